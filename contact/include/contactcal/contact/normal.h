// Normal slot: the repulsive (elastic or elasto-plastic) force f_ep and the normal dissipation of
// chapter Eq. 6, f^n = f_ep - gamma^n v^n - f_a. Adhesion f_a is its own slot (adhesion.h).
//
// Each sub-model provides
//   T repulsion(geometry, state)        f_ep [N], updating the plastic history in `state`;
//   T damping(geometry)                  gamma^n [N s/m];
//   double collision_time(m, R*, v)      for the time-step rule [s].
#pragma once

#include <array>
#include <cmath>
#include <numbers>
#include <string_view>

#include "contactcal/contact/geometry.h"
#include "contactcal/contact/parameters.h"
#include "contactcal/contact/state.h"

namespace contactcal {

// Linear spring-dashpot (chapter "Normal Contact Force", Luding 2008 Eq. 3).
template <class T>
struct LinearNormal {
  using Scalar = T;
  template <class U>
  using Rebind = LinearNormal<U>;
  static constexpr std::string_view model_name = "linear";
  T stiffness{};  // k^n
  T damping{};    // gamma^n

  template <class Self, class V>
  static void visit(Self& self, V&& visitor) {
    visitor(ParameterInfo{"stiffness", "N/m", "normal spring stiffness k^n", kRequired, kPositive},
            self.stiffness);
    visitor(ParameterInfo{"damping", "N s/m", "normal viscous damping gamma^n", 0.0, kNonNegative},
            self.damping);
  }

  T repulsion(const ContactGeometry<T>& g, ContactState<T>&) const {
    return choose(g.overlap > 0.0, T(stiffness * g.overlap), T(0.0));
  }
  T damping_coefficient(const ContactGeometry<T>&) const { return damping; }
  double collision_time(double effective_mass, double, double) const;
};

// Spring-dashpot constants from a collision time t_c and restitution e (Luding 2008 Eq. 4-5):
// eta = -ln(e)/t_c, k = m (pi^2/t_c^2 + eta^2), gamma = 2 m eta.
struct SpringDashpot {
  double stiffness;  // N/m
  double damping;    // N s/m
};
SpringDashpot spring_dashpot_from_collision(double collision_time, double restitution,
                                            double effective_mass);
// The inverse: t_c = pi / sqrt(k/m - eta^2), e = exp(-eta t_c), eta = gamma/(2m).
double linear_collision_time(double stiffness, double damping, double effective_mass);
double linear_restitution(double stiffness, double damping, double effective_mass);

// Hertz (chapter "Normal Contact Force"; Johnson 1985 Eq. 4.22):
// f_ep = (4/3) E* sqrt(R*) delta^(3/2), secant stiffness (4/3) E* a.
// Damping after Tsuji, Tanaka & Ishida (1992): gamma^n = alpha(e) sqrt(m (4/3) E* a), whose
// restitution is independent of the impact speed; alpha(e) is solved exactly (tsuji_alpha).
template <class T>
struct HertzNormal {
  using Scalar = T;
  template <class U>
  using Rebind = HertzNormal<U>;
  static constexpr std::string_view model_name = "hertz";
  T effective_modulus{};  // E*; NaN: from the particle and surface materials
  T restitution{};        // e
  T tsuji_alpha{};        // alpha(e); NaN: solved from the restitution by resolve()

  template <class Self, class V>
  static void visit(Self& self, V&& visitor) {
    visitor(ParameterInfo{"effective_modulus", "Pa",
                          "E*, 1/E* = (1-nu_i^2)/E_i + (1-nu_j^2)/E_j; omit to take it from the "
                          "materials",
                          kRequired, kPositive, true},
            self.effective_modulus);
    visitor(ParameterInfo{"restitution", "1",
                          "normal restitution e of the Tsuji dashpot (1: elastic)", 1.0,
                          kRestitution},
            self.restitution);
    visitor(ParameterInfo{"tsuji_alpha", "1",
                          "alpha of the Tsuji dashpot; omit to solve it from the restitution",
                          kRequired, kNonNegative, true},
            self.tsuji_alpha);
  }

  T repulsion(const ContactGeometry<T>& g, ContactState<T>&) const {
    using std::sqrt;
    if (!(g.overlap > 0.0)) return T(0.0);
    return (4.0 / 3.0) * effective_modulus * sqrt(g.reduced_radius) * g.overlap * sqrt(g.overlap);
  }
  T damping_coefficient(const ContactGeometry<T>& g) const {
    using std::sqrt;
    if (!(tsuji_alpha > 0.0) || !(g.overlap > 0.0)) return T(0.0);
    return tsuji_alpha * sqrt(g.effective_mass * (4.0 / 3.0) * effective_modulus * g.contact_radius());
  }
  double collision_time(double effective_mass, double reduced_radius, double impact_speed) const;
};

// alpha(e) of the Tsuji dashpot: the root of e(alpha) = e of the dimensionless collision
// xi'' = -xi^(3/2) - alpha xi^(1/4) xi', xi(0) = 0, xi'(0) = 1 (speed independent).
double tsuji_alpha_for(double restitution);
// Elastic Hertz impact (Johnson 1985, Sec. 11.4): maximum overlap
// (15 m v^2 / (16 E* sqrt(R*)))^(2/5), maximum force (4/3) E* sqrt(R*) delta_max^(3/2),
// duration 2.9432 delta_max / v.
double hertz_max_overlap(double effective_modulus, double reduced_radius, double effective_mass,
                         double impact_speed);
double hertz_contact_duration(double effective_modulus, double reduced_radius,
                              double effective_mass, double impact_speed);

// Which plastic-overlap rule luding_plastic follows (reading notes, "The plastic model").
enum class PlasticForm {
  chapter,    // Eq. 7-8: k from the plastic overlap with the power psi, plateau at delta_*
  luding2008  // Luding 2008 / MercuryDPM: k from the maximum overlap, delta_0 = (1 - k1/k2) d_max
};
inline constexpr std::array<std::string_view, 2> kPlasticFormNames{"chapter", "luding2008"};

// Elasto-plastic normal force (chapter Eq. 7-8; Luding 2008, Granular Matter 10:235, Eq. 6-8).
template <class T>
struct LudingPlasticNormal {
  using Scalar = T;
  template <class U>
  using Rebind = LudingPlasticNormal<U>;
  static constexpr std::string_view model_name = "luding_plastic";
  T k1{};         // loading stiffness
  T k_max{};      // k_*: largest unloading stiffness
  T delta_max{};  // delta_*: plastic overlap (chapter) or maximum overlap (luding2008) of k_max
  T psi{};        // power of Eq. 7
  T damping{};    // gamma^n
  PlasticForm form = PlasticForm::chapter;

  template <class Self, class V>
  static void visit(Self& self, V&& visitor) {
    visitor(ParameterInfo{"k1", "N/m", "loading stiffness k_1", kRequired, kPositive}, self.k1);
    visitor(ParameterInfo{"k_max", "N/m", "largest unloading stiffness k_* (> k1)", kRequired,
                          kPositive},
            self.k_max);
    visitor(ParameterInfo{"delta_max", "m",
                          "delta_*: plastic overlap (form chapter) or maximum overlap (form "
                          "luding2008) at which the unloading stiffness reaches k_max",
                          kRequired, kPositive},
            self.delta_max);
    visitor(ParameterInfo{"psi", "1", "power of Eq. 7 (1: Luding 2008, 0: Walton)", 1.0,
                          kNonNegative},
            self.psi);
    visitor(ParameterInfo{"damping", "N s/m", "normal viscous damping gamma^n", 0.0, kNonNegative},
            self.damping);
    visitor(ChoiceInfo{"form", "plastic-overlap rule: chapter (Eq. 7-8) or luding2008",
                       kPlasticFormNames, 0},
            self.form);
  }

  void check(std::string_view where) const {
    if (!(k_max > k1))
      throw InputError(std::string(where) + ".luding_plastic.k_max = " +
                       detail::format_number(value_of(k_max)) +
                       " N/m must exceed k1 = " + detail::format_number(value_of(k1)) + " N/m");
  }

  // Eq. 7: k(delta_p) = k1 + (k_* - k1) (delta_p / delta_*)^psi; psi = 0 is Walton's constant k_*.
  T unloading_stiffness(const T& plastic_overlap) const {
    using std::pow;
    if (all_lanes(psi == 0.0)) return k_max;
    const auto plastic = plastic_overlap > 0.0;
    if (!any_lane(plastic)) return k1;
    const T ratio = min_of(T(plastic_overlap / delta_max), T(1.0));
    const T stiffness = all_lanes(psi == 1.0) ? T(k1 + (k_max - k1) * ratio)
                                              : T(k1 + (k_max - k1) * pow(ratio, psi));
    return choose(plastic, stiffness, k1);
  }

  // The loading-branch overlap whose plastic overlap is p: k(p)(delta - p) = k1 delta solved for
  // delta, D(p) = k(p) p / (k(p) - k1) = p + k1 p^(1-psi) / c, with c = (k_* - k1) / delta_*^psi.
  template <class U>
  static U loading_overlap(const U& p, const U& k1_, const U& k_max_, const U& delta_max_,
                           const U& psi_) {
    using std::pow;
    const U c = (k_max_ - k1_) / pow(delta_max_, psi_);
    return p + k1_ * pow(p, 1.0 - psi_) / c;
  }
  template <class U>
  static U loading_overlap_slope(const U& p, const U& k1_, const U& k_max_, const U& delta_max_,
                                 const U& psi_) {
    using std::pow;
    const U c = (k_max_ - k1_) / pow(delta_max_, psi_);
    return 1.0 + k1_ * (1.0 - psi_) * pow(p, -psi_) / c;
  }

  // Largest root of Eq. 8's k(p)(delta - p) = k1 delta on [0, delta_*] (reading notes): p = 0 is
  // always a root; the physical branch is the one that grows with delta. Returns delta_* on the
  // plateau and `current` when delta is below the yield overlap of the current branch. V is
  // double, or a Pack (the closed forms for psi = 1 and 0 on all lanes, Newton lane by lane).
  template <class V>
  V plastic_overlap_on_loading(const V& overlap, const V& current) const {
    const double k1v = parameter_value(k1), kmv = parameter_value(k_max),
                 dmv = parameter_value(delta_max), psiv = parameter_value(psi);
    // Plateau: D(delta_*) = k_* delta_* / (k_* - k1). Compared multiplied out (k_* > k1): the
    // elastic path of the hot loop then needs no division.
    const double gap = kmv - k1v;
    const auto plateau = overlap * gap >= kmv * dmv;
    if (all_lanes(plateau)) return V(dmv);
    V updated = current;
    if (psiv == 1.0) {
      const auto yields = (overlap - current) * gap > k1v * dmv;
      if (any_lane(yields)) updated = choose(yields, V(overlap - k1v * dmv / gap), current);
    } else if (psiv == 0.0) {
      updated = max_of(current, V((1.0 - k1v / kmv) * overlap));
    } else {
      updated = lane_by_lane(
          [&](double o, double c) { return plastic_overlap_by_newton(o, c); }, overlap, current);
    }
    return choose(plateau, V(dmv), updated);
  }

  // plastic_overlap_on_loading for psi other than 0 and 1, below the plateau.
  double plastic_overlap_by_newton(double overlap, double current) const {
    const double k1v = parameter_value(k1), kmv = parameter_value(k_max),
                 dmv = parameter_value(delta_max), psiv = parameter_value(psi);
    // D is increasing above p_min (p_min = 0 for psi < 1; D'(p_min) = 0 for psi > 1).
    const double c = (kmv - k1v) / std::pow(dmv, psiv);
    const double p_min = psiv > 1.0 ? std::pow(k1v * (psiv - 1.0) / c, 1.0 / psiv) : 0.0;
    double lo = std::max(current, p_min);
    if (lo >= dmv) return dmv;
    if (lo > 0.0 && loading_overlap(lo, k1v, kmv, dmv, psiv) >= overlap) return current;
    double hi = dmv;
    // Safeguarded Newton on D(p) = delta, D increasing on [lo, hi].
    double p = 0.5 * (lo + hi);
    for (int iteration = 0; iteration < 100; ++iteration) {
      const double residual = loading_overlap(p, k1v, kmv, dmv, psiv) - overlap;
      if (residual > 0.0) hi = p; else lo = p;
      const double slope = loading_overlap_slope(p, k1v, kmv, dmv, psiv);
      double next = p - residual / slope;
      if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
      if (std::abs(next - p) <= 1e-15 * dmv) {
        p = next;
        break;
      }
      p = next;
    }
    return std::max(current, p);
  }

  T repulsion(const ContactGeometry<T>& g, ContactState<T>& s) const {
    const T& delta = g.overlap;
    if (form == PlasticForm::luding2008) {
      // Luding 2008 Eq. 7: k2 = k1 + (k2max - k1) (delta_max / delta_max*)^psi, capped at k2max;
      // delta_0 = (1 - k1/k2) delta_max; f = k2 (delta - delta_0) below delta_max, k1 delta above.
      s.max_overlap = choose(delta > s.max_overlap, delta, s.max_overlap);
      using std::pow;
      const T ratio = min_of(T(s.max_overlap / delta_max), T(1.0));
      const T k2 = all_lanes(psi == 0.0) ? k_max : T(k1 + (k_max - k1) * pow(ratio, psi));
      s.plastic_overlap = (1.0 - k1 / k2) * s.max_overlap;
      return choose(delta > s.plastic_overlap, T(k2 * (delta - s.plastic_overlap)), T(0.0));
    }
    // Chapter Eq. 8, first case: new plastic deformation on the loading branch.
    const auto below_plateau = s.plastic_overlap < delta_max;
    if (any_lane(below_plateau)) {
      const auto updated =
          plastic_overlap_on_loading(value_of(delta), value_of(s.plastic_overlap));
      const auto grows = below_plateau && updated > value_of(s.plastic_overlap);
      if (any_lane(grows)) {
        T next;
        if (all_lanes(psi == 1.0)) {
          next = delta - k1 * delta_max / (k_max - k1);
        } else {
          // One Newton step in T carries the derivatives of the root (implicit function theorem).
          const T p(updated);
          next = p - (loading_overlap(p, k1, k_max, delta_max, psi) - delta) /
                         loading_overlap_slope(p, k1, k_max, delta_max, psi);
        }
        next = choose(updated >= value_of(delta_max), delta_max, next);
        s.plastic_overlap = choose(grows, next, s.plastic_overlap);
      }
    }
    // Chapter Eq. 8, second case: below delta_p the plastic overlap follows delta down.
    s.plastic_overlap =
        choose(delta < s.plastic_overlap, max_of(delta, T(0.0)), s.plastic_overlap);
    const auto loaded = delta > s.plastic_overlap;
    if (!any_lane(loaded)) return T(0.0);
    return choose(loaded, T(unloading_stiffness(s.plastic_overlap) * (delta - s.plastic_overlap)),
                  T(0.0));
  }
  T damping_coefficient(const ContactGeometry<T>&) const { return damping; }
  double collision_time(double effective_mass, double, double) const;
};

template <class T>
double LinearNormal<T>::collision_time(double effective_mass, double, double) const {
  return linear_collision_time(value_of(stiffness), value_of(damping), effective_mass);
}

template <class T>
double HertzNormal<T>::collision_time(double effective_mass, double reduced_radius,
                                      double impact_speed) const {
  return hertz_contact_duration(value_of(effective_modulus), reduced_radius, effective_mass,
                                impact_speed);
}

// The stiffest branch, k_*, sets the shortest collision time.
template <class T>
double LudingPlasticNormal<T>::collision_time(double effective_mass, double, double) const {
  return linear_collision_time(value_of(k_max), value_of(damping), effective_mass);
}

}  // namespace contactcal
