#include "contactcal/data/units.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "contactcal/contact/error.h"

namespace contactcal {
namespace {

TEST(Units, PrefixedAndCompoundUnitsConvertToSi) {
  // Exact decimal factors: compared to the last bit of double (relative 1e-15).
  const std::pair<const char*, double> cases[] = {
      {"uN", 1e-6},   {"mN", 1e-3},   {"nm", 1e-9},     {"um", 1e-6}, {"GPa", 1e9},
      {"kN/m", 1e3},  {"N s/m", 1.0}, {"um/s", 1e-6},   {"uN/s", 1e-6}, {"mg", 1e-6},
      {"J/m^2", 1.0}, {"min", 60.0},  {"h", 3600.0},    {"1", 1.0},   {"\xC2\xB5m", 1e-6},
      {"m/s^2", 1.0}, {"kg m^-3", 1.0}, {"%", 0.01}};
  for (const auto& [text, factor] : cases)
    EXPECT_NEAR(parse_unit(text).factor / factor, 1.0, 1e-15) << text;
  EXPECT_EQ(parse_unit("kN/m").dimension, (Dimension{1, 0, -2, 0, 0}));
  EXPECT_EQ(parse_unit("N s/m").dimension, (Dimension{1, 0, -1, 0, 0}));
  // An affine and an angular conversion, to a few ulp of the result.
  EXPECT_NEAR(to_si(110.0, parse_unit("degC")), 383.15, 1e-12);
  EXPECT_NEAR(to_si(45.0, parse_unit("deg")), std::numbers::pi / 4.0, 1e-15);
}

TEST(Units, QuantitiesConvertToTheExpectedUnitOrFailNamingTheSetting) {
  // Tolerances: a few ulp of the converted value (1e-4 N has an ulp of 1.4e-20 N).
  EXPECT_NEAR(parse_quantity("100uN", "N", "x"), 1e-4, 1e-19);
  EXPECT_NEAR(parse_quantity("100 uN", "N", "x"), 1e-4, 1e-19);
  EXPECT_NEAR(parse_quantity("1e-4", "N", "x"), 1e-4, 0.0);
  EXPECT_NEAR(parse_quantity("110degC", "K", "x"), 383.15, 1e-12);
  EXPECT_NEAR(parse_quantity("15 K/min", "K/s", "x"), 0.25, 1e-15);
  auto message = [](const char* text, const char* unit) {
    try {
      parse_quantity(text, unit, "protocol.max_load");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message("100uM", "N"),
            "protocol.max_load: unknown unit \"uM\" in \"uM\" (expected SI prefixes p n u m c k M G "
            "on N, m, s, Pa, J, K, g, rad, or degC, deg, min, h, 1)");
  EXPECT_EQ(message("5 m", "N"),
            "protocol.max_load: unit \"m\" (m) does not match the expected \"N\" (kg m s^-2)");
  EXPECT_EQ(message("big", "N"),
            "protocol.max_load: expected a number (with an optional unit, e.g. 100uN), found \"big\"");
  EXPECT_EQ(message("nan", "N"),
            "protocol.max_load: expected a number (with an optional unit, e.g. 100uN), found \"nan\"");
}

TEST(Units, StrictNumbersRejectTrailingTextAndNonFiniteValues) {
  double v = 0.0;
  EXPECT_TRUE(parse_double(" 2.5e3 ", v));
  EXPECT_EQ(v, 2500.0);
  EXPECT_FALSE(parse_double("2.5x", v));
  EXPECT_FALSE(parse_double("inf", v));
  EXPECT_FALSE(parse_double("", v));
}

// The expected texts follow JCGM 100:2008 Sec. 7.2.6 by hand: the uncertainty to two significant
// digits, the value to the same decimal place. Exact strings: the format is what users read.
TEST(Units, ValuesWithUncertaintyShowTheDigitsTheUncertaintyAllows) {
  // The report's k1 and delta_max (in nm) of the synthetic indentation fit.
  EXPECT_EQ(with_uncertainty(9999.94, 1.91136), "9999.9 ± 1.9");
  EXPECT_EQ(with_uncertainty(100.011, 0.025617), "100.011 ± 0.026");
  EXPECT_EQ(with_uncertainty(0.2338, 0.0048, "+-"), "0.2338 +- 0.0048");
  // An uncertainty larger than the value, and a negative value.
  EXPECT_EQ(with_uncertainty(17.13, 43.0), "17 ± 43");
  EXPECT_EQ(with_uncertainty(-144.3, 33.0), "-144 ± 33");
  // Places left of the point are rounded, not printed as noise.
  EXPECT_EQ(with_uncertainty(123456.0, 3400.0), "123500 ± 3400");
  // Two significant digits after rounding: 0.0996 is 0.10, not 0.100.
  EXPECT_EQ(with_uncertainty(1.2345, 0.0996), "1.23 ± 0.10");
  // Small and large magnitudes share a power of ten, as the chapter prints (7.9 +- 0.3)e-4.
  EXPECT_EQ(with_uncertainty(0.000789, 3.0e-5), "(7.89 ± 0.30)e-4");
  EXPECT_EQ(with_uncertainty(2.5e6, 1.2e4), "(2.500 ± 0.012)e6");
  // A value that rounds to zero at the uncertainty's place reads 0.
  EXPECT_EQ(with_uncertainty(-0.001, 0.5), "0.00 ± 0.50");
  // No usable uncertainty: four significant digits and n/a.
  EXPECT_EQ(with_uncertainty(5.00012, 0.0), "5 ± n/a");
  EXPECT_EQ(with_uncertainty(12.3456, std::nan("")), "12.35 ± n/a");
  // Below a double's resolution (an exact fit): the value's 15 digits, not 15 decimals of zeros.
  EXPECT_EQ(with_uncertainty(1.25, 1e-20), "1.25 ± 1e-20");
  EXPECT_EQ(with_uncertainty(3.14159265358979, 3e-16), "3.14159265358979 ± 3e-16");
}

TEST(Units, IntervalsTakeTheDigitsOfTheirUncertainty) {
  // k1's 95% interval of the synthetic indentation fit (t = 1.99 for 87 degrees of freedom).
  EXPECT_EQ(interval_at_uncertainty(9996.14, 10003.74, 1.91136), "9996.1 .. 10003.7");
  EXPECT_EQ(interval_at_uncertainty(0.000729, 0.000849, 3.0e-5), "(7.29 .. 8.49)e-4");
  // An interval across zero: its lower end negative, its digits those of the uncertainty.
  EXPECT_EQ(interval_at_uncertainty(-68.9, 103.2, 43.0), "-69 .. 103");
  EXPECT_EQ(interval_at_uncertainty(1.0, 2.0, 0.0), "1 .. 2");
  EXPECT_EQ(interval_at_uncertainty(1.25, 1.25, 1e-20), "1.25 .. 1.25");
}

}  // namespace
}  // namespace contactcal
