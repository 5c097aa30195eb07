#include "contactcal/experiments/pull_off.h"

#include <algorithm>
#include <cmath>

#include "contactcal/experiments/integrator.h"
#include "contactcal/experiments/protocol_support.h"

namespace contactcal {

Curve simulate_pull_off(const ParameterSet& parameters, const PullOffConfig& config) {
  parameters.particle.check("particle");
  const double radius = parameters.particle.radius;
  const ContactModel<double> model = parameters.particle_wall();
  TwoBodySystem<double> system;
  Sphere<double> probe = Sphere<double>::from(parameters.particle, Vec3<double>(0.0, 0.0, radius));
  probe.free = false;
  const std::size_t i = system.add_sphere(probe);
  // Start outside the adhesive range, by 100 steps.
  const double start_gap = model.interaction_range() + 100.0 * config.step_length;
  Plane<double> surface =
      Plane<double>::fixed(Vec3<double>(0.0, 0.0, -start_gap), Vec3<double>::UnitZ());
  double surface_speed = config.approach_speed;  // along +z, towards the probe
  surface.prescribed_velocity = [&surface_speed](double) {
    return Vec3<double>(0.0, 0.0, surface_speed);
  };
  const std::size_t p = system.add_plane(surface);
  system.add_contact(i, p, true, model);

  Curve curve;
  curve.protocol = "pull_off";
  curve.notes.push_back(time_scaling_note(kPullOffScaling));
  const auto c_time = curve.add_column("time", "s");
  const auto c_separation = curve.add_column("separation", "m");
  const auto c_force = curve.add_column("normal_force", "N");
  const auto c_plastic = curve.add_column("plastic_overlap", "m");
  double most_tensile = 0.0, max_overlap = 0.0;
  auto advance = [&]() {
    system.quasi_static_step();
    const auto& contact = system.contacts().front();
    curve.columns[c_time].values.push_back(system.time());
    curve.columns[c_separation].values.push_back(-contact.geometry.overlap);
    curve.columns[c_force].values.push_back(contact.last.normal_force);
    curve.columns[c_plastic].values.push_back(contact.state.plastic_overlap);
    most_tensile = std::min(most_tensile, contact.last.normal_force);
    max_overlap = std::max(max_overlap, contact.geometry.overlap);
    return contact;
  };
  // The probe must reach the preload within a radius of travel.
  const long max_steps = static_cast<long>(std::ceil((start_gap + radius) / config.step_length));
  system.set_time_step(config.step_length / config.approach_speed);
  long k = 0;
  for (; k < max_steps && advance().last.normal_force < config.preload; ++k) {
  }
  if (k == max_steps)
    throw Error("pull_off: the preload " + detail::format_number(config.preload) +
                " N was not reached within one particle radius of travel");
  surface_speed = 0.0;
  const long hold_steps = static_cast<long>(std::ceil(config.hold_time / system.time_step()));
  for (long h = 0; h < hold_steps; ++h) advance();
  surface_speed = -config.retract_speed;
  system.set_time_step(config.step_length / config.retract_speed);
  // Retract until the contact has been out of range for 100 steps.
  for (long out = 0, steps = 0; out < 100; ++steps) {
    if (steps > 4 * max_steps)
      throw Error("pull_off: the contact did not release within four times the approach travel");
    out = advance().last.active ? 0 : out + 1;
  }
  curve.results.push_back({"pull_off_force", -most_tensile, "N", "largest tensile force"});
  curve.results.push_back({"max_overlap", max_overlap, "m", "overlap at the preload"});
  return curve;
}

}  // namespace contactcal
