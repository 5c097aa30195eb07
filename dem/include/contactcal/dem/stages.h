// The stages of a bed run (`calibrate bed --stage deposit,sinter,cool,indent`) and its outputs.
//
//   BedRun run(parameters, config, {Stage::deposit, Stage::sinter});
//   BedRunStatus status = run_bed(run, options);   // interrupted: a restart file was written
//
// deposit: random insertion, settling under `deposit_acceleration` with a background drag and the
//          adhesion off, until the rms speed falls below `settle_speed`.
// sinter:  physical gravity (g / mass_scale), adhesion on, the sinter slot moves delta_p (Eq. 13)
//          at `sinter_temperature` for `sinter_time`.
// cool:    sinter off; contacts keep their plastic overlap; the temperature ramps to
//          `end_temperature` over `cool_time`.
// indent:  a rigid sphere moves down at `indent_speed` from first contact to `indent_depth` below
//          it, then back up until it is free.
#pragma once

#include <atomic>
#include <csignal>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "contactcal/contact/curve.h"
#include "contactcal/dem/bed.h"

namespace contactcal::dem {

// Parses "deposit,sinter,cool,indent"; throws InputError naming the unknown stage.
std::vector<Stage> parse_stages(const std::string& text);

struct BedRun {
  BedRun(const ParameterSet& parameters, const BedConfig& config, std::vector<Stage> stages);

  Bed bed;
  std::vector<Stage> stages;
  std::size_t current = 0;          // index into stages of the stage in progress
  bool stage_started = false;
  double stage_start_time = 0.0;    // [s] bed time at which the current stage began
  double next_output_time = 0.0;    // [s]
  double next_snapshot_time = 0.0;  // [s]
  std::vector<double> snapshot_times;  // [s] of the VTK files written so far
  // Indent stage: the height of the indenter centre at first contact and the direction.
  double touch_height = 0.0;
  bool retracting = false;
  std::vector<std::string> notes;  // warnings and scalings, for the CSV headers
  Curve timeseries;                // time, stage, temperature, neck, coordination, thickness, KE
  Curve indentation;               // time, depth, force
  std::filesystem::path last_restart;  // written by run_bed (not stored in restart files)

  bool finished() const { return current >= stages.size(); }
};

struct BedProgress {
  std::string_view stage;
  double stage_time = 0.0;      // [s] simulated
  double stage_duration = 0.0;  // [s]; NaN when it is not known in advance (deposit)
  double steps_per_second = 0.0;
  double bed_time = 0.0;  // [s]
  double time_step = 0.0;  // [s]
};

struct BedRunOptions {
  std::filesystem::path output;  // directory for VTK snapshots and the restart file
  // Set asynchronously (SIGINT, SIGTERM): the run stops at the next step and writes a restart file.
  const volatile std::sig_atomic_t* stop = nullptr;
  std::function<void(const BedProgress&)> progress;  // called about four times a second
  bool write_vtk = true;
  // [s] of wall-clock time between checkpoints: a restart file written as the run goes (only
  // the latest is kept), so that a run killed or crashed loses at most this much; <= 0: none.
  double checkpoint_interval = 600.0;
};

enum class BedRunStatus { finished, interrupted };

// Runs the stages from where `run` stands. On an interrupt writes a restart file
// output/restart_STEP.bin (a new name each time: a restart file given as input is never
// overwritten) and returns interrupted; at the end writes one too, so a finished run can be
// continued with more stages. Checkpoints (BedRunOptions::checkpoint_interval) are restart files
// of the same form; each replaces the previous checkpoint, and the final file replaces the last.
BedRunStatus run_bed(BedRun& run, const BedRunOptions& options);

// One VTK XML unstructured grid (.vtu) of the particles: radius, velocity, spin, coordination.
void write_vtu(const std::filesystem::path& path, const Bed& bed);
// The ParaView collection (.pvd) of snapshots bed_0000.vtu ... at `times`.
void write_pvd(const std::filesystem::path& path, const std::vector<double>& times);

// Restart files: the parameter set, the settings, the run's progress and the whole bed state.
void write_restart(const std::filesystem::path& path, const BedRun& run);
BedRun read_restart(const std::filesystem::path& path);

}  // namespace contactcal::dem
