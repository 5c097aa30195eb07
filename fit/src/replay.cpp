#include "contactcal/fit/replay.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "contactcal/contact/error.h"
#include "contactcal/data/parameter_file.h"
#include "contactcal/experiments/friction_loop.h"
#include "contactcal/experiments/indent.h"
#include "contactcal/experiments/sinter.h"

namespace contactcal {
namespace {

ParameterSet friction_contact(double radius, double adhesion, double k_sliding, double mu) {
  ParameterSet p;
  p.particle.radius = radius;
  p.particle.density = 2230.0;
  p.particle.material = {71e9, 0.17};
  p.surface = {179e9, 0.25};
  // The lateral force of a linear sliding law does not depend on the normal stiffness.
  p.contact.normal = LinearNormal<double>{1e4, 0.0};
  if (adhesion > 0.0) p.contact.adhesion = LinearReversibleAdhesion<double>{adhesion, kRequired};
  p.contact.sliding = LinearSliding<double>{k_sliding, 0.0, mu};
  return p;
}

ParameterSet base_parameters(const Table& table, const std::string& model) {
  const auto file = table.metadata.find("parameters");
  if (file == table.metadata.end())
    throw InputError(table.source + ": " + model + ": missing metadata line \"# parameters: FILE.json\" "
                     "(the contact's parameter file, relative to the CSV)");
  return read_parameter_file(std::filesystem::path(table.source).parent_path() / file->second, {});
}

}  // namespace

FitOutput fit_friction_loop_replay(const Table& table, const FitSettings& settings) {
  const auto& displacement = table.require("displacement", "m");
  const auto& lateral = table.require("lateral_force", "N");
  const double load = table.metadata_number("normal_load", "N");
  const double radius = table.metadata_number("particle_radius", "m", 8.5e-6);
  const double adhesion = table.metadata_number("f_adhesion", "N", 0.0);
  if (table.rows() <= 2)
    throw InputError(table.source + ": friction_loop: " + std::to_string(table.rows()) +
                     " rows for 2 parameters: expected more");
  FrictionLoopConfig config;
  set_defaults(config);
  config.normal_load = load;
  const auto [low, high] = std::minmax_element(displacement.values.begin(), displacement.values.end());
  config.track_length = std::max(*high - *low, 1e-12);
  config.central_length = config.track_length;
  config.step_length = std::min(1e-9, config.track_length / 200.0);
  // Starting values: mu from the largest lateral force; k from the first points of the loop.
  const double largest = *std::max_element(lateral.values.begin(), lateral.values.end());
  const double mu0 = std::max(largest / (load + adhesion), 1e-3);
  double k0 = 1e3;
  for (std::size_t i = 1; i < table.rows(); ++i)
    if (std::abs(lateral.values[i]) > 0.2 * largest && displacement.values[i] != displacement.values[0]) {
      k0 = std::abs((lateral.values[i] - lateral.values[0]) / (displacement.values[i] - displacement.values[0]));
      break;
    }
  std::vector<FitParameter> p = {
      {"k_sliding", "N/m", k0, 0.0, kInfinity, "tangential spring stiffness k^l"},
      {"mu_sliding", "1", mu0, 0.0, kInfinity, "sliding friction coefficient mu^l"}};
  const std::vector<double>* path = &displacement.values;
  const std::vector<double>* measured = &lateral.values;
  FitProblem problem("friction_loop", p, table.rows(), lateral.sigma);
  problem.add_replay([=](const double* q, double* r) {
    if (!(q[0] > 0.0) || !(q[1] > 0.0)) return false;
    const auto simulated = friction_loop_along(friction_contact(radius, adhesion, q[0], q[1]), config, *path);
    for (std::size_t i = 0; i < simulated.size(); ++i) r[i] = simulated[i] - (*measured)[i];
    return true;
  });
  FitOutput out;
  out.result = problem.solve(settings.options);
  out.set_axes("displacement", "m", "lateral_force", "N");
  out.series.push_back({data_label(table), displacement.values, lateral.values, lateral.sigma, false});
  const auto fitted = friction_loop_along(
      friction_contact(radius, adhesion, out.result.values[0], out.result.values[1]), config,
      displacement.values);
  out.series.push_back({"replay", displacement.values, fitted, {}, true});
  return out;
}

FitOutput fit_sinter_replay(const Table& table, const FitSettings& settings) {
  const auto& time = table.require("time", "s");
  const auto& neck = table.require("neck_radius", "m");
  const ParameterSet base = base_parameters(table, "sinter_replay");
  SinterConfig config;
  set_defaults(config);
  const auto contact = table.metadata.find("contact");
  config.target = contact != table.metadata.end() && contact->second == "wall" ? ImpactTarget::wall
                                                                                : ImpactTarget::sphere;
  const double temperature = table.metadata_number("temperature", "K");
  config.start_temperature = config.hold_temperature = config.end_temperature = temperature;
  config.hold_time = *std::max_element(time.values.begin(), time.values.end());
  config.output_interval = config.hold_time / 400.0;
  if (table.rows() <= 2)
    throw InputError(table.source + ": sinter_replay: " + std::to_string(table.rows()) +
                     " rows for 2 parameters: expected more");
  // Start from the closed form's tau at the first point: (x / r_bar)^2 = t / tau.
  const double r_bar = sinter_harmonic_mean_radius(base.particle, config.target);
  const double ratio = neck.values.front() / r_bar;
  const double tau0 = time.values.front() / std::max(ratio * ratio, 1e-12);
  const double delta_star =
      std::get<LudingPlasticNormal<double>>(base.particle_particle().normal).delta_max;
  std::vector<FitParameter> p = {{"tau", "s", tau0, 1e-9, kInfinity, "sintering time scale (Eq. 13)"},
                                 {"n", "1", 1.0, 0.5, 5.0, "sintering exponent (Eq. 13)"}};
  auto neck_at = [=, &time](double tau, double n) {
    ParameterSet set = base;
    set.contact.sinter = PowerLawSinter<double>{tau, n};
    SinterConfig c = config;
    // The stability bound of the protocol: at least 40 steps to the plateau.
    c.time_step = std::min(0.2, tau * delta_star / r_bar / 40.0);
    c.output_interval = std::max(c.output_interval, c.time_step);
    const Curve curve = simulate_sinter(set, c);
    const auto& t = curve.column("time").values;
    const auto& x = curve.column("neck_radius").values;
    std::vector<double> out;
    for (const double when : time.values) {
      const auto above = std::lower_bound(t.begin(), t.end(), when);
      if (above == t.begin()) { out.push_back(x.front()); continue; }
      if (above == t.end()) { out.push_back(x.back()); continue; }
      const std::size_t k = static_cast<std::size_t>(above - t.begin());
      out.push_back(x[k - 1] + (x[k] - x[k - 1]) * (when - t[k - 1]) / (t[k] - t[k - 1]));
    }
    return out;
  };
  const std::vector<double>* measured = &neck.values;
  FitProblem problem("sinter_replay", p, table.rows(), neck.sigma);
  problem.add_replay([=](const double* q, double* r) {
    if (!(q[0] > 0.0) || !(q[1] > 0.0)) return false;
    const auto simulated = neck_at(q[0], q[1]);
    for (std::size_t i = 0; i < simulated.size(); ++i) r[i] = simulated[i] - (*measured)[i];
    return true;
  });
  FitOutput out;
  out.result = problem.solve(settings.options);
  out.set_axes("time", "s", "neck_radius", "m");
  out.series.push_back({data_label(table), time.values, neck.values, neck.sigma, false});
  out.series.push_back({"replay (Eq. 13 through the contact law)", time.values,
                        neck_at(out.result.values[0], out.result.values[1]), {}, true});
  return out;
}


FitOutput fit_indent_replay(const Table& table, const FitSettings& settings) {
  const auto& depth = table.require("displacement", "m");
  const auto& load = table.require("normal_load", "N");
  const ParameterSet base = base_parameters(table, "indent");
  const ContactModel<double> resolved = base.particle_wall();
  std::vector<FitParameter> p;
  // The normal slot's parameters, starting from the file's values.
  if (const auto* plastic = std::get_if<LudingPlasticNormal<double>>(&resolved.normal)) {
    p = {{"k1", "N/m", plastic->k1, 0.0, kInfinity, "loading stiffness"},
         {"k_max", "N/m", plastic->k_max, 0.0, kInfinity, "largest unloading stiffness"},
         {"delta_max", "m", plastic->delta_max, 0.0, kInfinity, "delta_* of Eq. 7"}};
  } else if (const auto* linear = std::get_if<LinearNormal<double>>(&resolved.normal)) {
    p = {{"stiffness", "N/m", linear->stiffness, 0.0, kInfinity, "normal stiffness"}};
  } else {
    const auto& hertz = std::get<HertzNormal<double>>(resolved.normal);
    p = {{"effective_modulus", "Pa", hertz.effective_modulus, 0.0, kInfinity, "E* of Hertz's law"}};
  }
  if (table.rows() <= p.size())
    throw InputError(table.source + ": indent: " + std::to_string(table.rows()) + " rows for " +
                     std::to_string(p.size()) + " parameters: expected more");
  auto with = [base](const double* q) {
    ParameterSet set = base;
    if (auto* plastic = std::get_if<LudingPlasticNormal<double>>(&set.contact.normal)) {
      plastic->k1 = q[0];
      plastic->k_max = q[1];
      plastic->delta_max = q[2];
    } else if (auto* linear = std::get_if<LinearNormal<double>>(&set.contact.normal)) {
      linear->stiffness = q[0];
    } else {
      std::get<HertzNormal<double>>(set.contact.normal).effective_modulus = q[0];
    }
    return set;
  };
  const std::vector<double>* path = &depth.values;
  const std::vector<double>* measured = &load.values;
  const std::size_t count = p.size();
  FitProblem problem("indent", p, table.rows(), load.sigma);
  problem.add_replay([=](const double* q, double* r) {
    for (std::size_t k = 0; k < count; ++k)
      if (!(q[k] > 0.0)) return false;
    // k_max > k1 (the law refuses otherwise): an infeasible trial step, not an error.
    if (count == 3 && !(q[1] > q[0])) return false;
    const auto simulated = indent_along(with(q), *path);
    for (std::size_t i = 0; i < simulated.size(); ++i) r[i] = simulated[i] - (*measured)[i];
    return true;
  });
  FitOutput out;
  out.result = problem.solve(settings.options);
  out.set_axes("displacement", "m", "normal_load", "N");
  out.series.push_back({data_label(table), depth.values, load.values, load.sigma, false});
  out.series.push_back({"replay", depth.values, indent_along(with(out.result.values.data()), depth.values), {}, true});
  return out;
}

}  // namespace contactcal
