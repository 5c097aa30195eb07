#include "contactcal/fit/models.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <numbers>

#include "contactcal/contact/error.h"
#include "contactcal/contact/materials.h"
#include "contactcal/contact/parameters.h"
#include "contactcal/fit/replay.h"
#include "contactcal/fit/residuals.h"

namespace contactcal {

std::string data_label(const Table& table) {
  return std::filesystem::path(table.source).filename().string();
}

namespace {

void require_points(const Table& table, std::size_t parameters, const std::string& model) {
  if (table.rows() <= parameters)
    throw InputError(table.source + ": " + std::to_string(table.rows()) + " data rows for the " +
                     std::to_string(parameters) + " parameters of " + model +
                     ": expected more rows than parameters");
}

void require_positive(const Table& table, const TableColumn& column, const std::string& what) {
  for (std::size_t i = 0; i < column.values.size(); ++i)
    if (!(column.values[i] > 0.0))
      throw InputError(table.where(column, i) + ": " + column.name + ": expected " + what +
                       " > 0, found " + detail::format_number(column.values[i] / column.unit.factor) +
                       " " + column.unit.text);
}

const Table& single(const std::vector<Table>& tables, const std::string& model) {
  if (tables.size() != 1)
    throw InputError(model + ": expected one CSV file, got " + std::to_string(tables.size()));
  return tables.front();
}

// Least-squares line y = a + b x, for starting values.
std::pair<double, double> line_fit(const std::vector<double>& x, const std::vector<double>& y) {
  const double n = static_cast<double>(x.size());
  double mx = 0, my = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    mx += x[i] / n;
    my += y[i] / n;
  }
  double sxy = 0, sxx = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    sxy += (x[i] - mx) * (y[i] - my);
    sxx += (x[i] - mx) * (x[i] - mx);
  }
  const double slope = sxx > 0 ? sxy / sxx : 0.0;
  return {my - slope * mx, slope};
}

Series data_series(const std::string& label, const TableColumn& x, const TableColumn& y) {
  return {label, x.values, y.values, y.sigma, false};
}

Series model_series(const std::string& label, double x0, double x1,
                    const std::function<double(double)>& f) {
  Series s{label, {}, {}, {}, true};
  for (int k = 0; k <= 100; ++k) {
    const double x = x0 + (x1 - x0) * k / 100.0;
    s.x.push_back(x);
    s.y.push_back(f(x));
  }
  return s;
}

// Solves a lateral-force-against-normal-load fit and starts its output with the data.
FitOutput solve_against_load(FitProblem& problem, const Table& table, const TableColumn& load,
                             const TableColumn& lateral, const FitSettings& settings) {
  FitOutput out;
  out.result = problem.solve(settings.options);
  out.set_axes("normal_load", "N", "lateral_force", "N");
  out.series.push_back(data_series(data_label(table), load, lateral));
  return out;
}

FitOutput friction_line(const Table& table, const std::string& model, const std::string& mu_name,
                        const std::string& adhesion_name, const FitSettings& settings) {
  const auto& load = table.require("normal_load", "N");
  const auto& lateral = table.require("lateral_force", "N");
  require_positive(table, load, "a normal load");
  require_points(table, 2, model);
  const auto [intercept, slope] = line_fit(load.values, lateral.values);
  const double mu0 = slope > 0 ? slope : 0.1;
  std::vector<FitParameter> p = {
      {mu_name, "1", mu0, 0.0, kInfinity, "friction coefficient (Eq. 11a / 14)"},
      {adhesion_name, "N", intercept / mu0 != 0.0 ? intercept / mu0 : 1e-6, -kInfinity,
       kInfinity, "effective adhesion f_a (Eq. 11a / 14)"}};
  FitProblem problem(model, p, table.rows(), lateral.sigma);
  problem.add_points<2>(LineResidual{&load.values, &lateral.values});
  FitOutput out = solve_against_load(problem, table, load, lateral, settings);
  const double mu = out.result.values[0], fa = out.result.values[1];
  const double top = *std::max_element(load.values.begin(), load.values.end());
  out.series.push_back(model_series("mu (f_n + f_a)", 0.0, top,
                                    [=](double x) { return coulomb_line(mu, fa, x); }));
  return out;
}

// Hertz contact radius a = (3 F R / (4 E*))^(1/3) (Johnson 1985 Eq. 4.22).
double hertz_radius(double load, double radius, double effective_modulus) {
  return std::cbrt(3.0 * load * radius / (4.0 * effective_modulus));
}


double material_modulus(const Table& t, const std::string& body) {
  const double e = t.metadata_number(body + "_youngs_modulus", "Pa");
  const double nu = t.metadata_number(body + "_poisson_ratio", "1");
  return effective_modulus({t.metadata_number("particle_youngs_modulus", "Pa"),
                            t.metadata_number("particle_poisson_ratio", "1")},
                           {e, nu});
}

FitOutput fit_rolling(const Table& table, const FitSettings& settings) {
  if (settings.lambda == "r")
    return friction_line(table, "rolling (lambda = r)", "mu_rolling", "f_adhesion_rolling", settings);
  if (settings.lambda != "a")
    throw InputError("rolling: --lambda must be r or a, found \"" + settings.lambda + "\"");
  const auto& load = table.require("normal_load", "N");
  const auto& lateral = table.require("lateral_force", "N");
  require_positive(table, load, "a normal load");
  require_points(table, 2, "rolling");
  const double radius = table.metadata_number("particle_radius", "m");
  const double e_substrate = material_modulus(table, "substrate");
  const double e_indenter = material_modulus(table, "indenter");
  // lambda = a: the mean Hertz contact radius of the substrate and indenter contacts at load f.
  auto contact_radius = [&](double f) {
    return 0.5 * (hertz_radius(f, radius, e_substrate) + hertz_radius(f, radius, e_indenter));
  };
  RollingContactRadiusResidual residual{&load.values, &lateral.values, {}};
  for (const double f : load.values) residual.arm.push_back(contact_radius(f) / radius);
  const double largest_load = *std::max_element(load.values.begin(), load.values.end());
  // Starting values from the lambda = r line divided by the mean arm.
  const auto [intercept, slope] = line_fit(load.values, lateral.values);
  double mean_arm = 0.0;
  for (double a : residual.arm) mean_arm += a / static_cast<double>(residual.arm.size());
  const double mu0 = slope > 0 ? slope / mean_arm : 1e-3;
  std::vector<FitParameter> p = {
      {"mu_rolling", "1", mu0, 0.0, kInfinity, "rolling friction coefficient (Eq. 14, lambda = a)"},
      // With lambda = a, mu -> 0 and f_a -> infinity with mu f_a fixed fits a line nearly as well
      // (a ~ f^(1/3)): an adhesion beyond ten times the largest load is more than the loads resolve.
      {"f_adhesion_rolling", "N", slope > 0 ? intercept / slope : 1e-4, -10.0 * largest_load,
       10.0 * largest_load, "rolling adhesion (Eq. 14)"}};
  FitProblem problem("rolling (lambda = a)", p, table.rows(), lateral.sigma);
  problem.add_points<2>(residual);
  FitOutput out = solve_against_load(problem, table, load, lateral, settings);
  const double mu = out.result.values[0], fa = out.result.values[1];
  const double top = *std::max_element(load.values.begin(), load.values.end());
  out.series.push_back(model_series("mu (a/r) (f_n + f_a)", top * 1e-3, top, [=](double f) {
    return contact_radius(f) / radius * coulomb_line(mu, fa, f);
  }));
  const double a_low = contact_radius(load.values.front()), a_high = contact_radius(top);
  out.notes.push_back("lambda = a: mean Hertz contact radius of the substrate and indenter contacts "
                      "at the applied load, " + std::to_string(a_low * 1e9) + " nm to " +
                      std::to_string(a_high * 1e9) + " nm (E* = " +
                      std::to_string(e_substrate * 1e-9) + " and " + std::to_string(e_indenter * 1e-9) +
                      " GPa, r = " + std::to_string(radius * 1e6) + " um)");
  return out;
}

// Independent fits side by side: parameters concatenated, covariance block-diagonal, sums of
// squares, AIC and BIC added (independent likelihoods), each with its own residual variance.
FitResult side_by_side(const std::string& model, const std::vector<FitResult>& parts) {
  FitResult out;
  out.model = model;
  out.converged = true;
  out.weighted = !parts.empty() && parts.front().weighted;
  int n = 0;
  for (const auto& r : parts) n += static_cast<int>(r.parameters.size());
  out.values.resize(n);
  out.stderrs.resize(n);
  out.interval_low.resize(n);
  out.interval_high.resize(n);
  out.covariance = Eigen::MatrixXd::Zero(n, n);
  out.correlation = Eigen::MatrixXd::Zero(n, n);
  double unweighted = 0.0;
  int at = 0;
  for (const auto& r : parts) {
    const int m = static_cast<int>(r.parameters.size());
    out.parameters.insert(out.parameters.end(), r.parameters.begin(), r.parameters.end());
    out.values.segment(at, m) = r.values;
    out.stderrs.segment(at, m) = r.stderrs;
    out.interval_low.segment(at, m) = r.interval_low;
    out.interval_high.segment(at, m) = r.interval_high;
    out.covariance.block(at, at, m, m) = r.covariance;
    out.correlation.block(at, at, m, m) = r.correlation;
    out.n_points += r.n_points;
    out.dof += r.dof;
    out.residual_sum += r.residual_sum;
    out.aic += r.aic;
    out.bic += r.bic;
    out.converged = out.converged && r.converged;
    out.rank_deficient = out.rank_deficient || r.rank_deficient;
    out.quantile = r.quantile;
    out.warnings.insert(out.warnings.end(), r.warnings.begin(), r.warnings.end());
    out.residuals.insert(out.residuals.end(), r.residuals.begin(), r.residuals.end());
    unweighted += r.rmse * r.rmse * static_cast<double>(r.n_points);
    if (!r.converged) {
      out.solver_message = r.solver_message;
      out.diagnosis = r.diagnosis;
    }
    at += m;
  }
  out.rmse = std::sqrt(unweighted / static_cast<double>(out.n_points));
  return out;
}

// One Coulomb line per rail angle, each fitted on its own: mu_rail_<deg>deg, f_adhesion_rail_<deg>deg.
FitOutput fit_rail(const Table& table, const FitSettings& settings) {
  const auto& load = table.require("normal_load", "N");
  const auto& lateral = table.require("lateral_force", "N");
  const auto& angle = table.require("rail_angle", "rad");
  require_positive(table, load, "a normal load");
  std::map<long, std::vector<std::size_t>> groups;  // by angle in 0.01 deg
  for (std::size_t i = 0; i < angle.values.size(); ++i)
    groups[std::lround(angle.values[i] * 180.0 / std::numbers::pi * 100.0)].push_back(i);
  FitOutput out;
  std::vector<FitResult> parts;
  const double top = *std::max_element(load.values.begin(), load.values.end());
  for (const auto& [centi_degrees, rows] : groups) {
    if (rows.size() <= 2)
      throw InputError(table.source + ": rail angle " +
                       detail::format_number(static_cast<double>(centi_degrees) / 100.0) + " deg has " +
                       std::to_string(rows.size()) + " rows: expected more than 2");
    auto x = std::make_shared<std::vector<double>>(), y = std::make_shared<std::vector<double>>();
    std::vector<double> sigma;
    for (auto i : rows) {
      x->push_back(load.values[i]);
      y->push_back(lateral.values[i]);
      if (!lateral.sigma.empty()) sigma.push_back(lateral.sigma[i]);
    }
    const auto [intercept, slope] = line_fit(*x, *y);
    const std::string degrees = detail::format_number(static_cast<double>(centi_degrees) / 100.0);
    const std::string tag = degrees + "deg";  // in the parameter names
    std::vector<FitParameter> p = {
        {"mu_rail_" + tag, "1", slope > 0 ? slope : 1e-3, 0.0, kInfinity, "effective rail friction coefficient"},
        {"f_adhesion_rail_" + tag, "N", slope > 0 ? intercept / slope : 1e-4, -kInfinity, kInfinity,
         "effective rail adhesion"}};
    FitProblem problem("rail " + tag, p, rows.size(), sigma);
    problem.add_points<2>(LineResidual{x.get(), y.get()});
    parts.push_back(problem.solve(settings.options));
    out.series.push_back({data_label(table) + ", " + degrees + " deg", *x, *y, sigma, false});
    const double mu = parts.back().values[0], fa = parts.back().values[1];
    out.series.push_back(model_series("fit, " + degrees + " deg", 0.0, top, [=](double f) { return coulomb_line(mu, fa, f); }));
  }
  out.result = side_by_side("rail", parts);
  out.set_axes("normal_load", "N", "lateral_force", "N");
  return out;
}

// Eq. 15 from rail data (reading notes; rail.h). The particle rolls about the line through its two
// rail contacts; per unit indenter travel the rolling torques dissipate
// [M_top + 2 cos(a) M_ro] / (r (1 + cos a)) and the torsion torques 2 sin(a) M_to / (r (1 + cos a)).
// With the effective normal load f_s^n = F / cos(a) (Fig. 11), rail-contact loads f_s^n / 2 and
// M = mu lambda (load + f_a): rolling part mu_ro 2 cos(a) / (1 + cos a) (f_s^n + f_a^ro), torsion
// part mu_to (lambda / r) tan(a / 2) (f_s^n + f_a^to). mu_ro and f_a^ro come from the chapter's
// roughness fits (Fig. 10, metadata) at each rail's RMS roughness, as the chapter does.
FitOutput fit_torsion(const Table& table, const FitSettings& settings) {
  const auto& load = table.require("normal_load", "N");
  const auto& lateral = table.require("lateral_force", "N");
  const auto& angle = table.require("rail_angle", "rad");
  const auto& rms = table.require("rms_roughness", "m");
  require_positive(table, load, "a normal load");
  require_points(table, 2, "torsion");
  const double b = table.metadata_number("rolling_mu_b", "1"), c = table.metadata_number("rolling_mu_c", "1"),
               d = table.metadata_number("rolling_mu_d", "m");
  const double ab = table.metadata_number("rolling_adhesion_b", "N"),
               ac = table.metadata_number("rolling_adhesion_c", "N"),
               ad = table.metadata_number("rolling_adhesion_d", "m");
  const bool contact_radius = settings.lambda == "a";
  if (settings.lambda != "r" && !contact_radius)
    throw InputError("torsion: --lambda must be r or a, found \"" + settings.lambda + "\"");
  double radius = 0.0, e_rail = 0.0;
  if (contact_radius) {
    radius = table.metadata_number("particle_radius", "m");
    e_rail = material_modulus(table, "substrate");
  }
  TorsionResidual residual{&load.values, {}, {}};
  double a_low = kInfinity, a_high = 0.0;
  for (std::size_t i = 0; i < table.rows(); ++i) {
    const double alpha = angle.values[i];
    if (!(alpha > 0.0 && alpha < 0.5 * std::numbers::pi))
      throw InputError(table.where(angle, i) + ": rail_angle: expected 0 < alpha < 90 deg for the "
                       "torsion fit, found " + detail::format_number(alpha * 180.0 / std::numbers::pi) + " deg");
    // Fig. 10: mu_ro = b + c exp(-rms/d), f_a^ro = b' - c' exp(-rms/d')
    const double mu_rolling = b + c * std::exp(-rms.values[i] / d);
    const double adhesion_rolling = ab - ac * std::exp(-rms.values[i] / ad);
    const double rolling = mu_rolling * 2.0 * std::cos(alpha) / (1.0 + std::cos(alpha)) *
                           (load.values[i] + adhesion_rolling);
    residual.torsion_part.push_back(lateral.values[i] - rolling);
    double arm = std::tan(0.5 * alpha);
    if (contact_radius) {
      const double a = hertz_radius(0.5 * load.values[i], radius, e_rail);
      a_low = std::min(a_low, a);
      a_high = std::max(a_high, a);
      arm *= a / radius;
    }
    residual.arm.push_back(arm);
  }
  const auto [intercept, slope] = [&] {
    std::vector<double> x, y;
    for (std::size_t i = 0; i < table.rows(); ++i) {
      x.push_back(load.values[i]);
      y.push_back(residual.torsion_part[i] / residual.arm[i]);
    }
    return line_fit(x, y);
  }();
  const double largest_load = *std::max_element(load.values.begin(), load.values.end());
  std::vector<FitParameter> p = {
      {"mu_torsion", "1", slope > 0 ? slope : 1e-3, 0.0, kInfinity,
       std::string("torsion friction coefficient (Eq. 15, lambda = ") + (contact_radius ? "a)" : "r)")},
      {"f_adhesion_torsion", "N", slope > 0 ? intercept / slope : 1e-4, -10.0 * largest_load,
       10.0 * largest_load, "torsion adhesion"}};
  FitProblem problem(contact_radius ? "torsion (lambda = a)" : "torsion (lambda = r)", p, table.rows(),
                     lateral.sigma);
  problem.add_points<2>(residual);
  FitOutput out;
  out.result = problem.solve(settings.options);
  out.set_axes("normal_load", "N", "torsion_part_of_lateral_force", "N");
  out.data_column = "lateral_force";
  std::map<long, Series> groups;
  for (std::size_t i = 0; i < table.rows(); ++i) {
    const long degrees = std::lround(angle.values[i] * 180.0 / std::numbers::pi);
    auto& g = groups[degrees];
    g.label = data_label(table) + ", " + std::to_string(degrees) + " deg";
    g.x.push_back(load.values[i]);
    g.y.push_back(residual.torsion_part[i]);
  }
  const double mu = out.result.values[0], fa = out.result.values[1];
  for (auto& [degrees, g] : groups) {
    out.series.push_back(g);
    const double alpha = static_cast<double>(degrees) * std::numbers::pi / 180.0;
    out.series.push_back(model_series("Eq. 15, " + std::to_string(degrees) + " deg", 0.0, largest_load,
                                      [=](double f) {
                                        double arm = std::tan(0.5 * alpha);
                                        if (contact_radius) arm *= hertz_radius(0.5 * f, radius, e_rail) / radius;
                                        return arm * coulomb_line(mu, fa, f);
                                      }));
  }
  out.notes.push_back("rolling part predicted from the chapter's roughness fits (Fig. 10) at each "
                      "rail's RMS roughness; effective normal load f_s^n = F / cos(alpha)");
  if (contact_radius)
    out.notes.push_back("lambda = a: Hertz contact radius of each rail contact at f_s^n / 2, " +
                        detail::format_number(a_low * 1e9) + " nm to " + detail::format_number(a_high * 1e9) +
                        " nm (E* = " + detail::format_number(e_rail * 1e-9) + " GPa); the chapter "
                        "reports mu_to = 0.064 for lambda = a");
  return out;
}

FitOutput fit_roughness(const Table& table, const FitSettings& settings) {
  const auto& rms = table.require("rms_roughness", "m");
  const auto& value = table.require("value", "1");
  if (table.rows() < 3)
    throw InputError(table.source + ": roughness: " + std::to_string(table.rows()) +
                     " rows for the 3 parameters b, c, d: expected at least 3 (with sigmas)");
  if (table.rows() == 3 && value.sigma.empty())
    throw InputError(table.source + ": roughness: 3 rows determine b, c, d exactly; give a "
                     "value_sigma column for uncertainties, or more rows");
  const double low = *std::min_element(value.values.begin(), value.values.end());
  const double high = *std::max_element(value.values.begin(), value.values.end());
  const double rms_mean = [&] { double s = 0; for (double x : rms.values) s += x; return s / static_cast<double>(rms.values.size()); }();
  std::vector<FitParameter> p = {{"b", "1", 0.5 * low, -kInfinity, kInfinity, "plateau b"},
                                 {"c", "1", 2.0 * (high - 0.5 * low), -kInfinity, kInfinity,
                                  "amplitude c"},
                                 {"d", "m", rms_mean, 1e-12, kInfinity, "decay length d"}};
  FitProblem problem("roughness", p, table.rows(), value.sigma);
  problem.add_points<3>(RoughnessResidual{&rms.values, &value.values});
  FitOutput out;
  out.result = problem.solve(settings.options);
  out.set_axes("rms_roughness", "m", "value", "1");
  out.series.push_back(data_series(data_label(table), rms, value));
  const double b = out.result.values[0], c = out.result.values[1], d = out.result.values[2];
  const double top = *std::max_element(rms.values.begin(), rms.values.end());
  out.series.push_back(model_series("b + c exp(-rms/d)", 0.0, 1.2 * top,
                                    [=](double x) { return b + c * std::exp(-x / d); }));
  return out;
}

// Hertz's law determines E* sqrt(R) alone: the metadata say which of the two is known. With the
// probe's radius (`radius`) the fit gives E*; with E* (`effective_modulus`, or both bodies'
// materials, particle_ and substrate_youngs_modulus and _poisson_ratio) it gives the radius, as
// a nanoindenter's tip is calibrated on fused quartz of known modulus.
FitOutput fit_hertz(const Table& table, const FitSettings& settings) {
  const auto& depth = table.require("displacement", "m");
  const auto& load = table.require("normal_load", "N");
  const auto given = [&](const std::string& key) { return table.metadata_line.count(key) > 0; };
  // E* as the metadata give it, if they do: the fixed value of a radius fit, else a comparison.
  const bool some_materials = given("particle_youngs_modulus") || given("particle_poisson_ratio") ||
                              given("substrate_youngs_modulus") || given("substrate_poisson_ratio");
  const bool all_materials = given("particle_youngs_modulus") && given("particle_poisson_ratio") &&
                             given("substrate_youngs_modulus") && given("substrate_poisson_ratio");
  // To fit the radius, part of the materials is an error naming the rest; beside a radius, only
  // a whole E* is compared with the fit.
  const bool modulus_given = given("effective_modulus") || some_materials;
  const std::string modulus_source =
      given("effective_modulus") ? "metadata effective_modulus" : "the materials' metadata";
  const auto known_modulus = [&] {
    const double e = given("effective_modulus") ? table.metadata_number("effective_modulus", "Pa")
                                                : material_modulus(table, "substrate");
    if (!(e > 0.0))
      // The line where one line gives it; from the materials, both bodies' lines share it.
      throw InputError(
          table.source +
          (given("effective_modulus")
               ? ":" + std::to_string(table.metadata_line.at("effective_modulus")) + ":1"
               : std::string()) +
          ": hertz: E* from " + modulus_source + ": expected > 0, found " +
          detail::format_number(e) + " Pa");
    return e;
  };
  // The radius, when given, is the fixed one (a file may carry the materials as well).
  const bool fits_radius = !given("radius") && modulus_given;
  if (!given("radius") && !fits_radius)
    throw InputError(
        table.source +
        ": hertz: missing metadata: the probe's radius "
        "(\"# radius[um]: 9\") to fit E*, or E* (\"# effective_modulus[GPa]: 36.6\", "
        "or particle_ and substrate_youngs_modulus and _poisson_ratio) to fit the radius");
  const double fixed = fits_radius ? known_modulus() : table.metadata_number("radius", "m");
  if (!(fixed > 0.0))
    throw InputError(table.source + ":" + std::to_string(table.metadata_line.at("radius")) +
                     ":1: hertz: expected a radius > 0, found " + detail::format_number(fixed) +
                     " m");
  const std::size_t count = settings.pull_off ? 3 : 2;
  require_points(table, count, "hertz");
  // Start: E* sqrt(R) from the largest point with no offset.
  std::size_t top = 0;
  for (std::size_t i = 0; i < load.values.size(); ++i)
    if (load.values[i] > load.values[top]) top = i;
  const double d_top = std::max(depth.values[top], 1e-12);
  const double product = load.values[top] / (4.0 / 3.0 * std::pow(d_top, 1.5));
  std::vector<FitParameter> p;
  if (fits_radius) {
    const double r0 = product > 0 ? std::pow(product / fixed, 2) : 1e-6;
    // The lower bound above zero: sqrt(R) has no derivative at R = 0.
    p.push_back({"radius", "m", r0, 1e-12, kInfinity, "probe radius R of Hertz's law"});
  } else {
    const double e0 = product / std::sqrt(fixed);
    p.push_back(
        {"effective_modulus", "Pa", e0 > 0 ? e0 : 1e9, 0.0, kInfinity, "E* of Hertz's law"});
  }
  p.push_back({"contact_offset", "m", 1e-3 * d_top, -kInfinity, kInfinity,
               "displacement at first contact"});
  if (settings.pull_off)
    p.push_back({"f_pull", "N", 1e-3 * load.values[top], -kInfinity, kInfinity, "DMT pull-off"});
  FitProblem problem("hertz", p, table.rows(), load.sigma);
  if (settings.pull_off)
    problem.add_points<3>(HertzResidual<true>{&depth.values, &load.values, fixed, fits_radius});
  else
    problem.add_points<2>(HertzResidual<false>{&depth.values, &load.values, fixed, fits_radius});
  FitOutput out;
  out.result = problem.solve(settings.options);
  out.set_axes("displacement", "m", "normal_load", "N");
  out.series.push_back(data_series(data_label(table), depth, load));
  const Eigen::VectorXd v = out.result.values;
  const double modulus_root_radius =
      fits_radius ? fixed * std::sqrt(v[0]) : v[0] * std::sqrt(fixed);
  const double d_max = *std::max_element(depth.values.begin(), depth.values.end());
  out.series.push_back(model_series("Hertz", 0.0, d_max, [=](double x) {
    const double d = x - v[1];
    return (d > 0 ? 4.0 / 3.0 * modulus_root_radius * std::pow(d, 1.5) : 0.0) -
           (v.size() > 2 ? v[2] : 0.0);
  }));
  if (fits_radius) {
    out.notes.push_back("the radius fitted with E* = " + detail::format_number(fixed * 1e-9) +
                        " GPa fixed (" + modulus_source + ")");
  } else {
    std::string note = "E* fitted with the radius R = " + detail::format_number(fixed * 1e6) +
                       " um fixed (metadata radius)";
    if (given("effective_modulus") || all_materials) {
      const double expected = known_modulus();
      note += "; E* from " + modulus_source + ": " + detail::format_number(expected * 1e-9) +
              " GPa, fitted / that = " + detail::format_number(v[0] / expected);
    }
    out.notes.push_back(note);
  }
  return out;
}


enum class NeckLaw { frenkel, modified_frenkel, power_law };

FitOutput fit_sinter_closed_form(const Table& table, const FitSettings& settings, NeckLaw law) {
  const auto& time = table.require("time", "s");
  const auto& neck = table.require("neck_radius", "m");
  require_positive(table, time, "a time");
  const double r_bar = table.metadata_number("harmonic_mean_radius", "m");
  const double delta_star =
      table.metadata_number("delta_star", "m", std::numeric_limits<double>::infinity());
  const bool power_law = law == NeckLaw::power_law;
  const std::string name = law == NeckLaw::frenkel            ? "frenkel"
                           : law == NeckLaw::modified_frenkel ? "modified_frenkel"
                                                              : "sinter";
  require_points(table, power_law ? 2 : 1, name);
  // Start from the first point with n = 1: (x / r_bar)^2 = t / tau (all three laws at early times).
  const double ratio = neck.values.front() / r_bar;
  const double tau0 = time.values.front() / std::max(ratio * ratio, 1e-12);
  std::vector<FitParameter> p = {{"tau", "s", tau0, 1e-12, kInfinity, "sintering time scale"}};
  if (power_law) p.push_back({"n", "1", 1.0, 0.2, 10.0, "sintering exponent"});
  FitProblem problem(name, p, table.rows(), neck.sigma);
  if (law == NeckLaw::frenkel)
    problem.add_points<1>(SinterClosedResidual<true>{&time.values, &neck.values, r_bar, delta_star});
  else if (law == NeckLaw::modified_frenkel)
    problem.add_points<1>(ModifiedFrenkelResidual{&time.values, &neck.values, r_bar, delta_star});
  else
    problem.add_points<2>(SinterClosedResidual<false>{&time.values, &neck.values, r_bar, delta_star});
  FitOutput out;
  out.result = problem.solve(settings.options);
  out.set_axes("time", "s", "neck_radius", "m");
  out.series.push_back(data_series(data_label(table), time, neck));
  const double tau = out.result.values[0], n = power_law ? out.result.values[1] : 1.0;
  const double t_max = *std::max_element(time.values.begin(), time.values.end());
  const std::string label = law == NeckLaw::frenkel            ? "Frenkel"
                            : law == NeckLaw::modified_frenkel ? "modified Frenkel (Pokluda 1997)"
                                                               : "power law (tau, n)";
  out.series.push_back(model_series(label, t_max * 1e-3, t_max, [=](double t) {
    return law == NeckLaw::modified_frenkel
               ? modified_frenkel_neck_radius(tau, t, r_bar, delta_star)
               : sinter_neck_radius(tau, n, t, r_bar, delta_star);
  }));
  return out;
}

}  // namespace

// Pokluda et al. 1997, Eq. 14, with time in units of tau = a0 eta / Gamma.
double pokluda_angle_rate(double theta) {
  const double c = std::cos(theta), s = std::sin(theta);
  // 1 - cos written as 2 sin^2(theta / 2): no cancellation at small angles.
  const double one_minus_c = 2.0 * std::pow(std::sin(0.5 * theta), 2);
  return std::pow(2.0, -5.0 / 3.0) * c * s * std::cbrt(2.0 - c) / (one_minus_c * std::cbrt(1.0 + c));
}

namespace {
// t / tau at the angle where y = -log(cos theta), i.e. w = 1 - cos(theta) = 1 - exp(-y): substituting c = cos(phi) in the integral of
// 1 / pokluda_angle_rate gives 2^(5/3) times the integral over v = 1 - c in [0, w] of
// f(v) = 1 / ((1 - v) (2 - v)^(2/3) (1 + v)^(1/3)). Its pole at v = 1 (theta = 90 deg, where
// growth stalls) is 2^(-1/3) / (1 - v), integrated exactly; the rest is analytic on [-1, 2) and a
// 16-point Gauss-Legendre rule takes it to round-off.
double pokluda_time(double y) {
  const double w = -std::expm1(-y);
  static constexpr double node[8] = {0.0950125098376374, 0.2816035507792589, 0.4580167776572274,
                                     0.6178762444026438, 0.7554044083550030, 0.8656312023878318,
                                     0.9445750230732326, 0.9894009349916499};
  static constexpr double weight[8] = {0.1894506104550685, 0.1826034150449236, 0.1691565193950025,
                                       0.1495959888165767, 0.1246289712555339, 0.0951585116824928,
                                       0.0622535239386479, 0.0271524594117541};
  const double pole = std::cbrt(0.5);  // 2^(-1/3)
  auto regular = [&](double v) {
    return (1.0 / (std::cbrt((2.0 - v) * (2.0 - v) * (1.0 + v))) - pole) / (1.0 - v);
  };
  double integral = 0.0;
  for (int k = 0; k < 8; ++k)
    integral += weight[k] * (regular(0.5 * w * (1.0 + node[k])) + regular(0.5 * w * (1.0 - node[k])));
  integral *= 0.5 * w;
  return std::pow(2.0, 5.0 / 3.0) * (integral + pole * y);
}
}  // namespace

double pokluda_angle(double s) {
  if (!(s > 0.0)) return 0.0;
  // Newton in y = -log(1 - w), in which t / tau grows about linearly (2 y at small angles,
  // 2^(4/3) y near 90 deg), so it converges from s / 2 in a few steps for any s.
  double y = 0.5 * s;
  for (int iteration = 0; iteration < 100; ++iteration) {
    const double w = -std::expm1(-y);
    // d(t / tau) / dy = 2^(5/3) f(w) (1 - w), with the pole cancelled by hand.
    const double slope = std::pow(2.0, 5.0 / 3.0) / std::cbrt((2.0 - w) * (2.0 - w) * (1.0 + w));
    const double step = (pokluda_time(y) - s) / slope;
    y = std::max(y - step, 0.5 * y);
    if (std::abs(step) <= 1e-15 * y) break;
  }
  const double w = -std::expm1(-y);
  return 2.0 * std::asin(std::sqrt(0.5 * w));
}

const std::vector<std::string>& fit_model_names() {
  static const std::vector<std::string> names = {
      "hertz", "coulomb", "rolling", "rail", "torsion", "roughness", "frenkel", "modified_frenkel",
      "sinter",
      "friction_loop", "indent", "sinter_replay"};
  return names;
}

namespace {
FitOutput dispatch_fit(const std::string& model, const std::vector<Table>& tables,
                       const FitSettings& settings) {
  if (model == "coulomb")
    return friction_line(single(tables, model), "coulomb", "mu", "f_adhesion", settings);
  if (model == "rolling") return fit_rolling(single(tables, model), settings);
  if (model == "rail") return fit_rail(single(tables, model), settings);
  if (model == "roughness") return fit_roughness(single(tables, model), settings);
  if (model == "torsion") return fit_torsion(single(tables, model), settings);
  if (model == "hertz") return fit_hertz(single(tables, model), settings);
  if (model == "frenkel")
    return fit_sinter_closed_form(single(tables, model), settings, NeckLaw::frenkel);
  if (model == "modified_frenkel")
    return fit_sinter_closed_form(single(tables, model), settings, NeckLaw::modified_frenkel);
  if (model == "sinter")
    return fit_sinter_closed_form(single(tables, model), settings, NeckLaw::power_law);
  if (model == "friction_loop") return fit_friction_loop_replay(single(tables, model), settings);
  if (model == "sinter_replay") return fit_sinter_replay(single(tables, model), settings);
  if (model == "indent") return fit_indent_replay(single(tables, model), settings);
  std::string known;
  for (const auto& n : fit_model_names()) known += (known.empty() ? "" : ", ") + n;
  throw InputError("unknown fit model \"" + model + "\": expected one of " + known);
}
}  // namespace

FitOutput fit_model(const std::string& model, const std::vector<Table>& tables,
                    const FitSettings& settings) {
  FitOutput out = dispatch_fit(model, tables, settings);
  // A start or bounds for a parameter the model does not have is a typo, not a no-op.
  auto check = [&](const std::string& name, const char* what) {
    for (const auto& p : out.result.parameters)
      if (p.name == name) return;
    std::string names;
    for (const auto& p : out.result.parameters) names += (names.empty() ? "" : ", ") + p.name;
    throw InputError(std::string(what) + " " + name + ": the " + model +
                     " fit has no such parameter; its parameters are " + names);
  };
  for (const auto& [name, value] : settings.options.start) check(name, "--start");
  for (const auto& [name, range] : settings.options.bounds) check(name, "--bounds");
  // The fits weight by the fitted quantity's uncertainty alone: a sigma column of another, the
  // load's say, would read as if the fit had used it.
  const std::string& weighting = out.data_column.empty() ? out.y_name : out.data_column;
  for (const Table& table : tables)
    for (const TableColumn& column : table.columns)
      if (!column.sigma.empty() && column.name != weighting)
        out.result.warnings.push_back(table.source + ": " + column.name +
                                      "_sigma is not used: the " + model +
                                      " fit weights by the uncertainty of " + weighting + " only");
  const FitResult& r = out.result;
  if (!std::isnan(r.loss_scale)) {
    const bool huber = settings.options.loss == RobustLoss::huber;
    out.notes.push_back(
        std::string(huber ? "huber" : "cauchy") + " loss: residuals beyond " +
        detail::format_number(r.loss_scale) + (r.weighted ? " sigma" : unit_suffix(out.y_unit)) +
        " downweighted (" +
        (r.loss_scale_from_data
             ? std::string(huber ? "1.345" : "2.385") +
                   " x the robust scatter, 1.4826 MAD, of the least-squares residuals"
             : std::string("the scale given")) +
        ")");
  }
  return out;
}

}  // namespace contactcal
