// calibrate export --params P.json --to json|lammps|liggghts|mercurydpm [-o FILE] [--strict]
//                  [--deck impact|rolling|bed]
#include <iostream>
#include <memory>

#include "commands.h"
#include "contactcal/data/export.h"
#include "contactcal/data/parameter_file.h"
#include "contactcal/dem/bed.h"
#include "contactcal/experiments/impact.h"
#include "contactcal/experiments/rolling.h"
#include "settings_help.h"

namespace contactcal::cli {

namespace {
struct ExportOptions {
  std::string params, target, output, deck;
  bool strict = false;
  std::vector<std::string> sets;
};
}  // namespace

void add_export_command(CLI::App& app, Action& action) {
  auto options = std::make_shared<ExportOptions>();
  CLI::App* sub = app.add_subcommand("export", "write a parameter set for another DEM code");
  sub->add_option("--params", options->params, "parameter file (JSON, SI units)")
      ->required()
      ->check(CLI::ExistingFile);
  sub->add_option("--to", options->target, "json, lammps, liggghts or mercurydpm")->required();
  sub->add_option("-o,--output", options->output, "file to write (default: standard output)");
  sub->add_flag("--strict", options->strict,
                "refuse (exit 2) instead of warning when the target cannot express a slot");
  sub->add_option("--deck", options->deck,
                  "lammps: a runnable input deck of a protocol instead of the coefficient lines "
                  "(impact, rolling: settings --set protocol.NAME=VALUE; bed: the deposit stage of "
                  "calibrate bed, same particles, settings --set bed.NAME=VALUE, run for "
                  "bed.deposit_time_limit)");
  sub->add_option("--set", options->sets,
                  "override: protocol.NAME=VALUE, bed.NAME=VALUE, SLOT.NAME=VALUE (each unit "
                  "optional, e.g. 5GPa)");
  sub->footer("Every conversion is in docs/export.md. What the target cannot express is named "
              "in a warning with the substitute used; --strict refuses instead.");
  sub->callback([options, &action]() {
    action = [options]() {
      std::vector<std::string> rest, overrides;
      const NamedValues bed_settings = protocol_settings<dem::BedConfig>(options->sets, rest, "bed.");
      const NamedValues settings = options->deck == "rolling"
                                       ? protocol_settings<RollingConfig>(rest, overrides)
                                       : protocol_settings<ImpactConfig>(rest, overrides);
      // A setting no part of this export reads is refused, not passed over.
      for (const std::string& set : options->sets) {
        const bool protocol = set.rfind("protocol.", 0) == 0, bed = set.rfind("bed.", 0) == 0;
        if (options->deck.empty() && (protocol || bed))
          throw InputError("--set " + set +
                           ": protocol and bed settings are for a deck (--deck "
                           "impact, rolling or bed); without one, only SLOT.NAME=VALUE");
        if ((options->deck == "bed" && protocol) || (options->deck != "bed" && bed))
          throw InputError("--set " + set + ": a " + (bed ? "bed" : "protocol") +
                           " setting, which --deck " + options->deck + " does not read (it reads " +
                           (options->deck == "bed" ? "bed." : "protocol.") +
                           "NAME=VALUE and SLOT.NAME=VALUE)");
      }
      refuse_output_over_input(options->output, {{"--params", options->params}});
      const ParameterSet parameters = read_parameter_file(options->params, overrides);
      const ExportTarget target = export_target(options->target);
      ExportResult result;
      if (!options->deck.empty()) {
        const bool engine = target == ExportTarget::lammps || target == ExportTarget::liggghts;
        if ((options->deck != "impact" && options->deck != "rolling" && options->deck != "bed") ||
            !engine || (options->deck != "impact" && target != ExportTarget::lammps))
          throw InputError("--deck " + options->deck +
                           ": expected --deck impact (--to lammps or liggghts), --deck rolling or "
                           "--deck bed (--to lammps)");
        if (options->deck == "bed") {
          // The particles calibrate bed inserts (same seed), at the start of its deposit stage.
          const dem::BedConfig config = configure<dem::BedConfig>(bed_settings, "bed");
          dem::Bed bed(parameters, config);
          bed.insert_random();
          BedDeckSetup setup;
          setup.box_side = bed.box_side();
          setup.centres = bed.particles().position;
          setup.radii = bed.particles().radius;
          double top = 0.0;
          for (std::size_t p = 0; p < setup.radii.size(); ++p)
            top = std::max(top, setup.centres[p].z() + setup.radii[p]);
          setup.height = 1.5 * top;
          setup.density = config.mass_scale * parameters.particle.density;
          setup.gravity = config.deposit_acceleration;
          setup.drag_rate = config.background_damping;
          setup.time_step = bed.time_step();
          setup.steps = std::lround(config.deposit_time_limit / bed.time_step());
          setup.skin = bed.skin();
          result = lammps_bed_deck(parameters, setup, options->strict);
          result.warnings.push_back(
              "deck bed: the deposit stage only, adhesion off as in calibrate bed; it runs for "
              "bed.deposit_time_limit = " + detail::format_number(config.deposit_time_limit) +
              " s (calibrate bed stops earlier once settled)");
          for (const auto& w : result.warnings) std::cerr << "calibrate: warning: " << w << "\n";
          emit(result.text, options->output);
          return 0;
        }
        if (options->deck == "rolling") {
          // The same parameter file for the substrate and the indenter, as simulate rolling
          // without --indenter; output every 100 steps.
          const RollingConfig config = configure<RollingConfig>(settings, "protocol");
          result = lammps_rolling_deck(parameters, config.normal_load, config.travel, config.speed,
                                       50.0, 100, options->strict);
          for (const auto& w : result.warnings) std::cerr << "calibrate: warning: " << w << "\n";
          emit(result.text, options->output);
          return 0;
        }
        const ImpactConfig config = configure<ImpactConfig>(settings, "protocol");
        if (config.target != ImpactTarget::wall)
          throw InputError("--deck impact: protocol.target must be wall for the LAMMPS deck");
        const auto deck = target == ExportTarget::lammps ? lammps_impact_deck : liggghts_impact_deck;
        result = deck(parameters, config.normal_speed, config.tangential_speed, config.spin,
                      config.spin_normal, config.steps_per_collision, options->strict);
      } else {
        result = export_parameters(parameters, target, options->strict);
      }
      for (const auto& w : result.warnings) std::cerr << "calibrate: warning: " << w << "\n";
      emit(result.text, options->output);
      return 0;
    };
  });
}

}  // namespace contactcal::cli
