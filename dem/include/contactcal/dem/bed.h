// The bed: a compact many-particle DEM of a particle layer on a base wall, periodic in x and y,
// with an optional spherical indenter (chapter, "Simulation Setup"). Every contact - particle
// pair, particle-wall, particle-indenter - is evaluated by ContactModel::evaluate of contact/, the
// same code the two-body integrator and the fits call.
//
//   Bed bed(parameters, config);     // empty bed, models resolved, time step from t_c
//   bed.insert_random(rng_seed);     // random non-overlapping particles
//   while (...) bed.step();          // velocity Verlet with rotations
//
// Design: particles are a struct of arrays. Pairs come from a cell list into a Verlet list (skin)
// sorted by (i, j); a rebuild merges the old sorted list into the new one, so the history of a
// pair survives rebuilds. Forces are computed per pair (in parallel), then gathered per particle
// in the fixed pair order, so a run gives the same numbers for any thread count.
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <string_view>
#include <utility>
#include <vector>

#include "contactcal/contact/contact_model.h"
#include "contactcal/contact/parameter_set.h"

namespace contactcal::dem {

namespace binary_io {
struct Reader;
}

// Settings of a bed run (`calibrate bed --set bed.NAME=VALUE`), SI units.
struct BedConfig {
  using Scalar = double;
  static constexpr std::string_view model_name = "bed";
  double particles = 2178;          // [1]
  double reference_box = 60e-6;     // [m] box side for 2178 particles (the chapter's)
  double min_radius = 1.35e-6;      // [m]
  double max_radius = 1.65e-6;      // [m]
  double mass_scale = 1e11;         // [1] inertia scaling; gravity scaled by its inverse
  double steps_per_collision = 50;  // [1] dt = t_c / this
  double gravity = 9.81;            // [m/s^2] physical; the bed applies gravity / mass_scale
  // deposit
  double deposit_acceleration = 1e-4;  // [m/s^2] settling acceleration of the deposit stage
  double background_damping = 20;      // [1/s] drag of the deposit stage only
  double settle_speed = 5e-8;          // [m/s] rms speed below which the layer is settled
  double deposit_time_limit = 30;      // [s]
  // sinter
  double sinter_temperature = 383.15;  // [K]
  double sinter_time = 180;            // [s]
  // [s] sinter and cool: relaxation time of the lateral stress, by letting the periodic box
  // follow the layer; 0 keeps the box fixed (the chapter's setup: constrained sintering)
  double lateral_relaxation = 0;
  // cool
  double end_temperature = 293.15;  // [K]
  double cool_time = 1;             // [s]
  // indent
  double indenter_radius = 63.5e-6;  // [m] the chapter's ruby sphere, d = 127 um
  double indent_speed = 2e-6;        // [m/s]
  double indent_depth = 3e-6;        // [m]
  // output
  double output_interval = 0.05;  // [s] between time-series rows
  double vtk_interval = 0;        // [s] between VTK snapshots; 0: one at the end of each stage
  double seed = 1;                // [1] random insertion
  double threads = 0;             // [1] OpenMP threads; 0: all

  template <class Self, class V>
  static void visit(Self& self, V&& visitor) {
    visitor(ParameterInfo{"particles", "1", "number of particles", 2178, kPositive}, self.particles);
    visitor(ParameterInfo{"reference_box", "m",
                          "box side for 2178 particles; other counts scale it by sqrt(N/2178), "
                          "keeping the thickness",
                          60e-6, kPositive},
            self.reference_box);
    visitor(ParameterInfo{"min_radius", "m", "smallest particle radius (uniform distribution)",
                          1.35e-6, kPositive},
            self.min_radius);
    visitor(ParameterInfo{"max_radius", "m", "largest particle radius", 1.65e-6, kPositive},
            self.max_radius);
    visitor(ParameterInfo{"mass_scale", "1",
                          "factor on the particle masses (inertia only: gravity is divided by it, "
                          "so weights stay physical)",
                          1e11, kPositive},
            self.mass_scale);
    visitor(ParameterInfo{"steps_per_collision", "1", "time step = collision time / this", 50,
                          kPositive},
            self.steps_per_collision);
    visitor(ParameterInfo{"gravity", "m/s^2", "gravitational acceleration (applied as "
                                              "gravity / mass_scale)",
                          9.81, kNonNegative},
            self.gravity);
    visitor(ParameterInfo{"deposit_acceleration", "m/s^2",
                          "settling acceleration of the deposit stage (adhesion off)", 1e-4,
                          kPositive},
            self.deposit_acceleration);
    visitor(ParameterInfo{"background_damping", "1/s",
                          "drag rate of the deposit stage only (force -m rate v, no drag on spin)", 20,
                          kNonNegative},
            self.background_damping);
    visitor(ParameterInfo{"settle_speed", "m/s",
                          "the deposit ends when sqrt(2 E_kin / M), translation and rotation, falls below this", 5e-8,
                          kPositive},
            self.settle_speed);
    visitor(ParameterInfo{"deposit_time_limit", "s", "longest deposit stage", 30, kPositive},
            self.deposit_time_limit);
    visitor(ParameterInfo{"sinter_temperature", "K", "temperature of the sinter stage", 383.15,
                          kPositive},
            self.sinter_temperature);
    visitor(ParameterInfo{"sinter_time", "s", "duration of the sinter stage", 180, kNonNegative},
            self.sinter_time);
    visitor(ParameterInfo{"lateral_relaxation", "s",
                          "sinter and cool: relaxation time of the lateral stress (the periodic "
                          "box follows the layer; 0: fixed box, constrained sintering)",
                          0, kNonNegative},
            self.lateral_relaxation);
    visitor(ParameterInfo{"end_temperature", "K", "temperature at the end of the cool stage",
                          293.15, kPositive},
            self.end_temperature);
    visitor(ParameterInfo{"cool_time", "s", "duration of the cool stage (sinter off)", 1,
                          kNonNegative},
            self.cool_time);
    visitor(ParameterInfo{"indenter_radius", "m", "radius of the spherical indenter", 63.5e-6,
                          kPositive},
            self.indenter_radius);
    visitor(ParameterInfo{"indent_speed", "m/s", "indenter speed, in and out", 2e-6, kPositive},
            self.indent_speed);
    visitor(ParameterInfo{"indent_depth", "m", "depth below first contact at which it turns",
                          3e-6, kPositive},
            self.indent_depth);
    visitor(ParameterInfo{"output_interval", "s", "simulated time between time-series rows",
                          0.05, kPositive},
            self.output_interval);
    visitor(ParameterInfo{"vtk_interval", "s",
                          "simulated time between VTK snapshots (0: one at the end of each stage)",
                          0, kNonNegative},
            self.vtk_interval);
    visitor(ParameterInfo{"seed", "1", "seed of the random insertion", 1, kNonNegative}, self.seed);
    visitor(ParameterInfo{"threads", "1", "OpenMP threads (0: all cores)", 0, kNonNegative},
            self.threads);
  }

  std::size_t particle_count() const { return static_cast<std::size_t>(particles); }
  // Box side [m]: the reference box scaled at the same thickness.
  double box_side() const;
  void check() const;  // throws InputError naming the setting
};

enum class Stage : std::uint8_t { deposit, sinter, cool, indent };
inline constexpr std::array<std::string_view, 4> kStageNames{"deposit", "sinter", "cool", "indent"};

// Which parts of the contact law act in a stage: the deposit packs without adhesion (the layer
// must pack densely, as the chapter's ~0.57 solid fraction at 5 diameters needs); only the sinter
// stage moves the plastic overlap by Eq. 13.
struct StagePhysics {
  bool adhesion = true;
  bool sinter = false;
  double gravity = 0.0;             // [m/s^2] acceleration along -z
  double background_damping = 0.0;  // [1/s]
  double temperature = 293.15;      // [K]
  double lateral_relaxation = 0.0;  // [s] 0: fixed periodic box (BedConfig::lateral_relaxation)
};

// Particles as a struct of arrays (SI units; masses already scaled).
struct Particles {
  std::vector<Vec3<double>> position, velocity, spin, force, torque;
  // Scratch of the step: end-of-step predictions (for dashpots) and half-step values (springs).
  std::vector<Vec3<double>> predicted_velocity, predicted_spin;
  std::vector<double> radius, mass, inverse_mass, inverse_inertia;
  // Insertion index: the bed renumbers particles in cell order at every pair-list rebuild.
  std::vector<std::uint32_t> id;
  std::size_t size() const { return radius.size(); }
  void add(const Vec3<double>& centre, double r, double m);
};

// The pairs' contact histories in two arrays: the part every law reads and writes (the sliding
// spring and the flags, 32 bytes) apart from the rest (112 bytes), so that the linear law's pair
// loop streams 32 of the ContactState's 144 bytes per pair where the bed is larger than the
// caches. The packed pair loop gathers from both (gather_states, packed_law.h); the
// one-contact loop, the rebuild, the statistics and the restart file see whole ContactStates.
struct PairHistory {
  struct Sliding {
    Vec3<double> sliding_spring = Vec3<double>::Zero();
    bool virgin_tangential_loading = true;
    bool sliding_yielded = false;
    bool in_contact = false;
  };
  // In ContactState's order: gather_states reads two doubles past max_overlap and one past each
  // vector (the Mindlin-Deresiewicz forces, the last, are never gathered: no packed form).
  struct Rest {
    double plastic_overlap = 0.0;
    double max_overlap = 0.0;
    Vec3<double> rolling_spring = Vec3<double>::Zero();
    Vec3<double> torsion_spring = Vec3<double>::Zero();
    Vec3<double> tangential_force = Vec3<double>::Zero();
    Vec3<double> reversal_force = Vec3<double>::Zero();
  };
  std::vector<Sliding> sliding;
  std::vector<Rest> rest;

  std::size_t size() const { return sliding.size(); }
  void resize(std::size_t n) {
    sliding.resize(n);
    rest.resize(n);
  }
  ContactState<double> get(std::size_t k) const {
    ContactState<double> s;
    const Sliding& a = sliding[k];
    const Rest& b = rest[k];
    s.plastic_overlap = b.plastic_overlap;
    s.max_overlap = b.max_overlap;
    s.sliding_spring = a.sliding_spring;
    s.rolling_spring = b.rolling_spring;
    s.torsion_spring = b.torsion_spring;
    s.tangential_force = b.tangential_force;
    s.reversal_force = b.reversal_force;
    s.virgin_tangential_loading = a.virgin_tangential_loading;
    s.sliding_yielded = a.sliding_yielded;
    s.in_contact = a.in_contact;
    return s;
  }
  void set(std::size_t k, const ContactState<double>& s) {
    sliding[k] = {s.sliding_spring, s.virgin_tangential_loading, s.sliding_yielded, s.in_contact};
    rest[k] = {s.plastic_overlap, s.max_overlap,      s.rolling_spring,
               s.torsion_spring,  s.tangential_force, s.reversal_force};
  }
  // History k of `from` as history k_here of this one.
  void copy(std::size_t k_here, const PairHistory& from, std::size_t k) {
    sliding[k_here] = from.sliding[k];
    rest[k_here] = from.rest[k];
  }
};
static_assert(sizeof(PairHistory::Sliding) == 4 * sizeof(double) &&
                  sizeof(PairHistory::Rest) == 14 * sizeof(double),
              "PairHistory: 32 + 112 bytes, no padding inside the records gather_states reads");
// get and set copy ContactState field by field: a field added there must be added here too.
static_assert(sizeof(PairHistory::Sliding) + sizeof(PairHistory::Rest) ==
                  sizeof(ContactState<double>),
              "ContactState has a field PairHistory does not keep (get, set)");

// j's periodic image relative to position[j]: (dx L, dy L, 0) for dx, dy in {-1, 0, 1} and the
// box side L, as one code (dx + 1) + 3 (dy + 1): one byte a pair where the vector took 24, read
// for every pair of every step (on the 139392 bed 70 bytes a particle-step).
struct ImageShifts {
  static constexpr std::uint8_t kCodes = 9;
  static constexpr std::uint8_t kNoShift = 4;  // the code of (0, 0, 0): dx = dy = 0
  std::array<Vec3<double>, kCodes> shift;
  explicit ImageShifts(double box);
  // The code of a shift that is one of the nine (component by component equal), else kCodes.
  static std::uint8_t code_of(const Vec3<double>& shift, double box);
};

// The pair list, in the order of (min(i, j), max(i, j)), except that a pair across the periodic
// boundary in y is ordered as (max(i, j), min(i, j)) (Bed::rebuild_pairs); j's image is at
// position[j] + ImageShifts(box).shift[image]. A pair keeps its orientation across rebuilds: its
// history is written from i's side.
struct PairList {
  std::vector<std::uint32_t> i, j;
  std::vector<std::uint8_t> image;  // ImageShifts code
  PairHistory state;
  // The force loop adds a pair's force and torques to its particles' totals directly, in pair
  // order, where one thread evaluates all of a particle's pairs. A particle whose pairs two
  // threads share gets its sides stored here instead (side 0 on i, side 1 on j; force on j =
  // -force on i), in the order of `entries` (load[first_entry[p]] .. load[first_entry[p + 1] -
  // 1]), and summed after the loop in that order: the same sums in the same order either way.
  // A side is valid only in the step that wrote it, for a pair engaged after that step.
  struct Load {
    Vec3<double> force, torque;
  };
  std::vector<Load> load;
  std::vector<std::uint32_t> slot;  // side 2 k + s of pair k -> its place in entries and load
  // The first and the last pair of each particle (from `entries`); first > last: no pair.
  struct Span {
    std::uint32_t first, last;
  };
  std::vector<Span> span;
  // Per pair, f_i . l_ij over x and y of its last evaluation [N m] (l_ij: branch from j's image
  // to i; 0 out of contact), for Bed::lateral_stress.
  std::vector<double> virial;
  // state.sliding[k].in_contact, kept apart (one byte a pair) so that the force loop skips the pairs of
  // the skin that do not touch without reading their history: their forces are zero (an
  // evaluation out of range gives zero), and so is their virial. Derived from the states after a
  // rebuild or a restart.
  std::vector<std::uint8_t> engaged;
  // Per particle, the pairs it belongs to in pair order: entry = 2 * pair + (1 if it is j).
  std::vector<std::uint32_t> first_entry, entries;
  // Per particle, the thread share that holds all its pairs for the share boundaries
  // `owner_bounds` (share t: pairs owner_bounds[t] .. owner_bounds[t + 1] - 1), kSharedByTwo if
  // two shares hold some, kNoPairs if it has none. One load where the span test against the
  // boundaries took four and two compares for each side of each pair (callgrind, 2178 bed on two
  // threads: 25 instructions a pair against 6 on one thread, and 20 a particle in the drift).
  using Owner = std::uint16_t;
  static constexpr Owner kSharedByTwo = 0xffff, kNoPairs = 0xfffe;
  std::vector<Owner> owner;
  std::vector<std::size_t> owner_bounds;  // empty: `owner` not computed for this list
  std::size_t size() const { return i.size(); }
  // Fills `slot` and `span` from `entries`; false if entries and first_entry do not list each
  // side of each pair exactly once, in pair order per particle (a damaged restart file).
  bool index_slots();
  // Empties every vector, keeping its capacity.
  void clear();
  // Room in every per-pair vector for at least `pairs` pairs.
  void reserve(std::size_t pairs);
  // Brings `owner` to the boundaries `bounds` (ascending, from 0 to size(), at most kNoPairs
  // shares): only the particles of the pairs a boundary moved over, unless the list or the
  // number of shares changed.
  void update_owners(const std::vector<std::size_t>& bounds);
};

// A particle's contacts with the indenter: one history per particle, and the force and torque
// of the last evaluation (the indentation load is their sum).
struct BodyContacts {
  std::vector<ContactState<double>> state;
  std::vector<Vec3<double>> force, torque;  // on the particle, last evaluation
};

struct BodyLoads;  // bed.cpp

class Bed {
 public:
  Bed(const ParameterSet& parameters, const BedConfig& config);

  // Random, non-overlapping insertion of config.particles particles with uniform radii, at a
  // solid fraction of about 0.2 above the base wall; zero velocities.
  void insert_random();
  // Adds one particle (tests, tiling); its mass is scaled by mass_scale.
  void add_particle(const Vec3<double>& centre, double radius);
  // Sets the velocity [m/s] and angular velocity [rad/s] of particle p (tests, prepared states).
  void set_motion(std::size_t p, const Vec3<double>& velocity, const Vec3<double>& spin);

  void set_physics(const StagePhysics& physics);
  // Only the temperature changes (the cool stage's ramp): forces stay valid.
  void set_temperature(double temperature) { physics_.temperature = temperature; }
  const StagePhysics& physics() const { return physics_; }
  void set_walls(bool base_wall) { base_wall_ = base_wall; }
  // How the pair loop evaluates the contacts: kPackLanes at a time (contact/pack.h), where the
  // build has that loop (AVX2, see CMakeLists.txt), or one at a time. The two give the same bits
  // (tests/bed_test.cpp), but which is faster depends on the law and the processor (session 12's
  // VM ran the linear law about 11% slower in packs, session 15's 10% faster, and the chapter's
  // bed law 3% slower and 15% faster; docs/performance.md), so `timed`, the default, runs both on
  // the first steps of each law (set_physics) and keeps the faster.
  enum class PairLoop { timed, one_contact, packed };
  void set_pair_loop(PairLoop loop) { pair_loop_ = loop; }
  static bool has_packed_pair_loop();
  // Whether the last step's pair loop took packs, and whether the loop is chosen for good (not
  // still being timed).
  bool pairs_in_packs() const { return pairs_in_packs_; }
  bool pair_loop_chosen() const {
    return pair_loop_ != PairLoop::timed || !law_has_packed_form_ || pair_loop_trial_.decided;
  }

  // The indenter: a rigid sphere under displacement control (centre, velocity).
  void set_indenter(double radius, const Vec3<double>& centre);
  void remove_indenter() { indenter_ = false; }
  void set_indenter_velocity(const Vec3<double>& velocity) { indenter_velocity_ = velocity; }
  const Vec3<double>& indenter_centre() const { return indenter_centre_; }
  // Force of the particles on the indenter [N] (z component: the indentation load, > 0 pushing up).
  Vec3<double> indenter_force() const;

  void step();

  // Observables.
  double time() const { return time_; }
  double time_step() const { return dt_; }
  double collision_time() const { return collision_time_; }
  double kinetic_energy() const;           // translational + rotational [J], scaled masses
  Vec3<double> momentum() const;           // [kg m/s]
  double largest_overlap_ratio() const;    // max over contacts of overlap / smaller radius [1]
  struct NeckStatistics {
    double mean = 0.0, spread = 0.0;   // neck radius x = sqrt(r_bar delta) [m], over pair contacts
    double plastic_fraction = 0.0;     // mean delta_p / delta_* [1] (0 without a plastic law)
    double capped_fraction = 0.0;      // share of contacts with delta_p at delta_* [1]
    std::size_t contacts = 0;
    // Mean neck radius over the contacts present at mark_neck_reference() that still touch [m]
    // (NaN before a mark): contacts as old as the stage, like the single-contact protocol's.
    double mean_of_reference = std::numeric_limits<double>::quiet_NaN();
  };
  NeckStatistics neck_statistics() const;
  // Remembers the pair contacts in contact now (by insertion ids), for mean_of_reference.
  void mark_neck_reference();
  double coordination_number() const;  // 2 * (pair contacts) / N [1]
  std::vector<int> contacts_per_particle() const;  // particle-particle contacts (overlap > 0)
  // Geometry of pair k and of particle p with the base wall, as the contact law sees them.
  ContactGeometry<double> pair_geometry(std::size_t k) const;
  ContactGeometry<double> wall_geometry(std::size_t p) const;
  // Twice the mean centre height [m]: the thickness of a uniform layer.
  double layer_thickness() const;
  // Mean lateral stress of the pair contacts, (sigma_xx + sigma_yy) / 2 = sum f_i . l_ij (x and y
  // parts) / (2 V), V = box^2 x layer thickness [Pa]; > 0 compressive, < 0 tensile.
  double lateral_stress() const;
  // Highest point at which a sphere of `radius` centred above (x, y) first touches a particle.
  double first_touch_height(double x, double y, double radius) const;
  double box_side() const { return box_; }
  double skin() const { return skin_; }  // [m] Verlet skin of the pair list
  // [m] The largest gap between two surfaces at which the list holds their pair: the pair law's
  // interaction range plus the skin.
  double list_margin() const { return cutoff_margin_ + skin_; }

  // The particles at the end of the last step (close_step).
  const Particles& particles() const {
    close_step();
    return particles_;
  }
  const PairList& pairs() const { return pairs_; }
  // The positions [m] the pair list was built from, wrapped into the box (index as the particles).
  const std::vector<Vec3<double>>& built_at() const { return built_at_; }
  const ParameterSet& parameters() const { return parameters_; }
  const BedConfig& config() const { return config_; }
  // The setting the sinter and cool stages read for the box (BedConfig::lateral_relaxation):
  // one deposited bed can then be sintered both in a fixed box and in one that follows it [s].
  void set_lateral_relaxation(double seconds);
  std::size_t rebuilds() const { return rebuilds_; }
  std::size_t steps() const { return steps_; }
  int threads() const { return threads_; }

  // The whole dynamic state, for restart files (binary, platform-native doubles).
  void save_state(std::vector<char>& out) const;
  void load_state(binary_io::Reader& in);

 private:
  void rebuild_pairs();
  bool pairs_valid() const;
  void relax_lateral_stress();
  std::uint64_t id_key(std::size_t pair) const;  // (smaller id, larger id) of a pair
  // Forces at the current positions; rebuilds the pair list unless it is up to date, packs the
  // pair loop's particle records unless the caller did (pack_hot) and starts the particles'
  // totals from gravity, drag and the bodies unless the caller did (totals_started, with the
  // histories of the bodies advanced by history_dt). Leaves the step open (close_step), with
  // the closing half kick v += half_kick F / m, omega += half_kick M / I to come if half_kick > 0
  // [s].
  void compute_forces(double history_dt, bool pairs_up_to_date, bool hot_packed,
                      bool totals_started, double half_kick = 0.0);
  // A step ends open (step_open_): velocity Verlet's closing half kick, and the sums of the sides
  // stored for the particles whose pairs two threads shared, are left to the next step's drift,
  // which reads the same forces and velocities anyway (one pass over the particles a step instead
  // of two; the same operations in the same order, so the same bits). Whatever reads or changes
  // the particles closes the step first; close_step throws as step() would on a non-finite
  // velocity. Const and on mutable members: closing the step changes nothing one can observe.
  void close_step() const;
  // The particle pair k of pairs_ is listed under (rebuild_pairs' key_of, here from the pair's
  // image code); the particle count for k >= pairs_.size().
  std::size_t listed_under(std::size_t k) const;
  // The drift writes the half-step velocities and spins and its predictions (the dashpots'
  // end-of-step velocities) to the pair loop's records only, not to particles_, and the next
  // drift reads the velocities and spins back from the records: 144 bytes a particle-step less
  // to and from memory. This copies them into particles_, for whatever reads the particles and
  // for the rebuild, which packs the records again from particles_ (close_step and rebuild_pairs
  // call it); the drift after it reads particles_, which the caller may have changed.
  void records_to_arrays() const;
  // Where the totals of each particle start (gravity, drag, base wall, indenter), for a step of
  // history_dt [s].
  BodyLoads body_loads_for(double history_dt);
  void balance_pair_shares();
  void adjust_pair_shares();
  void pack_hot(std::size_t p);
  Vec3<double> periodic_offset(const Vec3<double>& from, const Vec3<double>& to) const;

  ParameterSet parameters_;
  BedConfig config_;
  ContactModel<double> pair_model_, wall_model_;  // as resolved
  ContactModel<double> pair_law_, wall_law_;      // with the stage's adhesion/sinter choices
  StagePhysics physics_;
  double box_ = 0.0;
  double dt_ = 0.0, collision_time_ = 0.0, time_ = 0.0;
  double cutoff_margin_ = 0.0;  // interaction range of the pair law [m]
  double skin_ = 0.0;
  bool base_wall_ = true;
  PairLoop pair_loop_ = PairLoop::timed;
  // The timed choice (PairLoop::timed): blocks of kSteps steps, one contact at a time in even
  // blocks and in packs in odd ones; the fastest step of each loop decides after kBlocks blocks.
  // Short blocks, so that both loops see the same phases of a shared machine.
  struct PairLoopTrial {
    static constexpr int kSteps = 4, kBlocks = 16;
    int block = 0, step = 0;
    double fastest[2] = {kInfinity, kInfinity};  // [s] one contact at a time, in packs
    bool decided = false, packs = false;
  };
  PairLoopTrial pair_loop_trial_;
  bool law_has_packed_form_ = false;  // the pair law's (set_physics)
  bool pairs_in_packs_ = false;
  bool pair_loop_takes_packs() const;
  bool forces_ready_ = false;
  mutable bool step_open_ = false;
  mutable bool arrays_behind_records_ = false;  // records_to_arrays
  double open_half_kick_ = 0.0;  // [s] the half kick left open (0: only the sums)
  // The pair loop's share boundaries of the open step (open_pair_bounds_[t] .. [t + 1]).
  std::vector<std::size_t> open_pair_bounds_;
  // The drift's particles per thread, drift_split_[t] .. drift_split_[t + 1] (step()).
  std::vector<std::size_t> drift_split_;
  int threads_ = 1;
  std::size_t rebuilds_ = 0, steps_ = 0;

  mutable Particles particles_;  // mutable for close_step
  // A per-step copy of what the pair loop reads of each particle (see pack_hot).
  struct HotBody {
    Vec3<double> position, predicted_velocity, predicted_spin, velocity, spin;
    double radius, mass;
  };
  // No padding: the packed pair loop loads four doubles from each vector (the fourth unused
  // but after the spin, where it is the radius; BodyPacks in bed.cpp).
  static_assert(sizeof(HotBody) == 17 * sizeof(double));
  std::vector<HotBody> hot_;
  PairList pairs_;
  PairList spare_pairs_;  // the list before last, emptied: rebuild_pairs builds in its vectors
  // rebuild_pairs' neighbour search, one part of the particles per thread: the pairs (i, j) found.
  std::vector<std::pair<std::vector<std::uint32_t>, std::vector<std::uint32_t>>> found_pairs_;
  // The pair loop's thread shares, pair_share_[t] .. pair_share_[t + 1], for the list of rebuild
  // number pair_share_rebuild_ (balance_pair_shares).
  std::vector<std::size_t> pair_share_;
  std::size_t pair_share_rebuild_ = std::numeric_limits<std::size_t>::max();
  std::vector<double> pair_busy_;  // per thread: seconds to the end of its pairs, last step
  std::vector<Vec3<double>> built_at_;  // positions at the last rebuild
  std::vector<ContactState<double>> wall_states_;  // base wall: one history per particle
  // wall_states_[p].in_contact, one byte a particle: the drift reads it for every particle.
  std::vector<std::uint8_t> wall_engaged_;
  BodyContacts indenter_contacts_;
  std::vector<std::uint64_t> neck_reference_;  // sorted id keys (mark_neck_reference)
  bool indenter_ = false;
  double indenter_radius_ = 0.0;
  Vec3<double> indenter_centre_ = Vec3<double>::Zero();
  Vec3<double> indenter_velocity_ = Vec3<double>::Zero();
};

}  // namespace contactcal::dem
