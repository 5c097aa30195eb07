#include "contactcal/experiments/rolling.h"

#include <cmath>

#include "contactcal/experiments/integrator.h"
#include "contactcal/experiments/protocol_support.h"

namespace contactcal {

Curve simulate_rolling(const ParameterSet& substrate, const ParameterSet& indenter,
                       const RollingConfig& config) {
  substrate.particle.check("particle");
  const double radius = substrate.particle.radius;
  // The indenter contact: the particle of the substrate file against the indenter's surface.
  ParameterSet indenter_set = indenter;
  indenter_set.particle = substrate.particle;

  TwoBodySystem<double> system;
  const std::size_t i =
      system.add_sphere(Sphere<double>::from(substrate.particle, Vec3<double>(0.0, 0.0, radius)));
  const std::size_t floor =
      system.add_plane(Plane<double>::fixed(Vec3<double>::Zero(), Vec3<double>::UnitZ()));
  const std::size_t top = system.add_plane(
      Plane<double>::fixed(Vec3<double>(0.0, 0.0, 2.0 * radius), -Vec3<double>::UnitZ()));
  system.add_contact(i, floor, true, substrate.particle_wall());
  system.add_contact(i, top, true, indenter_set.particle_wall());

  Curve curve;
  curve.protocol = "rolling";
  curve.notes.push_back(time_scaling_note(kRollingScaling));
  drive_flat_indenter(system, top, config, curve);
  return curve;
}

}  // namespace contactcal
