// Sinter slot: a viscous rate on the plastic overlap (chapter Eq. 13),
//   d(delta_p)/dt = f_ep r_bar / (n f_a tau) (r_bar / x)^(n-1),  x = sqrt(r_bar delta),
// capped at delta_* of the plastic normal law. f_ep is the elasto-plastic repulsion (reading
// notes: for an unloaded contact it balances f_a). Each sub-model provides
//   T rate(geometry, repulsion, pull_off, temperature)   [m/s].
#pragma once

#include <cmath>
#include <string_view>

#include "contactcal/contact/geometry.h"
#include "contactcal/contact/parameters.h"

namespace contactcal {

template <class T>
T sinter_rate(const ContactGeometry<T>& g, const T& repulsion, const T& pull_off, const T& tau,
              const T& exponent) {
  using std::pow;
  const auto sintering = g.overlap > 0.0 && repulsion > 0.0 && pull_off > 0.0;
  if (!any_lane(sintering)) return T(0.0);
  const T neck = g.neck_radius();
  // Eq. 13
  const T rate = repulsion * g.harmonic_mean_radius / (exponent * pull_off * tau);
  if (all_lanes(exponent == 1.0)) return choose(sintering, rate, T(0.0));
  return choose(sintering, T(rate * pow(T(g.harmonic_mean_radius / neck), T(exponent - 1.0))),
                T(0.0));
}

template <class T>
struct NoSinter {
  using Scalar = T;
  template <class U>
  using Rebind = NoSinter<U>;
  static constexpr std::string_view model_name = "none";
  template <class Self, class V>
  static void visit(Self&, V&&) {}
  T rate(const ContactGeometry<T>&, const T&, const T&, double) const { return T(0.0); }
};

template <class T>
struct PowerLawSinter {
  using Scalar = T;
  template <class U>
  using Rebind = PowerLawSinter<U>;
  static constexpr std::string_view model_name = "power_law";
  T tau{};  // sintering time scale
  T n{};    // sintering exponent: 1 viscous (Frenkel), 3 surface sintering

  template <class Self, class V>
  static void visit(Self& self, V&& visitor) {
    visitor(ParameterInfo{"tau", "s", "sintering time scale tau (Eq. 13)", kRequired, kPositive},
            self.tau);
    visitor(ParameterInfo{"n", "1", "sintering exponent n (1 viscous, 3 surface)", 1.0, kPositive},
            self.n);
  }
  T rate(const ContactGeometry<T>& g, const T& repulsion, const T& pull_off, double) const {
    return sinter_rate(g, repulsion, pull_off, tau, n);
  }
};

// Eq. 13 with tau following temperature through Williams-Landel-Ferry (1955):
// log10(tau(T) / tau_ref) = -C1 (T - T_ref) / (C2 + T - T_ref); no sintering where C2 + T - T_ref <= 0.
template <class T>
struct WlfPowerLawSinter {
  using Scalar = T;
  template <class U>
  using Rebind = WlfPowerLawSinter<U>;
  static constexpr std::string_view model_name = "power_law_wlf";
  T tau_ref{};
  T reference_temperature{};
  T c1{};
  T c2{};
  T n{};

  template <class Self, class V>
  static void visit(Self& self, V&& visitor) {
    visitor(ParameterInfo{"tau_ref", "s", "sintering time scale at the reference temperature",
                          kRequired, kPositive},
            self.tau_ref);
    visitor(ParameterInfo{"reference_temperature", "K", "WLF reference temperature T_ref",
                          kRequired, kPositive},
            self.reference_temperature);
    visitor(ParameterInfo{"c1", "1", "WLF constant C1 (17.44 universal)", 17.44, kPositive},
            self.c1);
    visitor(ParameterInfo{"c2", "K", "WLF constant C2 (51.6 K universal)", 51.6, kPositive},
            self.c2);
    visitor(ParameterInfo{"n", "1", "sintering exponent n (1 viscous, 3 surface)", 1.0, kPositive},
            self.n);
  }
  T time_scale(double temperature) const {
    using std::pow;
    const T shift = temperature - reference_temperature;
    if (!(c2 + shift > 0.0)) return T(kInfinity);
    return tau_ref * pow(T(10.0), -c1 * shift / (c2 + shift));
  }
  T rate(const ContactGeometry<T>& g, const T& repulsion, const T& pull_off,
         double temperature) const {
    const T tau = time_scale(temperature);
    if (!(value_of(tau) < kInfinity)) return T(0.0);
    return sinter_rate(g, repulsion, pull_off, tau, n);
  }
};

}  // namespace contactcal
