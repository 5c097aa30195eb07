#include "contactcal/experiments/sinter.h"

#include <algorithm>
#include <cmath>

#include "contactcal/experiments/integrator.h"
#include "contactcal/experiments/protocol_support.h"

namespace contactcal {

double SinterConfig::temperature(double t) const {
  const double heating = std::abs(hold_temperature - start_temperature) / heating_rate;
  if (t < heating)
    return start_temperature + std::copysign(heating_rate * t, hold_temperature - start_temperature);
  t -= heating;
  if (t < hold_time) return hold_temperature;
  t -= hold_time;
  const double cooling = std::abs(end_temperature - hold_temperature) / cooling_rate;
  if (t < cooling)
    return hold_temperature + std::copysign(cooling_rate * t, end_temperature - hold_temperature);
  return end_temperature;
}

double SinterConfig::duration() const {
  return std::abs(hold_temperature - start_temperature) / heating_rate + hold_time +
         std::abs(end_temperature - hold_temperature) / cooling_rate;
}

namespace {

// tau at `temperature` of the model's sinter slot [s].
double time_scale(const ContactModel<double>& model, double temperature) {
  if (const auto* law = std::get_if<PowerLawSinter<double>>(&model.sinter)) return law->tau;
  if (const auto* law = std::get_if<WlfPowerLawSinter<double>>(&model.sinter))
    return law->time_scale(temperature);
  return kInfinity;
}

}  // namespace

double sinter_harmonic_mean_radius(const Particle& particle, ImpactTarget target) {
  const Vec3<double> centre(0.0, 0.0, particle.radius);
  const auto g = target == ImpactTarget::wall
                     ? sphere_wall_geometry<double>(centre, particle.radius, 1.0, Vec3<double>::Zero(),
                                                    Vec3<double>::UnitZ())
                     : sphere_sphere_geometry<double>(centre, particle.radius, 1.0,
                                                      Vec3<double>(0.0, 0.0, -particle.radius),
                                                      particle.radius, 1.0);
  return g.harmonic_mean_radius;
}

Curve simulate_sinter(const ParameterSet& parameters, const SinterConfig& config) {
  parameters.particle.check("particle");
  const double radius = parameters.particle.radius;
  const bool on_wall = config.target == ImpactTarget::wall;
  const ContactModel<double> model =
      on_wall ? parameters.particle_wall() : parameters.particle_particle();
  if (model.sinter.index() == 0)
    throw InputError("the sinter protocol needs a sinter law: set sinter.model=power_law (tau, n) "
                     "or power_law_wlf in the parameter file");
  // Eq. 13 for n = 1 at f_ep = f_a: delta_p grows at r_bar / tau; the plateau comes at
  // t = tau delta_* / r_bar. The explicit update needs at least 20 steps to get there.
  const double harmonic_mean_radius = sinter_harmonic_mean_radius(parameters.particle, config.target);
  const double delta_star = std::get<LudingPlasticNormal<double>>(model.normal).delta_max;
  const double plateau_time =
      time_scale(model, config.hold_temperature) * delta_star / harmonic_mean_radius;
  if (config.time_step > plateau_time / 20.0)
    throw InputError("protocol.time_step = " + detail::format_number(config.time_step) +
                     " s is above the stability bound " + detail::format_number(plateau_time / 20.0) +
                     " s of the explicit sinter update (1/20 of the time to the plateau, tau "
                     "delta_*/r_bar, at the hold temperature); set protocol.time_step to at most " +
                     detail::format_number(plateau_time / 20.0) + " s");

  TwoBodySystem<double> system;
  // Touching at zero overlap; adhesion pulls the contact to its equilibrium overlap.
  const std::size_t i = system.add_sphere(
      Sphere<double>::from(parameters.particle, Vec3<double>(0.0, 0.0, on_wall ? radius : 2.0 * radius)));
  if (on_wall) {
    const std::size_t wall =
        system.add_plane(Plane<double>::fixed(Vec3<double>::Zero(), Vec3<double>::UnitZ()));
    system.add_contact(i, wall, true, model);
  } else {
    Sphere<double> fixed = Sphere<double>::from(parameters.particle, Vec3<double>::Zero());
    fixed.free = false;
    const std::size_t j = system.add_sphere(fixed);
    system.add_contact(i, j, false, model);
  }
  system.set_temperature([&config](double t) { return config.temperature(t); });
  system.set_time_step(config.time_step);

  Curve curve;
  curve.protocol = "sinter";
  curve.notes.push_back(time_scaling_note(kSinterScaling));
  const auto c_time = curve.add_column("time", "s");
  const auto c_temperature = curve.add_column("temperature", "K");
  const auto c_overlap = curve.add_column("overlap", "m");
  const auto c_plastic = curve.add_column("plastic_overlap", "m");
  const auto c_neck = curve.add_column("neck_radius", "m");
  auto record = [&]() {
    const auto& contact = system.contacts().front();
    curve.columns[c_time].values.push_back(system.time());
    curve.columns[c_temperature].values.push_back(config.temperature(system.time()));
    curve.columns[c_overlap].values.push_back(contact.geometry.overlap);
    curve.columns[c_plastic].values.push_back(contact.state.plastic_overlap);
    curve.columns[c_neck].values.push_back(contact.geometry.neck_radius());
  };
  system.compute_forces();
  record();
  const long steps = std::lround(std::ceil(config.duration() / config.time_step));
  double next_output = config.output_interval, reached_plateau = kInfinity;
  for (long k = 0; k < steps; ++k) {
    system.quasi_static_step();
    const auto& contact = system.contacts().front();
    if (!contact.last.active)
      throw Error("sinter: the contact opened at t = " + detail::format_number(system.time()) +
                  " s; it needs adhesion to stay closed without load");
    if (!std::isfinite(reached_plateau) && contact.state.plastic_overlap >= delta_star * (1.0 - 1e-12))
      reached_plateau = system.time();
    if (system.time() >= next_output * (1.0 - 1e-12) || k == steps - 1) {
      record();
      next_output += config.output_interval;
    }
  }
  const auto& contact = system.contacts().front();
  curve.results.push_back({"harmonic_mean_radius", harmonic_mean_radius, "m",
                           "r_bar of the contact (2 r against a wall)"});
  curve.results.push_back({"plateau_time", reached_plateau, "s",
                           "time at which delta_p reached delta_*"});
  curve.results.push_back({"final_plastic_overlap", contact.state.plastic_overlap, "m",
                           "delta_p at the end"});
  curve.results.push_back({"final_neck_radius", contact.geometry.neck_radius(), "m",
                           "x = sqrt(r_bar delta) at the end"});
  return curve;
}

}  // namespace contactcal
