// ParameterSet: everything a parameter file holds - the particle, the counterpart surface and the
// contact model - in SI units. data/ reads and writes it as JSON.
#pragma once

#include <numbers>
#include <string_view>

#include "contactcal/contact/contact_model.h"

namespace contactcal {

struct Particle {
  double radius = kRequired;   // m
  double density = kRequired;  // kg/m^3
  Material material;

  double mass() const { return 4.0 / 3.0 * std::numbers::pi * radius * radius * radius * density; }
  // Solid sphere: I = (2/5) m r^2
  double moment_of_inertia() const { return 0.4 * mass() * radius * radius; }
  void check(std::string_view where) const;
};

struct ParameterSet {
  Particle particle;
  Material surface;               // the flat counterpart (substrate, indenter, wall)
  ContactModel<double> contact;   // as given; derived parameters still NaN

  // The contact model resolved for a particle-surface or a particle-particle contact.
  ContactModel<double> particle_wall() const;
  ContactModel<double> particle_particle() const;
  void check() const;  // particle, surface and the slot choices; throws InputError
};

}  // namespace contactcal
