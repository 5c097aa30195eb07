// Small builders shared by the tests.
#pragma once

#include "contactcal/contact/parameter_set.h"

namespace contactcal::testing {

// Chapter Table 1: borosilicate sphere R = 8.5 um, E = 71 GPa, nu = 0.17; Si(100) E = 179 GPa,
// nu = 0.25. Density 2230 kg/m^3 (borosilicate glass; not in the chapter).
inline Particle borosilicate() {
  Particle p;
  p.radius = 8.5e-6;
  p.density = 2230.0;
  p.material = {71e9, 0.17};
  return p;
}
inline Material silicon_100() { return {179e9, 0.25}; }

template <class Model>
Model with_defaults() {
  Model m;
  set_defaults(m);
  return m;
}

inline LudingPlasticNormal<double> luding(double k1, double k_max, double delta_max, double psi,
                                          PlasticForm form = PlasticForm::chapter) {
  auto m = with_defaults<LudingPlasticNormal<double>>();
  m.k1 = k1;
  m.k_max = k_max;
  m.delta_max = delta_max;
  m.psi = psi;
  m.form = form;
  return m;
}

// A sphere of radius r resting on the plane z = 0 with overlap delta, at rest.
inline ContactGeometry<double> wall_contact(double radius, double overlap, double mass = 1.0) {
  return sphere_wall_geometry<double>(Vec3<double>(0, 0, radius - overlap), radius, mass,
                                      Vec3<double>::Zero(), Vec3<double>::UnitZ());
}

}  // namespace contactcal::testing
