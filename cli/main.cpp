// calibrate: the command line of contactcal. Only parsing, calling a library, printing.
#include <CLI/CLI.hpp>
#include <iostream>

#include "commands.h"
#include "contactcal/contact/error.h"
#include "contactcal/fit/least_squares.h"
#include "contactcal/version.h"

int main(int argc, char** argv) {
  contactcal::silence_solver_logging(argv[0]);
  CLI::App app{"calibrate - DEM contact parameters from single-particle contact experiments"};
  app.set_version_flag("--version", std::string("calibrate (contactcal) ") + CONTACTCAL_VERSION);
  app.require_subcommand(1);
  contactcal::cli::Action action;
  contactcal::cli::add_simulate_command(app, action);
  contactcal::cli::add_models_command(app, action);
  contactcal::cli::add_fit_command(app, action);
  contactcal::cli::add_run_command(app, action);
  contactcal::cli::add_export_command(app, action);
  contactcal::cli::add_bed_command(app, action);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& error) {
    const int code = app.exit(error);
    return code == 0 ? 0 : 2;
  }
  try {
    return action ? action() : 0;
  } catch (const contactcal::InputError& error) {
    std::cerr << "calibrate: error: " << error.what() << "\n";
    return 2;
  } catch (const contactcal::Error& error) {
    std::cerr << "calibrate: failed: " << error.what() << "\n";
    return 1;
  } catch (const std::exception& error) {
    std::cerr << "calibrate: internal error: " << error.what() << "\n";
    return 1;
  }
}
