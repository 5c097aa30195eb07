// calibrate fit MODEL CSV... [--json] [--lambda r|a] [--pull-off] [--loss none|huber|cauchy]
#include <cmath>
#include <iomanip>
#include <iostream>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "commands.h"
#include "contactcal/contact/error.h"
#include "contactcal/data/table.h"
#include "contactcal/data/units.h"
#include "contactcal/fit/models.h"

namespace contactcal::cli {

std::string fit_table_text(const FitOutput& output) {
  const FitResult& r = output.result;
  std::ostringstream out;
  out << r.model << ": " << r.n_points << " points, " << (r.weighted ? "weighted by the sigma column" : "unweighted")
      << (r.converged ? ", converged" : ", NOT CONVERGED") << "\n";
  out << "  " << std::left << std::setw(26) << "parameter" << std::right << std::setw(14) << "value"
      << std::setw(14) << "stderr" << std::setw(30) << "95% interval" << "  unit\n";
  for (std::size_t k = 0; k < r.parameters.size(); ++k) {
    const int i = static_cast<int>(k);
    // In the digits the standard error allows (data/units.h), as the report gives it.
    const std::string interval =
        interval_at_uncertainty(r.interval_low[i], r.interval_high[i], r.stderrs[i]);
    out << "  " << std::left << std::setw(26) << r.parameters[k].name << std::right
        << std::setprecision(6) << std::setw(14) << r.values[i] << std::setw(14) << r.stderrs[i]
        << std::setw(30) << interval << "  "
        << (r.parameters[k].unit == "1" ? "(dimensionless)" : r.parameters[k].unit) << "\n";
  }
  out << std::setprecision(6) << "  rmse " << r.rmse << " " << output.y_unit << ", AIC " << r.aic
      << ", BIC " << r.bic << ", " << (r.weighted ? "chi^2 " : "RSS ") << r.residual_sum
      << (r.weighted ? "" : " " + output.y_unit + "^2") << ", dof " << r.dof << "\n";
  if (r.parameters.size() > 1) {
    out << "  correlation:\n";
    for (int a = 0; a < r.correlation.rows(); ++a) {
      out << "   ";
      for (int b = 0; b < r.correlation.cols(); ++b)
        out << " " << std::setw(8) << std::fixed << std::setprecision(4) << r.correlation(a, b);
      out << std::defaultfloat << "\n";
    }
  }
  for (const auto& note : output.notes) out << "  note: " << note << "\n";
  return out.str();
}

nlohmann::json fit_json(const FitOutput& output) {
  const FitResult& r = output.result;
  nlohmann::json parameters = nlohmann::json::object();
  for (std::size_t k = 0; k < r.parameters.size(); ++k) {
    const int i = static_cast<int>(k);
    parameters[r.parameters[k].name] = {{"value", r.values[i]},
                                        {"stderr", r.stderrs[i]},
                                        {"unit", r.parameters[k].unit},
                                        {"interval95", {r.interval_low[i], r.interval_high[i]}}};
  }
  nlohmann::json covariance = nlohmann::json::array();
  for (int a = 0; a < r.covariance.rows(); ++a) {
    nlohmann::json row = nlohmann::json::array();
    for (int b = 0; b < r.covariance.cols(); ++b) row.push_back(r.covariance(a, b));
    covariance.push_back(row);
  }
  return {{"model", r.model},           {"parameters", parameters}, {"covariance", covariance},
          {"rmse", r.rmse},             {"converged", r.converged}, {"n_points", r.n_points},
          {"aic", r.aic},               {"bic", r.bic},             {"rank_deficient", r.rank_deficient},
          {"warnings", r.warnings},     {"notes", output.notes}};
}

namespace {

struct FitCommandOptions {
  std::string model;
  std::vector<std::string> files;
  bool json = false;
  std::string lambda = "r";
  bool pull_off = false;
  std::string loss = "none";
  double loss_scale = std::numeric_limits<double>::quiet_NaN();  // from the data
  std::vector<std::string> start, bounds;
  std::vector<std::string> columns;  // NAME[UNIT]=HEADER
  int max_iterations = 200;
};

// NAME[UNIT]=HEADER for --column: the header field HEADER of the files is the column NAME[UNIT].
ColumnNames parse_columns(const std::vector<std::string>& items) {
  ColumnNames columns;
  for (const auto& item : items) {
    const auto k = item.find('=');
    if (k == std::string::npos || k == 0 || k + 1 == item.size())
      throw InputError("--column " + item + ": expected NAME[UNIT]=HEADER, e.g. "
                       "normal_load[uN]=\"Load (uN)\"");
    add_column_name(columns, item.substr(0, k), item.substr(k + 1), "--column");
  }
  return columns;
}

// NAME=VALUE (SI) for --start, NAME=LOW:HIGH for --bounds.
void parse_start_and_bounds(const std::vector<std::string>& start,
                            const std::vector<std::string>& bounds, FitOptions& options) {
  auto split = [](const std::string& text, char at, const std::string& option,
                  const std::string& expected) {
    const auto k = text.find(at);
    if (k == std::string::npos || k == 0)
      throw InputError(option + " " + text + ": expected " + expected);
    return std::make_pair(text.substr(0, k), text.substr(k + 1));
  };
  auto number = [](const std::string& text, const std::string& option, const std::string& item) {
    double value = 0.0;
    if (!parse_double(text, value))
      throw InputError(option + " " + item + ": expected a number in SI units, found \"" + text + "\"");
    return value;
  };
  for (const auto& item : start) {
    const auto [name, value] = split(item, '=', "--start", "NAME=VALUE (SI)");
    if (!options.start.emplace(name, number(value, "--start", item)).second)
      throw InputError("--start " + item + ": a start for " + name +
                       " is given already: expected one --start per parameter");
  }
  for (const auto& item : bounds) {
    const auto [name, range] = split(item, '=', "--bounds", "NAME=LOW:HIGH (SI)");
    const auto [low, high] = split(range, ':', "--bounds", "NAME=LOW:HIGH (SI)");
    const double lo = number(low, "--bounds", item), hi = number(high, "--bounds", item);
    if (!(lo < hi))
      throw InputError("--bounds " + item + ": expected LOW < HIGH, found " + low + " and " + high);
    if (!options.bounds.emplace(name, std::make_pair(lo, hi)).second)
      throw InputError("--bounds " + item + ": bounds for " + name +
                       " are given already: expected one --bounds per parameter");
  }
}

}  // namespace

FitSettings fit_settings(const std::string& lambda, bool pull_off, const std::string& loss,
                         double loss_scale) {
  FitSettings settings;
  settings.lambda = lambda;
  settings.pull_off = pull_off;
  settings.options.loss = robust_loss_named(loss, "--loss");
  if (!std::isnan(loss_scale)) {
    if (loss == "none")
      throw InputError("--loss-scale " + detail::format_number(loss_scale) +
                       ": a scale of the robust loss needs --loss huber or cauchy");
    if (!(loss_scale > 0.0) || !std::isfinite(loss_scale))
      throw InputError("--loss-scale " + detail::format_number(loss_scale) +
                       ": expected a residual size > 0 (the data's SI unit, or sigmas when the "
                       "data carry them)");
  }
  settings.options.loss_scale = loss_scale;
  return settings;
}

void add_fit_command(CLI::App& app, Action& action) {
  auto options = std::make_shared<FitCommandOptions>();
  CLI::App* fit = app.add_subcommand("fit", "fit one model to measured CSV files and print it");
  std::string models;
  for (const auto& n : fit_model_names()) models += (models.empty() ? "" : ", ") + n;
  fit->add_option("model", options->model, "fit model: " + models)->required();
  fit->add_option("csv", options->files, "measured CSV file(s) with unit-tagged headers")
      ->required()
      ->check(CLI::ExistingFile);
  fit->add_flag("--json", options->json, "print DESIGN.md's JSON object instead of a table");
  fit->add_option("--lambda", options->lambda, "rolling: length scale r or a (default r)");
  fit->add_flag("--pull-off", options->pull_off, "hertz: fit a DMT pull-off force too");
  fit->add_option("--loss", options->loss, "robust loss: none, huber, cauchy (default none)");
  fit->add_option("--loss-scale", options->loss_scale,
                  "residual size where the robust loss starts to downweight (data units, SI; "
                  "default: 1.345 (huber) or 2.385 (cauchy) times the robust scatter of the "
                  "least-squares residuals)");
  fit->add_option("--start", options->start, "NAME=VALUE: starting value of a parameter (SI)");
  fit->add_option("--bounds", options->bounds, "NAME=LOW:HIGH: bounds of a parameter (SI)");
  fit->add_option("--column", options->columns,
                  "NAME[UNIT]=HEADER: read the files' header field HEADER as the column NAME[UNIT] "
                  "(an instrument's export, e.g. normal_load[uN]=\"Load (uN)\")");
  fit->add_option("--max-iterations", options->max_iterations, "solver iterations (default 200)")
      ->check(CLI::Range(1, 100000));
  fit->callback([options, fit, &action]() {
    // An option the model does not read is refused, not passed over: "--lambda a" on a coulomb
    // fit had printed the lambda-free fit as if it were the one asked for.
    const bool lambda_given = fit->count("--lambda") > 0,
               pull_off_given = fit->count("--pull-off") > 0;
    action = [options, lambda_given, pull_off_given]() {
      if (lambda_given && options->model != "rolling" && options->model != "torsion")
        throw InputError("--lambda " + options->lambda + ": the " + options->model +
                         " fit has no length scale; --lambda is for the rolling and torsion fits");
      if (pull_off_given && options->model != "hertz")
        throw InputError("--pull-off: the " + options->model +
                         " fit has no pull-off force; --pull-off is for the hertz fit");
      std::vector<Table> tables;
      const ColumnNames columns = parse_columns(options->columns);
      for (const auto& f : options->files) tables.push_back(read_table(f, columns));
      FitSettings settings =
          fit_settings(options->lambda, options->pull_off, options->loss, options->loss_scale);
      parse_start_and_bounds(options->start, options->bounds, settings.options);
      settings.options.max_iterations = options->max_iterations;
      const FitOutput output = fit_model(options->model, tables, settings);
      for (const auto& w : output.result.warnings)
        if (output.result.converged || w.find("did not converge") == std::string::npos)
          std::cerr << "calibrate: warning: " << w << "\n";
      if (options->json)
        std::cout << fit_json(output).dump(2) << "\n";
      else
        std::cout << fit_table_text(output);
      if (!output.result.converged) {
        std::cerr << "calibrate: failed: " << output.result.model << " did not converge ("
                  << output.result.solver_message << "); " << output.result.diagnosis << "\n";
        return 1;
      }
      return 0;
    };
  });
}

}  // namespace contactcal::cli
