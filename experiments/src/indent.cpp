#include "contactcal/experiments/indent.h"

#include <algorithm>
#include <cmath>

#include "contactcal/experiments/integrator.h"
#include "contactcal/experiments/protocol_support.h"

namespace contactcal {

namespace {

// The probe, held rigidly, touching the surface z = 0 from above at zero overlap.
std::size_t add_probe(TwoBodySystem<double>& system, const ParameterSet& parameters) {
  parameters.particle.check("particle");
  Sphere<double> probe =
      Sphere<double>::from(parameters.particle, Vec3<double>(0.0, 0.0, parameters.particle.radius));
  probe.free = false;
  return system.add_sphere(probe);
}

}  // namespace

Curve simulate_indent(const ParameterSet& parameters, const IndentConfig& config) {
  TwoBodySystem<double> system;
  const std::size_t i = add_probe(system, parameters);
  // The surface, below the probe, pushed up along its normal by the load.
  Plane<double> surface = Plane<double>::fixed(Vec3<double>::Zero(), Vec3<double>::UnitZ());
  const double loading_end = config.max_load / config.loading_rate;
  const double hold_end = loading_end + config.hold_time;
  const double total = hold_end + config.max_load / config.unloading_rate;
  surface.load = [=](double t) {
    if (t <= loading_end) return config.loading_rate * t;
    if (t <= hold_end) return config.max_load;
    return std::max(config.max_load - config.unloading_rate * (t - hold_end), 0.0);
  };
  const std::size_t p = system.add_plane(surface);
  system.add_contact(i, p, true, parameters.particle_wall());
  const int steps = static_cast<int>(std::lround(config.steps));
  system.set_time_step(total / steps);

  Curve curve;
  curve.protocol = "indent";
  curve.notes.push_back(time_scaling_note(kIndentScaling));
  const auto c_time = curve.add_column("time", "s");
  const auto c_displacement = curve.add_column("displacement", "m");
  const auto c_load = curve.add_column("normal_load", "N");
  const auto c_plastic = curve.add_column("plastic_overlap", "m");
  double max_displacement = 0.0, max_load = 0.0;
  for (int k = 0; k < steps; ++k) {
    system.quasi_static_step();
    const auto& contact = system.contacts().front();
    curve.columns[c_time].values.push_back(system.time());
    curve.columns[c_displacement].values.push_back(contact.geometry.overlap);
    curve.columns[c_load].values.push_back(contact.last.normal_force);
    curve.columns[c_plastic].values.push_back(contact.state.plastic_overlap);
    max_displacement = std::max(max_displacement, contact.geometry.overlap);
    max_load = std::max(max_load, contact.last.normal_force);
  }
  const auto& contact = system.contacts().front();
  curve.results.push_back({"max_displacement", max_displacement, "m", "largest overlap"});
  curve.results.push_back({"max_load", max_load, "N", "largest normal load"});
  curve.results.push_back({"residual_depth", contact.geometry.overlap, "m",
                           "overlap when the load is back at zero (the plastic depth)"});
  return curve;
}

std::vector<double> indent_along(const ParameterSet& parameters, const std::vector<double>& path,
                                 double speed) {
  TwoBodySystem<double> system;
  const std::size_t i = add_probe(system, parameters);
  Vec3<double> surface_velocity = Vec3<double>::Zero();
  Plane<double> surface = Plane<double>::fixed(Vec3<double>::Zero(), Vec3<double>::UnitZ());
  surface.prescribed_velocity = [&surface_velocity](double) { return surface_velocity; };
  const std::size_t p = system.add_plane(surface);
  system.add_contact(i, p, true, parameters.particle_wall());
  std::vector<double> load;
  load.reserve(path.size());
  double overlap = 0.0;
  for (const double target : path) {
    const double gap = target - overlap;
    // One displacement-controlled step per point: the surface moves by the change of overlap.
    if (gap != 0.0) {
      system.set_time_step(std::abs(gap) / speed);
      surface_velocity = Vec3<double>(0.0, 0.0, gap > 0.0 ? speed : -speed);
      system.quasi_static_step();
      overlap = target;
    } else if (load.empty()) {
      system.compute_forces();
    }
    load.push_back(system.contacts().front().last.normal_force);
  }
  return load;
}

}  // namespace contactcal
