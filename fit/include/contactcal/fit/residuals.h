// The residuals of the closed-form fit models (models.cpp), templated for Ceres's automatic
// differentiation: r = model - data [SI] for point i of the physical parameters p.
#pragma once

#include <cmath>
#include <vector>

#include "contactcal/fit/models.h"

namespace contactcal {

// f_l = mu (f_n + f_a) on the points `rows` of `load` and `lateral`.
struct LineResidual {
  const std::vector<double>* load;
  const std::vector<double>* lateral;
  template <class T>
  bool operator()(const T* p, std::size_t i, T* r) const {
    r[0] = coulomb_line(p[0], p[1], (*load)[i]) - (*lateral)[i];
    return true;
  }
};

// Eq. 14 with lambda = a: f_l = mu (a_mean / r) (f_n + f_a), a_mean the mean Hertz radius of the
// substrate and indenter contacts at the applied load.
struct RollingContactRadiusResidual {
  const std::vector<double>* load;
  const std::vector<double>* lateral;
  std::vector<double> arm;  // a_mean / r per point
  template <class T>
  bool operator()(const T* p, std::size_t i, T* r) const {
    r[0] = arm[i] * coulomb_line(p[0], p[1], (*load)[i]) - (*lateral)[i];
    return true;
  }
};

// Eq. 15 on rail data: the torsion part of the lateral force, f_l - (predicted rolling part),
// equals mu_to (lambda / r) tan(alpha / 2) (f_s^n + f_a^to); arm = (lambda / r) tan(alpha / 2).
struct TorsionResidual {
  const std::vector<double>* load;
  std::vector<double> torsion_part, arm;
  template <class T>
  bool operator()(const T* p, std::size_t i, T* r) const {
    r[0] = arm[i] * coulomb_line(p[0], p[1], (*load)[i]) - torsion_part[i];
    return true;
  }
};

// value = b + c exp(-rms / d) (chapter, Fig. 10)
struct RoughnessResidual {
  const std::vector<double>* rms;
  const std::vector<double>* value;
  template <class T>
  bool operator()(const T* p, std::size_t i, T* r) const {
    using std::exp;
    r[0] = p[0] + p[1] * exp(-(*rms)[i] / p[2]) - (*value)[i];
    return true;
  }
};

// Hertz (Johnson 1985 Eq. 4.22) with a contact offset and an optional DMT pull-off:
// F = (4/3) E* sqrt(R) (delta - delta_0)^(3/2) - f_pull for delta > delta_0. E* and R enter only
// as E* sqrt(R): p[0] is E* with R `fixed`, or (fits_radius) R with E* `fixed`.
template <bool PullOff>
struct HertzResidual {
  const std::vector<double>* depth;
  const std::vector<double>* load;
  double fixed;  // R [m], or E* [Pa] when fits_radius
  bool fits_radius = false;
  template <class T>
  bool operator()(const T* p, std::size_t i, T* r) const {
    using std::sqrt;
    const T d = (*depth)[i] - p[1];
    const T modulus_root_radius = fits_radius ? T(fixed * sqrt(p[0])) : T(p[0] * std::sqrt(fixed));
    T f = d > 0.0 ? T(4.0 / 3.0) * modulus_root_radius * d * sqrt(d) : T(0.0);
    if constexpr (PullOff) f -= p[2];
    r[0] = f - (*load)[i];
    return true;
  }
};

// The neck radius of the unloaded sinter law (models.h); Frenkel is n = 1 (one parameter).
template <bool Frenkel>
struct SinterClosedResidual {
  const std::vector<double>* time;
  const std::vector<double>* neck;
  double harmonic_mean_radius, delta_star;
  template <class T>
  bool operator()(const T* p, std::size_t i, T* r) const {
    T n(1.0);
    if constexpr (!Frenkel) n = p[1];
    r[0] = sinter_neck_radius(p[0], n, (*time)[i], harmonic_mean_radius, delta_star) - (*neck)[i];
    return true;
  }
};

// The neck radius of the modified Frenkel model (models.h), one parameter tau.
struct ModifiedFrenkelResidual {
  const std::vector<double>* time;
  const std::vector<double>* neck;
  double harmonic_mean_radius, delta_star;
  template <class T>
  bool operator()(const T* p, std::size_t i, T* r) const {
    r[0] = modified_frenkel_neck_radius(p[0], (*time)[i], harmonic_mean_radius, delta_star) -
           (*neck)[i];
    return true;
  }
};

}  // namespace contactcal
