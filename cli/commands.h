// Subcommands of `calibrate`: each binds its options to a struct and calls one library function.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace contactcal::cli {

// The action of the chosen subcommand; returns the process exit code.
using Action = std::function<int()>;

void add_simulate_command(CLI::App& app, Action& action);
void add_models_command(CLI::App& app, Action& action);
void add_fit_command(CLI::App& app, Action& action);
void add_run_command(CLI::App& app, Action& action);
void add_export_command(CLI::App& app, Action& action);
void add_bed_command(CLI::App& app, Action& action);

// Prints `text` to stdout, or writes it atomically to `path` when one is given.
void emit(const std::string& text, const std::string& path);
// InputError unless `output` (empty: standard output) is none of `inputs`, each an option name
// and the file it named: an input is never overwritten (-o P.json had replaced the parameters).
void refuse_output_over_input(const std::string& output,
                              const std::vector<std::pair<std::string, std::string>>& inputs);

}  // namespace contactcal::cli
