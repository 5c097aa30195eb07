// A campaign: a JSON file listing datasets, the fit model of each, model comparisons, and how
// the fitted values fill a parameter file. `calibrate run` executes one (data/sets/campaign.json
// calibrates everything the chapter measured).
//
//   {"fits": [{"name": "sliding_untreated", "model": "coulomb", "files": ["sliding_untreated.csv"],
//              "title": "Sliding, Si untreated", "chapter": {"mu": "0.23 +- 0.005"}}, ...],
//    "comparisons": [{"title": "...", "fits": ["a", "b"]}],
//    "parameters": {"base": "params/x.json", "set": {"sliding.mu": "sliding_untreated.mu"}}}
//
// Paths are relative to the campaign file.
#pragma once

#include <csignal>
#include <filesystem>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "contactcal/contact/error.h"
#include "contactcal/data/table.h"
#include "contactcal/fit/models.h"

namespace contactcal {

struct CampaignFit {
  std::string name, model, title;
  std::vector<std::filesystem::path> files;
  ColumnNames columns;  // "columns": {"NAME[UNIT]": "header field"}
  FitSettings settings;
  std::map<std::string, std::string> chapter;  // parameter -> the chapter's printed value
};

struct CampaignComparison {
  std::string title;
  std::vector<std::string> fits;
};

// A parameter file the campaign writes: a base file with fitted values set into it.
struct ParameterOutput {
  std::string key;                                       // campaign key, e.g. "parameters"
  std::filesystem::path base;
  std::vector<std::pair<std::string, std::string>> set;  // "slot.name" -> "fit.parameter" or a literal
  std::string file_name() const { return key + ".json"; }
};

struct Campaign {
  std::filesystem::path source;
  std::vector<CampaignFit> fits;
  std::vector<CampaignComparison> comparisons;
  std::vector<ParameterOutput> parameter_files;  // "parameters" -> parameters.json, "bed_parameters" -> ...
};

Campaign read_campaign(const std::filesystem::path& path);
// The same from the file's text; `path` names it in messages and anchors relative file names.
Campaign parse_campaign(const std::string& text, const std::filesystem::path& path);

struct CampaignSummary {
  std::vector<std::pair<CampaignFit, FitOutput>> fits;
  std::vector<std::string> failures;  // fits that did not converge
  std::vector<std::string> warnings;
  std::vector<std::string> written;   // files, relative to the output directory
};

// Runs every fit and writes, into `output` (replaced only once everything is written):
// parameters.json, fits.csv, curves/NAME.csv, plots/NAME.png|svg, report.md, report.html.
// `progress` receives one line per step.
// Raised by run_campaign when *stop became non-zero (a signal): nothing in `output` was touched.
struct CampaignInterrupted : Error {
  using Error::Error;
};

// `stop` (optional): polled before each fit, each plot and the final swap; when non-zero the run
// ends with CampaignInterrupted. On any failure the staging directory is removed and `output`
// keeps the previous results byte for byte.
CampaignSummary run_campaign(const Campaign& campaign, const std::filesystem::path& output,
                             const std::function<void(const std::string&)>& progress,
                             const volatile std::sig_atomic_t* stop = nullptr);

}  // namespace contactcal
