#include "contactcal/data/table.h"

#include <gtest/gtest.h>

#include "contactcal/contact/error.h"
#include "contactcal/fit/models.h"

namespace contactcal {
namespace {

std::string error_of(const std::string& text, const std::string& model = "") {
  try {
    const Table t = parse_table(text, "data.csv");
    if (!model.empty()) fit_model(model, {t}, FitSettings{});
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(Table, ReadsUnitsSigmaColumnsAndMetadataInSi) {
  // Tolerances: a few ulp of each SI value (decimal prefixes are not exact in binary).
  const Table t = parse_table(
      "# surface: Si untreated\n# rms_roughness[nm]: 0.3\n"
      "normal_load[uN],lateral_force[mN],lateral_force_sigma[uN]\n3,0.002,0.1\n5,0.003,0.2\n",
      "data.csv");
  EXPECT_EQ(t.metadata.at("surface"), "Si untreated");
  EXPECT_NEAR(t.metadata_si.at("rms_roughness"), 0.3e-9, 1e-24);
  ASSERT_EQ(t.rows(), 2u);
  EXPECT_NEAR(t.require("normal_load", "N").values[1], 5e-6, 1e-21);
  EXPECT_NEAR(t.require("lateral_force", "N").values[0], 2e-6, 1e-21);
  EXPECT_NEAR(t.require("lateral_force", "N").sigma[1], 0.2e-6, 1e-21);
  EXPECT_EQ(t.find("lateral_force_sigma"), nullptr);  // attached, not a column of its own
}

TEST(Table, EveryBadInputGetsOneMessageWithFileLineAndColumn) {
  EXPECT_EQ(error_of(""), "data.csv:1:1: empty file: expected a header NAME[UNIT],...");
  EXPECT_EQ(error_of("normal_load[uN],lateral_force\n1,2\n"),
            "data.csv:1:2: expected NAME[UNIT] (e.g. normal_load[uN], [1] if dimensionless), found "
            "\"lateral_force\"");
  EXPECT_EQ(error_of("normal_load[uX]\n1\n"),
            "data.csv:1:1: column normal_load: unknown unit \"uX\" in \"uX\" (expected SI prefixes p "
            "n u m c k M G on N, m, s, Pa, J, K, g, rad, or degC, deg, min, h, 1)");
  EXPECT_EQ(error_of("normal_load[uN],lateral_force[uN]\n1,2\n3,abc\n"),
            "data.csv:3:2: lateral_force: expected a finite number, found \"abc\"");
  EXPECT_EQ(error_of("normal_load[uN],lateral_force[uN]\n1,nan\n"),
            "data.csv:2:2: lateral_force: expected a finite number, found \"nan\"");
  EXPECT_EQ(error_of("normal_load[uN],lateral_force[uN]\ninf,1\n"),
            "data.csv:2:1: normal_load: expected a finite number, found \"inf\"");
  EXPECT_EQ(error_of("normal_load[uN],normal_load[mN]\n1,2\n"),
            "data.csv:1:2: column \"normal_load\" appears twice (also column 1)");
  EXPECT_EQ(error_of("normal_load[uN],lateral_force[uN]\n1,2,3\n"),
            "data.csv:2:3: expected 2 values as in the header, found 3");
  EXPECT_EQ(error_of("normal_load[uN],lateral_force[uN]\n"), "data.csv: no data rows below the header");
  // Against a fit model: a missing column, a wrong dimension, too few points, a negative load.
  EXPECT_EQ(error_of("normal_load[uN],friction[uN]\n1,2\n2,3\n3,4\n", "coulomb"),
            "data.csv:1:1: missing column lateral_force (a quantity in N or a prefixed unit of it, "
            "e.g. lateral_force[N]); the header has normal_load, friction");
  EXPECT_EQ(error_of("normal_load[um],lateral_force[uN]\n1,2\n2,3\n3,4\n", "coulomb"),
            "data.csv:1:1: column normal_load [um] must have the dimension of N");
  EXPECT_EQ(error_of("normal_load[uN],lateral_force[uN]\n1,2\n2,3\n", "coulomb"),
            "data.csv: 2 data rows for the 2 parameters of coulomb: expected more rows than "
            "parameters");
  EXPECT_EQ(error_of("normal_load[uN],lateral_force[uN]\n1,2\n-2,3\n3,4\n", "coulomb"),
            "data.csv:3:1: normal_load: expected a normal load > 0, found -2 uN");
  EXPECT_EQ(error_of("normal_load[uN],lateral_force[uN],lateral_force_sigma[uN]\n1,2,0\n",
                     "coulomb"),
            "data.csv:2:3: lateral_force_sigma: expected a standard deviation > 0, found 0");
}

}  // namespace
}  // namespace contactcal
