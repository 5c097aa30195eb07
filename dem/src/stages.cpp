#include "contactcal/dem/stages.h"

#include <chrono>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <sstream>

#include "binary_io.h"
#include "contactcal/data/atomic_file.h"
#include "contactcal/data/parameter_file.h"

namespace contactcal::dem {

using namespace binary_io;

std::vector<Stage> parse_stages(const std::string& text) {
  std::vector<Stage> stages;
  std::stringstream list(text);
  std::string name;
  while (std::getline(list, name, ',')) {
    bool known = false;
    for (std::size_t s = 0; s < kStageNames.size(); ++s)
      if (kStageNames[s] == name) {
        stages.push_back(static_cast<Stage>(s));
        known = true;
      }
    if (!known)
      throw InputError("--stage: unknown stage '" + name +
                       "'; expected a comma-separated list of deposit, sinter, cool, indent");
  }
  if (stages.empty()) throw InputError("--stage: expected at least one stage");
  return stages;
}

BedRun::BedRun(const ParameterSet& parameters, const BedConfig& config, std::vector<Stage> plan)
    : bed(parameters, config), stages(std::move(plan)) {
  timeseries.protocol = "bed";
  for (const auto& [name, unit] :
       std::initializer_list<std::pair<const char*, const char*>>{
           {"time", "s"}, {"stage", "1"}, {"stage_time", "s"}, {"temperature", "K"},
           {"neck_radius_mean", "m"}, {"neck_radius_spread", "m"}, {"plastic_fraction", "1"},
           {"coordination_number", "1"}, {"layer_thickness", "m"}, {"kinetic_energy", "J"},
           {"lateral_stress", "Pa"}, {"box_side", "m"}, {"neck_radius_mean_since_sinter", "m"}})
    timeseries.add_column(name, unit);
  indentation.protocol = "bed_indent";
  for (const auto& [name, unit] : std::initializer_list<std::pair<const char*, const char*>>{
           {"time", "s"}, {"depth", "m"}, {"force", "N"}})
    indentation.add_column(name, unit);
  std::ostringstream scaling;
  scaling << "masses x " << config.mass_scale << " (inertia only; gravity / " << config.mass_scale
          << "); collision time " << bed.collision_time() << " s, time step " << bed.time_step()
          << " s";
  notes.push_back(scaling.str());
  notes.push_back("stage: 0 deposit, 1 sinter, 2 cool, 3 indent; neck radius x = sqrt(r_bar "
                  "delta) over particle pairs in contact; plastic_fraction = mean delta_p / "
                  "delta_*; layer_thickness = twice the mean centre height; lateral_stress = pair "
                  "virial (xx + yy) / (2 V), > 0 compressive; neck_radius_mean_since_sinter: over "
                  "the contacts that touched at the start of the sinter stage");
}

namespace {

// sqrt(2 E_kin / M): the rms speed, with the rotational energy counted in.
double rms_speed(const Bed& bed) {
  double m = 0.0;
  for (double mass : bed.particles().mass) m += mass;
  return m > 0.0 ? std::sqrt(2.0 * bed.kinetic_energy() / m) : 0.0;
}

double stage_duration(const BedRun& run, Stage stage) {
  const BedConfig& c = run.bed.config();
  switch (stage) {
    case Stage::sinter: return c.sinter_time;
    case Stage::cool: return c.cool_time;
    case Stage::indent: return 2.0 * c.indent_depth / c.indent_speed;
    case Stage::deposit: break;
  }
  return std::nan("");
}

void record_row(BedRun& run) {
  const Bed& bed = run.bed;
  const auto neck = bed.neck_statistics();
  const double values[] = {bed.time(),
                           static_cast<double>(run.stages[run.current]),
                           bed.time() - run.stage_start_time,
                           bed.physics().temperature,
                           neck.mean,
                           neck.spread,
                           neck.plastic_fraction,
                           bed.coordination_number(),
                           bed.layer_thickness(),
                           bed.kinetic_energy(),
                           bed.lateral_stress(),
                           bed.box_side(),
                           neck.mean_of_reference};
  for (std::size_t c = 0; c < run.timeseries.columns.size(); ++c)
    run.timeseries.columns[c].values.push_back(values[c]);
}

void snapshot(BedRun& run, const BedRunOptions& options) {
  if (!options.write_vtk) return;
  std::ostringstream name;
  name << "bed_" << std::setw(4) << std::setfill('0') << run.snapshot_times.size() << ".vtu";
  std::filesystem::create_directories(options.output / "vtk");
  write_vtu(options.output / "vtk" / name.str(), run.bed);
  run.snapshot_times.push_back(run.bed.time());
  write_pvd(options.output / "vtk" / "bed.pvd", run.snapshot_times);
}

void begin_stage(BedRun& run, Stage stage) {
  Bed& bed = run.bed;
  const BedConfig& c = bed.config();
  StagePhysics physics;
  physics.gravity = c.gravity / c.mass_scale;
  physics.temperature = c.end_temperature;
  if (stage != Stage::deposit && bed.particles().size() == 0)
    throw InputError(std::string("stage ") + std::string(kStageNames[static_cast<int>(stage)]) +
                     " needs a bed: start the stage list with deposit, or continue a run "
                     "with --restart");
  bed.remove_indenter();
  bed.set_indenter_velocity(Vec3<double>::Zero());
  switch (stage) {
    case Stage::deposit:
      physics.adhesion = false;
      physics.gravity = c.deposit_acceleration;
      physics.background_damping = c.background_damping;
      if (bed.particles().size() == 0) bed.insert_random();
      break;
    case Stage::sinter:
      physics.sinter = true;
      physics.temperature = c.sinter_temperature;
      physics.lateral_relaxation = c.lateral_relaxation;
      bed.mark_neck_reference();
      break;
    case Stage::cool:
      physics.temperature = c.sinter_temperature;
      physics.lateral_relaxation = c.lateral_relaxation;
      break;
    case Stage::indent: {
      const double side = bed.box_side();
      run.touch_height = bed.first_touch_height(0.5 * side, 0.5 * side, c.indenter_radius);
      const double gap = 0.05 * c.min_radius;
      bed.set_indenter(c.indenter_radius, Vec3<double>(0.5 * side, 0.5 * side, run.touch_height + gap));
      bed.set_indenter_velocity(Vec3<double>(0.0, 0.0, -c.indent_speed));
      run.retracting = false;
      break;
    }
  }
  bed.set_physics(physics);
  run.stage_start_time = bed.time();
  run.next_output_time = bed.time();
  run.next_snapshot_time = bed.time();
  run.stage_started = true;
}

// Advances the stage by one step; true when it is complete.
bool advance(BedRun& run, Stage stage) {
  Bed& bed = run.bed;
  const BedConfig& c = bed.config();
  bed.step();
  const double elapsed = bed.time() - run.stage_start_time;
  const double half_step = 0.5 * bed.time_step();
  switch (stage) {
    case Stage::deposit: {
      if (bed.steps() % 50 != 0) return false;
      // Particles start at rest: wait until they have fallen at the drag's terminal speed for a
      // while (ten drag times, at least 100 collision times) before testing the rms speed.
      const double settling_time =
          std::max(10.0 / std::max(c.background_damping, 1e-300), 100.0 * bed.collision_time());
      if (elapsed >= settling_time && rms_speed(bed) < c.settle_speed) return true;
      if (elapsed >= c.deposit_time_limit) {
        std::ostringstream note;
        note << "deposit: not settled after " << c.deposit_time_limit << " s (rms speed "
             << rms_speed(bed) << " m/s > settle_speed " << c.settle_speed << " m/s)";
        run.notes.push_back(note.str());
        return true;
      }
      return false;
    }
    case Stage::sinter:
      return elapsed >= c.sinter_time - half_step;
    case Stage::cool: {
      const double fraction = c.cool_time > 0.0 ? std::min(1.0, elapsed / c.cool_time) : 1.0;
      bed.set_temperature(c.sinter_temperature + fraction * (c.end_temperature - c.sinter_temperature));
      return elapsed >= c.cool_time - half_step;
    }
    case Stage::indent: {
      const double depth = run.touch_height - bed.indenter_centre().z();
      const auto rows_every = static_cast<std::uint64_t>(
          std::max(1.0, std::round(c.indent_depth / (c.indent_speed * bed.time_step()) / 1000.0)));
      if (bed.steps() % rows_every == 0) {
        run.indentation.columns[0].values.push_back(bed.time());
        run.indentation.columns[1].values.push_back(depth);
        run.indentation.columns[2].values.push_back(bed.indenter_force().z());
      }
      if (!run.retracting && depth >= c.indent_depth) {
        run.retracting = true;
        bed.set_indenter_velocity(Vec3<double>(0.0, 0.0, c.indent_speed));
      }
      return run.retracting && depth <= -0.05 * c.min_radius;
    }
  }
  return true;
}

// Writes the restart file output/restart_STEP.bin, then removes the previous checkpoint of this
// run (only ever a file it wrote itself). A run continued from a restart that has not moved yet
// (steps == start_steps) is the state of that file: it is not written again, so the input of the
// run is never overwritten.
void save_checkpoint(BedRun& run, const BedRunOptions& options, std::size_t start_steps,
                     std::filesystem::path& previous_checkpoint) {
  std::ostringstream name;
  name << "restart_" << std::setw(9) << std::setfill('0') << run.bed.steps() << ".bin";
  run.last_restart = options.output / name.str();
  std::error_code ignored;
  if (start_steps > 0 && run.bed.steps() == start_steps &&
      std::filesystem::exists(run.last_restart, ignored))
    return;
  write_restart(run.last_restart, run);
  if (!previous_checkpoint.empty() && previous_checkpoint != run.last_restart)
    std::filesystem::remove(previous_checkpoint, ignored);
  previous_checkpoint = run.last_restart;
}

}  // namespace

BedRunStatus run_bed(BedRun& run, const BedRunOptions& options) {
  using Clock = std::chrono::steady_clock;
  std::filesystem::create_directories(options.output);
  auto last_report = Clock::now();
  auto last_checkpoint = last_report;
  std::filesystem::path previous_checkpoint;
  const std::size_t start_steps = run.bed.steps();
  std::size_t steps_at_report = run.bed.steps();
  while (!run.finished()) {
    const Stage stage = run.stages[run.current];
    if (!run.stage_started) begin_stage(run, stage);
    const BedConfig& c = run.bed.config();
    bool done = false;
    while (!done) {
      if (options.stop && *options.stop) {
        save_checkpoint(run, options, start_steps, previous_checkpoint);
        return BedRunStatus::interrupted;
      }
      if (options.checkpoint_interval > 0.0 && run.bed.steps() % 256 == 0 &&
          run.bed.steps() != start_steps) {
        const auto now = Clock::now();
        if (std::chrono::duration<double>(now - last_checkpoint).count() >=
            options.checkpoint_interval) {
          save_checkpoint(run, options, start_steps, previous_checkpoint);
          last_checkpoint = now;
        }
      }
      if (run.bed.time() >= run.next_output_time) {
        record_row(run);
        run.next_output_time += c.output_interval;
      }
      if (c.vtk_interval > 0.0 && run.bed.time() >= run.next_snapshot_time) {
        snapshot(run, options);
        run.next_snapshot_time += c.vtk_interval;
      }
      done = advance(run, stage);
      if (options.progress && run.bed.steps() % 64 == 0) {
        const auto now = Clock::now();
        const double seconds = std::chrono::duration<double>(now - last_report).count();
        if (seconds >= 0.25) {
          BedProgress progress;
          progress.stage = kStageNames[static_cast<int>(stage)];
          progress.stage_time = run.bed.time() - run.stage_start_time;
          progress.stage_duration = stage_duration(run, stage);
          progress.steps_per_second = static_cast<double>(run.bed.steps() - steps_at_report) / seconds;
          progress.bed_time = run.bed.time();
          progress.time_step = run.bed.time_step();
          options.progress(progress);
          last_report = now;
          steps_at_report = run.bed.steps();
        }
      }
    }
    record_row(run);
    run.next_output_time = run.bed.time() + c.output_interval;
    if (c.vtk_interval == 0.0) snapshot(run, options);
    run.bed.remove_indenter();
    ++run.current;
    run.stage_started = false;
  }
  save_checkpoint(run, options, start_steps, previous_checkpoint);
  return BedRunStatus::finished;
}

void write_vtu(const std::filesystem::path& path, const Bed& bed) {
  const auto& P = bed.particles();
  const std::size_t n = P.size();
  const std::vector<int> contacts = bed.contacts_per_particle();
  std::ostringstream out;
  out << std::setprecision(9);
  out << "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" "
         "byte_order=\"LittleEndian\">\n<UnstructuredGrid>\n<Piece NumberOfPoints=\""
      << n << "\" NumberOfCells=\"" << n << "\">\n";
  out << "<Points>\n<DataArray type=\"Float64\" Name=\"position_m\" NumberOfComponents=\"3\" "
         "format=\"ascii\">\n";
  for (const auto& x : P.position) out << x.x() << ' ' << x.y() << ' ' << x.z() << '\n';
  out << "</DataArray>\n</Points>\n<Cells>\n<DataArray type=\"Int64\" Name=\"connectivity\" "
         "format=\"ascii\">\n";
  for (std::size_t p = 0; p < n; ++p) out << p << '\n';
  out << "</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
  for (std::size_t p = 0; p < n; ++p) out << p + 1 << '\n';
  out << "</DataArray>\n<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n";
  for (std::size_t p = 0; p < n; ++p) out << "1\n";  // VTK_VERTEX
  out << "</DataArray>\n</Cells>\n<PointData Scalars=\"radius_m\" Vectors=\"velocity_m_per_s\">\n";
  out << "<DataArray type=\"Float64\" Name=\"radius_m\" format=\"ascii\">\n";
  for (double r : P.radius) out << r << '\n';
  out << "</DataArray>\n<DataArray type=\"Float64\" Name=\"velocity_m_per_s\" "
         "NumberOfComponents=\"3\" format=\"ascii\">\n";
  for (const auto& v : P.velocity) out << v.x() << ' ' << v.y() << ' ' << v.z() << '\n';
  out << "</DataArray>\n<DataArray type=\"Float64\" Name=\"spin_rad_per_s\" "
         "NumberOfComponents=\"3\" format=\"ascii\">\n";
  for (const auto& w : P.spin) out << w.x() << ' ' << w.y() << ' ' << w.z() << '\n';
  out << "</DataArray>\n<DataArray type=\"Int32\" Name=\"contacts\" format=\"ascii\">\n";
  for (int c : contacts) out << c << '\n';
  out << "</DataArray>\n</PointData>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n";
  write_file_atomically(path, out.str());
}

void write_pvd(const std::filesystem::path& path, const std::vector<double>& times) {
  std::ostringstream out;
  out << std::setprecision(12);
  out << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n<Collection>\n";
  for (std::size_t s = 0; s < times.size(); ++s)
    out << "<DataSet timestep=\"" << times[s] << "\" file=\"bed_" << std::setw(4)
        << std::setfill('0') << s << std::setfill(' ') << ".vtu\"/>\n";
  out << "</Collection>\n</VTKFile>\n";
  write_file_atomically(path, out.str());
}

// ---- restart files ----------------------------------------------------------------------------

namespace {
// 2: box side saved; 3: per pair the virial instead of the loads, no base-wall loads; 4: as 3,
// with a checksum of everything before it as the last 8 bytes. Format 3 is still read.
constexpr char kMagic[8] = {'C', 'C', 'B', 'E', 'D', 'R', 'S', '4'};
constexpr char kMagicWithoutChecksum[8] = {'C', 'C', 'B', 'E', 'D', 'R', 'S', '3'};

// FNV-1a, 64 bit (Fowler, Noll & Vo): a damaged byte anywhere changes it, so a corrupted file
// is refused instead of continuing the run with a changed number.
std::uint64_t checksum_of(const char* begin, const char* end) {
  std::uint64_t hash = 14695981039346656037ull;
  for (const char* c = begin; c != end; ++c) {
    hash ^= static_cast<unsigned char>(*c);
    hash *= 1099511628211ull;
  }
  return hash;
}
}  // namespace

void write_restart(const std::filesystem::path& path, const BedRun& run) {
  std::vector<char> out(kMagic, kMagic + 8);
  put(out, parameter_set_to_json(run.bed.parameters()));
  put(out, run.bed.config());
  put(out, static_cast<std::uint64_t>(run.stages.size()));
  for (Stage s : run.stages) put(out, s);
  put(out, static_cast<std::uint64_t>(run.current));
  put(out, run.stage_started);
  put(out, run.stage_start_time);
  put(out, run.next_output_time);
  put(out, run.next_snapshot_time);
  put_vector(out, run.snapshot_times);
  put(out, run.touch_height);
  put(out, run.retracting);
  put(out, static_cast<std::uint64_t>(run.notes.size()));
  for (const auto& note : run.notes) put(out, note);
  for (const Curve* curve : {&run.timeseries, &run.indentation})
    for (const auto& column : curve->columns) put_vector(out, column.values);
  run.bed.save_state(out);
  put(out, checksum_of(out.data(), out.data() + out.size()));
  write_file_atomically(path, std::string(out.begin(), out.end()));
}

BedRun read_restart(const std::filesystem::path& path) {
  std::ifstream file(path, std::ios::binary);
  if (!file) throw InputError(path.string() + ": cannot read the restart file");
  const std::string bytes((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
  Reader in{bytes.data(), bytes.data(), bytes.data() + bytes.size()};
  if (bytes.size() >= 8 && bytes.compare(0, 8, "CCBEDRS2") == 0)
    throw InputError(path.string() + ": a bed restart file of an earlier contactcal (format "
                     "CCBEDRS2; this one reads CCBEDRS3 and CCBEDRS4): run its stages again from "
                     "the start");
  const bool checksummed = bytes.size() >= 8 && std::memcmp(in.cursor, kMagic, 8) == 0;
  if (!checksummed && (bytes.size() < 8 || std::memcmp(in.cursor, kMagicWithoutChecksum, 8) != 0))
    throw InputError(path.string() + ": not a contactcal bed restart file: expected the header "
                     "CCBEDRS4, found \"" + bytes.substr(0, std::min<std::size_t>(8, bytes.size())) + "\"");
  if (checksummed) {
    constexpr std::size_t kChecksumBytes = sizeof(std::uint64_t);
    if (bytes.size() < 8 + kChecksumBytes)
      throw InputError(path.string() + ": restart file is truncated at byte " +
                       std::to_string(bytes.size()) + ": expected the 8-byte header and an 8-byte "
                       "checksum, found " + std::to_string(bytes.size()) + " bytes in all");
    in.end -= kChecksumBytes;
    std::uint64_t stored = 0;
    std::memcpy(&stored, in.end, kChecksumBytes);
    if (stored != checksum_of(in.begin, in.end))
      throw InputError(path.string() + ": restart file is damaged (its checksum does not match "
                       "its " + std::to_string(bytes.size()) + " bytes; truncated or overwritten): "
                       "continue from another restart file of the run if there is one, or run "
                       "its stages again");
  }
  in.cursor += 8;
  try {
    std::string parameters_json;
    get(in, parameters_json);
    BedConfig config;
    get(in, config);
    std::uint64_t count = 0;
    get(in, count);
    if (count > 64) throw InputError("restart file is inconsistent (stage count)");
    std::vector<Stage> stages(count);
    for (auto& s : stages) {
      get(in, s);
      if (static_cast<std::size_t>(s) >= kStageNames.size())
        throw InputError("restart file is inconsistent (unknown stage)");
    }
    BedRun run(build_parameter_set(parse_parameter_json(parameters_json, path.string())), config,
               stages);
    get(in, count);
    run.current = count;
    get(in, run.stage_started);
    get(in, run.stage_start_time);
    get(in, run.next_output_time);
    get(in, run.next_snapshot_time);
    get_vector(in, run.snapshot_times);
    get(in, run.touch_height);
    get(in, run.retracting);
    get(in, count);
    if (count > 1000) throw InputError("restart file is inconsistent (note count)");
    run.notes.resize(count);
    for (auto& note : run.notes) get(in, note);
    for (Curve* curve : {&run.timeseries, &run.indentation})
      for (auto& column : curve->columns) get_vector(in, column.values);
    run.bed.load_state(in);
    if (in.cursor != in.end)
      throw InputError("restart file has " + std::to_string(in.end - in.cursor) +
                       " bytes after the end of the state");
    return run;
  } catch (const InputError& e) {
    throw InputError(path.string() + ": " + e.what());
  }
}

}  // namespace contactcal::dem
