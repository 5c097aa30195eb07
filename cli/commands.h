// Subcommands of `calibrate`: each binds its options to a struct and calls one library function.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <string>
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

}  // namespace contactcal::cli
