// The fit models of DESIGN.md's table, each from measured tables to a FitResult plus the series a
// plot of fit against data needs. Closed forms use automatic differentiation; replay fits
// (replay.h) run a protocol.
#pragma once

#include <cmath>
#include <string>
#include <type_traits>
#include <vector>

#include "contactcal/data/table.h"
#include "contactcal/fit/least_squares.h"

namespace contactcal {

// The label of a table's points in plots and curve files: its file name (messages keep the path
// it was read from).
std::string data_label(const Table& table);

// One line or point set of a plot.
struct Series {
  std::string label;
  std::vector<double> x, y, sigma;  // SI
  bool is_model = false;            // a line (the fit) rather than points (the data)
};

struct FitOutput {
  FitResult result;
  std::string x_name, x_unit, y_name, y_unit;  // SI units of the series
  std::vector<Series> series;
  std::vector<std::string> notes;  // e.g. the contact radius a rolling fit with lambda = a used
  // The measured column the fit compares with, whose NAME_sigma weights it: y_name unless the
  // plotted quantity is derived from it (torsion: from lateral_force).
  std::string data_column;

  void set_axes(std::string x, std::string x_si_unit, std::string y, std::string y_si_unit) {
    x_name = std::move(x);
    x_unit = std::move(x_si_unit);
    y_name = std::move(y);
    y_unit = std::move(y_si_unit);
  }
};

struct FitSettings {
  std::string lambda = "r";  // rolling, torsion: "r" or "a"
  bool pull_off = false;     // hertz: fit a DMT pull-off force too
  FitOptions options;
};

// Names accepted by fit_model, in DESIGN.md order.
const std::vector<std::string>& fit_model_names();

// Runs the fit `model` on `tables` (most models take one; rail takes one table with a rail_angle
// column). InputError for data that do not fit the model's columns; the result's `converged`
// says whether Ceres converged.
FitOutput fit_model(const std::string& model, const std::vector<Table>& tables,
                    const FitSettings& settings);

// Closed forms, exposed for tests and for the replay comparison.
// Eq. 11a / Eq. 14 with lambda = r: f_l = mu (f_n + f_a).
template <class T>
T coulomb_line(const T& mu, const T& adhesion, double normal_load) {
  return mu * (normal_load + adhesion);
}
// The sinter law's unloaded solution (reading notes): u = delta_p / r_bar =
// ((n+1) t / (2 n tau))^(2/(n+1)), neck x = r_bar sqrt(u), capped where delta_p reaches delta_*.
template <class T>
T sinter_neck_radius(const T& tau, const T& n, double time, double harmonic_mean_radius,
                     double delta_star) {
  using std::pow;
  using std::sqrt;
  T u = pow((n + 1.0) * time / (2.0 * n * tau), 2.0 / (n + 1.0));
  const double cap = delta_star / harmonic_mean_radius;
  if (u > cap) u = T(cap);
  return harmonic_mean_radius * sqrt(u);
}

// Modified Frenkel (Pokluda, Bellehumeur & Vlachopoulos, AIChE J. 43 (1997) 3253, Eq. 14):
// viscous coalescence of two equal spheres of initial radius a0 in the sintering angle theta
// (sin theta = x / a), with volume conservation a = a0 (4 / ((1 + cos)^2 (2 - cos)))^(1/3).
// Time is measured in tau = a0 eta / Gamma, so that at small angles theta^2 = t / tau and the
// neck x / a0 = sqrt(t / tau) is the chapter's Frenkel line with the same tau.
// Pokluda's rate d theta / d(t / tau) = 2^(-5/3) cos sin (2 - cos)^(1/3) / ((1 - cos)(1 + cos)^(1/3)).
double pokluda_angle_rate(double theta);
// theta at t / tau = s (s >= 0): the inverse of the integral of 1 / pokluda_angle_rate.
double pokluda_angle(double s);

namespace detail {
template <class T>
double scalar_part(const T& x) {
  if constexpr (std::is_same_v<T, double>) return x;
  else return x.a;  // ceres::Jet
}
}  // namespace detail

// The neck radius of the modified Frenkel model, x = a sin(theta); capped, like the power law,
// where the contact law's plastic overlap would reach delta_* (x* = sqrt(r_bar delta_*)), so that
// a comparison on the same data tests the growth law only. a0 = r_bar (exact for equal spheres).
template <class T>
T modified_frenkel_neck_radius(const T& tau, double time, double harmonic_mean_radius,
                               double delta_star) {
  using std::cos;
  using std::pow;
  using std::sin;
  const T s = time / tau;
  const double theta0 = pokluda_angle(detail::scalar_part(s));
  // Implicit function theorem: d theta / d s = Pokluda's rate, carried through the Jet part.
  const T theta = T(theta0) + (s - T(detail::scalar_part(s))) * pokluda_angle_rate(theta0);
  const T c = cos(theta);
  const T radius = harmonic_mean_radius * pow(4.0 / ((1.0 + c) * (1.0 + c) * (2.0 - c)), 1.0 / 3.0);
  T neck = radius * sin(theta);
  const double cap = std::sqrt(harmonic_mean_radius * delta_star);
  if (neck > cap) neck = T(cap);
  return neck;
}

}  // namespace contactcal
