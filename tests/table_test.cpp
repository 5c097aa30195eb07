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

TEST(Table, MetadataNumbersAreCheckedForTheirUnitAndForASecondValue) {
  const std::string rows = "displacement[nm],normal_load[uN]\n1,1\n2,3\n3,5\n";
  // A radius in GPa is refused, not taken as 9e9 m; a radius without a unit is no number.
  EXPECT_EQ(error_of("# radius[GPa]: 9\n" + rows, "hertz"),
            "data.csv:1:1: metadata radius [GPa] must have the dimension of m");
  EXPECT_EQ(error_of("# radius: 9\n" + rows, "hertz"),
            "data.csv:1:1: metadata radius has no unit: expected \"# radius[UNIT]: VALUE\" with m "
            "or a prefixed unit");
  // A second, different value is refused; the same value in another unit is not, though
  // 1.1 nm and 1.1e-9 m differ in their last bit once converted (1.1 x 1e-9 rounds up).
  EXPECT_EQ(error_of("# radius[um]: 9\n# radius[um]: 10\n" + rows),
            "data.csv:2:1: metadata radius is given again, as 10 um (line 1: 9 um): expected one "
            "value");
  const Table t = parse_table("# gap[nm]: 1.1\n# gap[m]: 1.1e-9\n" + rows, "data.csv");
  EXPECT_NE(1.1 * 1e-9, 1.1e-9);
  EXPECT_NEAR(t.metadata_number("gap", "m"), 1.1e-9, 1e-24);
}

// The same two rows written the three ways spreadsheets and instruments export tables: each must
// give the values of the comma-separated original to the ulp (the decimal comma is read as the
// point it stands for, so the parsed doubles are the same).
TEST(Table, ReadsSemicolonTabAndQuotedTablesAsTheCommaSeparatedOne) {
  const Table reference = parse_table(
      "# rms_roughness[nm]: 0.3\nnormal_load[uN],lateral_force[mN]\n3.5,0.0025\n-1e-1,7\n",
      "comma.csv");
  const std::string spellings[] = {
      // Excel in a decimal-comma locale: semicolons, decimal commas, in the metadata too.
      "# rms_roughness[nm]: 0,3\nnormal_load[uN];lateral_force[mN]\n3,5;0,0025\n-1e-1;7\n",
      // An instrument's text export: tabs.
      "# rms_roughness[nm]: 0.3\nnormal_load[uN]\tlateral_force[mN]\n3.5\t0.0025\n-1e-1\t7\n",
      // Quoted fields (RFC 4180), with spaces around the quotes and a CRLF line end.
      "# rms_roughness[nm]: 0.3\r\n\"normal_load[uN]\", \"lateral_force[mN]\"\r\n"
      "\"3.5\" ,0.0025\r\n-1e-1,\"7\"\r\n",
  };
  for (const std::string& text : spellings) {
    const Table t = parse_table(text, "other.csv");
    ASSERT_EQ(t.rows(), 2u) << text;
    EXPECT_EQ(t.metadata_si.at("rms_roughness"), reference.metadata_si.at("rms_roughness")) << text;
    for (const char* name : {"normal_load", "lateral_force"})
      for (std::size_t row = 0; row < 2; ++row)
        EXPECT_EQ(t.require(name, "N").values[row], reference.require(name, "N").values[row])
            << text << " " << name << " row " << row;
  }
  EXPECT_EQ(reference.require("normal_load", "N").values[0], 3.5e-6);
  // A quoted header may hold the separator and a doubled quote stands for one.
  const Table odd = parse_table("\"load, as set[uN]\",\"say \"\"hi\"\"[1]\"\n1,2\n", "odd.csv");
  EXPECT_NE(odd.find("load, as set"), nullptr);
  EXPECT_NE(odd.find("say \"hi\""), nullptr);
}

// An instrument's export with its own header names, read through a column mapping: the mapped
// columns must hold exactly the values of the same table written with NAME[UNIT] headers, and the
// export's other columns are left unread.
TEST(Table, ReadsAnExportThroughAColumnMapping) {
  const Table reference =
      parse_table("normal_load[uN],lateral_force[uN]\n1.5,0.9\n2.5,1.4\n", "reference.csv");
  const std::string export_text =
      "Time (s)\tLoad (\xC2\xB5N)\tLateral (\xC2\xB5N)\tDepth [V]\n0\t1.5\t0.9\t0.1\n1\t2.5\t1.4\t0.2\n";
  const ColumnNames columns{{"Load (\xC2\xB5N)", "normal_load[uN]"},
                            {"Lateral (\xC2\xB5N)", "lateral_force[uN]"}};
  const Table t = parse_table(export_text, "export.txt", columns);
  ASSERT_EQ(t.rows(), 2u);
  ASSERT_EQ(t.columns.size(), 2u);  // Time, and Depth in volts (no unit of contactcal's), unread
  for (const char* name : {"normal_load", "lateral_force"})
    for (std::size_t row = 0; row < 2; ++row)
      EXPECT_EQ(t.require(name, "N").values[row], reference.require(name, "N").values[row]);
  EXPECT_EQ(t.require("lateral_force", "N").file_column, 3);  // messages name the export's column
  // A mapped field the header does not have, and a mapping that is not NAME[UNIT].
  try {
    parse_table(export_text, "export.txt", {{"Load (uN)", "normal_load[uN]"}});
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(),
                 "export.txt:1:1: the column \"Load (uN)\" given for normal_load[uN] is not in the "
                 "header, which has \"Time (s)\", \"Load (\xC2\xB5N)\", \"Lateral (\xC2\xB5N)\", "
                 "\"Depth [V]\"");
  }
  ColumnNames built;
  auto add_error = [&](const std::string& meaning, const std::string& field) -> std::string {
    try {
      add_column_name(built, meaning, field, "--column");
    } catch (const InputError& e) {
      return e.what();
    }
    return "no error";
  };
  EXPECT_EQ(add_error("normal_load[uX]", "Load"),
            "--column \"Load\": column normal_load: unknown unit \"uX\" in \"uX\" (expected SI "
            "prefixes p n u m c k M G on N, m, s, Pa, J, K, g, rad, or degC, deg, min, h, 1)");
  EXPECT_TRUE(built.empty()) << "a refused mapping was kept";
  // One header field read as two columns would lose one of them: refused.
  EXPECT_EQ(add_error("normal_load[uN]", "Load"), "no error");
  EXPECT_EQ(add_error("lateral_force[uN]", "Load"),
            "--column \"Load\": given for both normal_load[uN] and lateral_force[uN]: expected one "
            "NAME[UNIT] per header field");
  EXPECT_EQ(built, (ColumnNames{{"Load", "normal_load[uN]"}}));
  // Without a mapping an export header is refused as before, at its first field.
  try {
    parse_table(export_text, "export.txt");
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "export.txt:1:1: expected NAME[UNIT] (e.g. normal_load[uN], [1] if "
                           "dimensionless), found \"Time (s)\"");
  }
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
  // Separators and quotes: a decimal comma outside a semicolon table is refused with the reason
  // (in a tab table "1,500" could be a thousands separator; read as 1.5 it would be a wrong number).
  EXPECT_EQ(error_of("normal_load[uN]\tlateral_force[uN]\n1\t2,5\n"),
            "data.csv:2:2: lateral_force: expected a finite number, found \"2,5\" (a decimal comma "
            "is read only in tables separated by semicolons; write a decimal point)");
  EXPECT_EQ(error_of("normal_load[uN];lateral_force[uN]\n1;1.234,5\n"),
            "data.csv:2:2: lateral_force: expected a finite number, found \"1.234,5\"");
  EXPECT_EQ(error_of("normal_load[uN],lateral_force[uN]\n1,\"2\n"),
            "data.csv:2:2: a quoted field runs to the end of the line: expected a closing \" (a "
            "field cannot span lines)");
  EXPECT_EQ(error_of("normal_load[uN],lateral_force[uN]\n1,\"2\"x\n"),
            "data.csv:2:2: expected a separator after the closing quote, found \"x\"");
  EXPECT_EQ(error_of("# radius[um]: 1,5x\nnormal_load[uN];lateral_force[uN]\n1;2\n"),
            "data.csv:1:14: metadata radius: expected a finite number, found \"1,5x\"");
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
