// calibrate bed [--params P.json] [--particles N] [--stage deposit,sinter,cool,indent] [-o DIR]
//               [--restart FILE] [--set bed.NAME=VALUE | SLOT.NAME=VALUE ...]
// The many-particle bed of the chapter: runs the stages, writes the time series, the indentation
// curve, VTK snapshots, plots and a restart file; Ctrl-C or SIGTERM stops it with a restart file.
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <memory>

#include "commands.h"
#include "contactcal/data/csv_writer.h"
#include "contactcal/data/parameter_file.h"
#include "contactcal/data/plot.h"
#include "contactcal/dem/stages.h"
#include "contactcal/experiments/sinter.h"
#include "settings_help.h"

#ifndef CONTACTCAL_BED_PARAMETERS
#define CONTACTCAL_BED_PARAMETERS "data/sets/params/polystyrene_sinter.json"
#endif

namespace contactcal::cli {

namespace {

volatile std::sig_atomic_t stop_requested = 0;
extern "C" void request_stop(int signal_number) { stop_requested = signal_number; }

struct BedOptions {
  std::string params;
  std::string particles;  // as given: checked as --set bed.particles=N is
  std::string stages = "deposit,sinter,cool,indent";
  std::string output = "bed";
  std::string restart;
  double checkpoint = 600.0;  // [s] wall clock
  std::vector<std::string> sets;
};

// The parameters `calibrate run` wrote for the bed, else the bundled polystyrene contact.
std::string default_parameters() {
  const std::filesystem::path fitted = "results/bed_parameters.json";
  if (std::filesystem::exists(fitted)) return fitted.string();
  return CONTACTCAL_BED_PARAMETERS;
}

std::string format_duration(double seconds) {
  std::ostringstream out;
  if (!std::isfinite(seconds)) return "?";
  const long s = std::lround(seconds);
  if (s >= 3600) out << s / 3600 << " h " << (s % 3600) / 60 << " min";
  else if (s >= 60) out << s / 60 << " min " << s % 60 << " s";
  else out << s << " s";
  return out.str();
}

// Neck radius against time: the bed's mean (and spread) against the single contact of two mean
// particles (the sinter protocol, isothermal at the bed's sinter temperature).
void plot_neck(const dem::BedRun& run, const std::filesystem::path& dir,
               std::vector<std::string>& warnings) {
  const auto& series = run.timeseries;
  const auto& stage = series.column("stage").values;
  const auto& stage_time = series.column("stage_time").values;
  const auto& mean = series.column("neck_radius_mean").values;
  const auto& spread = series.column("neck_radius_spread").values;
  const auto& since_sinter = series.column("neck_radius_mean_since_sinter").values;
  std::vector<std::size_t> sinter_rows;
  for (std::size_t r = 0; r < series.rows(); ++r)
    if (stage[r] == static_cast<double>(dem::Stage::sinter)) sinter_rows.push_back(r);
  if (sinter_rows.empty()) return;
  // The mean as a line, the spread as error bars on about 30 of its points (on every row they
  // would hide the line), and the contacts that touched when sintering began, which the single
  // contact describes.
  PlotSeries mean_line{"bed: mean neck radius, all contacts", {}, {}, {}, true};
  PlotSeries spread_bars{"bed: spread over contacts", {}, {}, {}, false};
  PlotSeries since_line{"bed: mean of the contacts present when sintering began", {}, {}, {}, true};
  const std::size_t every = std::max<std::size_t>(1, sinter_rows.size() / 30);
  for (std::size_t k = 0; k < sinter_rows.size(); ++k) {
    const std::size_t r = sinter_rows[k];
    mean_line.x.push_back(stage_time[r]);
    mean_line.y.push_back(mean[r] * 1e6);
    if (std::isfinite(since_sinter[r])) {
      since_line.x.push_back(stage_time[r]);
      since_line.y.push_back(since_sinter[r] * 1e6);
    }
    if (k % every != 0) continue;
    spread_bars.x.push_back(stage_time[r]);
    spread_bars.y.push_back(mean[r] * 1e6);
    spread_bars.sigma.push_back(spread[r] * 1e6);
  }
  const auto& config = run.bed.config();
  PlotSpec spec{"Sintering bed vs single contact", "sintering time [s]", "neck radius [um]", {}};
  spec.series.push_back(mean_line);
  spec.series.push_back(spread_bars);
  if (!since_line.x.empty()) spec.series.push_back(since_line);
  try {
    SinterConfig single;
    single.start_temperature = single.hold_temperature = single.end_temperature =
        config.sinter_temperature;
    single.hold_time = config.sinter_time;
    single.output_interval = std::max(config.sinter_time / 200.0, 1e-12);
    single.time_step = std::min(single.output_interval, config.sinter_time / 2000.0);
    ParameterSet pair = run.bed.parameters();
    pair.particle.radius = 0.5 * (config.min_radius + config.max_radius);
    const Curve reference = simulate_sinter(pair, single);
    PlotSeries line{"single contact, r = " +
                        detail::format_number(pair.particle.radius * 1e6) + " um (sinter protocol)",
                    reference.column("time").values, {}, {}, true};
    for (double x : reference.column("neck_radius").values) line.y.push_back(x * 1e6);
    spec.series.push_back(line);
  } catch (const std::exception& e) {
    warnings.push_back(std::string("no single-contact reference in the neck plot: ") + e.what());
  }
  std::string error;
  if (!plot_png_and_svg(spec, dir / "neck_radius", error))
    warnings.push_back("no neck-radius plot: " + error);
}

void plot_indentation(const dem::BedRun& run, const std::filesystem::path& dir,
                      std::vector<std::string>& warnings) {
  if (run.indentation.rows() == 0) return;
  PlotSeries line{"bed indentation", {}, {}, {}, true};
  for (double d : run.indentation.column("depth").values) line.x.push_back(d * 1e6);
  const auto& force = run.indentation.column("force").values;
  double largest = 0.0;
  for (double f : force) largest = std::max(largest, std::abs(f));
  const auto [unit, factor] = display_unit("N", largest);
  for (double f : force) line.y.push_back(f / factor);
  PlotSpec spec{"Indentation of the bed", "depth [um]", "force [" + unit + "]", {line}};
  std::string error;
  if (!plot_png_and_svg(spec, dir / "indentation", error))
    warnings.push_back("no indentation plot: " + error);
}

}  // namespace

void add_bed_command(CLI::App& app, Action& action) {
  auto options = std::make_shared<BedOptions>();
  CLI::App* sub = app.add_subcommand(
      "bed", "the many-particle bed: deposit, sinter, cool and indent a particle layer");
  sub->add_option("--params", options->params,
                  "parameter file of the particle contact (default: results/bed_parameters.json "
                  "from calibrate run, else the bundled polystyrene_sinter.json)")
      ->check(CLI::ExistingFile);
  sub->add_option("--particles", options->particles,
                  "number of particles (the box scales at the same thickness; default 2178)");
  sub->add_option("--stage", options->stages,
                  "comma-separated stages to run, in order (default deposit,sinter,cool,indent)");
  sub->add_option("-o,--output", options->output, "output directory (default: bed/)");
  sub->add_option("--restart", options->restart,
                  "continue from a restart file; --stage then appends stages to a finished run")
      ->check(CLI::ExistingFile);
  sub->add_option("--checkpoint", options->checkpoint,
                  "wall-clock seconds between checkpoint restart files (the latest is kept; "
                  "0: none; default 600)")
      ->check(CLI::NonNegativeNumber);
  sub->add_option("--set", options->sets,
                  "override: bed.NAME=VALUE (unit optional, e.g. 5um), SLOT.NAME=VALUE (unit "
                  "optional, e.g. 1.2kN/m), "
                  "SLOT.model=NAME");
  sub->footer("Bed settings (--set bed.NAME=VALUE; shown in SI units):\n" +
              settings_table<dem::BedConfig>("bed.") +
              "Time scaling: masses are multiplied by bed.mass_scale (inertia only: gravity is "
              "divided by it), which keeps the collision time long and the contacts stiff enough;\n"
              "the mean neck after 2 s changes by under 2% from 1e11 to 4e11 (see the tests).\n"
              "Outputs in DIR: "
              "timeseries.csv, indentation.csv, vtk/bed.pvd, plots/, restart_STEP.bin (also written\n"
              "every --checkpoint seconds while the run goes, the latest kept).\n");
  sub->callback([options, sub, &action]() {
    const bool stages_given = sub->count("--stage") > 0;
    action = [options, stages_given]() {
      std::vector<std::string> overrides;
      // --particles N is --set bed.particles=N, with its check (a count below 1 or 2.5 had been
      // passed over or cut to a whole number without a word).
      std::vector<std::string> sets = options->sets;
      if (!options->particles.empty()) {
        for (const std::string& set : sets)
          if (set.rfind("bed.particles=", 0) == 0)
            throw InputError("--particles " + options->particles + " and --set " + set +
                             ": expected the number of particles once");
        char* end = nullptr;
        const double count = std::strtod(options->particles.c_str(), &end);
        if (end == options->particles.c_str() || *end != '\0' || !(count >= 1.0) ||
            count != std::floor(count) || count > 4e9)
          throw InputError("--particles " + options->particles +
                           ": expected a whole number of particles from 1 to 4e9");
        sets.push_back("bed.particles=" + options->particles);
      }
      const NamedValues settings = protocol_settings<dem::BedConfig>(sets, overrides, "bed.");
      const std::filesystem::path output = options->output;
      std::unique_ptr<dem::BedRun> run;
      if (!options->restart.empty()) {
        if (!options->sets.empty() || !options->params.empty() || !options->particles.empty())
          throw InputError("--restart continues a run with its own parameters and settings: "
                           "leave out --params, --particles and --set");
        run = std::make_unique<dem::BedRun>(dem::read_restart(options->restart));
        if (stages_given) {
          if (!run->finished())
            throw InputError("--restart " + options->restart +
                             ": the run is not finished; continue it first without --stage");
          for (dem::Stage s : dem::parse_stages(options->stages)) run->stages.push_back(s);
        }
        std::cerr << "calibrate bed: continuing " << options->restart << " at t = "
                  << run->bed.time() << " s\n";
      } else {
        dem::BedConfig config = configure<dem::BedConfig>(settings, "bed");
        config.check();
        const auto stages = dem::parse_stages(options->stages);
        const std::string params = options->params.empty() ? default_parameters() : options->params;
        std::cerr << "calibrate bed: parameters from " << params << "\n";
        run = std::make_unique<dem::BedRun>(read_parameter_file(params, overrides), config, stages);
      }
      if (std::filesystem::exists(output) && !std::filesystem::is_directory(output))
        throw InputError("-o " + output.string() + ": exists and is not a directory");
      std::cerr << "calibrate bed: " << run->bed.config().particle_count() << " particles in a "
                << run->bed.box_side() * 1e6 << " um box, " << run->bed.threads()
                << " thread(s); " << run->notes.front() << "\n";

      stop_requested = 0;
      std::signal(SIGINT, request_stop);
      std::signal(SIGTERM, request_stop);
      dem::BedRunOptions run_options;
      run_options.output = output;
      run_options.stop = &stop_requested;
      run_options.checkpoint_interval = options->checkpoint;
      const bool terminal = isatty(STDERR_FILENO) != 0;
      if (terminal)
        run_options.progress = [](const dem::BedProgress& p) {
          std::ostringstream line;
          line << "\r" << std::left << std::setw(8) << p.stage << std::right << std::fixed
               << std::setprecision(3) << " t = " << p.stage_time << " s";
          if (std::isfinite(p.stage_duration)) {
            const double fraction = std::clamp(p.stage_time / p.stage_duration, 0.0, 1.0);
            const int filled = static_cast<int>(fraction * 20.0);
            const double steps_left = (p.stage_duration - p.stage_time) / p.time_step;
            line << " / " << p.stage_duration << " s [" << std::string(filled, '#')
                 << std::string(20 - filled, '.') << "] ";
            line << std::setprecision(0) << p.steps_per_second << " steps/s, "
                 << format_duration(steps_left / std::max(p.steps_per_second, 1e-9)) << " left";
          } else {
            line << std::setprecision(0) << "  " << p.steps_per_second << " steps/s (settling)";
          }
          std::cerr << line.str() << "   " << std::flush;
        };
      const auto start = std::chrono::steady_clock::now();
      const std::size_t steps_before = run->bed.steps();
      dem::BedRunStatus status = dem::BedRunStatus::finished;
      try {
        status = dem::run_bed(*run, run_options);
      } catch (const InputError&) {
        throw;
      } catch (const Error& e) {
        // An unstable run: say where the last checkpoint is (the run so far is in it).
        if (run->last_restart.empty()) throw;
        throw Error(std::string(e.what()) + "; the last checkpoint is " +
                    run->last_restart.string());
      }
      std::signal(SIGINT, SIG_DFL);
      std::signal(SIGTERM, SIG_DFL);
      if (terminal) std::cerr << "\n";
      const double seconds =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

      // Outputs so far, also after an interrupt (nothing lost).
      Curve timeseries = run->timeseries;
      timeseries.notes = run->notes;
      write_curve_csv(output / "timeseries.csv", timeseries);
      std::vector<std::string> warnings;
      if (run->indentation.rows() > 0) {
        Curve indentation = run->indentation;
        indentation.notes = run->notes;
        write_curve_csv(output / "indentation.csv", indentation);
      }
      std::filesystem::create_directories(output / "plots");
      plot_neck(*run, output / "plots", warnings);
      plot_indentation(*run, output / "plots", warnings);
      for (const auto& w : warnings) std::cerr << "calibrate: warning: " << w << "\n";
      for (std::size_t n = 1; n < run->notes.size(); ++n)
        if (run->notes[n].rfind("deposit: not settled", 0) == 0)
          std::cerr << "calibrate: warning: " << run->notes[n] << "\n";

      const auto neck = run->bed.neck_statistics();
      const double particle_steps = static_cast<double>(run->bed.steps() - steps_before) *
                                    static_cast<double>(run->bed.particles().size());
      std::cout << std::setprecision(4) << "t = " << run->bed.time() << " s, "
                << run->bed.steps() << " steps; mean neck radius " << neck.mean * 1e6
                << " um over " << neck.contacts << " contacts, coordination "
                << run->bed.coordination_number() << ", layer thickness "
                << run->bed.layer_thickness() * 1e6 << " um; "
                << particle_steps / std::max(seconds, 1e-9) / 1e6 << " M particle-steps/s\n";
      if (status == dem::BedRunStatus::interrupted) {
        std::cerr << "calibrate bed: interrupted; wrote " << run->last_restart.string()
                  << "; continue with: calibrate bed --restart " << run->last_restart.string()
                  << " -o " << output.string() << "\n";
        return 128 + static_cast<int>(stop_requested);
      }
      std::cout << "wrote " << output.string() << "/: timeseries.csv"
                << (run->indentation.rows() ? ", indentation.csv" : "") << ", vtk/bed.pvd, plots/, "
                << run->last_restart.filename().string() << "\n";
      return 0;
    };
  });
}

}  // namespace contactcal::cli
