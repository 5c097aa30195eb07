#include "contactcal/data/units.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <iomanip>
#include <numbers>
#include <sstream>
#include <vector>

#include "contactcal/contact/error.h"

namespace contactcal {
namespace {

struct BaseUnit {
  std::string_view name;
  double factor;
  Dimension dimension;
  bool prefixable;
};

// kg, m, s, K, rad
constexpr BaseUnit kBaseUnits[] = {
    {"m", 1.0, {0, 1, 0, 0, 0}, true},
    {"g", 1e-3, {1, 0, 0, 0, 0}, true},
    {"s", 1.0, {0, 0, 1, 0, 0}, true},
    {"N", 1.0, {1, 1, -2, 0, 0}, true},
    {"Pa", 1.0, {1, -1, -2, 0, 0}, true},
    {"J", 1.0, {1, 2, -2, 0, 0}, true},
    {"W", 1.0, {1, 2, -3, 0, 0}, true},
    {"Hz", 1.0, {0, 0, -1, 0, 0}, true},
    {"K", 1.0, {0, 0, 0, 1, 0}, true},
    {"rad", 1.0, {0, 0, 0, 0, 1}, true},
    {"deg", std::numbers::pi / 180.0, {0, 0, 0, 0, 1}, false},
    {"min", 60.0, {0, 0, 1, 0, 0}, false},
    {"h", 3600.0, {0, 0, 1, 0, 0}, false},
    {"1", 1.0, {0, 0, 0, 0, 0}, false},
    {"%", 0.01, {0, 0, 0, 0, 0}, false},
};

struct Prefix {
  std::string_view symbol;
  double factor;
};
constexpr Prefix kPrefixes[] = {{"p", 1e-12}, {"n", 1e-9}, {"u", 1e-6}, {"\xC2\xB5", 1e-6},
                                {"\xCE\xBC", 1e-6}, {"m", 1e-3},  {"c", 1e-2}, {"k", 1e3},
                                {"M", 1e6},  {"G", 1e9},  {"T", 1e12}};

const BaseUnit* find_base(std::string_view name) {
  for (const auto& base : kBaseUnits)
    if (base.name == name) return &base;
  return nullptr;
}

[[noreturn]] void unknown(std::string_view where, std::string_view text, std::string_view factor) {
  throw InputError(std::string(where) + ": unknown unit \"" + std::string(factor) + "\" in \"" +
                   std::string(text) +
                   "\" (expected SI prefixes p n u m c k M G on N, m, s, Pa, J, K, g, rad, "
                   "or degC, deg, min, h, 1)");
}

}  // namespace

bool parse_double(std::string_view text, double& value) {
  while (!text.empty() && (text.front() == ' ' || text.front() == '\t')) text.remove_prefix(1);
  while (!text.empty() && (text.back() == ' ' || text.back() == '\t' || text.back() == '\r'))
    text.remove_suffix(1);
  if (text.empty()) return false;
  if (text.front() == '+') text.remove_prefix(1);
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  return error == std::errc() && end == text.data() + text.size() && std::isfinite(value);
}

Unit parse_unit(std::string_view text, std::string_view where) {
  Unit unit;
  unit.text = std::string(text);
  std::string_view rest = text;
  while (!rest.empty() && rest.front() == ' ') rest.remove_prefix(1);
  while (!rest.empty() && rest.back() == ' ') rest.remove_suffix(1);
  if (rest.empty()) throw InputError(std::string(where) + ": empty unit (write [1] for dimensionless)");
  if (rest == "degC" || rest == "\xC2\xB0" "C") {
    unit.offset = 273.15;
    unit.dimension = {0, 0, 0, 1, 0};
    return unit;
  }
  int sign = 1;
  std::size_t position = 0;
  while (position < rest.size()) {
    const char c = rest[position];
    if (c == ' ' || c == '*' || c == '.') {
      ++position;
      continue;
    }
    if (c == '/') {
      if (sign < 0) throw InputError(std::string(where) + ": more than one '/' in unit \"" +
                                     std::string(text) + "\"");
      sign = -1;
      ++position;
      continue;
    }
    std::size_t end = position;
    while (end < rest.size() && rest[end] != ' ' && rest[end] != '*' && rest[end] != '/' &&
           rest[end] != '^' && !(rest[end] == '.' && end > position))
      ++end;
    const std::string_view factor = rest.substr(position, end - position);
    // degC is a temperature with an offset: within a product or quotient it would be read as K
    // or with the offset, both wrong for a rate in degC/min if one did not know which.
    if (factor == "degC" || factor == "\xC2\xB0" "C")
      throw InputError(std::string(where) + ": degC only stands alone, as a temperature; in \"" +
                       std::string(text) + "\" write K for the temperature difference (K/min)");
    int power = 1;
    if (end < rest.size() && rest[end] == '^') {
      std::size_t power_end = end + 1;
      if (power_end < rest.size() && (rest[power_end] == '-' || rest[power_end] == '+')) ++power_end;
      while (power_end < rest.size() && std::isdigit(static_cast<unsigned char>(rest[power_end])))
        ++power_end;
      const std::string_view digits = rest.substr(end + 1, power_end - end - 1);
      const auto [ptr, error] = std::from_chars(
          digits.data() + (digits.starts_with('+') ? 1 : 0), digits.data() + digits.size(), power);
      if (error != std::errc() || ptr != digits.data() + digits.size())
        throw InputError(std::string(where) + ": bad power in unit \"" + std::string(text) + "\"");
      end = power_end;
    }
    double factor_value = 0.0;
    const BaseUnit* base = find_base(factor);
    if (base) {
      factor_value = base->factor;
    } else {
      for (const auto& prefix : kPrefixes) {
        if (!factor.starts_with(prefix.symbol)) continue;
        const BaseUnit* candidate = find_base(factor.substr(prefix.symbol.size()));
        if (candidate && candidate->prefixable) {
          base = candidate;
          factor_value = prefix.factor * candidate->factor;
          break;
        }
      }
    }
    if (!base) unknown(where, text, factor);
    const int exponent = sign * power;
    unit.factor *= std::pow(factor_value, exponent);
    for (std::size_t d = 0; d < unit.dimension.size(); ++d)
      unit.dimension[d] += exponent * base->dimension[d];
    position = end;
  }
  return unit;
}

bool same_dimension(const Unit& a, const Unit& b) { return a.dimension == b.dimension; }

std::string describe_dimension(const Dimension& dimension) {
  static constexpr std::string_view names[] = {"kg", "m", "s", "K", "rad"};
  std::string out;
  for (std::size_t d = 0; d < dimension.size(); ++d) {
    if (dimension[d] == 0) continue;
    if (!out.empty()) out += " ";
    out += names[d];
    if (dimension[d] != 1) {
      out += '^';
      out += std::to_string(dimension[d]);
    }
  }
  return out.empty() ? "1" : out;
}

double parse_quantity(std::string_view text, std::string_view si_unit, std::string_view where) {
  std::string_view trimmed = text;
  while (!trimmed.empty() && trimmed.front() == ' ') trimmed.remove_prefix(1);
  while (!trimmed.empty() && trimmed.back() == ' ') trimmed.remove_suffix(1);
  // The longest leading part that is a number; the rest is the unit.
  std::size_t split = trimmed.size();
  double value = 0.0;
  while (split > 0 && !parse_double(trimmed.substr(0, split), value)) --split;
  if (split == 0)
    throw InputError(std::string(where) + ": expected a number (with an optional unit, e.g. 100uN), "
                     "found \"" + std::string(text) + "\"");
  const std::string_view unit_text = trimmed.substr(split);
  if (unit_text.find_first_not_of(' ') == std::string_view::npos) return value;
  const Unit given = parse_unit(unit_text, where);
  const Unit expected = parse_unit(si_unit, where);
  if (!same_dimension(given, expected))
    throw InputError(std::string(where) + ": unit \"" + std::string(unit_text) + "\" (" +
                     describe_dimension(given.dimension) + ") does not match the expected \"" +
                     std::string(si_unit) + "\" (" + describe_dimension(expected.dimension) + ")");
  return (to_si(value, given) - expected.offset) / expected.factor;
}

namespace {

// Where numbers measured to an uncertainty end: a shared power of ten and the decimal places.
struct Place {
  int exponent = 0;
  int decimals = 0;
};

Place place_of(double magnitude, double uncertainty) {
  Place place;
  // A shared power of ten where fixed notation would be hard to read.
  if (magnitude < 1e-2 || magnitude >= 1e6)
    place.exponent = static_cast<int>(std::floor(std::log10(magnitude)));
  const double u = uncertainty * std::pow(10.0, -place.exponent);
  // JCGM 100:2008 Sec. 7.2.6: two significant digits of the uncertainty set the last place shown.
  place.decimals = 1 - static_cast<int>(std::floor(std::log10(u)));
  // 0.0996 rounds to 0.100 at three decimals: two significant digits are 0.10.
  if (std::round(u * std::pow(10.0, place.decimals)) >= 100.0) --place.decimals;
  return place;
}

// x rounded at `place`, without the power of ten. Rounded here, not only by the stream: places
// left of the point are printed whole ("123500"), and a value that rounds to zero reads 0, not
// -0.00.
std::string digits_at(double x, Place place) {
  const double unit = std::pow(10.0, -place.decimals);
  const double rounded = std::round(x * std::pow(10.0, -place.exponent) / unit) * unit + 0.0;
  std::ostringstream out;
  out << std::fixed << std::setprecision(std::clamp(place.decimals, 0, 15)) << rounded;
  return out.str();
}

std::string with_power(const std::string& text, Place place) {
  return place.exponent == 0 ? text : "(" + text + ")e" + std::to_string(place.exponent);
}

bool usable(double uncertainty) {
  return uncertainty > 0.0 && std::isfinite(uncertainty);
}

std::string significant(double x, int digits = 4) {
  std::ostringstream out;
  out << std::setprecision(digits) << x;
  return out.str();
}

// An uncertainty below a double's resolution of the value (an exact fit's): its place would lie
// past the digits a double holds, so the value gets all 15 that are meaningful.
bool below_resolution(double magnitude, double uncertainty) {
  return uncertainty < 1e-14 * magnitude;
}

}  // namespace

std::string with_uncertainty(double value, double uncertainty, std::string_view plus_minus) {
  if (!usable(uncertainty) || !std::isfinite(value))
    return significant(value) + " " + std::string(plus_minus) + " n/a";
  const double magnitude = std::max(std::abs(value), uncertainty);
  if (below_resolution(magnitude, uncertainty))
    return significant(value, 15) + " " + std::string(plus_minus) + " " +
           significant(uncertainty, 2);
  const Place place = place_of(magnitude, uncertainty);
  return with_power(
      digits_at(value, place) + " " + std::string(plus_minus) + " " + digits_at(uncertainty, place),
      place);
}

std::string interval_at_uncertainty(double low, double high, double uncertainty) {
  if (!usable(uncertainty) || !std::isfinite(low) || !std::isfinite(high))
    return significant(low) + " .. " + significant(high);
  const double magnitude = std::max({std::abs(low), std::abs(high), uncertainty});
  if (below_resolution(magnitude, uncertainty))
    return significant(low, 15) + " .. " + significant(high, 15);
  const Place place = place_of(magnitude, uncertainty);
  return with_power(digits_at(low, place) + " .. " + digits_at(high, place), place);
}

std::string unit_suffix(std::string_view unit) {
  if (unit == "1") return {};
  // Appended, not " " + std::string(unit): GCC 12 warns of an overlapping memcpy there
  // (-Wrestrict, a false positive of its inlined operator+).
  std::string suffix(1, ' ');
  suffix.append(unit);
  return suffix;
}

}  // namespace contactcal
