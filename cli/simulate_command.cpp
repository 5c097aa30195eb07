// calibrate simulate PROTOCOL --params P.json [--indenter I.json] [--set NAME=VALUE ...] [-o out.csv]
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <memory>
#include <optional>

#include "commands.h"
#include "contactcal/data/atomic_file.h"
#include "contactcal/data/csv_writer.h"
#include "contactcal/data/parameter_file.h"
#include "contactcal/data/units.h"
#include "contactcal/experiments/friction_loop.h"
#include "contactcal/experiments/impact.h"
#include "contactcal/experiments/indent.h"
#include "contactcal/experiments/pull_off.h"
#include "contactcal/experiments/rail.h"
#include "contactcal/experiments/rolling.h"
#include "contactcal/experiments/sinter.h"
#include "settings_help.h"

namespace contactcal::cli {

void emit(const std::string& text, const std::string& path) {
  if (path.empty())
    std::cout << text;
  else
    write_file_atomically(path, text);
}

void refuse_output_over_input(const std::string& output,
                              const std::vector<std::pair<std::string, std::string>>& inputs) {
  if (output.empty()) return;
  for (const auto& [option, input] : inputs) {
    if (input.empty()) continue;
    std::error_code status;
    const bool same =
        std::filesystem::exists(output, status)
            ? std::filesystem::equivalent(output, input, status)
            : std::filesystem::weakly_canonical(std::filesystem::absolute(output), status) ==
                  std::filesystem::weakly_canonical(std::filesystem::absolute(input), status);
    if (same && !status)
      throw InputError("-o " + output + " is the input " + option + " " + input +
                       ": choose another output file (an input is never overwritten)");
  }
}

namespace {

struct SimulateOptions {
  std::string params;
  std::string indenter;
  std::vector<std::string> sets;
  std::string output;
};

// What a protocol run receives: the contact's parameters and, for rolling and rail, the
// indenter's (the same file unless --indenter is given).
struct ProtocolInputs {
  ParameterSet parameters;
  ParameterSet indenter;
};

std::string format_value(const Quantity& q) {
  std::ostringstream out;
  out << std::setprecision(6) << q.value << (q.unit == "1" ? " (dimensionless)" : " " + q.unit);
  return out.str();
}

void print_results(const Curve& curve, const std::string& output) {
  for (const auto& note : curve.notes)
    if (note.rfind("time scaling: ", 0) != 0) std::cerr << "calibrate: warning: " << note << "\n";
  std::ostream& out = output.empty() ? std::cerr : std::cout;
  out << curve.protocol << " results:\n";
  for (const auto& q : curve.results)
    out << "  " << std::left << std::setw(28) << q.name << format_value(q) << "\n";
  if (!output.empty()) out << "wrote " << curve.rows() << " rows to " << output << "\n";
}

template <class Config, class Run>
void add_protocol(CLI::App& simulate, const std::string& name, const std::string& about,
                  std::string_view scaling, bool has_indenter, Action& action, Run run) {
  auto options = std::make_shared<SimulateOptions>();
  CLI::App* sub = simulate.add_subcommand(name, about);
  sub->add_option("--params", options->params, "parameter file (JSON, SI units)")
      ->required()
      ->check(CLI::ExistingFile);
  if (has_indenter)
    sub->add_option("--indenter", options->indenter,
                    "parameter file of the indenter contact (its surface and contact sections; "
                    "default: --params)")
        ->check(CLI::ExistingFile);
  sub->add_option("--set", options->sets,
                  "override: protocol.NAME=VALUE (unit optional, e.g. 100uN), SLOT.NAME=VALUE "
                  "(unit optional, e.g. 50GPa), SLOT.model=NAME");
  sub->add_option("-o,--output", options->output, "CSV file to write (default: standard output)");
  sub->footer("Protocol settings (--set protocol.NAME=VALUE; shown in SI units):\n" +
              settings_table<Config>("protocol.") + "Time scaling: " + std::string(scaling) + "\n");
  sub->callback([options, &action, run]() {
    action = [options, run]() {
      std::vector<std::string> overrides;
      const NamedValues settings = protocol_settings<Config>(options->sets, overrides);
      const Config config = configure<Config>(settings, "protocol");
      refuse_output_over_input(options->output,
                               {{"--params", options->params}, {"--indenter", options->indenter}});
      ProtocolInputs inputs;
      inputs.parameters = read_parameter_file(options->params, overrides);
      inputs.indenter = options->indenter.empty()
                            ? inputs.parameters
                            : read_parameter_file(options->indenter, overrides);
      const Curve curve = run(inputs, config);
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
  add_protocol<ImpactConfig>(
      *simulate, "impact", "normal or oblique impact with spin on a wall or a second sphere",
      "none: real time, time step = collision time / steps_per_collision", false, action,
      [](const ProtocolInputs& in, const ImpactConfig& c) { return simulate_impact(in.parameters, c); });
  add_protocol<IndentConfig>(
      *simulate, "indent", "load-controlled loading and unloading of a colloid probe (Fig. 6)",
      kIndentScaling, false, action,
      [](const ProtocolInputs& in, const IndentConfig& c) { return simulate_indent(in.parameters, c); });
  add_protocol<PullOffConfig>(
      *simulate, "pull_off", "approach, hold and retract; the pull-off force", kPullOffScaling,
      false, action, [](const ProtocolInputs& in, const PullOffConfig& c) {
        return simulate_pull_off(in.parameters, c);
      });
  add_protocol<FrictionLoopConfig>(
      *simulate, "friction_loop", "sliding friction loop at constant normal load (Fig. 8)",
      kFrictionLoopScaling, false, action, [](const ProtocolInputs& in, const FrictionLoopConfig& c) {
        return simulate_friction_loop(in.parameters, c);
      });
  add_protocol<RollingConfig>(
      *simulate, "rolling", "free particle rolled by a flat indenter (Eq. 14)", kRollingScaling,
      true, action, [](const ProtocolInputs& in, const RollingConfig& c) {
        return simulate_rolling(in.parameters, in.indenter, c);
      });
  add_protocol<RailConfig>(
      *simulate, "rail", "particle rolled along a V-rail by a flat indenter (rolling + torsion)",
      kRailScaling, true, action, [](const ProtocolInputs& in, const RailConfig& c) {
        return simulate_rail(in.parameters, in.indenter, c);
      });
  add_protocol<SinterConfig>(
      *simulate, "sinter", "neck growth under a temperature history (Eq. 13)", kSinterScaling,
      false, action,
      [](const ProtocolInputs& in, const SinterConfig& c) { return simulate_sinter(in.parameters, c); });
}

}  // namespace contactcal::cli
