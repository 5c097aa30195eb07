#include "contactcal/fit/campaign.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <typeinfo>

#include "contactcal/contact/error.h"

namespace contactcal {
namespace {

std::string error_of(const std::string& text) {
  const auto path = std::filesystem::path(::testing::TempDir()) /
                    ("campaign_" + std::to_string(::getpid()) + ".json");
  std::ofstream(path) << text;
  try {
    read_campaign(path);
  } catch (const InputError& e) {
    const std::string message = e.what();
    return message.substr(path.string().size());  // without the temporary path
  }
  return "no error";
}

TEST(Campaign, TheBundledCampaignReadsAndNamesItsFiles) {
  const Campaign c = read_campaign(CONTACTCAL_SOURCE_DIR "/data/sets/campaign.json");
  ASSERT_EQ(c.fits.size(), 20u);
  EXPECT_EQ(c.fits.front().name, "sliding_untreated");
  EXPECT_EQ(c.fits.front().files.front().filename(), "sliding_untreated.csv");
  EXPECT_EQ(c.comparisons.size(), 5u);
}

TEST(Campaign, MalformedCampaignsGetOneMessageEach) {
  // The stray } is the 16th character of line 2.
  EXPECT_EQ(error_of("{\"fits\": [\n  {\"name\": \"a\",}\n]}"),
            ": line 2, column 16: not valid JSON: syntax error while parsing object key - "
            "unexpected '}'; expected string literal");
  EXPECT_EQ(error_of("{\"fits\": {}}"),
            ": expected an object with a \"fits\" array (and optionally \"comparisons\" and a "
            "\"parameters\" object)");
  EXPECT_EQ(error_of("{\"fits\": [{\"name\": \"a\", \"model\": \"coulomb\"}]}"),
            ": fits[0].files: expected a non-empty array of CSV file names");
  EXPECT_EQ(error_of("{\"fits\": [{\"name\": \"a\", \"model\": \"hertz\", \"files\": [\"x.csv\"], "
                     "\"pull_off\": \"yes\"}]}"),
            ": fits[0].pull_off: expected true or false, found \"yes\"");
  // Settings the model does not read, and keys the campaign does not know, are refused: they
  // had been passed over ("lamda": "a" fitted lambda = r without a word).
  EXPECT_EQ(
      error_of("{\"fits\": [{\"name\": \"a\", \"model\": \"coulomb\", \"files\": [\"x.csv\"], "
               "\"pull_off\": true}]}"),
      ": fits[0] (a).pull_off: the coulomb fit has no pull-off force; pull_off is for the "
      "hertz fit");
  EXPECT_EQ(
      error_of("{\"fits\": [{\"name\": \"a\", \"model\": \"coulomb\", \"files\": [\"x.csv\"], "
               "\"lambda\": \"a\"}]}"),
      ": fits[0] (a).lambda: the coulomb fit has no length scale; lambda is for the rolling "
      "and torsion fits");
  EXPECT_EQ(
      error_of("{\"fits\": [{\"name\": \"a\", \"model\": \"rolling\", \"files\": [\"x.csv\"], "
               "\"lamda\": \"a\", \"_why\": \"a comment\"}]}"),
      ": fits[0]: unknown key \"lamda\"; expected one of name, model, title, files, lambda, "
      "pull_off, start, bounds, max_iterations, loss, loss_scale, columns, chapter (or a comment "
      "key starting with _)");
  EXPECT_EQ(
      error_of("{\"fits\": [{\"name\": \"a\", \"model\": \"coulomb\", \"files\": [\"x.csv\"], "
               "\"loss_scale\": 1e-6}]}"),
      ": fits[0] (a).loss_scale: a scale of the robust loss needs \"loss\": \"huber\" or "
      "\"cauchy\"");
  EXPECT_EQ(
      error_of("{\"fits\": [{\"name\": \"a\", \"model\": \"coulomb\", \"files\": [\"x.csv\"], "
               "\"loss\": \"l1\"}]}"),
      ": fits[0] (a).loss: expected none, huber or cauchy, found \"l1\"");
  EXPECT_EQ(error_of("{\"fits\": [], \"parameter\": {}}"),
            ": unknown key \"parameter\"; expected one of fits, comparisons, parameters, "
            "bed_parameters (or a comment key starting with _)");
  EXPECT_EQ(error_of("{\"fits\": [], \"comparisons\": [{\"title\": \"t\", \"fits\": [1]}]}"),
            ": comparisons[0].fits: expected fit names, found 1");
  EXPECT_EQ(error_of("{\"fits\": [], \"parameters\": {\"base\": \"b.json\", \"set\": {\"mu\": 1}}}"),
            ": parameters.set.mu: expected \"slot.name\": \"fit.parameter\" or a text value, found 1");
}

TEST(Campaign, StartAndBoundsAreCheckedWhenRead) {
  EXPECT_EQ(error_of("{\"fits\": [{\"name\": \"a\", \"model\": \"frenkel\", \"files\": [\"x.csv\"], "
                     "\"bounds\": {\"tau\": [5, 1]}}]}"),
            ": fits[0].bounds.tau: expected [low, high] with low < high, found [5,1]");
  EXPECT_EQ(error_of("{\"fits\": [{\"name\": \"a\", \"model\": \"frenkel\", \"files\": [\"x.csv\"], "
                     "\"start\": {\"tau\": \"600 s\"}}]}"),
            ": fits[0].start.tau: expected a number (SI), found \"600 s\"");
}

TEST(Campaign, ARobustLossIsReadIntoTheFitsOptions) {
  // The campaign's "loss" and "loss_scale" are calibrate fit's --loss and --loss-scale.
  const auto dir =
      std::filesystem::path(::testing::TempDir()) / ("campaign_loss_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  std::filesystem::copy_file(CONTACTCAL_SOURCE_DIR "/data/sets/sliding_untreated.csv",
                             dir / "sliding.csv",
                             std::filesystem::copy_options::overwrite_existing);
  std::ofstream(dir / "c.json")
      << "{\"fits\": [{\"name\": \"a\", \"model\": \"coulomb\", \"files\": [\"sliding.csv\"], "
         "\"loss\": \"cauchy\", \"loss_scale\": 2e-6}, {\"name\": \"b\", \"model\": \"coulomb\", "
         "\"files\": [\"sliding.csv\"], \"loss\": \"huber\"}]}";
  const Campaign c = read_campaign(dir / "c.json");
  ASSERT_EQ(c.fits.size(), 2u);
  EXPECT_EQ(c.fits[0].settings.options.loss, RobustLoss::cauchy);
  EXPECT_EQ(c.fits[0].settings.options.loss_scale, 2e-6);
  EXPECT_EQ(c.fits[1].settings.options.loss, RobustLoss::huber);
  EXPECT_TRUE(std::isnan(c.fits[1].settings.options.loss_scale));  // from the data
  std::filesystem::remove_all(dir);
}

TEST(Campaign, ColumnMappingsAreReadAndChecked) {
  const auto csv = std::filesystem::path(::testing::TempDir()) /
                   ("campaign_columns_" + std::to_string(::getpid()) + ".txt");
  std::ofstream(csv) << "Load (uN)\tLateral (uN)\n1\t0.3\n2\t0.5\n3\t0.8\n";
  const Campaign c = parse_campaign(
      "{\"fits\": [{\"name\": \"a\", \"model\": \"coulomb\", \"files\": [\"" + csv.string() +
          "\"], \"columns\": {\"normal_load[uN]\": \"Load (uN)\", \"lateral_force[uN]\": "
          "\"Lateral (uN)\"}}]}",
      "campaign.json");
  ASSERT_EQ(c.fits.size(), 1u);
  EXPECT_EQ(c.fits[0].columns, (ColumnNames{{"Load (uN)", "normal_load[uN]"},
                                             {"Lateral (uN)", "lateral_force[uN]"}}));
  // The fit's files read through its mapping, as run_campaign reads them: 2 uN in SI.
  const Table t = read_table(c.fits[0].files[0].string(), c.fits[0].columns);
  EXPECT_EQ(t.require("normal_load", "N").values[1], 2.0 * 1e-6);
  std::filesystem::remove(csv);
  EXPECT_EQ(error_of("{\"fits\": [{\"name\": \"a\", \"model\": \"coulomb\", \"files\": [\"x.csv\"], "
                     "\"columns\": {\"normal_load[uN]\": 1}}]}"),
            ": fits[0].columns.normal_load[uN]: expected the header field as a string, found 1");
  EXPECT_EQ(error_of("{\"fits\": [{\"name\": \"a\", \"model\": \"coulomb\", \"files\": [\"x.csv\"], "
                     "\"columns\": {\"normal_load\": \"Load\"}}]}"),
            ": fits[0].columns \"Load\": expected NAME[UNIT] (e.g. normal_load[uN], [1] if "
            "dimensionless), found \"normal_load\"");
}

TEST(Campaign, FuzzFindingsStayInputErrors) {
  // Every input in fuzz/corpus/campaign (crashes found by scripts/fuzz.sh, kept) must end in an
  // InputError or a campaign, never another exception. The 2026-12-14 finding: a file name longer
  // than the system allows made std::filesystem::exists throw.
  const auto corpus = std::filesystem::path(CONTACTCAL_SOURCE_DIR) / "fuzz" / "corpus" / "campaign";
  int inputs = 0;
  for (const auto& entry : std::filesystem::directory_iterator(corpus)) {
    std::ifstream in(entry.path(), std::ios::binary);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    try {
      (void)parse_campaign(text, "fuzz/campaign.json");
    } catch (const InputError&) {
    } catch (const std::exception& e) {
      ADD_FAILURE() << entry.path() << ": " << typeid(e).name() << ": " << e.what();
    }
    ++inputs;
  }
  EXPECT_GE(inputs, 2);
  const std::string too_long(300, 'a');
  EXPECT_EQ(error_of("{\"fits\": [{\"name\": \"a\", \"model\": \"coulomb\", \"files\": [\"" + too_long + "\"]}]}"),
            ": fits[0] (a).files: " + too_long + " cannot be opened (File name too long)");
}

}  // namespace
}  // namespace contactcal
