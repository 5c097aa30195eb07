#include "contactcal/experiments/rail.h"

#include <cmath>

#include "contactcal/experiments/integrator.h"
#include "contactcal/experiments/protocol_support.h"

namespace contactcal {

Curve simulate_rail(const ParameterSet& rail, const ParameterSet& indenter,
                    const RailConfig& config) {
  rail.particle.check("particle");
  const double radius = rail.particle.radius;
  ParameterSet indenter_set = indenter;
  indenter_set.particle = rail.particle;
  const double alpha = config.rail_angle;

  TwoBodySystem<double> system;
  const Vec3<double> centre(0.0, 0.0, radius);
  const std::size_t i = system.add_sphere(Sphere<double>::from(rail.particle, centre));
  // Wall normals tilted by alpha about the rail axis x; each wall touches the particle.
  const Vec3<double> left(0.0, std::sin(alpha), std::cos(alpha));
  const Vec3<double> right(0.0, -std::sin(alpha), std::cos(alpha));
  const std::size_t wall_left =
      system.add_plane(Plane<double>::fixed(Vec3<double>(centre - radius * left), left));
  const std::size_t wall_right =
      system.add_plane(Plane<double>::fixed(Vec3<double>(centre - radius * right), right));
  const std::size_t top = system.add_plane(
      Plane<double>::fixed(Vec3<double>(centre + radius * Vec3<double>::UnitZ()),
                           -Vec3<double>::UnitZ()));
  const ContactModel<double> wall_model = rail.particle_wall();
  system.add_contact(i, wall_left, true, wall_model);
  system.add_contact(i, wall_right, true, wall_model);
  system.add_contact(i, top, true, indenter_set.particle_wall());

  Curve curve;
  curve.protocol = "rail";
  curve.notes.push_back(time_scaling_note(kRailScaling));
  drive_flat_indenter(system, top, config, curve);
  curve.results.push_back({"rail_angle", alpha, "rad", "inclination of the rail walls"});
  // The rail contacts' normal loads: F / (2 cos alpha) only without friction; the sliding springs
  // of the wedge carry part of the load (see the header).
  const auto& contacts = system.contacts();
  curve.results.push_back({"rail_normal_load",
                           0.5 * (contacts[0].last.normal_force + contacts[1].last.normal_force), "N",
                           "mean f^n of the two rail contacts at the end"});
  curve.results.push_back({"indenter_normal_load", contacts[2].last.normal_force, "N",
                           "f^n of the indenter contact at the end"});
  return curve;
}

}  // namespace contactcal
