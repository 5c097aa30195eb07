// calibrate simulate PROTOCOL --params P.json [--set slot.name=value ...] [-o out.csv]
#include <iomanip>
#include <iostream>
#include <memory>

#include "commands.h"
#include "contactcal/data/atomic_file.h"
#include "contactcal/data/csv_writer.h"
#include "contactcal/data/parameter_file.h"
#include "contactcal/experiments/impact.h"
#include "settings_help.h"

namespace contactcal::cli {

void emit(const std::string& text, const std::string& path) {
  if (path.empty())
    std::cout << text;
  else
    write_file_atomically(path, text);
}

namespace {

struct SimulateOptions {
  std::string params;
  std::vector<std::string> sets;
  std::string output;
};

// Splits --set values into protocol settings and parameter-file overrides.
NamedValues protocol_settings(const std::vector<std::string>& sets,
                              std::vector<std::string>& parameter_overrides) {
  NamedValues values;
  values.source = "--set";
  for (const auto& assignment : sets) {
    if (assignment.rfind("protocol.", 0) != 0) {
      parameter_overrides.push_back(assignment);
      continue;
    }
    const auto equals = assignment.find('=');
    if (equals == std::string::npos)
      throw InputError("--set " + assignment + ": expected protocol.NAME=VALUE");
    const std::string name = assignment.substr(9, equals - 9);
    const std::string text = assignment.substr(equals + 1);
    std::size_t used = 0;
    double number = 0.0;
    try {
      number = std::stod(text, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == text.size() && used > 0)
      values.numbers[name] = number;
    else
      values.choices[name] = text;
  }
  return values;
}

void print_results(const Curve& curve, const std::string& output) {
  for (const auto& note : curve.notes) std::cerr << "calibrate: warning: " << note << "\n";
  std::ostream& out = output.empty() ? std::cerr : std::cout;
  out << curve.protocol << " results:\n";
  for (const auto& q : curve.results)
    out << "  " << std::left << std::setw(28) << q.name << std::setprecision(6) << q.value
        << (q.unit == "1" ? " (dimensionless)" : " " + q.unit) << "\n";
  if (!output.empty()) out << "wrote " << curve.rows() << " rows to " << output << "\n";
}

template <class Config, class Run>
void add_protocol(CLI::App& simulate, const std::string& name, const std::string& about,
                  const std::string& scaling, Action& action, Run run) {
  auto options = std::make_shared<SimulateOptions>();
  CLI::App* sub = simulate.add_subcommand(name, about);
  sub->add_option("--params", options->params, "parameter file (JSON, SI units)")
      ->required()
      ->check(CLI::ExistingFile);
  sub->add_option("--set", options->sets,
                  "override: protocol.NAME=VALUE, SLOT.NAME=VALUE, SLOT.model=NAME (SI units)");
  sub->add_option("-o,--output", options->output, "CSV file to write (default: standard output)");
  sub->footer("Protocol settings (--set protocol.NAME=VALUE, SI units):\n" +
              settings_table<Config>("protocol.") + "Time scaling: " + scaling + "\n");
  sub->callback([options, &action, run]() {
    action = [options, run]() {
      std::vector<std::string> overrides;
      const NamedValues settings = protocol_settings(options->sets, overrides);
      const Config config = configure<Config>(settings, "protocol");
      const ParameterSet parameters = read_parameter_file(options->params, overrides);
      const Curve curve = run(parameters, config);
      emit(curve_to_csv(curve), options->output);
      print_results(curve, options->output);
      return 0;
    };
  });
}

}  // namespace

void add_simulate_command(CLI::App& app, Action& action) {
  CLI::App* simulate = app.add_subcommand("simulate", "replay an experiment on the contact model");
  simulate->require_subcommand(1);
  add_protocol<ImpactConfig>(*simulate, "impact",
                             "normal or oblique impact with spin on a wall or a second sphere",
                             "none: real time, time step = collision time / steps_per_collision",
                             action, simulate_impact);
}

}  // namespace contactcal::cli
