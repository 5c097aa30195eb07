// Elastic materials and the effective moduli of a contact between two of them.
#pragma once

#include <string_view>

#include "contactcal/contact/parameters.h"

namespace contactcal {

struct Material {
  double youngs_modulus = kRequired;  // E [Pa]
  double poisson_ratio = kRequired;   // nu [1]

  // E / (2 (1 + nu)); MercuryDPM's E/2*(1+nu) is a known slip (reading notes).
  double shear_modulus() const { return youngs_modulus / (2.0 * (1.0 + poisson_ratio)); }
  void check(std::string_view where) const;
};

// 1/E* = (1 - nu_i^2)/E_i + (1 - nu_j^2)/E_j (Hertz; reading notes, "Geometry and kinematics").
double effective_modulus(const Material& a, const Material& b);

// 1/G* = (2 - nu_i)/G_i + (2 - nu_j)/G_j (Mindlin 1949). The chapter prints (2 - nu^2), which does
// not reproduce its own 11.87 GPa for borosilicate on Si(100); (2 - nu) gives 11.80 GPa.
double effective_shear_modulus(const Material& a, const Material& b);

}  // namespace contactcal
