// Units of CSV headers, metadata and --set values: SI prefixes on N, m, s, Pa, J, K, g, rad, with
// products, one '/', and powers ("kN/m", "N s/m", "J/m^2", "um/s"), plus the non-SI units users
// type: degC (affine), deg, min, h. Everything inside contactcal is SI; these convert at the edge.
//
//   Unit u = parse_unit("uN");              // factor 1e-6, dimension of force
//   double f = to_si(100.0, u);             // 1e-4 N
//   double a = parse_quantity("45 deg", "rad", "protocol.rail_angle");   // 0.785398
#pragma once

#include <array>
#include <string>
#include <string_view>

namespace contactcal {

// Exponents of kg, m, s, K, rad.
using Dimension = std::array<int, 5>;

struct Unit {
  double factor = 1.0;  // SI value = factor * value + offset
  double offset = 0.0;  // non-zero only for degC
  Dimension dimension{};
  std::string text;     // as written
};

// Throws InputError naming `where` when a factor is not a known unit.
Unit parse_unit(std::string_view text, std::string_view where = "unit");
inline double to_si(double value, const Unit& unit) { return unit.factor * value + unit.offset; }
bool same_dimension(const Unit& a, const Unit& b);
// "kg m^-1 s^-2"-style description of a dimension, for messages ("1" when dimensionless).
std::string describe_dimension(const Dimension& dimension);
// The text after a number in `unit`: nothing for a dimensionless one ("1"), else " unit".
std::string unit_suffix(std::string_view unit);

// A number with an optional unit ("100uN", "100 uN", "1e-4"); a bare number is taken in
// `si_unit`. Throws InputError naming `where` for text that is not a number, a wrong dimension,
// or a non-finite value.
double parse_quantity(std::string_view text, std::string_view si_unit, std::string_view where);

// Strict number parsing: the whole text must be one finite floating-point number.
bool parse_double(std::string_view text, double& value);

// "value ± uncertainty" as a measurement is written (JCGM 100:2008, Sec. 7.2.6): the
// uncertainty to two significant digits and the value to the same decimal place, so that the
// text shows as many of the value's digits as the data determine ("9999.9 ± 1.9", "100.011 ±
// 0.026", "17 ± 43"). Values below 0.01 or from 10^6 in magnitude share a power of ten,
// "(7.89 ± 0.30)e-4". An uncertainty that is not a positive finite number gives the value to
// four significant digits and "± n/a"; one below a double's resolution of the value (under
// 1e-14 of it, an exact fit's) gives the value to 15 significant digits and the uncertainty to 2.
// `plus_minus` is the sign as the output wants it ("±",
// "&plusmn;", "+-").
std::string with_uncertainty(double value, double uncertainty, std::string_view plus_minus = "±");
// An interval [low, high] of a quantity measured to `uncertainty`, in with_uncertainty's digits:
// "9996.1 .. 10003.7", "(7.30 .. 8.49)e-4".
std::string interval_at_uncertainty(double low, double high, double uncertainty);

}  // namespace contactcal
