#include "contactcal/experiments/impact.h"

#include <algorithm>
#include <cmath>

#include "contactcal/experiments/integrator.h"

namespace contactcal {

Curve simulate_impact(const ParameterSet& parameters, const ImpactConfig& config) {
  parameters.particle.check("particle");
  const double radius = parameters.particle.radius;
  const bool on_wall = config.target == ImpactTarget::wall;
  const ContactModel<double> model =
      on_wall ? parameters.particle_wall() : parameters.particle_particle();

  TwoBodySystem<double> system;
  // The gap is the adhesive range plus a small margin, so the approach starts out of contact.
  const double gap = model.interaction_range() + 1e-3 * radius;
  const Vec3<double> approach(config.tangential_speed, 0.0, -config.normal_speed);
  Sphere<double> ball =
      Sphere<double>::from(parameters.particle, Vec3<double>(0.0, 0.0, radius + gap), approach);
  ball.spin = Vec3<double>(0.0, config.spin, config.spin_normal);
  const std::size_t i = system.add_sphere(ball);
  if (on_wall) {
    const std::size_t wall =
        system.add_plane(Plane<double>::fixed(Vec3<double>::Zero(), Vec3<double>::UnitZ()));
    system.add_contact(i, wall, true, model);
  } else {
    // The second sphere rests below; relative approach speed = normal_speed.
    const std::size_t j = system.add_sphere(
        Sphere<double>::from(parameters.particle, Vec3<double>(0.0, 0.0, -radius)));
    system.add_contact(i, j, false, model);
  }
  system.collision_time_step(config.normal_speed, config.steps_per_collision);
  const double dt = system.time_step();

  Curve curve;
  curve.protocol = "impact";
  curve.notes = system.warnings();
  const auto c_time = curve.add_column("time", "s");
  const auto c_overlap = curve.add_column("overlap", "m");
  const auto c_normal = curve.add_column("normal_force", "N");
  const auto c_tangential = curve.add_column("tangential_force", "N");
  const auto c_vx = curve.add_column("velocity_x", "m/s");
  const auto c_vz = curve.add_column("velocity_z", "m/s");
  const auto c_spin = curve.add_column("spin_y", "rad/s");
  const auto c_plastic = curve.add_column("plastic_overlap", "m");

  auto relative_velocity = [&]() -> Vec3<double> {
    const auto& s = system.spheres();
    return on_wall ? s[0].velocity : Vec3<double>(s[0].velocity - s[1].velocity);
  };
  auto record = [&]() {
    const auto& contact = system.contacts().front();
    const auto& s = system.spheres()[0];
    curve.columns[c_time].values.push_back(system.time());
    curve.columns[c_overlap].values.push_back(contact.geometry.overlap);
    curve.columns[c_normal].values.push_back(contact.last.normal_force);
    curve.columns[c_tangential].values.push_back(contact.last.sliding_force.x());
    curve.columns[c_vx].values.push_back(s.velocity.x());
    curve.columns[c_vz].values.push_back(s.velocity.z());
    curve.columns[c_spin].values.push_back(s.spin.y());
    curve.columns[c_plastic].values.push_back(contact.state.plastic_overlap);
  };

  system.compute_forces();
  record();
  double max_overlap = 0.0, max_force = 0.0, contact_start = -1.0, contact_end = -1.0,
         contact_release = -1.0;
  double next_output = config.output_interval;
  // Time to close the gap, then at most 20 collision times (an overdamped or adhesive contact may
  // never separate: the run then ends with the particle captured).
  const double time_limit = gap / config.normal_speed + 20.0 * dt * config.steps_per_collision;
  double previous_overlap = system.contacts().front().geometry.overlap;
  // Energy check: with fixed walls nothing does work on the particles but the contact, whose
  // springs and dashpots only store and dissipate, and adhesion, which can add at most its force
  // times the approach. Kinetic energy above that (5% for the integrator's O(dt^2) exchange with
  // the springs) means a spring is integrated unstably, e.g. a rolling or torsion spring stiffer
  // than the normal one that sets the time step.
  auto kinetic_energy = [&]() {
    double energy = 0.0;
    for (const auto& s : system.spheres())
      if (s.free)
        energy += 0.5 * s.mass * s.velocity.squaredNorm() +
                  0.5 * s.moment_of_inertia * s.spin.squaredNorm();
    return energy;
  };
  const double initial_energy = kinetic_energy();
  double adhesion_work = 0.0;
  while (system.time() < time_limit) {
    system.step();
    const auto& contact = system.contacts().front();
    const double overlap = contact.geometry.overlap;
    adhesion_work += contact.last.adhesion * std::max(0.0, overlap - previous_overlap);
    const double energy = kinetic_energy();
    if (energy > 1.05 * initial_energy + adhesion_work)
      throw Error("simulation became unstable at t = " + detail::format_number(system.time()) +
                  " s (step " + std::to_string(std::lround(system.time() / dt)) + ", overlap " +
                  detail::format_number(overlap) + " m): the kinetic energy grew to " +
                  detail::format_number(energy / initial_energy) +
                  " times its initial value with nothing doing work on the particle; raise "
                  "protocol.steps_per_collision or lower the sliding, rolling or torsion stiffness "
                  "(the time step follows the normal collision time only)");
    const bool touching = overlap > 0.0;
    // Touch and release times interpolated linearly within the step where the overlap crosses 0.
    if (touching && contact_start < 0.0)
      contact_start = system.time() - dt * overlap / (overlap - previous_overlap);
    if (!touching && contact_start >= 0.0 && previous_overlap > 0.0)
      contact_release = system.time() - dt * overlap / (overlap - previous_overlap);
    previous_overlap = overlap;
    if (touching) {
      max_overlap = std::max(max_overlap, contact.geometry.overlap);
      max_force = std::max(max_force, contact.last.normal_force);
    }
    if (config.output_interval == 0.0 || system.time() >= next_output) {
      record();
      next_output += config.output_interval;
    }
    if (contact_start >= 0.0 && !touching && !contact.last.active) {
      contact_end = system.time();
      break;
    }
  }
  if (curve.rows() == 0 || curve.columns[c_time].values.back() != system.time()) record();

  const Vec3<double> rebound = relative_velocity();
  curve.results.push_back({"max_overlap", max_overlap, "m", "largest overlap"});
  curve.results.push_back({"max_normal_force", max_force, "N", "largest normal force f^n"});
  const bool separated = contact_end > 0.0;
  curve.results.push_back({"contact_duration",
                           contact_release > 0.0 ? contact_release - contact_start : kInfinity, "s",
                           "time with positive overlap, from touch to release"});
  curve.results.push_back({"normal_restitution", separated ? rebound.z() / config.normal_speed : 0.0,
                           "1", "rebound over approach normal speed"});
  curve.results.push_back({"rebound_tangential_velocity", rebound.x(), "m/s",
                           "relative velocity along x after the impact"});
  curve.results.push_back({"rebound_spin", system.spheres()[0].spin.y(), "rad/s",
                           "angular velocity about y after the impact"});
  curve.results.push_back({"rebound_spin_normal", system.spheres()[0].spin.z(), "rad/s",
                           "angular velocity about z after the impact"});
  curve.results.push_back({"time_step", dt, "s", "integration time step"});
  if (!separated)
    curve.notes.push_back("the particle did not separate within 20 collision times (captured)");
  return curve;
}

}  // namespace contactcal
