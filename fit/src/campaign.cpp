#include "contactcal/fit/campaign.h"

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string_view>

#include "contactcal/contact/error.h"
#include "contactcal/data/atomic_file.h"
#include "contactcal/data/json_document.h"
#include "contactcal/data/parameter_file.h"
#include "contactcal/data/plot.h"
#include "contactcal/data/units.h"

namespace contactcal {
namespace {

using nlohmann::json;

std::string text_of(const json& j, const char* key, const std::string& where, bool required = true) {
  if (!j.contains(key)) {
    if (required) throw InputError(where + ": missing \"" + key + "\"");
    return "";
  }
  if (!j[key].is_string()) throw InputError(where + "." + key + ": expected a string");
  return j[key].get<std::string>();
}

std::string format(double value, int digits = 4) {
  std::ostringstream out;
  out << std::setprecision(digits) << value;
  return out.str();
}

// "value +- stderr unit" in a readable unit, with the digits the standard error allows.
std::string with_error(double value, double error, const std::string& si_unit) {
  const auto [unit, factor] = display_unit(si_unit, std::max(std::abs(value), std::abs(error)));
  return with_uncertainty(value / factor, error / factor, "&plusmn;") + unit_suffix(unit);
}

// The 95% interval in with_error's unit and digits.
std::string interval_text(double value, double error, double low, double high,
                          const std::string& si_unit) {
  const auto [unit, factor] = display_unit(si_unit, std::max(std::abs(value), std::abs(error)));
  return interval_at_uncertainty(low / factor, high / factor, error / factor) + unit_suffix(unit);
}

// A value in a readable unit, four significant digits (rmse).
std::string in_display_unit(double value, const std::string& si_unit) {
  const auto [unit, factor] = display_unit(si_unit, std::abs(value));
  return format(value / factor) + unit_suffix(unit);
}

// Correlations of the estimates this strong mean the data fix a combination of the two better
// than either (the standard errors then overstate how well each is known on its own).
constexpr double kStrongCorrelation = 0.9;

// Per fit: each parameter with its 95% interval, the residual, and the strongly correlated pairs.
void write_fit_details(const FitOutput& out, std::ostream& md, std::ostream& html) {
  const FitResult& r = out.result;
  md << "\n| parameter | fitted | 95% interval |\n|---|---|---|\n";
  html << "<table><tr><th>parameter</th><th>fitted</th><th>95% interval</th></tr>\n";
  for (std::size_t k = 0; k < r.parameters.size(); ++k) {
    const int i = static_cast<int>(k);
    const std::string& unit = r.parameters[k].unit;
    const std::string value = with_error(r.values[i], r.stderrs[i], unit);
    const std::string interval =
        interval_text(r.values[i], r.stderrs[i], r.interval_low[i], r.interval_high[i], unit);
    md << "| " << r.parameters[k].name << " | " << value << " | " << interval << " |\n";
    html << "<tr><td>" << r.parameters[k].name << "</td><td>" << value << "</td><td>" << interval
         << "</td></tr>\n";
  }
  html << "</table>\n";
  std::ostringstream summary;
  summary << "rmse " << in_display_unit(r.rmse, out.y_unit) << ", " << r.dof
          << " degrees of freedom, AIC " << format(r.aic, 6) << ", BIC " << format(r.bic, 6) << ".";
  for (int a = 0; a < r.correlation.rows(); ++a)
    for (int b = a + 1; b < r.correlation.cols(); ++b)
      if (std::abs(r.correlation(a, b)) >= kStrongCorrelation)
        summary << " " << r.parameters[static_cast<std::size_t>(a)].name << " and "
                << r.parameters[static_cast<std::size_t>(b)].name << " are correlated at "
                << std::fixed << std::setprecision(3) << r.correlation(a, b) << std::defaultfloat
                << ": the data fix a combination of the two better than either alone.";
  md << "\n" << summary.str() << "\n";
  html << "<p>" << summary.str() << "</p>\n";
}

std::string csv_escape(const std::string& s) {
  if (s.find_first_of(",\"") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

}  // namespace

Campaign read_campaign(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path.string() + ": cannot open the campaign file");
  std::stringstream text;
  text << in.rdbuf();
  return parse_campaign(text.str(), path);
}

namespace {
// A key the campaign does not know is a typo ("lamda"), not a comment: refused. Keys beginning
// with "_" are comments (JSON has no others).
void refuse_unknown_keys(const json& object, const std::string& at,
                         std::initializer_list<std::string_view> known) {
  for (const auto& [key, unused] : object.items()) {
    if (key.rfind('_', 0) == 0 || std::find(known.begin(), known.end(), key) != known.end())
      continue;
    std::string list;
    for (const auto name : known) list += (list.empty() ? "" : ", ") + std::string(name);
    throw InputError(at + ": unknown key \"" + key + "\"; expected one of " + list +
                     " (or a comment key starting with _)");
  }
}
}  // namespace

Campaign parse_campaign(const std::string& text, const std::filesystem::path& path) {
  json root = parse_json_document(text, path.string());
  const std::string where = path.string();
  if (!root.is_object() || !root.contains("fits") || !root["fits"].is_array() ||
      (root.contains("parameters") && !root["parameters"].is_object()))
    throw InputError(where + ": expected an object with a \"fits\" array (and optionally "
                     "\"comparisons\" and a \"parameters\" object)");
  refuse_unknown_keys(root, where, {"fits", "comparisons", "parameters", "bed_parameters"});
  Campaign c;
  c.source = path;
  const auto dir = path.parent_path();
  for (std::size_t k = 0; k < root["fits"].size(); ++k) {
    const json& f = root["fits"][k];
    const std::string at = where + ": fits[" + std::to_string(k) + "]";
    if (!f.is_object()) throw InputError(at + ": expected an object");
    refuse_unknown_keys(f, at,
                        {"name", "model", "title", "files", "lambda", "pull_off", "start", "bounds",
                         "max_iterations", "loss", "loss_scale", "columns", "chapter"});
    CampaignFit fit;
    fit.name = text_of(f, "name", at);
    // The name is the file name of the fit's curve and plots: "../x" wrote beside the results.
    const bool plain_name = !fit.name.empty() && fit.name.front() != '.' &&
                            std::all_of(fit.name.begin(), fit.name.end(), [](unsigned char ch) {
                              return std::isalnum(ch) || ch == '_' || ch == '-' || ch == '.';
                            });
    if (!plain_name)
      throw InputError(at + ".name: expected letters, digits, _ - and . (not first), found \"" +
                       fit.name + "\": it names the fit's curve and plot files");
    fit.model = text_of(f, "model", at);
    const auto& models = fit_model_names();
    if (std::find(models.begin(), models.end(), fit.model) == models.end()) {
      std::string known;
      for (const auto& m : models) known += (known.empty() ? "" : ", ") + m;
      throw InputError(at + " (" + fit.name + "): unknown model \"" + fit.model +
                       "\"; expected one of " + known);
    }
    fit.title = f.contains("title") ? text_of(f, "title", at) : fit.name;
    if (f.contains("lambda") && fit.model != "rolling" && fit.model != "torsion")
      throw InputError(at + " (" + fit.name + ").lambda: the " + fit.model +
                       " fit has no length scale; lambda is for the rolling and torsion fits");
    if (f.contains("pull_off") && fit.model != "hertz")
      throw InputError(at + " (" + fit.name + ").pull_off: the " + fit.model +
                       " fit has no pull-off force; pull_off is for the hertz fit");
    if (f.contains("lambda")) fit.settings.lambda = text_of(f, "lambda", at);
    if (f.contains("pull_off")) {
      if (!f["pull_off"].is_boolean())
        throw InputError(at + ".pull_off: expected true or false, found " + f["pull_off"].dump());
      fit.settings.pull_off = f["pull_off"].get<bool>();
    }
    // Starting values and bounds by parameter name, SI: {"tau": 600}, {"tau": [1, 1e4]}.
    if (f.contains("start")) {
      if (!f["start"].is_object())
        throw InputError(at + ".start: expected {\"parameter\": number (SI)}, found " + f["start"].dump());
      for (const auto& [name, value] : f["start"].items()) {
        if (!value.is_number())
          throw InputError(at + ".start." + name + ": expected a number (SI), found " + value.dump());
        fit.settings.options.start[name] = value.get<double>();
      }
    }
    if (f.contains("bounds")) {
      if (!f["bounds"].is_object())
        throw InputError(at + ".bounds: expected {\"parameter\": [low, high] (SI)}, found " +
                         f["bounds"].dump());
      for (const auto& [name, range] : f["bounds"].items()) {
        if (!range.is_array() || range.size() != 2 || !range[0].is_number() || !range[1].is_number())
          throw InputError(at + ".bounds." + name + ": expected [low, high] (SI), found " + range.dump());
        if (!(range[0].get<double>() < range[1].get<double>()))
          throw InputError(at + ".bounds." + name + ": expected [low, high] with low < high, found " +
                           range.dump());
        fit.settings.options.bounds[name] = {range[0].get<double>(), range[1].get<double>()};
      }
    }
    // A robust loss, as calibrate fit --loss and --loss-scale (FitOptions).
    if (f.contains("loss"))
      fit.settings.options.loss =
          robust_loss_named(text_of(f, "loss", at), at + " (" + fit.name + ").loss");
    if (f.contains("loss_scale")) {
      if (fit.settings.options.loss == RobustLoss::none)
        throw InputError(at + " (" + fit.name +
                         ").loss_scale: a scale of the robust loss needs "
                         "\"loss\": \"huber\" or \"cauchy\"");
      if (!f["loss_scale"].is_number() || !(f["loss_scale"].get<double>() > 0.0))
        throw InputError(at + " (" + fit.name +
                         ").loss_scale: expected a residual size > 0 (the "
                         "data's SI unit, or sigmas when the data carry them), found " +
                         f["loss_scale"].dump());
      fit.settings.options.loss_scale = f["loss_scale"].get<double>();
    }
    if (f.contains("max_iterations")) {
      if (!f["max_iterations"].is_number_integer() || f["max_iterations"].get<long>() < 1)
        throw InputError(at + ".max_iterations: expected a whole number >= 1, found " +
                         f["max_iterations"].dump());
      fit.settings.options.max_iterations = f["max_iterations"].get<int>();
    }
    // An instrument's header fields read as NAME[UNIT]: {"normal_load[uN]": "Load (uN)"}.
    if (f.contains("columns")) {
      if (!f["columns"].is_object())
        throw InputError(at + ".columns: expected {\"NAME[UNIT]\": \"header field\"}, found " +
                         f["columns"].dump());
      for (const auto& [meaning, field] : f["columns"].items()) {
        if (!field.is_string())
          throw InputError(at + ".columns." + meaning + ": expected the header field as a string, found " +
                           field.dump());
        add_column_name(fit.columns, meaning, field.get<std::string>(), at + ".columns");
      }
    }
    if (!f.contains("files") || !f["files"].is_array() || f["files"].empty())
      throw InputError(at + ".files: expected a non-empty array of CSV file names");
    for (const auto& file : f["files"]) {
      if (!file.is_string()) throw InputError(at + ".files: expected strings");
      fit.files.push_back(dir / file.get<std::string>());
      // The error_code form: a name the system refuses (too long, found by fuzzing) is a file
      // that is not there, not an exception.
      std::error_code status;
      if (!std::filesystem::exists(fit.files.back(), status))
        throw InputError(at + " (" + fit.name + ").files: " + file.get<std::string>() +
                         (status ? " cannot be opened (" + status.message() + ")"
                                 : " not found (file names are relative to the campaign's folder " +
                                       (dir.empty() ? std::string(".") : dir.string()) + ")"));
    }
    if (f.contains("chapter") && !f["chapter"].is_object())
      throw InputError(at + ".chapter: expected {\"parameter\": \"printed value\"}");
    if (f.contains("chapter"))
      for (const auto& [key, value] : f["chapter"].items())
        fit.chapter[key] = value.is_string() ? value.get<std::string>() : value.dump();
    for (const auto& other : c.fits)
      if (other.name == fit.name) throw InputError(at + ".name: \"" + fit.name + "\" appears twice");
    c.fits.push_back(fit);
  }
  if (root.contains("comparisons")) {
    if (!root["comparisons"].is_array())
      throw InputError(where + ": comparisons: expected an array of {\"title\", \"fits\"}");
    for (std::size_t k = 0; k < root["comparisons"].size(); ++k) {
      const json& comparison = root["comparisons"][k];
      const std::string at = where + ": comparisons[" + std::to_string(k) + "]";
      if (!comparison.is_object()) throw InputError(at + ": expected an object");
      refuse_unknown_keys(comparison, at, {"title", "fits"});
      CampaignComparison cc;
      cc.title = text_of(comparison, "title", at);
      if (!comparison.contains("fits") || !comparison["fits"].is_array())
        throw InputError(at + ".fits: expected an array of fit names");
      for (const auto& name : comparison["fits"]) {
        if (!name.is_string()) throw InputError(at + ".fits: expected fit names, found " + name.dump());
        cc.fits.push_back(name.get<std::string>());
      }
      c.comparisons.push_back(cc);
    }
  }
  // "parameters" writes parameters.json; "bed_parameters" the contact of the bed (calibrate bed).
  for (const std::string key : {"parameters", "bed_parameters"}) {
    if (!root.contains(key)) continue;
    const json& p = root[key];
    if (!p.is_object()) throw InputError(where + ": " + key + ": expected an object {\"base\", \"set\"}");
    refuse_unknown_keys(p, where + ": " + key, {"base", "set"});
    ParameterOutput output;
    output.key = key;
    output.base = dir / text_of(p, "base", where + ": " + key);
    if (p.contains("set")) {
      if (!p["set"].is_object())
        throw InputError(where + ": " + key + ".set: expected {\"slot.name\": \"fit.parameter\"}");
      for (const auto& [name, value] : p["set"].items()) {
        if (!value.is_string() || name.find('.') == std::string::npos)
          throw InputError(where + ": " + key + ".set." + name + ": expected \"slot.name\": "
                           "\"fit.parameter\" or a text value, found " + value.dump());
        output.set.push_back({name, value.get<std::string>()});
      }
    }
    c.parameter_files.push_back(std::move(output));
  }
  return c;
}

namespace {
// Removes the staging directory unless the run got as far as swapping it into place.
struct StagingGuard {
  std::filesystem::path path;
  bool keep = false;
  ~StagingGuard() {
    if (keep) return;
    std::error_code ignored;
    std::filesystem::remove_all(path, ignored);
  }
};

// Whether `path` is `folder` or lies inside it (both as the file system resolves them).
bool is_within(const std::filesystem::path& path, const std::filesystem::path& folder) {
  std::error_code ignored;
  const auto inner = std::filesystem::weakly_canonical(std::filesystem::absolute(path), ignored);
  const auto outer = std::filesystem::weakly_canonical(std::filesystem::absolute(folder), ignored);
  const auto [end, unused] = std::mismatch(outer.begin(), outer.end(), inner.begin(), inner.end());
  return end == outer.end();
}

// What a run writes at the top of its folder: a parameter file carries the run's note.
bool written_by_a_run(const std::filesystem::directory_entry& entry) {
  const std::string name = entry.path().filename().string();
  if (name == "fits.csv" || name == "report.md" || name == "report.html")
    return entry.is_regular_file();
  if (name == "curves" || name == "plots") return entry.is_directory();
  if (entry.path().extension() != ".json" || !entry.is_regular_file()) return false;
  std::ifstream in(entry.path());
  std::string head(4096, '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<std::size_t>(in.gcount()));
  return head.find("\"_note\": \"Written by calibrate run") != std::string::npos;
}

// The run replaces the whole output folder: refused, before any fit, where that would delete an
// input of the campaign or anything an earlier run did not write there (-o data/sets had
// replaced the bundled datasets with the results).
void check_output_folder(const Campaign& campaign, const std::filesystem::path& output) {
  const std::string where = output.string() + ": ";
  std::vector<std::filesystem::path> inputs{campaign.source};
  for (const auto& fit : campaign.fits)
    inputs.insert(inputs.end(), fit.files.begin(), fit.files.end());
  for (const auto& file : campaign.parameter_files) inputs.push_back(file.base);
  for (const auto& input : inputs)
    if (is_within(input, output))
      throw InputError(where + "the results folder would hold the input " + input.string() +
                       ", and a run replaces the whole folder: choose another -o");
  std::error_code status;
  if (!std::filesystem::exists(output, status)) return;
  if (!std::filesystem::is_directory(output, status))
    throw InputError(where +
                     "exists and is not a folder: expected a folder for the results "
                     "(choose another -o)");
  for (const auto& entry : std::filesystem::directory_iterator(output, status))
    if (!written_by_a_run(entry))
      throw InputError(where + "holds " + entry.path().filename().string() +
                       ", which calibrate run does not write; a run replaces the whole folder, so "
                       "it would be lost: move it elsewhere or choose another -o");
}
}  // namespace

CampaignSummary run_campaign(const Campaign& campaign, const std::filesystem::path& output,
                             const std::function<void(const std::string&)>& progress,
                             const volatile std::sig_atomic_t* stop) {
  auto check_stop = [&]() {
    if (stop && *stop)
      throw CampaignInterrupted("interrupted: " + output.string() +
                                " keeps the previous results unchanged");
  };
  check_output_folder(campaign, output);
  CampaignSummary summary;
  // Everything goes to a fresh directory beside the output, renamed into place at the end: an
  // interrupted or failed run leaves the previous results as they were.
  const auto parent = std::filesystem::absolute(output).parent_path();
  const auto staging = parent / (output.filename().string() + ".partial");
  StagingGuard guard{staging};
  {
    // A read-only or missing place for the results fails here, before anything is written.
    std::error_code status;
    std::filesystem::create_directories(parent, status);
    if (!status) std::filesystem::remove_all(staging, status);
    if (!status) std::filesystem::create_directories(staging / "curves", status);
    if (!status) std::filesystem::create_directories(staging / "plots", status);
    if (status)
      throw Error("cannot write the results beside " + output.string() + " (in " +
                  staging.string() + ": " + status.message() + "); " + output.string() +
                  " keeps the previous results unchanged");
  }
  auto record = [&](const std::string& relative, const std::string& content) {
    try {
      write_file_atomically(staging / relative, content);
    } catch (const Error& e) {
      throw Error(std::string(e.what()) + " (a full disk?); " + output.string() +
                  " keeps the previous results unchanged");
    }
    summary.written.push_back(relative);
  };

  const auto start = std::chrono::steady_clock::now();
  std::map<std::string, const FitOutput*> by_name;
  std::size_t index = 0;
  for (const auto& fit : campaign.fits) {
    ++index;
    std::ostringstream line;
    line << "[" << index << "/" << campaign.fits.size() << "] " << fit.name << " (" << fit.model << ")";
    check_stop();
    progress(line.str());
    std::vector<Table> tables;
    for (const auto& file : fit.files) tables.push_back(read_table(file.string(), fit.columns));
    FitOutput out = fit_model(fit.model, tables, fit.settings);
    for (const auto& w : out.result.warnings) summary.warnings.push_back(fit.name + ": " + w);
    if (!out.result.converged) summary.failures.push_back(fit.name);
    summary.fits.push_back({fit, std::move(out)});
  }
  for (const auto& [fit, out] : summary.fits) by_name[fit.name] = &out;

  // fits.csv: one row per fitted parameter.
  std::ostringstream fits_csv;
  fits_csv << "# every fitted parameter of " << campaign.source.filename().string()
           << "; values in SI, the unit column names it; rmse (of the fitted quantity) in "
              "rmse_unit; aic and bic dimensionless\n"
           << "fit,model,parameter,value,stderr,ci95_low,ci95_high,unit,n_points,rmse,aic,bic,"
              "converged,rmse_unit\n";
  for (const auto& [fit, out] : summary.fits) {
    const auto& r = out.result;
    for (std::size_t k = 0; k < r.parameters.size(); ++k) {
      const int i = static_cast<int>(k);
      fits_csv << fit.name << "," << csv_escape(r.model) << "," << r.parameters[k].name << ","
               << std::setprecision(10) << r.values[i] << "," << r.stderrs[i] << ","
               << r.interval_low[i] << "," << r.interval_high[i] << "," << r.parameters[k].unit
               << "," << r.n_points << "," << r.rmse << "," << r.aic << "," << r.bic << ","
               << (r.converged ? "true" : "false") << "," << out.y_unit << "\n";
    }
  }
  record("fits.csv", fits_csv.str());

  // Fitted curves and plots.
  for (const auto& [fit, out] : summary.fits) {
    double largest_x = 0.0, largest_y = 0.0;
    for (const auto& s : out.series)
      for (std::size_t i = 0; i < s.x.size(); ++i) {
        largest_x = std::max(largest_x, std::abs(s.x[i]));
        largest_y = std::max(largest_y, std::abs(s.y[i]));
      }
    const auto [xu, xf] = display_unit(out.x_unit, largest_x);
    const auto [yu, yf] = display_unit(out.y_unit, largest_y);
    std::ostringstream curve;
    curve << "# " << fit.title << ": data and the fitted " << fit.model << " model\n"
          << "series,kind," << out.x_name << "[" << xu << "]," << out.y_name << "[" << yu << "],"
          << out.y_name << "_sigma[" << yu << "]\n";
    // Axis titles in words (the curve file keeps the column names).
    const auto words = [](std::string name) {
      std::replace(name.begin(), name.end(), '_', ' ');
      return name;
    };
    PlotSpec spec{fit.title + " (" + out.result.model + ")", words(out.x_name) + " [" + xu + "]",
                  words(out.y_name) + " [" + yu + "]", {}};
    // Several point sets, each followed by its fitted line (the rail's angles): each pair in one
    // colour.
    const auto point_sets = std::count_if(out.series.begin(), out.series.end(),
                                          [](const Series& s) { return !s.is_model; });
    int color = 0;
    bool after_points = false;
    for (const auto& s : out.series) {
      PlotSeries p{s.label, {}, {}, {}, s.is_model};
      if (point_sets > 1) {
        if (!(s.is_model && after_points)) ++color;
        p.color = color;
      }
      after_points = !s.is_model;
      for (std::size_t i = 0; i < s.x.size(); ++i) {
        p.x.push_back(s.x[i] / xf);
        p.y.push_back(s.y[i] / yf);
        if (!s.sigma.empty()) p.sigma.push_back(s.sigma[i] / yf);
        curve << csv_escape(s.label) << "," << (s.is_model ? "fit" : "data") << ","
              << std::setprecision(8) << s.x[i] / xf << "," << s.y[i] / yf << ","
              << (s.sigma.empty() ? 0.0 : s.sigma[i] / yf) << "\n";
      }
      spec.series.push_back(p);
    }
    record("curves/" + fit.name + ".csv", curve.str());
    check_stop();
    std::string error;
    if (plot_png_and_svg(spec, staging / "plots" / fit.name, error)) {
      summary.written.push_back("plots/" + fit.name + ".png");
      summary.written.push_back("plots/" + fit.name + ".svg");
    } else {
      summary.warnings.push_back(fit.name + ": no plot: " + error);
    }
  }

  // parameters.json (and bed_parameters.json): the base file with the fitted values as
  // {"value", "stderr"}.
  for (const ParameterOutput& file : campaign.parameter_files) {
    std::ifstream in(file.base);
    if (!in) throw InputError(file.base.string() + ": cannot open the base parameter file");
    json root = json::parse(in);
    root["_note"] = "Written by calibrate run from " + campaign.source.filename().string() +
                    ": fitted values carry their standard error; the rest is from " +
                    file.base.filename().string();
    for (const auto& [target, source] : file.set) {
      const auto dot = target.find('.');
      const std::string slot = target.substr(0, dot), name = target.substr(dot + 1);
      const auto source_dot = source.rfind('.');
      const auto fit = source_dot == std::string::npos ? by_name.end() : by_name.find(source.substr(0, source_dot));
      if (fit == by_name.end()) {
        root[slot][name] = source;  // a literal, e.g. a model name
        continue;
      }
      const std::string parameter = source.substr(source_dot + 1);
      root[slot][name] = {{"value", fit->second->result.value(parameter)},
                          {"stderr", fit->second->result.stderr_of(parameter)}};
    }
    const std::string text = root.dump(2) + "\n";
    // It must be a valid parameter file.
    build_parameter_set(parse_parameter_json(text, file.file_name())).check();
    record(file.file_name(), text);
  }

  // report.md and report.html
  std::ostringstream md, html;
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  md << "# contactcal calibration report\n\nCampaign `" << campaign.source.filename().string() << "`, "
     << summary.fits.size() << " fits in " << format(seconds, 3) << " s. Values are mean &plusmn; "
     << "standard error; the 95% intervals use Student t (normal with known sigmas).\n\n";
  html << "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>contactcal report</title>"
       << "<style>body{font-family:sans-serif;max-width:1000px;margin:auto}table{border-collapse:"
       << "collapse}td,th{border:1px solid #999;padding:3px 8px}</style></head><body>\n"
       << "<h1>contactcal calibration report</h1>\n<p>Campaign <code>"
       << campaign.source.filename().string() << "</code>, " << summary.fits.size() << " fits in "
       << format(seconds, 3) << " s. Values are mean &plusmn; standard error.</p>\n";
  md << "## Fitted contact properties (cf. the chapter's Table 2)\n\n| fit | parameter | fitted | chapter |\n|---|---|---|---|\n";
  html << "<h2>Fitted contact properties (cf. the chapter's Table 2)</h2>\n<table><tr><th>fit</th>"
       << "<th>parameter</th><th>fitted</th><th>chapter</th></tr>\n";
  for (const auto& [fit, out] : summary.fits) {
    const auto& r = out.result;
    for (std::size_t k = 0; k < r.parameters.size(); ++k) {
      const int i = static_cast<int>(k);
      const auto chapter = fit.chapter.find(r.parameters[k].name);
      const std::string printed = chapter == fit.chapter.end() ? "" : chapter->second;
      const std::string value = with_error(r.values[i], r.stderrs[i], r.parameters[k].unit);
      md << "| " << fit.title << " | " << r.parameters[k].name << " | " << value << " | "
         << printed << " |\n";
      html << "<tr><td>" << fit.title << "</td><td>" << r.parameters[k].name << "</td><td>" << value
           << "</td><td>" << printed << "</td></tr>\n";
    }
  }
  html << "</table>\n";
  if (!campaign.comparisons.empty()) {
    md << "\n## Model comparison\n\nLower AIC / BIC is better; differences below about 2 mean "
          "the data cannot decide between the models.\n";
    html << "<h2>Model comparison</h2><p>Lower AIC / BIC is better; differences below about 2 "
            "mean the data cannot decide.</p>\n";
    for (const auto& comparison : campaign.comparisons) {
      md << "\n### " << comparison.title << "\n\n| fit | model | parameters | rmse | AIC | BIC |\n|---|---|---|---|---|---|\n";
      html << "<h3>" << comparison.title << "</h3><table><tr><th>fit</th><th>model</th><th>"
           << "parameters</th><th>rmse</th><th>AIC</th><th>BIC</th></tr>\n";
      for (const auto& name : comparison.fits) {
        const auto it = by_name.find(name);
        if (it == by_name.end())
          throw InputError(campaign.source.string() + ": comparison \"" + comparison.title +
                           "\" names an unknown fit \"" + name + "\"");
        const auto& r = it->second->result;
        md << "| " << name << " | " << r.model << " | " << r.parameters.size() << " | "
           << format(r.rmse) << " " << it->second->y_unit << " | " << format(r.aic, 6) << " | "
           << format(r.bic, 6) << " |\n";
        html << "<tr><td>" << name << "</td><td>" << r.model << "</td><td>" << r.parameters.size()
             << "</td><td>" << format(r.rmse) << " " << it->second->y_unit << "</td><td>"
             << format(r.aic, 6) << "</td><td>" << format(r.bic, 6) << "</td></tr>\n";
      }
      html << "</table>\n";
    }
  }
  md << "\n## Fits\n";
  html << "<h2>Fits</h2>\n";
  for (const auto& [fit, out] : summary.fits) {
    md << "\n### " << fit.title << "\n\n`" << fit.model << "` on";
    for (const auto& f : fit.files) md << " `" << f.filename().string() << "`";
    md << ": " << out.result.n_points << " points, " << (out.result.converged ? "converged" : "**did not converge**") << ".\n\n";
    md << "![" << fit.name << "](plots/" << fit.name << ".png)\n";
    html << "<h3>" << fit.title << "</h3><p><code>" << fit.model << "</code>, " << out.result.n_points
         << " points, " << (out.result.converged ? "converged" : "<b>did not converge</b>") << "</p>\n"
         << "<img src=\"plots/" << fit.name << ".svg\" alt=\"" << fit.name << "\" width=\"800\">\n";
    write_fit_details(out, md, html);
    for (const auto& note : out.notes) {
      md << "\n" << note << "\n";
      html << "<p>" << note << "</p>\n";
    }
  }
  if (!summary.warnings.empty()) {
    md << "\n## Warnings\n\n";
    html << "<h2>Warnings</h2><ul>\n";
    for (const auto& w : summary.warnings) {
      md << "- " << w << "\n";
      html << "<li>" << w << "</li>\n";
    }
    html << "</ul>\n";
  }
  html << "</body></html>\n";
  record("report.md", md.str());
  record("report.html", html.str());

  // Swap the staging directory into place (a signal from here on waits for the swap).
  check_stop();
  const auto previous = parent / (output.filename().string() + ".previous");
  std::error_code status;
  std::filesystem::remove_all(previous, status);
  const bool had_results = std::filesystem::exists(output, status);
  if (had_results) std::filesystem::rename(output, previous, status);
  if (!status) std::filesystem::rename(staging, output, status);
  if (status) {
    // Put the previous results back if they were moved aside.
    std::error_code ignored;
    if (had_results && !std::filesystem::exists(output, ignored))
      std::filesystem::rename(previous, output, ignored);
    throw Error("cannot move the new results into " + output.string() + " (" + status.message() +
                "); " + output.string() + " keeps the previous results unchanged");
  }
  guard.keep = true;
  std::filesystem::remove_all(previous, status);
  return summary;
}

}  // namespace contactcal
