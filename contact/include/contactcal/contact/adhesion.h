// Adhesion slot: f_a of chapter Eq. 6, subtracted from the normal force.
//
// Each sub-model provides T force(geometry) [N] (>= 0, attractive), T pull_off(geometry) [N]
// (its value in contact, used by the sinter law) and double range() [m], the gap up to which it
// still acts (the integrator keeps such contacts open).
#pragma once

#include <numbers>
#include <string_view>

#include "contactcal/contact/geometry.h"
#include "contactcal/contact/parameters.h"

namespace contactcal {

template <class T>
struct NoAdhesion {
  using Scalar = T;
  template <class U>
  using Rebind = NoAdhesion<U>;
  static constexpr std::string_view model_name = "none";
  template <class Self, class V>
  static void visit(Self&, V&&) {}
  T force(const ContactGeometry<T>&) const { return T(0.0); }
  T pull_off(const ContactGeometry<T>&) const { return T(0.0); }
  double range() const { return 0.0; }
};

// Chapter Eq. 9: f_a = f_pull for delta >= 0, k_c delta + f_pull down to delta = -f_pull/k_c, then 0.
template <class T>
struct LinearReversibleAdhesion {
  using Scalar = T;
  template <class U>
  using Rebind = LinearReversibleAdhesion<U>;
  static constexpr std::string_view model_name = "linear_reversible";
  T f_pull{};  // pull-off force
  T k_c{};     // stiffness of the tensile tail; the chapter uses k_c = k1

  template <class Self, class V>
  static void visit(Self& self, V&& visitor) {
    visitor(ParameterInfo{"f_pull", "N", "pull-off force f_pull (Eq. 9)", kRequired, kNonNegative},
            self.f_pull);
    visitor(ParameterInfo{"k_c", "N/m",
                          "stiffness of the tensile tail (Eq. 9); omit to use the normal slot's "
                          "stiffness or k1, as the chapter does",
                          kRequired, kPositive, true},
            self.k_c);
  }

  T force(const ContactGeometry<T>& g) const {
    const auto in_tail = g.overlap < 0.0;
    if (!any_lane(in_tail)) return f_pull;
    const T tail = k_c * g.overlap + f_pull;
    return choose(in_tail, choose(tail > 0.0, tail, T(0.0)), f_pull);
  }
  T pull_off(const ContactGeometry<T>&) const { return f_pull; }
  double range() const { return parameter_value(f_pull) / parameter_value(k_c); }
};

// Derjaguin-Muller-Toporov: f_a = 2 pi w R* in contact, 0 outside (DMT 1975; Johnson 1985 Sec. 5.5).
template <class T>
struct DmtAdhesion {
  using Scalar = T;
  template <class U>
  using Rebind = DmtAdhesion<U>;
  static constexpr std::string_view model_name = "dmt";
  T work_of_adhesion{};  // w = 2 gamma_surface

  template <class Self, class V>
  static void visit(Self& self, V&& visitor) {
    visitor(ParameterInfo{"work_of_adhesion", "J/m^2", "work of adhesion w (pull-off 2 pi w R*)",
                          kRequired, kNonNegative},
            self.work_of_adhesion);
  }

  T pull_off(const ContactGeometry<T>& g) const {
    return 2.0 * std::numbers::pi * work_of_adhesion * g.reduced_radius;
  }
  T force(const ContactGeometry<T>& g) const {
    return choose(g.overlap > 0.0, pull_off(g), T(0.0));
  }
  double range() const { return 0.0; }
};

}  // namespace contactcal
