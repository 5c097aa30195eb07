// Sliding slot: the lateral force f^l of chapter Eq. 10a with the Coulomb yield of Eq. 11a,
// |f^l| <= mu (f^n + f_a), on the non-adhesive normal force f^n + f_a = f_ep - gamma^n v^n.
//
// Each sub-model provides
//   Vec3<T> force(geometry, sliding_velocity, increment, normal_load, state)  the force on i [N];
// it advances its history in `state` by the step's sliding displacement `increment`.
#pragma once

#include <cmath>
#include <string_view>

#include "contactcal/contact/geometry.h"
#include "contactcal/contact/kinematics.h"
#include "contactcal/contact/parameters.h"
#include "contactcal/contact/state.h"

namespace contactcal {

// Spring-dashpot with Coulomb yield (Luding 2008 Sec. 2.3; chapter Eq. 10a, 11a): the spring xi is
// advanced by the step's relative displacement `increment` (v^l dt at the step's midpoint), the
// trial force -k xi - gamma v^l is cut to the yield limit, and the spring is then set to what the
// cut force implies, xi = -(f + gamma v^l) / k. The dashpot sees `velocity`, the velocity at the
// end of the step. V is Vec3<T> for the sliding and rolling springs, or T for the torsion spring,
// whose force, spring and velocity all lie along the normal (their signed lengths).
template <class T, class V>
CONTACTCAL_INLINE V spring_dashpot_with_yield(const T& stiffness, const T& damping, const T& limit,
                                              const V& velocity, const V& increment, V& spring,
                                              MaskOf<T>& yielded) {
  spring += increment;
  V force = -stiffness * spring - damping * velocity;
  // Compare squares first: the square root is only needed when the contact yields.
  const T magnitude_squared = squared_magnitude(force);
  // A local copy: `yielded` lives in the history, which Eigen's packet stores may alias.
  const MaskOf<T> yields = magnitude_squared > limit * limit;
  yielded = yields;
  if (!any_lane(yields)) return force;
  const T magnitude = magnitude_from_square(force, magnitude_squared);
  // With s = limit / |f|: f' = s f and xi' = -(f' + gamma v) / k = s xi - (1 - s) (gamma / k) v.
  // gamma / k depends on the parameters alone: a force loop computes it once, and the chain from
  // the spring to the cut force has one square root and one division.
  const T scale = limit / magnitude;
  V cut_spring = scale * spring - ((1.0 - scale) * (damping / stiffness)) * velocity;
  const auto stiff = stiffness > 0.0;
  // Without a spring (k = 0) the force is the cut dashpot alone and the spring stays at zero.
  if (!all_lanes(stiff)) cut_spring = choose(stiff, cut_spring, zero_of<V>());
  spring = choose(yields, cut_spring, spring);
  return choose(yields, V(scale * force), force);
}

// Frictionless contact: no lateral force.
template <class T>
struct NoSliding {
  using Scalar = T;
  template <class U>
  using Rebind = NoSliding<U>;
  static constexpr std::string_view model_name = "none";
  template <class Self, class V>
  static void visit(Self&, V&&) {}
  Vec3<T> force(const ContactGeometry<T>&, const Vec3<T>&, const Vec3<T>&, const T&,
                ContactState<T>&) const {
    return Vec3<T>::Zero();
  }
};

template <class T>
struct LinearSliding {
  using Scalar = T;
  template <class U>
  using Rebind = LinearSliding<U>;
  static constexpr std::string_view model_name = "linear";
  T stiffness{};  // k^l
  T damping{};    // gamma^l
  T mu{};         // mu^l

  template <class Self, class V>
  static void visit(Self& self, V&& visitor) {
    visitor(ParameterInfo{"stiffness", "N/m", "tangential spring stiffness k^l", kRequired,
                          kNonNegative},
            self.stiffness);
    visitor(ParameterInfo{"damping", "N s/m", "tangential damping gamma^l", 0.0, kNonNegative},
            self.damping);
    visitor(ParameterInfo{"mu", "1", "sliding friction coefficient mu^l (Eq. 11a)", kRequired,
                          kNonNegative},
            self.mu);
  }

  // Inlined by name: the bed's flattened packed pair loop had called it out of line (GCC 12).
  CONTACTCAL_INLINE Vec3<T> force(const ContactGeometry<T>&, const Vec3<T>& velocity,
                                  const Vec3<T>& increment, const T& normal_load,
                                  ContactState<T>& s) const {
    return spring_dashpot_with_yield(stiffness, damping, T(mu * normal_load), velocity, increment,
                                     s.sliding_spring, s.sliding_yielded);
  }
};

// Mindlin (1949) no-slip stiffness k^l = 8 G* a (chapter Eq. 12) on the spring displacement, as
// LAMMPS's `tangential mindlin` does; G* from the materials unless given.
template <class T>
struct MindlinSliding {
  using Scalar = T;
  template <class U>
  using Rebind = MindlinSliding<U>;
  static constexpr std::string_view model_name = "mindlin";
  T shear_modulus{};  // G*
  T damping{};
  T mu{};

  template <class Self, class V>
  static void visit(Self& self, V&& visitor) {
    visitor(ParameterInfo{"shear_modulus", "Pa",
                          "G*, 1/G* = (2-nu_i)/G_i + (2-nu_j)/G_j; omit to take it from the "
                          "materials",
                          kRequired, kPositive, true},
            self.shear_modulus);
    visitor(ParameterInfo{"damping", "N s/m", "tangential damping gamma^l", 0.0, kNonNegative},
            self.damping);
    visitor(ParameterInfo{"mu", "1", "sliding friction coefficient mu^l (Eq. 11a)", kRequired,
                          kNonNegative},
            self.mu);
  }

  CONTACTCAL_INLINE Vec3<T> force(const ContactGeometry<T>& g, const Vec3<T>& velocity,
                                  const Vec3<T>& increment, const T& normal_load,
                                  ContactState<T>& s) const {
    // Eq. 12
    const T stiffness = 8.0 * shear_modulus * g.contact_radius();
    return spring_dashpot_with_yield(stiffness, damping, T(mu * normal_load), velocity, increment,
                                     s.sliding_spring, s.sliding_yielded);
  }
};

// Mindlin-Deresiewicz (1953) as simplified by Thornton, Cummins & Cleary (2013), Powder Technol.
// 233:30-46, Sec. 2.2: dT = 8 G* a theta d(xi), with theta = (1 - |T - T_r| / (c mu N))^(1/3), where
// T_r is the force at the last reversal of the loading direction (0 on virgin loading) and c = 1 on
// virgin loading, 2 after a reversal. The normal-load-change term of the full model is left out
// (TCC 2013 show it matters little); the force is carried incrementally, as the chapter requires
// for a history-dependent stiffness. Stiffness at a reversal is 8 G* a, the Mindlin value.
template <class T>
struct MindlinDeresiewiczSliding {
  using Scalar = T;
  template <class U>
  using Rebind = MindlinDeresiewiczSliding<U>;
  static constexpr std::string_view model_name = "mindlin_deresiewicz";
  T shear_modulus{};
  T mu{};

  template <class Self, class V>
  static void visit(Self& self, V&& visitor) {
    visitor(ParameterInfo{"shear_modulus", "Pa",
                          "G*, 1/G* = (2-nu_i)/G_i + (2-nu_j)/G_j; omit to take it from the "
                          "materials",
                          kRequired, kPositive, true},
            self.shear_modulus);
    visitor(ParameterInfo{"mu", "1", "sliding friction coefficient mu^l (Eq. 11a)", kRequired,
                          kNonNegative},
            self.mu);
  }

  Vec3<T> force(const ContactGeometry<T>& g, const Vec3<T>&, const Vec3<T>& increment,
                const T& normal_load, ContactState<T>& s) const {
    using std::cbrt;
    Vec3<T>& f = s.tangential_force;
    f = rotate_into_tangent_plane(f, g.normal);
    s.reversal_force = rotate_into_tangent_plane(s.reversal_force, g.normal);
    const T limit = mu * normal_load;
    if (!(limit > 0.0)) {
      f.setZero();
      s.sliding_yielded = true;
      return f;
    }
    // The force on i opposes the displacement: loading means the increment drives f further from
    // the reversal force; a reversal when it drives f back towards it.
    const Vec3<T> from_reversal = f - s.reversal_force;
    if (dot_of(from_reversal, Vec3<T>(-increment)) < 0.0 &&
        squared_norm_of(from_reversal) > 0.0) {
      s.reversal_force = f;
      s.virgin_tangential_loading = false;
    }
    const double c = s.virgin_tangential_loading ? 1.0 : 2.0;
    const T span = safe_norm(Vec3<T>(f - s.reversal_force));
    const T remaining = max_of(T(1.0 - span / (c * limit)), T(0.0));
    const T theta = value_of(remaining) > 0.0 ? cbrt(remaining) : T(0.0);
    f -= 8.0 * shear_modulus * g.contact_radius() * theta * increment;
    const T magnitude = safe_norm(f);
    s.sliding_yielded = !(magnitude < limit);
    if (s.sliding_yielded && magnitude > 0.0) f *= limit / magnitude;
    return f;
  }
};

}  // namespace contactcal
