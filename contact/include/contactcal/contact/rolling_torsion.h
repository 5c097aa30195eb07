// Rolling and torsion slots: spring-dashpot "forces" on the rolling and torsion displacements
// (chapter Eq. 10a), turned into torques by a length lambda (Eq. 10b), each with its own yield
// |M| <= mu lambda (f^n + f_a) (Eq. 11b).
//
// Torque on i: rolling M^ro = lambda^ro n x f^ro, torsion M^to = lambda^to f^to n with f^to the
// signed length of the torsion pseudo-force along n (the torsion's spring, velocity and force all
// lie along n, Eq. 3c); the counterpart receives the opposite couple. The chapter writes
// M^ro = (lambda/r) b x f^ro with the branch vector b, |b| = r; the unit-normal form used here
// makes Eq. 11b hold exactly for any radius.
#pragma once

#include <array>
#include <string_view>
#include <type_traits>

#include "contactcal/contact/sliding.h"

namespace contactcal {

enum class LengthScale {
  radius,         // lambda = R*, the reduced radius (the sphere radius against a flat)
  contact_radius  // lambda = a = sqrt(R* delta)
};
inline constexpr std::array<std::string_view, 2> kLengthScaleNames{"radius", "contact_radius"};

template <class T>
T torque_length(LengthScale scale, const ContactGeometry<T>& g) {
  return scale == LengthScale::radius ? g.reduced_radius : g.contact_radius();
}

template <class T>
struct NoTorque {
  using Scalar = T;
  template <class U>
  using Rebind = NoTorque<U>;
  static constexpr std::string_view model_name = "none";
  template <class Self, class V>
  static void visit(Self&, V&&) {}
  template <class V>
  Vec3<T> torque(const ContactGeometry<T>&, const V&, const V&, const T&, V&) const {
    return Vec3<T>::Zero();
  }
};

// Shared by the rolling and the torsion slot (same law, different displacement and arm).
template <class T, bool IsTorsion>
struct LinearTorque {
  using Scalar = T;
  template <class U>
  using Rebind = LinearTorque<U, IsTorsion>;
  static constexpr std::string_view model_name = "linear";
  T stiffness{};  // k^ro or k^to
  T damping{};    // gamma^ro or gamma^to
  T mu{};         // mu^ro or mu^to
  LengthScale lambda = LengthScale::radius;

  template <class Self, class V>
  static void visit(Self& self, V&& visitor) {
    visitor(ParameterInfo{"stiffness", "N/m",
                          IsTorsion ? "torsion spring stiffness k^to" : "rolling spring stiffness k^ro",
                          kRequired, kNonNegative},
            self.stiffness);
    visitor(ParameterInfo{"damping", "N s/m",
                          IsTorsion ? "torsion damping gamma^to" : "rolling damping gamma^ro", 0.0,
                          kNonNegative},
            self.damping);
    visitor(ParameterInfo{"mu", "1",
                          IsTorsion ? "torsion friction coefficient mu^to (Eq. 11b)"
                                    : "rolling friction coefficient mu^ro (Eq. 11b)",
                          kRequired, kNonNegative},
            self.mu);
    visitor(ChoiceInfo{"lambda", "length scale of Eq. 10b: radius (R*) or contact_radius (a)",
                       kLengthScaleNames, 0},
            self.lambda);
  }

  // Rolling: vectors in the tangent plane. Torsion: the signed lengths along the normal of the
  // spring, velocity and pseudo-force (Eq. 3c), which all lie along it.
  using Displacement = std::conditional_t<IsTorsion, T, Vec3<T>>;

  // The torque on i [N m]; advances `spring` by the step's `increment` (Eq. 5) with the yield of
  // Eq. 11b; the dashpot sees `velocity`.
  Vec3<T> torque(const ContactGeometry<T>& g, const Displacement& velocity,
                 const Displacement& increment, const T& normal_load, Displacement& spring) const {
    const T arm = torque_length(lambda, g);
    // Eq. 11b: |M| <= mu lambda (f^n + f_a)  <=>  |f| <= mu (f^n + f_a).
    MaskOf<T> yielded = false;
    const Displacement pseudo_force =
        spring_dashpot_with_yield(stiffness, damping, T(mu * normal_load), velocity, increment, spring,
                                  yielded);
    // Eq. 10b
    if constexpr (IsTorsion)
      return Vec3<T>((arm * pseudo_force) * g.normal);
    else
      return arm * g.normal.cross(pseudo_force);
  }
};

template <class T>
using LinearRolling = LinearTorque<T, false>;
template <class T>
using LinearTorsion = LinearTorque<T, true>;

}  // namespace contactcal
