#include "contactcal/contact/materials.h"

#include <string>

namespace contactcal {

void Material::check(std::string_view where) const {
  if (!(youngs_modulus > 0.0) || !std::isfinite(youngs_modulus))
    throw InputError(std::string(where) + ".youngs_modulus = " +
                     detail::format_number(youngs_modulus) + " Pa: expected > 0");
  if (!(poisson_ratio > -1.0 && poisson_ratio < 0.5))
    throw InputError(std::string(where) + ".poisson_ratio = " +
                     detail::format_number(poisson_ratio) + ": expected in (-1, 0.5)");
}

double effective_modulus(const Material& a, const Material& b) {
  // Reading notes: 1/E* = (1 - nu_i^2)/E_i + (1 - nu_j^2)/E_j
  return 1.0 / ((1.0 - a.poisson_ratio * a.poisson_ratio) / a.youngs_modulus +
                (1.0 - b.poisson_ratio * b.poisson_ratio) / b.youngs_modulus);
}

double effective_shear_modulus(const Material& a, const Material& b) {
  // Mindlin 1949; reading notes: 1/G* = (2 - nu_i)/G_i + (2 - nu_j)/G_j
  return 1.0 / ((2.0 - a.poisson_ratio) / a.shear_modulus() +
                (2.0 - b.poisson_ratio) / b.shear_modulus());
}

}  // namespace contactcal
