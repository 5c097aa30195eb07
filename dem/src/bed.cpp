#include "contactcal/dem/bed.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <numbers>
#include <random>
#include <string>

#include <omp.h>

#include "contactcal/contact/error.h"
#if defined(CONTACTCAL_PACKED_PAIR_LOOP)
#include "contactcal/contact/packed_law.h"
#endif
#include "binary_io.h"
#include "stream_record.h"

namespace contactcal::dem {

namespace {
constexpr std::size_t kReferenceParticles = 2178;  // the chapter's bed

double sphere_volume(double r) { return 4.0 / 3.0 * std::numbers::pi * r * r * r; }

// Calls f(law) for the force loops: with the law compiled for its sub-models
// (ContactModel::with_fixed_slots), except in sanitizer builds (scripts/sanitize.sh), which take
// the run-time slots: the same evaluate_contact body, without the 16 compiled forms that made
// this file take GCC 6.5 minutes under ASan. tests/contact_model_test checks that the compiled
// forms give the run-time slots' result to the bit.
template <class F>
void with_loop_law(const ContactModel<double>& law, F&& f) {
#if defined(CONTACTCAL_SANITIZER_BUILD)
  law.with_run_time_slots(std::forward<F>(f));
#else
  law.with_fixed_slots(std::forward<F>(f));
#endif
}

// The first of thread t's items when `count` items are split into `threads` contiguous shares
// of (nearly) equal size; share_of(threads, threads, count) = count.
std::size_t share_of(int thread, int threads, std::size_t count) {
  return count * static_cast<std::size_t>(thread) / static_cast<std::size_t>(threads);
}

// The end of an open step (Bed::close_step) for one particle, as the drift and close_step do it:
// the sides stored for it summed onto its totals in entry order (which is pair order) where its
// pairs lay in two threads' shares, then velocity Verlet's closing half kick.
struct OpenStep {
  const PairList::Owner* owner;  // PairList::owner, for the shares of the open step
  const std::uint32_t* first_entry;
  const std::uint32_t* entries;
  const PairList::Load* loads;
  const std::uint8_t* engaged;
  int shares;
  double half_kick;  // [s] 0: the sums only
};

// Adds to `force` and `torque` the sides stored for particle p, if its pairs lay in two shares.
// A stored side counts if its pair is engaged: it was evaluated in that step (a pair out of
// contact contributes zero anyway). Returns whether it added any.
CONTACTCAL_INLINE bool add_stored_sides(const OpenStep& o, std::size_t p, Vec3<double>& force,
                                        Vec3<double>& torque) {
  if (o.shares < 2 || o.owner[p] != PairList::kSharedByTwo) return false;
  for (std::uint32_t e = o.first_entry[p]; e < o.first_entry[p + 1]; ++e) {
    if (!o.engaged[o.entries[e] / 2]) continue;
    force += o.loads[e].force;
    torque += o.loads[e].torque;
  }
  return true;
}

// v += h F / m and omega += h M / I with p's totals; whether the velocity is finite.
CONTACTCAL_INLINE bool closing_kick(const OpenStep& o, std::size_t p, const Vec3<double>& force,
                                    const Vec3<double>& torque, const double* inverse_mass,
                                    const double* inverse_inertia, Vec3<double>& velocity,
                                    Vec3<double>& spin) {
  velocity += (o.half_kick * inverse_mass[p]) * force;
  spin += (o.half_kick * inverse_inertia[p]) * torque;
  return std::isfinite(velocity.squaredNorm());
}

// The open step of `pairs` whose shares had the boundaries `bounds`: compute_forces brought the
// pairs' owners to them (PairList::update_owners) when it left the step open.
OpenStep open_step(const PairList& pairs, const std::vector<std::size_t>& bounds, double half_kick) {
  return {pairs.owner.data(),   pairs.first_entry.data(), pairs.entries.data(),
          pairs.load.data(),    pairs.engaged.data(),
          static_cast<int>(bounds.size()) - 1, half_kick};
}

std::string unstable_message(double time) {
  return "bed became unstable at t = " + detail::format_number(time) +
         " s: a particle has a non-finite velocity; raise steps_per_collision";
}

// The base wall: the plane z = 0 with outward normal +z.
ContactGeometry<double> base_wall_geometry(const Vec3<double>& centre, double radius, double mass) {
  return sphere_wall_geometry(centre, radius, mass, Vec3<double>::Zero().eval(),
                              Vec3<double>::UnitZ().eval());
}

// One component of the periodic shift: box * round(d / box) for d = from - to, -box, 0 or box.
// Closer than 0.49 box, d / box rounds to below 0.5 and the shift is a zero of d's sign (as
// box * round(d / box) gives it), without the division and the call to round: the pair list's
// rebuild takes one for each of a particle's ~40 neighbour candidates (docs/performance.md,
// session 27).
CONTACTCAL_INLINE double nearest_image_component(double d, double box) {
  return std::abs(d) < 0.49 * box ? std::copysign(0.0, d) : box * std::round(d / box);
}

// The shift to add to `to` that brings it to its periodic image nearest `from` (x and y).
CONTACTCAL_INLINE Vec3<double> nearest_image_shift(const Vec3<double>& from, const Vec3<double>& to,
                                                   double box) {
  return Vec3<double>(nearest_image_component(from.x() - to.x(), box),
                      nearest_image_component(from.y() - to.y(), box), 0.0);
}

}  // namespace

ImageShifts::ImageShifts(double box) {
  for (int dy = -1; dy <= 1; ++dy)
    for (int dx = -1; dx <= 1; ++dx)
      shift[static_cast<std::size_t>((dx + 1) + 3 * (dy + 1))] =
          Vec3<double>(dx * box, dy * box, 0.0);
}

std::uint8_t ImageShifts::code_of(const Vec3<double>& shift, double box) {
  // -0.0 == 0.0: nearest_image_shift gives box * round(-0.3) = -0.0; the image is the same.
  const auto step = [box](double x) { return x == 0.0 ? 0 : x == box ? 1 : x == -box ? -1 : 2; };
  const int dx = step(shift.x()), dy = step(shift.y());
  if (dx == 2 || dy == 2 || shift.z() != 0.0) return kCodes;
  return static_cast<std::uint8_t>((dx + 1) + 3 * (dy + 1));
}

// What a particle's totals of force and torque start from, before the pair loop adds its pairs:
// gravity, the drag on the translation, the base wall z = 0 and the indenter (one history per
// particle and body). Copied into the loop that uses it, so that its pointers stay in registers.
struct BodyLoads {
  ContactState<double>* wall_states;
  std::uint8_t* wall_engaged;
  ContactState<double>* indenter_states;
  Vec3<double>* indenter_force;
  Vec3<double>* indenter_torque;
  Vec3<double>* total_force;
  Vec3<double>* total_torque;
  bool base_wall, indenter;
  double box, indenter_radius, range, dt, kelvin, drag;
  Vec3<double> gravity, indenter_centre, indenter_velocity;
};

namespace {

// Starts the totals of particle p (`body`: its record for the pair loop) with `wall_law`.
template <class Law, class Body>
CONTACTCAL_INLINE void start_totals(const BodyLoads& c, const Law& wall_law, std::size_t p,
                                    const Body& body) {
  const Vec3<double> zero = Vec3<double>::Zero();
  Vec3<double> wall_force = zero, wall_torque = zero;
  if (c.base_wall && (c.wall_engaged[p] || body.radius - body.position.z() > -c.range)) {
    auto& state = c.wall_states[p];
    const auto g = base_wall_geometry(body.position, body.radius, body.mass);
    const auto kinematics =
        wall_law.kinematics(g, body.predicted_velocity, body.predicted_spin, zero, zero);
    const auto moved = wall_law.kinematics(g, body.velocity, body.spin, zero, zero);
    const auto f = wall_law(g, kinematics, state, c.dt, c.kelvin, &moved);
    c.wall_engaged[p] = state.in_contact;
    wall_force = f.force_on_i;
    wall_torque = f.torque_on_i;
  }
  Vec3<double> indenter_force = zero, indenter_torque = zero;
  if (c.indenter) {
    auto& touch = c.indenter_states[p];
    const Vec3<double> image =
        body.position + nearest_image_shift(c.indenter_centre, body.position, c.box);
    const double reach = body.radius + c.indenter_radius + c.range;
    if (touch.in_contact || (image - c.indenter_centre).squaredNorm() < reach * reach) {
      // The indenter is the parameter file's counterpart surface: the particle-wall model.
      auto g = sphere_sphere_geometry(image, body.radius, body.mass, c.indenter_centre,
                                      c.indenter_radius, body.mass);
      g.effective_mass = body.mass;  // the indenter is rigid and of infinite mass
      const auto kinematics = wall_law.kinematics(g, body.predicted_velocity, body.predicted_spin,
                                                  c.indenter_velocity, zero);
      const auto moved =
          wall_law.kinematics(g, body.velocity, body.spin, c.indenter_velocity, zero);
      const auto f = wall_law(g, kinematics, touch, c.dt, c.kelvin, &moved);
      indenter_force = f.force_on_i;
      indenter_torque = f.torque_on_i;
    }
    c.indenter_force[p] = indenter_force;
    c.indenter_torque[p] = indenter_torque;
  }
  Vec3<double> force = body.mass * c.gravity + wall_force + indenter_force;
  // Drag on the translation only, as LAMMPS's fix viscous: a drag on the spin as well keeps the
  // particles from rolling into place and leaves the deposited layer about 6% thicker (measured
  // against the exported LAMMPS deck: 16.4 um against 15.5 um for 200 particles).
  if (c.drag > 0.0) force -= (c.drag * body.mass) * body.predicted_velocity;
  c.total_force[p] = force;
  c.total_torque[p] = wall_torque + indenter_torque;
}

#if defined(CONTACTCAL_PACKED_PAIR_LOOP)
// The bodies of kPackLanes contacts as packs (body[lane]: a HotBody), each field by one
// transpose of four rows (HotBody's layout: bed.h): the values of pack_of lane by lane in fewer
// instructions, and without pack_of's scalar stores that its wide loads then wait for. Each field
// is transposed where the pair loop first uses it: all seventeen transposed before the geometry
// stayed live across it and were spilled to the stack (perf on bed_bench --only linear:1:1: 21% of
// the pair loop's samples on instructions with a stack operand, 15% with the fields on demand).
template <class Body>
struct BodyPacks {
  const Body* const* body;
  CONTACTCAL_INLINE Vec3<Pack> operator()(Vec3<double> Body::*member) const {
    return vector_pack_at([&](int lane) { return (body[lane]->*member).data(); });
  }
  // spin.x, spin.y, spin.z, radius: the radius is the fourth row of the spin's transpose.
  CONTACTCAL_INLINE std::array<Pack, 4> spin_and_radius() const {
    return transposed(
        {body[0]->spin.data(), body[1]->spin.data(), body[2]->spin.data(), body[3]->spin.data()});
  }
  // Lane by lane: only laws that read the reduced radius or the effective mass (one shared
  // division, sphere_sphere_geometry) load it; the linear laws do not.
  CONTACTCAL_INLINE Pack mass() const {
    return pack_of([&](int lane) { return body[lane]->mass; });
  }
};
#endif

}  // namespace

double BedConfig::box_side() const {
  // Same thickness: the area grows with N, the side with sqrt(N).
  return reference_box * std::sqrt(particles / static_cast<double>(kReferenceParticles));
}

void BedConfig::check() const {
  auto number = [](double v) { return detail::format_number(v); };
  if (!(particles >= 1.0) || particles != std::floor(particles) || particles > 4.0e9)
    throw InputError("bed.particles: expected a whole number from 1 to 4e9, found " +
                     number(particles));
  if (!(min_radius > 0.0) || !(max_radius >= min_radius))
    throw InputError("bed.min_radius, bed.max_radius: expected 0 < min_radius <= max_radius, found " +
                     number(min_radius) + " m and " + number(max_radius) + " m");
  if (threads != std::floor(threads) || threads < 0.0 || threads > 1024.0)
    throw InputError("bed.threads: expected a whole number from 0 to 1024, found " + number(threads));
  if (seed != std::floor(seed) || seed < 0.0)
    throw InputError("bed.seed: expected a whole number >= 0, found " + number(seed));
}

void Particles::add(const Vec3<double>& centre, double r, double m) {
  const Vec3<double> zero = Vec3<double>::Zero();
  position.push_back(centre);
  for (auto* v : {&velocity, &spin, &force, &torque, &predicted_velocity, &predicted_spin})
    v->push_back(zero);
  radius.push_back(r);
  mass.push_back(m);
  inverse_mass.push_back(1.0 / m);
  // Solid sphere: I = (2/5) m r^2
  inverse_inertia.push_back(1.0 / (0.4 * m * r * r));
  id.push_back(static_cast<std::uint32_t>(id.size()));
}

Bed::Bed(const ParameterSet& parameters, const BedConfig& config)
    : parameters_(parameters), config_(config) {
  config_.check();
  parameters_.check();
  pair_model_ = parameters_.particle_particle();
  wall_model_ = parameters_.particle_wall();
  box_ = config_.box_side();
  threads_ = config_.threads > 0.0 ? static_cast<int>(config_.threads) : omp_get_max_threads();
  // The time step from the collision time of the mean pair (the shortest of pair and wall).
  const double r = 0.5 * (config_.min_radius + config_.max_radius);
  const double m = config_.mass_scale * parameters_.particle.density * sphere_volume(r);
  const double typical_speed = config_.deposit_acceleration / std::max(config_.background_damping, 1.0);
  collision_time_ = std::min(pair_model_.collision_time(0.5 * m, 0.5 * r, typical_speed),
                             wall_model_.collision_time(m, r, typical_speed));
  if (!std::isfinite(collision_time_) || !(collision_time_ > 0.0))
    throw InputError("the bed's contact has no finite collision time (overdamped normal law?)");
  dt_ = collision_time_ / config_.steps_per_collision;
  cutoff_margin_ = std::max(pair_model_.interaction_range(), 0.0);
  skin_ = 0.1 * config_.min_radius;
  set_physics(StagePhysics{});
}

bool Bed::has_packed_pair_loop() {
#if defined(CONTACTCAL_PACKED_PAIR_LOOP)
  return true;
#else
  return false;
#endif
}

void Bed::set_lateral_relaxation(double seconds) {
  // Checked against BedConfig's declared range, as a parameter file's value is.
  BedConfig next = config_;
  next.lateral_relaxation = seconds;
  validate(next, "bed");
  config_ = next;
}

void Bed::set_physics(const StagePhysics& physics) {
  close_step();
  physics_ = physics;
  pair_law_ = pair_model_;
  wall_law_ = wall_model_;
  if (!physics.adhesion) {
    pair_law_.adhesion = NoAdhesion<double>{};
    wall_law_.adhesion = NoAdhesion<double>{};
  }
  if (!physics.sinter) {
    pair_law_.sinter = NoSinter<double>{};
    wall_law_.sinter = NoSinter<double>{};
  }
  forces_ready_ = false;  // the law changed: forces at the current positions are recomputed
  // A new law: the timed choice of the pair loop starts again (PairLoop::timed).
  law_has_packed_form_ = false;
#if defined(CONTACTCAL_PACKED_PAIR_LOOP)
  with_loop_law(pair_law_, [&](const auto& law) {
    law_has_packed_form_ = has_packed_form<std::decay_t<decltype(law)>>;
  });
#endif
  pair_loop_trial_ = PairLoopTrial{};
}

bool Bed::pair_loop_takes_packs() const {
  if (!law_has_packed_form_) return false;
  switch (pair_loop_) {
    case PairLoop::one_contact: return false;
    case PairLoop::packed: return true;
    case PairLoop::timed: break;
  }
  const PairLoopTrial& trial = pair_loop_trial_;
  return trial.decided ? trial.packs : trial.block % 2 == 1;
}

void Bed::add_particle(const Vec3<double>& centre, double radius) {
  close_step();
  const double m = config_.mass_scale * parameters_.particle.density * sphere_volume(radius);
  particles_.add(centre, radius, m);
  wall_states_.emplace_back();
  wall_engaged_.push_back(0);
  indenter_contacts_.state.emplace_back();
  indenter_contacts_.force.push_back(Vec3<double>::Zero());
  indenter_contacts_.torque.push_back(Vec3<double>::Zero());
  built_at_.clear();  // forces a rebuild
  forces_ready_ = false;
}

void Bed::set_motion(std::size_t p, const Vec3<double>& velocity, const Vec3<double>& spin) {
  close_step();
  particles_.velocity.at(p) = velocity;
  particles_.spin.at(p) = spin;
  forces_ready_ = false;  // dashpots depend on the velocities
}

void Bed::insert_random() {
  close_step();
  const std::size_t n = config_.particle_count();
  std::mt19937_64 rng(static_cast<std::uint64_t>(config_.seed));
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double r_min = config_.min_radius, r_max = config_.max_radius;
  // <r^3> of a uniform radius distribution: (r_max^4 - r_min^4) / (4 (r_max - r_min)).
  const double mean_volume =
      r_max > r_min ? 4.0 / 3.0 * std::numbers::pi * (std::pow(r_max, 4) - std::pow(r_min, 4)) /
                          (4.0 * (r_max - r_min))
                    : sphere_volume(r_max);
  const double height = r_max + static_cast<double>(n) * mean_volume / (0.2 * box_ * box_);
  // A grid of cells 2 r_max wide: an overlapping particle lies in a neighbouring cell.
  const double cell = 2.0 * r_max;
  const int nx = std::max(1, static_cast<int>(box_ / cell));
  const int nz = std::max(1, static_cast<int>(height / cell) + 1);
  const double wx = box_ / nx;
  std::vector<std::vector<std::uint32_t>> grid(static_cast<std::size_t>(nx * nx * nz));
  auto cell_index = [&](int cx, int cy, int cz) {
    return static_cast<std::size_t>((cz * nx + cy) * nx + cx);
  };
  const std::size_t first = particles_.size();
  for (std::size_t p = 0; p < n; ++p) {
    const double r = r_min + (r_max - r_min) * unit(rng);
    bool placed = false;
    for (int attempt = 0; attempt < 10000 && !placed; ++attempt) {
      const Vec3<double> c(box_ * unit(rng), box_ * unit(rng), r + (height - r) * unit(rng));
      const int cx = std::min(nx - 1, static_cast<int>(c.x() / wx));
      const int cy = std::min(nx - 1, static_cast<int>(c.y() / wx));
      const int cz = std::min(nz - 1, static_cast<int>(c.z() / cell));
      bool free = true;
      for (int dz = -1; dz <= 1 && free; ++dz) {
        const int z = cz + dz;
        if (z < 0 || z >= nz) continue;
        for (int dy = -1; dy <= 1 && free; ++dy)
          for (int dx = -1; dx <= 1 && free; ++dx) {
            const int x = (cx + dx + nx) % nx, y = (cy + dy + nx) % nx;
            for (std::uint32_t q : grid[cell_index(x, y, z)]) {
              const Vec3<double> other = particles_.position[q] + periodic_offset(c, particles_.position[q]);
              const double reach = r + particles_.radius[q];
              if ((c - other).squaredNorm() < reach * reach) {
                free = false;
                break;
              }
            }
          }
      }
      if (!free) continue;
      add_particle(c, r);
      grid[cell_index(cx, cy, cz)].push_back(static_cast<std::uint32_t>(particles_.size() - 1));
      placed = true;
    }
    if (!placed)
      throw Error("bed: could not place particle " + std::to_string(p - first + 1) + " of " +
                  std::to_string(n) + " without overlap in 10000 tries (insertion region " +
                  detail::format_number(box_ * 1e6) + " um x " + detail::format_number(box_ * 1e6) +
                  " um x " + detail::format_number(height * 1e6) + " um)");
  }
}

void Bed::set_indenter(double radius, const Vec3<double>& centre) {
  close_step();
  indenter_ = true;
  indenter_radius_ = radius;
  indenter_centre_ = centre;
  for (auto& s : indenter_contacts_.state) s = ContactState<double>{};
  for (auto* v : {&indenter_contacts_.force, &indenter_contacts_.torque})
    std::fill(v->begin(), v->end(), Vec3<double>::Zero());
  forces_ready_ = false;
}

Vec3<double> Bed::indenter_force() const {
  Vec3<double> total = Vec3<double>::Zero();
  if (!indenter_) return total;
  for (const auto& f : indenter_contacts_.force) total -= f;  // fixed order: deterministic
  return total;
}

// The shift to add to `to` that brings it to its periodic image nearest `from` (x and y).
Vec3<double> Bed::periodic_offset(const Vec3<double>& from, const Vec3<double>& to) const {
  return nearest_image_shift(from, to, box_);
}

// What the pair loop reads of a particle, packed in one record: a neighbour then costs two or
// three cache lines instead of one per array.
CONTACTCAL_INLINE void Bed::pack_hot(std::size_t p) {
  const auto& P = particles_;
  hot_[p] = {.position = P.position[p],
             .predicted_velocity = P.predicted_velocity[p],
             .predicted_spin = P.predicted_spin[p],
             .velocity = P.velocity[p],
             .spin = P.spin[p],
             .radius = P.radius[p],
             .mass = P.mass[p]};
}

bool PairList::index_slots() {
  const std::size_t sides = 2 * size();
  const std::size_t particles = first_entry.empty() ? 0 : first_entry.size() - 1;
  if (entries.size() != sides || (sides > 0 && first_entry.empty())) return false;
  if (!first_entry.empty() && (first_entry.front() != 0 || first_entry.back() != sides))
    return false;
  for (std::size_t p = 0; p < particles; ++p)
    if (first_entry[p] > first_entry[p + 1]) return false;
  constexpr std::uint32_t kUnset = std::numeric_limits<std::uint32_t>::max();
  slot.assign(sides, kUnset);
  for (std::size_t e = 0; e < sides; ++e) {
    const std::uint32_t side = entries[e];
    if (side >= sides || slot[side] != kUnset) return false;  // each side exactly once
    slot[side] = static_cast<std::uint32_t>(e);
  }
  // A particle's entries in pair order (the force loop's sums rely on it), each on its own side.
  span.assign(particles, Span{kUnset, 0});
  for (std::size_t p = 0; p < particles; ++p) {
    for (std::uint32_t e = first_entry[p]; e < first_entry[p + 1]; ++e) {
      const std::uint32_t pair = entries[e] / 2;
      if (e > first_entry[p] && !(pair > entries[e - 1] / 2)) return false;
      if ((entries[e] % 2 == 0 ? i[pair] : j[pair]) != p) return false;
    }
    if (first_entry[p] < first_entry[p + 1])
      span[p] = {entries[first_entry[p]] / 2, entries[first_entry[p + 1] - 1] / 2};
  }
  owner_bounds.clear();  // the spans changed
  return true;
}

void PairList::clear() {
  for (auto* v : {&i, &j, &first_entry, &entries, &slot}) v->clear();
  image.clear();
  engaged.clear();
  state.sliding.clear();
  state.rest.clear();
  load.clear();
  span.clear();
  virial.clear();
  owner.clear();
  owner_bounds.clear();
}

void PairList::reserve(std::size_t pairs) {
  if (i.capacity() >= pairs) return;
  // A quarter more than asked: the list grows and shrinks by a little from one rebuild to the
  // next, and each vector grown past its capacity is copied into pages the kernel maps on first
  // touch (on the 139392 bed such a rebuild took 241 ms against 61..66).
  const std::size_t room = pairs + pairs / 4;
  i.reserve(room);
  j.reserve(room);
  image.reserve(room);
  engaged.reserve(room);
  state.sliding.reserve(room);
  state.rest.reserve(room);
  virial.reserve(room);
  // Two sides a pair.
  slot.reserve(2 * room);
  entries.reserve(2 * room);
  load.reserve(2 * room);
}

void PairList::update_owners(const std::vector<std::size_t>& bounds) {
  const std::size_t particles = span.size();
  const auto owner_of = [&](std::size_t p) -> Owner {
    const Span s = span[p];
    if (s.first > s.last) return kNoPairs;
    // The share of p's first pair: bounds[t] <= first < bounds[t + 1].
    const auto t = static_cast<std::size_t>(
        std::upper_bound(bounds.begin() + 1, bounds.end() - 1, std::size_t{s.first}) -
        bounds.begin() - 1);
    return s.last < bounds[t + 1] ? static_cast<Owner>(t) : kSharedByTwo;
  };
  if (owner_bounds.size() != bounds.size() || owner.size() != particles) {
    owner.resize(particles);
    for (std::size_t p = 0; p < particles; ++p) owner[p] = owner_of(p);
  } else {
    // A particle's owner changes only if its first or its last pair lies between a boundary's
    // old and new place: it is one of those pairs' particles.
    for (std::size_t t = 1; t + 1 < bounds.size(); ++t)
      for (std::size_t k = std::min(owner_bounds[t], bounds[t]);
           k < std::max(owner_bounds[t], bounds[t]); ++k) {
        owner[i[k]] = owner_of(i[k]);
        owner[j[k]] = owner_of(j[k]);
      }
  }
  owner_bounds = bounds;
}

bool Bed::pairs_valid() const {
  const std::size_t n = particles_.size();
  if (built_at_.size() != n) return false;
  // Verlet list: valid while no particle moved more than half the skin.
  const double limit = 0.25 * skin_ * skin_;
  for (std::size_t p = 0; p < n; ++p)
    if ((particles_.position[p] - built_at_[p]).squaredNorm() > limit) return false;
  return true;
}

void Bed::rebuild_pairs() {
  records_to_arrays();  // the renumbered records are packed from the arrays
  auto& P = particles_;
  const std::size_t n = P.size();
  double z_low = kInfinity, z_high = -kInfinity, r_max = 0.0;
  for (std::size_t p = 0; p < n; ++p) {
    auto& x = P.position[p];
    x.x() -= box_ * std::floor(x.x() / box_);
    x.y() -= box_ * std::floor(x.y() / box_);
    z_low = std::min(z_low, x.z());
    z_high = std::max(z_high, x.z());
    r_max = std::max(r_max, P.radius[p]);
  }
  const double reach_margin = cutoff_margin_ + skin_;
  const double cell = 2.0 * r_max + reach_margin;
  const int nx = static_cast<int>(box_ / cell);
  if (nx < 3)
    throw InputError("bed: the box side " + detail::format_number(box_ * 1e6) +
                     " um is smaller than three neighbour cells of " +
                     detail::format_number(cell * 1e6) + " um; use more particles (bed.particles) "
                     "or a larger bed.reference_box");
  const double wx = box_ / nx;
  const int nz = n ? static_cast<int>((z_high - z_low) / cell) + 1 : 1;
  const std::size_t cells = static_cast<std::size_t>(nx) * nx * nz;
  // Cells in columns, z fastest: the layer is a few cells thick, so a cell's neighbours above and
  // below are next to it in memory and those in y a few columns away; with z slowest (rows of
  // x, then y, then layers) the neighbours below were a whole layer of cells away, outside the
  // L2 cache on large beds.
  auto cell_index = [&](int cx, int cy, int cz) {
    return static_cast<std::size_t>((cy * nx + cx) * nz + cz);
  };
  // Counting sort of the particles into cells; within a cell they stay in index order.
  std::vector<std::uint32_t> cell_of(n), cell_start(cells + 1, 0), members(n);
  for (std::size_t p = 0; p < n; ++p) {
    const auto& x = P.position[p];
    const int cx = std::min(nx - 1, static_cast<int>(x.x() / wx));
    const int cy = std::min(nx - 1, static_cast<int>(x.y() / wx));
    const int cz = std::min(nz - 1, static_cast<int>((x.z() - z_low) / cell));
    cell_of[p] = static_cast<std::uint32_t>(cell_index(cx, cy, cz));
    ++cell_start[cell_of[p] + 1];
  }
  for (std::size_t c = 0; c < cells; ++c) cell_start[c + 1] += cell_start[c];
  {
    std::vector<std::uint32_t> fill(cell_start.begin(), cell_start.end() - 1);
    for (std::size_t p = 0; p < n; ++p) members[fill[cell_of[p]]++] = static_cast<std::uint32_t>(p);
  }
  // Renumber the particles in cell order, so that neighbours are close in memory (the pair loop
  // then reads positions from cache). `members` lists the old indices in the new order.
  std::vector<std::uint32_t> renumbered(n);
  for (std::size_t k = 0; k < n; ++k) renumbered[members[k]] = static_cast<std::uint32_t>(k);
  auto permute = [&](auto& values) {
    auto copy = values;
    for (std::size_t k = 0; k < n; ++k) values[k] = copy[members[k]];
  };
  for (auto* v : {&P.position, &P.velocity, &P.spin, &P.force, &P.torque, &P.predicted_velocity,
                  &P.predicted_spin})
    permute(*v);
  for (auto* v : {&P.radius, &P.mass, &P.inverse_mass, &P.inverse_inertia}) permute(*v);
  permute(P.id);
  permute(wall_states_);
  permute(wall_engaged_);
  permute(indenter_contacts_.state);
  permute(indenter_contacts_.force);
  permute(indenter_contacts_.torque);
  {
    auto old_cells = cell_of;
    for (std::size_t k = 0; k < n; ++k) cell_of[k] = old_cells[members[k]];
    for (std::size_t k = 0; k < n; ++k) members[k] = static_cast<std::uint32_t>(k);
  }
  // A pair is listed under its lower index, except where it crosses the periodic boundary in y
  // (the cells' slowest index), where it is listed under its higher one. The threads' shares
  // are contiguous parts of the list, so a pair lies in the share of the particle it is listed
  // under: listed under the lower index, the pairs across both boundaries of a two-way split
  // (the middle and the periodic one) fell to the first thread, which then read the other
  // core's records for both, while the second thread's drift summed the stored sides of both
  // (docs/performance.md, session 25). Now each thread has one boundary's. bed_bench --only
  // linear:1:2, twelve alternating rounds: 1.12x (1.03..1.17); one thread unchanged.
  const auto crosses_y = [&](std::uint32_t a, std::uint32_t b) {
    return periodic_offset(P.position[a], P.position[b]).y() != 0.0;
  };
  // The key the list is ordered by: (the index it is listed under, the other index). A pair
  // keeps its orientation (which particle is i) apart from it: its history is written from i's
  // side.
  const auto key_of = [&](std::uint32_t a, std::uint32_t b) {
    const std::uint64_t low = std::min(a, b), high = std::max(a, b);
    return crosses_y(a, b) ? (high << 32) | low : (low << 32) | high;
  };
  // The old pairs in key order: (key, index), each key unique.
  std::vector<std::pair<std::uint64_t, std::uint32_t>> old_by_key(pairs_.size());
  for (std::size_t k = 0; k < pairs_.size(); ++k) {
    pairs_.i[k] = renumbered[pairs_.i[k]];
    pairs_.j[k] = renumbered[pairs_.j[k]];
    old_by_key[k] = {key_of(pairs_.i[k], pairs_.j[k]), static_cast<std::uint32_t>(k)};
  }
  std::sort(old_by_key.begin(), old_by_key.end());
  // Built in the vectors of the list before last, which keep their capacity (a second list's
  // memory, about 250 bytes a pair): vectors new at each rebuild are pages the kernel maps on
  // first touch. Carrying the histories over took 0.46 ms of a 2178-particle rebuild in new
  // vectors, 0.09 ms in reused ones (docs/performance.md, session 27).
  PairList next = std::move(spare_pairs_);
  next.clear();
  // With five columns of cells or more, two neighbouring columns span less than 0.49 box, so a
  // pair crosses the periodic side in y (crosses_y: its nearest image is shifted in y) exactly
  // where the neighbour column lies across that side; and the particles are numbered in cell
  // order, so all of a neighbour cell's particles are below i or all above. Whether key_of lists
  // a pair under i is then decided cell by cell, and only half of the ~40 candidates of a
  // particle are looked at (a 2178-particle rebuild's neighbour search 0.90 -> 0.68 ms).
  const bool cells_decide = nx >= 5;
  // The neighbour columns across the periodic sides, without a modulo for each of the 27 cells.
  const auto wrapped = [nx](int x) { return x < 0 ? x + nx : x >= nx ? x - nx : x; };
  // The search in one contiguous part of the particles per thread, each part's pairs in its own
  // lists (kept from rebuild to rebuild, as the list's vectors are), joined in order: the list of
  // one pass over all particles.
  found_pairs_.resize(static_cast<std::size_t>(threads_));
  int parts = 1;
#pragma omp parallel num_threads(threads_)
  {
    const int part = omp_get_thread_num();
    if (part == 0) parts = omp_get_num_threads();
    auto& [found_i, found_j] = found_pairs_[static_cast<std::size_t>(part)];
    found_i.clear();
    found_j.clear();
    std::vector<std::uint32_t> candidates;
    const std::size_t last = share_of(part + 1, omp_get_num_threads(), n);
    for (std::size_t i = share_of(part, omp_get_num_threads(), n); i < last; ++i) {
      const Vec3<double>& centre = P.position[i];
      const int c = static_cast<int>(cell_of[i]);
      const int cz = c % nz, cx = (c / nz) % nx, cy = c / (nz * nx);
      candidates.clear();
      for (int dz = -1; dz <= 1; ++dz) {
        const int z = cz + dz;
        if (z < 0 || z >= nz) continue;
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) {
            const std::size_t neighbour = cell_index(wrapped(cx + dx), wrapped(cy + dy), z);
            std::uint32_t m = cell_start[neighbour];
            if (cells_decide) {
              const bool across_y = cy + dy < 0 || cy + dy >= nx;
              if (neighbour == static_cast<std::size_t>(c))
                m = static_cast<std::uint32_t>(i) + 1;  // the pairs with the cell's later particles
              else if ((neighbour < static_cast<std::size_t>(c)) != across_y)
                continue;
            }
            for (; m < cell_start[neighbour + 1]; ++m) {
              const std::uint32_t j = members[m];
              // periodic_offset(centre, x_j), its y first: crosses_y(i, j) is shift_y != 0.
              const Vec3<double>& other = P.position[j];
              const double shift_y = nearest_image_component(centre.y() - other.y(), box_);
              // Each pair once, under the index key_of lists it under.
              if (!cells_decide && (j == i || (j < i) != (shift_y != 0.0))) continue;
              const Vec3<double> image =
                  other +
                  Vec3<double>(nearest_image_component(centre.x() - other.x(), box_), shift_y, 0.0);
              const double reach = P.radius[i] + P.radius[j] + reach_margin;
              if ((centre - image).squaredNorm() < reach * reach) candidates.push_back(j);
            }
          }
      }
      std::sort(candidates.begin(), candidates.end());
      for (std::uint32_t j : candidates) {
        found_i.push_back(static_cast<std::uint32_t>(i));
        found_j.push_back(j);
      }
    }
  }
  std::size_t found = 0;
  for (int part = 0; part < parts; ++part)
    found += found_pairs_[static_cast<std::size_t>(part)].first.size();
  next.reserve(found);
  for (int part = 0; part < parts; ++part) {
    const auto& [found_i, found_j] = found_pairs_[static_cast<std::size_t>(part)];
    next.i.insert(next.i.end(), found_i.begin(), found_i.end());
    next.j.insert(next.j.end(), found_j.begin(), found_j.end());
  }
  // Carry the histories (and orientations) over: both lists are in key order (the new one is
  // built in it: i ascending, each i's candidates ascending).
  const std::size_t count = next.size();
  next.state.resize(count);
  for (std::size_t a = 0, b = 0; a < count && b < old_by_key.size();) {
    // key_of of the new pair: it is listed under next.i[a] (the orientation is not yet restored).
    const std::uint64_t key_new = (std::uint64_t{next.i[a]} << 32) | next.j[a];
    const auto [key_old, old] = old_by_key[b];
    if (key_new == key_old) {
      next.i[a] = pairs_.i[old];
      next.j[a] = pairs_.j[old];
      next.state.copy(a++, pairs_.state, old);
      ++b;
    } else if (key_new < key_old) {
      ++a;
    } else {
      ++b;
    }
  }
  next.image.resize(count);
  for (std::size_t k = 0; k < count; ++k) {
    // The positions were just wrapped into the box: the nearest image is at most a side away.
    next.image[k] = ImageShifts::code_of(
        periodic_offset(P.position[next.i[k]], P.position[next.j[k]]), box_);
    if (next.image[k] == ImageShifts::kCodes)
      throw Error("bed: a pair's nearest periodic image is more than a box side away");
  }
  next.engaged.resize(count);
  for (std::size_t k = 0; k < count; ++k) next.engaged[k] = next.state.sliding[k].in_contact;
  next.load.assign(2 * count, PairList::Load{Vec3<double>::Zero(), Vec3<double>::Zero()});
  next.virial.assign(count, 0.0);
  // Per-particle entries in pair order, for the deterministic gather.
  next.first_entry.assign(n + 1, 0);
  for (std::size_t k = 0; k < count; ++k) {
    ++next.first_entry[next.i[k] + 1];
    ++next.first_entry[next.j[k] + 1];
  }
  for (std::size_t p = 0; p < n; ++p) next.first_entry[p + 1] += next.first_entry[p];
  next.entries.resize(2 * count);
  {
    std::vector<std::uint32_t> fill(next.first_entry.begin(), next.first_entry.end() - 1);
    for (std::size_t k = 0; k < count; ++k) {
      next.entries[fill[next.i[k]]++] = static_cast<std::uint32_t>(2 * k);
      next.entries[fill[next.j[k]]++] = static_cast<std::uint32_t>(2 * k + 1);
    }
  }
  next.index_slots();
  std::swap(pairs_, next);
  spare_pairs_ = std::move(next);
  built_at_ = P.position;
  ++rebuilds_;
}

// Splits the pair list into contiguous thread shares of equal estimated work: an engaged pair
// costs an evaluation (1), a pair of the skin out of contact a distance check (0.15, a guess that
// adjust_pair_shares corrects from the measured times). The wall contacts are evaluated in the
// drift (step()), outside the pair loop. Recomputed at each rebuild of the list, when its pairs
// change.
void Bed::balance_pair_shares() {
  const std::size_t pair_count = pairs_.size();
  const auto threads = static_cast<std::size_t>(threads_);
  constexpr double kSkinPairCost = 0.15;
  double total = 0.0;
  for (std::size_t k = 0; k < pair_count; ++k) total += pairs_.engaged[k] ? 1.0 : kSkinPairCost;
  const double target = total / static_cast<double>(threads);
  pair_share_.assign(threads + 1, pair_count);
  pair_share_[0] = 0;
  std::size_t k = 0;
  for (std::size_t t = 0; t + 1 < threads; ++t) {
    double work = 0.0;
    while (k < pair_count && work < target) work += pairs_.engaged[k++] ? 1.0 : kSkinPairCost;
    pair_share_[t + 1] = k;
  }
  pair_share_rebuild_ = rebuilds_;
}

// Moves the boundaries of the pair shares towards equal busy times of the threads (the cost
// model of balance_pair_shares is a first guess; what a pair costs depends on the law and the
// machine). Moving a boundary by (a - b) / (a + b) / 2 of its neighbours' pairs levels their last
// times a and b if the time is proportional to the pairs; it moves half of that, and by at most
// 1% of those pairs per step, so that one step slowed by the machine does not throw it off.
// Which thread evaluates a pair changes no result.
void Bed::adjust_pair_shares() {
  if (pair_share_.size() != pair_busy_.size() + 1 || pair_busy_.size() < 2) return;
  for (std::size_t t = 1; t < pair_busy_.size(); ++t) {
    const double before = pair_busy_[t - 1], after = pair_busy_[t];
    if (!(before > 0.0) || !(after > 0.0)) return;  // a thread without a timed share this step
    const auto low = static_cast<double>(pair_share_[t - 1]);
    const auto high = static_cast<double>(pair_share_[t + 1]);
    const double span = high - low;
    const double shift = std::clamp(0.25 * (before - after) / (before + after) * span,
                                    -0.01 * span, 0.01 * span);
    pair_share_[t] = static_cast<std::size_t>(
        std::clamp(std::round(static_cast<double>(pair_share_[t]) - shift), low, high));
  }
}

BodyLoads Bed::body_loads_for(double history_dt) {
  return {.wall_states = wall_states_.data(),
          .wall_engaged = wall_engaged_.data(),
          .indenter_states = indenter_contacts_.state.data(),
          .indenter_force = indenter_contacts_.force.data(),
          .indenter_torque = indenter_contacts_.torque.data(),
          .total_force = particles_.force.data(),
          .total_torque = particles_.torque.data(),
          .base_wall = base_wall_,
          .indenter = indenter_,
          .box = box_,
          .indenter_radius = indenter_radius_,
          .range = wall_law_.interaction_range(),
          .dt = history_dt,
          .kelvin = physics_.temperature,
          .drag = physics_.background_damping,
          .gravity = Vec3<double>(0.0, 0.0, -physics_.gravity),
          .indenter_centre = indenter_centre_,
          .indenter_velocity = indenter_velocity_};
}

// The particle pair k is listed under (key_of in rebuild_pairs): its higher index across the
// periodic side in y (its image shifted in y), else its lower one; the particle count for k past
// the list's end.
std::size_t Bed::listed_under(std::size_t k) const {
  if (k >= pairs_.size()) return particles_.size();
  const std::uint32_t a = pairs_.i[k], b = pairs_.j[k];
  const bool across_y = pairs_.image[k] / 3 != 1;  // ImageShifts: code = (dx + 1) + 3 (dy + 1)
  return across_y ? std::max(a, b) : std::min(a, b);
}

void Bed::compute_forces(double history_dt, bool pairs_up_to_date, bool hot_packed,
                         bool totals_started, double half_kick) {
  if (!pairs_up_to_date) {
    rebuild_pairs();
    hot_packed = false;  // the particles were renumbered
  }
  auto& P = particles_;
  const std::size_t n = P.size();
  const double temperature = physics_.temperature;
  const double pair_range = pair_law_.interaction_range();
  const std::size_t pair_count = pairs_.size();
  int region_threads = 1;
  if (pair_share_rebuild_ != rebuilds_ || pair_share_.empty() || pair_share_.back() != pair_count ||
      pair_share_.size() != static_cast<std::size_t>(threads_) + 1)
    balance_pair_shares();
  const std::vector<std::size_t>& pair_share = pair_share_;

  hot_.resize(n);
  pair_busy_.assign(static_cast<std::size_t>(threads_), 0.0);
  const BodyLoads body_loads = body_loads_for(history_dt);
  [[maybe_unused]] const bool packs = pairs_in_packs_ = pair_loop_takes_packs();
  pairs_.update_owners(pair_share);
#pragma omp parallel num_threads(threads_)
  {
    const double region_start = omp_get_wtime();
    const int thread = omp_get_thread_num(), threads = omp_get_num_threads();
    if (thread == 0) region_threads = threads;
    // The pair loop's shares: balanced (balance_pair_shares). Where a share holds all of a
    // particle's pairs (PairList::owner), its thread adds their forces to the particle's totals
    // directly; where two shares hold some, both store those sides (PairList::load) and the next
    // drift sums them (close_step). If the run-time gave another number of threads than asked
    // (a nested region, a thread limit), the first thread takes the whole list, for which the
    // owners are not needed.
    const bool balanced = pair_share.size() == static_cast<std::size_t>(threads) + 1;
    const auto boundary = [&](int t) {
      return balanced ? pair_share[static_cast<std::size_t>(t)] : t == 0 ? 0 : pair_count;
    };
    if (!hot_packed) {
#pragma omp for schedule(static)
      for (std::size_t p = 0; p < n; ++p) pack_hot(p);
    }
    // Each particle's totals start from gravity, drag, the base wall and the indenter (unless
    // the drift of step() started them), before the pair loop adds to them.
    if (!totals_started) {
      with_loop_law(wall_law_, [&](const auto& wall_evaluate) CONTACTCAL_FLATTEN {
        const BodyLoads loads = body_loads;
        const HotBody* const hot = hot_.data();
        const std::size_t wall_end = share_of(thread + 1, threads, n);
        for (std::size_t p = share_of(thread, threads, n); p < wall_end; ++p)
          start_totals(loads, wall_evaluate, p, hot[p]);
      });
      // The pair loop adds to the totals of particles of other threads' shares.
      if (threads > 1) {
#pragma omp barrier
      }
    }

    // The law compiled for its sub-models, nothing for the slots that are off
    // (ContactModel::with_fixed_slots), and flattened as ContactModel::evaluate is: left to its
    // heuristics, GCC calls Eigen's small functions out of line part-way through the loop.
    with_loop_law(pair_law_, [&](const auto& pair_evaluate) CONTACTCAL_FLATTEN {
      // The arrays as local pointers, kept in registers: read through the vectors (or captured
      // from outside the lambda), they would be loaded again after every store of an Eigen packet
      // or a byte (types that may alias anything).
      Vec3<double>* const total_force = P.force.data();
      Vec3<double>* const total_torque = P.torque.data();
      PairList::Load* const loads = pairs_.load.data();
      std::uint8_t* const engaged = pairs_.engaged.data();
      const HotBody* const hot = hot_.data();
      const std::uint32_t* const first = pairs_.i.data();
      const std::uint32_t* const second = pairs_.j.data();
      const std::uint8_t* const image_code = pairs_.image.data();
      const ImageShifts shifts(box_);
      PairHistory& history = pairs_.state;
      const std::uint32_t* const slot = pairs_.slot.data();
      double* const virial = pairs_.virial.data();
      const double range = pair_range, dt = history_dt, kelvin = temperature;
      // A pair that is not engaged has zero forces (its last evaluation was out of range, or it
      // is new): it is passed over unless it has come within reach (image: j's periodic image).
      // An engaged pair (most pairs) is decided by its byte alone: neither j's image nor the
      // reach is formed (callgrind: 1.5% of the linear law's step). The test reads the particles'
      // positions and radii (as the drift wrote them, the records' values), not the records: on
      // the 139392 bed a pair out of contact was often the first to touch i's record in the
      // step, a miss to memory, where the compact arrays are more likely cached (bed_bench
      // --only linear:64:1, one binary switched by a variable, three rounds: 97.6..101.1 against
      // 110.5..119.3 ns a particle-step; alternating binaries on a loaded VM: 0.98..1.32).
      const Vec3<double>* const position = P.position.data();
      const double* const radius = P.radius.data();
      const auto passed_over = [&](std::size_t k) {
        if (engaged[k]) return false;
        const std::uint32_t i = first[k], j = second[k];
        const double reach = radius[i] + radius[j] + range;
        return (position[i] - Vec3<double>(position[j] + shifts.shift[image_code[k]]))
                   .squaredNorm() >= reach * reach;
      };
      // f_i . l_ij over x and y, for lateral_stress (l_ij = x_i - image of x_j).
      const auto virial_of = [](const auto& force, const auto& centre, const auto& image) {
        return force.x() * (centre.x() - image.x()) + force.y() * (centre.y() - image.y());
      };
      // Each thread a contiguous share of the list, balanced on the work (balance_pair_shares,
      // adjust_pair_shares). bed_bench linear:1:2, alternating rounds against the same build
      // with schedule(dynamic, 256), cells then in rows: even static shares 0.93 (the wall
      // contacts and the denser bottom of the bed fell to the first thread), cost-model shares
      // 1.00, adjusted shares 1.06 (medians of 6-8 rounds), within this VM's scatter; the
      // threads' busy times in the pair phase 0.918 s and 0.920 s (docs/performance.md).
      const std::size_t begin = boundary(thread), end = boundary(thread + 1);
      // Whether all of p's pairs are in this share: then no other thread touches p's totals.
      // kWholeList: this thread has the whole list (one thread), and every particle is its own.
      // The loops that add the pairs are compiled for either case, so that one thread does not
      // test the ownership of each pair's particles (callgrind, bed_bench --only linear:1:1
      // --quick: 6 instructions a pair).
      const bool whole_list = begin == 0 && end == pair_count;
      const PairList::Owner* const owner = pairs_.owner.data();
      const auto share = static_cast<PairList::Owner>(thread);
      const auto own = [&]<bool kWholeList>(std::uint32_t p) {
        return kWholeList || owner[p] == share;
      };
      // Pair k's force on i and torques, in pair order onto each total, or stored for the last
      // pass: the same sums either way. Field by field: written as Load{...} temporaries, session
      // 13's pair loop took 100 M more instructions (callgrind, docs/performance.md).
      const auto add_pair = [&]<bool kWholeList>(std::size_t k, const Vec3<double>& force_on_i,
                                const Vec3<double>& torque_on_i, const Vec3<double>& torque_on_j) {
        const std::uint32_t i = first[k], j = second[k];
        if (own.template operator()<kWholeList>(i)) {
          total_force[i] += force_on_i;
          total_torque[i] += torque_on_i;
        } else {
          PairList::Load& on_i = loads[slot[2 * k]];
          on_i.force = force_on_i;
          on_i.torque = torque_on_i;
        }
        if (own.template operator()<kWholeList>(j)) {
          total_force[j] -= force_on_i;
          total_torque[j] += torque_on_j;
        } else {
          PairList::Load& on_j = loads[slot[2 * k + 1]];
          on_j.force = -force_on_i;
          on_j.torque = torque_on_j;
        }
      };
      bool evaluated_in_packs = false;
#if defined(CONTACTCAL_PACKED_PAIR_LOOP)
      using Law = std::decay_t<decltype(pair_evaluate)>;
      if constexpr (has_packed_form<Law>) if (packs) {
        evaluated_in_packs = true;
        // kPackLanes pairs at a time (contact/pack.h): the same law, evaluate_contact on packs.
        // Each block of the share collects its engaged pairs, then evaluates them in packs; a
        // last partial pack repeats its last pair, whose extra lanes compute the same numbers and
        // are not added. The pairs are added in pair order, as in the one-contact loop.
        const auto packed = packed_law(pair_evaluate);
        constexpr std::size_t kBlock = 256;
        // Where the bodies' records outgrow a core's L2 (1 to 2 MB on current x86 cores; the
        // 2178 bed's are 0.3 MB), the block's engaged pairs prefetch them. bed_bench --only
        // linear:64:1, five alternating rounds on a noisy VM: 1.13x the rate without (per-round
        // ratios 0.95..1.18); on the 2178 bed they were 2% more instructions for nothing.
        const bool prefetch_bodies = n * sizeof(HotBody) > (std::size_t{1} << 20);
        for (std::size_t block_start = begin; block_start < end; block_start += kBlock) {
          // The block's engaged pairs and their bodies, padded to whole packs.
          std::array<std::uint32_t, kBlock + kPackLanes> active;
          std::array<const HotBody*, kBlock + kPackLanes> active_i, active_j;
          int count = 0;
          const std::size_t block_end = std::min(end, block_start + kBlock);
          // Compiled with and without the prefetches, as the loops that add the pairs are
          // (whole_list): one test a block instead of one a pair.
          const auto collect = [&]<bool kPrefetch>() {
            for (std::size_t k = block_start; k < block_end; ++k) {
              if (passed_over(k)) continue;
              const HotBody& a = hot[first[k]];
              const HotBody& b = hot[second[k]];
              if constexpr (kPrefetch) {
                // The records the pack will read, requested now: this loop then has a block's
                // misses in flight at once, as it had when it read j's position for every pair.
                const char* const record = reinterpret_cast<const char*>(&b);
                __builtin_prefetch(record);
                __builtin_prefetch(record + 64);
                __builtin_prefetch(record + sizeof(HotBody) - 1);
              }
              active[count] = static_cast<std::uint32_t>(k);
              active_i[count] = &a;
              active_j[count++] = &b;
            }
          };
          if (prefetch_bodies)
            collect.template operator()<true>();
          else
            collect.template operator()<false>();
          for (int extra = count; count > 0 && extra % kPackLanes != 0; ++extra) {
            active[extra] = active[count - 1];
            active_i[extra] = active_i[count - 1];
            active_j[extra] = active_j[count - 1];
          }
          for (int start = 0; start < count; start += kPackLanes) {
            // The pack's pairs and bodies, read in place from the block's arrays.
            const std::uint32_t* const pair = &active[static_cast<std::size_t>(start)];
            const BodyPacks<HotBody> i{&active_i[static_cast<std::size_t>(start)]};
            const BodyPacks<HotBody> j{&active_j[static_cast<std::size_t>(start)]};
            const Vec3<Pack> position_i = i(&HotBody::position);
            const std::array<Pack, 4> spin_and_radius_i = i.spin_and_radius();
            const std::array<Pack, 4> spin_and_radius_j = j.spin_and_radius();
            // j's image: per lane the same sum as j's position + offset one pair at a time. Where
            // no pair of the pack crosses the box (most packs), j's position itself: x + 0.0 is x
            // for every x but -0.0, which no position is (rebuild_pairs wraps them into
            // [0, box), and x + dt v is -0.0 only where x is).
            int shifted = 0;
            for (int lane = 0; lane < kPackLanes; ++lane)
              shifted |= image_code[pair[lane]] ^ ImageShifts::kNoShift;
            const Vec3<Pack> image =
                shifted != 0 ? Vec3<Pack>(j(&HotBody::position) + vector_pack_of([&](int l) {
                                            return shifts.shift[image_code[pair[l]]];
                                          }))
                             : j(&HotBody::position);
            const auto g = sphere_sphere_geometry<Pack>(position_i, spin_and_radius_i[3], i.mass(),
                                                        image, spin_and_radius_j[3], j.mass());
            const auto kinematics =
                packed.kinematics(g, i(&HotBody::predicted_velocity), i(&HotBody::predicted_spin),
                                  j(&HotBody::predicted_velocity), j(&HotBody::predicted_spin));
            const auto spin = [](const std::array<Pack, 4>& rows) {
              return Vec3<Pack>(rows[0], rows[1], rows[2]);
            };
            const auto moved = packed.kinematics(g, i(&HotBody::velocity), spin(spin_and_radius_i),
                                                 j(&HotBody::velocity), spin(spin_and_radius_j));
            std::array<PairHistory::Sliding*, kPackLanes> lane_sliding;
            std::array<PairHistory::Rest*, kPackLanes> lane_rest;
            for (int lane = 0; lane < kPackLanes; ++lane) {
              lane_sliding[lane] = &history.sliding[pair[lane]];
              lane_rest[lane] = &history.rest[pair[lane]];
            }
            ContactState<Pack> state = gather_states<Law>(lane_sliding, lane_rest);
            const auto f = packed(g, kinematics, state, dt, kelvin, &moved);
            scatter_states<Law>(state, lane_sliding, lane_rest);
            // virial_of on the pack: per lane the operations of one pair at a time.
            const Pack pair_virial = virial_of(f.force_on_i, position_i, image);
            const int lanes = std::min(kPackLanes, count - start);
            const auto add_lanes = [&]<bool kWholeList>() {
              for (int lane = 0; lane < lanes; ++lane) {
                const std::size_t k = pair[lane];
                add_pair.template operator()<kWholeList>(k, lane_of(f.force_on_i, lane),
                                                         lane_of(f.torque_on_i, lane),
                                                         lane_of(f.torque_on_j, lane));
                // A local: read back through the byte array, the flag is loaded again after the
                // store (a byte may alias anything).
                const bool lane_engaged = f.active.lane(lane);
                engaged[k] = lane_engaged;
                virial[k] = lane_engaged ? pair_virial.lane(lane) : 0.0;
              }
            };
            if (whole_list)
              add_lanes.template operator()<true>();
            else
              add_lanes.template operator()<false>();
          }
        }
      }
#endif
      if (!evaluated_in_packs)
      for (std::size_t k = begin; k < end; ++k) {
        const std::uint32_t i = first[k], j = second[k];
        const HotBody& a = hot[i];
        const HotBody& b = hot[j];
        const Vec3<double> image = b.position + shifts.shift[image_code[k]];
        if (passed_over(k)) continue;
        ContactState<double> state = history.get(k);
        const auto g = sphere_sphere_geometry(a.position, a.radius, a.mass, image, b.radius, b.mass);
        // Dashpots see the predicted end-of-step velocities, springs the half-step ones (as the
        // two-body integrator).
        const auto kinematics = pair_evaluate.kinematics(g, a.predicted_velocity, a.predicted_spin,
                                                         b.predicted_velocity, b.predicted_spin);
        const auto moved = pair_evaluate.kinematics(g, a.velocity, a.spin, b.velocity, b.spin);
        const auto f = pair_evaluate(g, kinematics, state, dt, kelvin, &moved);
        history.set(k, state);
        if (whole_list)
          add_pair.template operator()<true>(k, f.force_on_i, f.torque_on_i, f.torque_on_j);
        else
          add_pair.template operator()<false>(k, f.force_on_i, f.torque_on_i, f.torque_on_j);
        engaged[k] = state.in_contact;
        virial[k] = state.in_contact ? virial_of(f.force_on_i, a.position, image) : 0.0;
      }
      if (balanced) pair_busy_[static_cast<std::size_t>(thread)] = omp_get_wtime() - region_start;
    });
  }
  // The totals of the particles whose pairs two threads shared are summed, and velocity Verlet's
  // closing half kick given, by the next step's drift or by close_step (the step is left open).
  if (pair_share.size() == static_cast<std::size_t>(region_threads) + 1)
    open_pair_bounds_ = pair_share;
  else
    open_pair_bounds_ = {0, pair_count};  // one share: the first thread took the whole list
  step_open_ = true;
  open_half_kick_ = half_kick;
  forces_ready_ = true;
  adjust_pair_shares();
}

void Bed::records_to_arrays() const {
  if (!arrays_behind_records_) return;
  arrays_behind_records_ = false;
  auto& P = particles_;
  for (std::size_t p = 0; p < P.size(); ++p) {
    const HotBody& record = hot_[p];
    P.velocity[p] = record.velocity;
    P.spin[p] = record.spin;
    P.predicted_velocity[p] = record.predicted_velocity;
    P.predicted_spin[p] = record.predicted_spin;
  }
}

void Bed::close_step() const {
  records_to_arrays();
  if (!step_open_) return;
  step_open_ = false;
  auto& P = particles_;
  const OpenStep open = open_step(pairs_, open_pair_bounds_, open_half_kick_);
  bool finite = true;
  for (std::size_t p = 0; p < P.size(); ++p) {
    Vec3<double> force = P.force[p], torque = P.torque[p];
    if (add_stored_sides(open, p, force, torque)) {
      P.force[p] = force;
      P.torque[p] = torque;
    }
    if (open.half_kick > 0.0)
      finite = closing_kick(open, p, force, torque, P.inverse_mass.data(), P.inverse_inertia.data(),
                            P.velocity[p], P.spin[p]) &&
               finite;
  }
  if (!finite) throw Error(unstable_message(time_));
}

// Velocity Verlet (Allen & Tildesley 1987) with the two-body integrator's treatment of the
// velocity-dependent forces: dashpots see the end-of-step predictor v(t) + dt a(t), the springs
// advance by the half-step velocities v(t) + dt/2 a(t) that moved the particles.
void Bed::step() {
  auto& P = particles_;
  const std::size_t n = P.size();
  PairLoopTrial& trial = pair_loop_trial_;
  const bool timing = pair_loop_ == PairLoop::timed && law_has_packed_form_ && !trial.decided;
  const double started = timing ? omp_get_wtime() : 0.0;
  if (!forces_ready_) {
    close_step();
    P.predicted_velocity = P.velocity;
    P.predicted_spin = P.spin;
    compute_forces(0.0, pairs_valid(), false, false);
  }
  const double half = 0.5 * dt_;
  // The drift first ends the last step as close_step would (the shared particles' sums, the
  // closing half kick), then gives the opening half kick and moves the particles. It also packs the pair loop's
  // record of each particle, starts its totals with gravity, drag, the base wall and the indenter
  // at the new position, and finds the largest move since the pair list was built (one pass over
  // the particles instead of five).
  const bool closes = step_open_;
  step_open_ = false;
  const OpenStep open = open_step(pairs_, open_pair_bounds_, open_half_kick_);
  bool finite = true;
  const bool list_built = built_at_.size() == n;
  const double dt = dt_;
  double largest_move_squared = 0.0;
  hot_.resize(n);
  indenter_centre_ += dt * indenter_velocity_;
  const BodyLoads body_loads = body_loads_for(dt);
  // bed_bench, alternating rounds against the drift reading and writing the velocity and spin
  // arrays (docs/performance.md, session 26): linear:1:1 0.948 of the time (eight rounds),
  // linear:1:2 0.960, linear:64:1 0.92 (with the records then not streamed: streamed, 1.085).
  const bool from_records = arrays_behind_records_;
  // Each thread drifts the particles whose pairs its share of the last pair loop was listed
  // under (the first pair of share t is listed under particle drift_split_[t]), so that its
  // drift reads the totals its own pair loop added to: split into equal halves, about 40
  // particles a step were drifted by the other core (bed_bench --only linear:1:2, eight
  // alternating rounds on a VM whose cores were ~350 ns apart: 0.981 of the time, the chapter's
  // bed law 0.978; ~100 ns apart: 0.993 and 1.006, and 0.978; docs/performance.md, session 27).
  // Which thread drifts a particle changes no result.
  drift_split_.clear();
  if (open_pair_bounds_.size() > 2) {
    for (const std::size_t bound : open_pair_bounds_) drift_split_.push_back(listed_under(bound));
    drift_split_.front() = 0;
  }
  with_loop_law(wall_law_, [&](const auto& wall_evaluate) CONTACTCAL_FLATTEN {
    double move_squared = 0.0;  // a local: OpenMP reduces into it, not through a reference
    bool closed_finite = true;
#pragma omp parallel num_threads(threads_) reduction(max : move_squared) reduction(&& : closed_finite)
    {
      // Each thread's own copies of the loads, pointers and step sizes, as in the pair loop
      // (compute_forces): read through the parallel region's shared variables they were loaded
      // again after every store of a vector (an Eigen packet may alias anything).
      const BodyLoads loads = body_loads;
      const OpenStep last = open;
      const double half_step = half, step = dt;
      const bool check_moves = list_built, close_last = closes;
      const bool sums = close_last && last.shares > 1, kicks = close_last && last.half_kick > 0.0;
      const double* const inverse_mass = P.inverse_mass.data();
      const double* const inverse_inertia = P.inverse_inertia.data();
      const double* const radius = P.radius.data();
      const double* const mass = P.mass.data();
      const Vec3<double>* const force = P.force.data();
      const Vec3<double>* const torque = P.torque.data();
      const Vec3<double>* const built_at = built_at_.data();
      bool thread_finite = true;
      Vec3<double>* const position = P.position.data();
      const Vec3<double>* const velocity = P.velocity.data();
      const Vec3<double>* const spin = P.spin.data();
      HotBody* const hot = hot_.data();
      const bool motion_from_records = from_records;
      // Where the records outgrow a core's L2, and the drift does not read them, the pair loop
      // reads them back from memory anyway: written past the caches (stream_record). bed_bench
      // --only linear:64:1, one binary switched by a variable, four rounds: 1.06x, and 1.10x with
      // the predictions left out of the arrays too (below); both with the wall prefetch, four
      // alternating rounds against 8fa8288: 1.16..1.25x.
      const bool stream_records =
          !motion_from_records && n * sizeof(HotBody) > (std::size_t{1} << 20);
      // Where the wall's histories outgrow a core's L2, as for the pair loop's bodies.
      // bed_bench --only linear:64:1, five alternating rounds against 8fa8288: 1.12x (1.11..1.24);
      // the distance (8 to 64 particles) made no difference.
      const bool prefetch_wall_states =
          loads.base_wall && n * sizeof(ContactState<double>) > (std::size_t{1} << 20);
      constexpr std::size_t kWallPrefetchAhead = 16;
      const int thread = omp_get_thread_num(), threads = omp_get_num_threads();
      const bool split_by_pairs = drift_split_.size() == static_cast<std::size_t>(threads) + 1;
      const std::size_t first = split_by_pairs ? drift_split_[static_cast<std::size_t>(thread)]
                                               : share_of(thread, threads, n);
      const std::size_t end = split_by_pairs ? drift_split_[static_cast<std::size_t>(thread) + 1]
                                             : share_of(thread + 1, threads, n);
      for (std::size_t p = first; p < end; ++p) {
        Vec3<double> total_force = force[p], total_torque = torque[p];
        if (sums) add_stored_sides(last, p, total_force, total_torque);
        // The half-step velocity and spin of the last drift, from its record, or from the arrays
        // after records_to_arrays (which the caller may then have changed).
        Vec3<double> last_velocity = motion_from_records ? hot[p].velocity : velocity[p];
        Vec3<double> last_spin = motion_from_records ? hot[p].spin : spin[p];
        if (kicks)
          thread_finite = closing_kick(last, p, total_force, total_torque, inverse_mass,
                                       inverse_inertia, last_velocity, last_spin) &&
                          thread_finite;
        const Vec3<double> dv = (half_step * inverse_mass[p]) * total_force;
        const Vec3<double> dw = (half_step * inverse_inertia[p]) * total_torque;
        const Vec3<double> v = last_velocity + dv, w = last_spin + dw;
        const Vec3<double> x = position[p] + step * v;
        position[p] = x;
        // pack_hot, from the values at hand: calling it reloads the arrays (callgrind: the drift
        // then takes 240 M instructions instead of 156 M, bed_bench --only linear:1:1 --quick).
        // The velocities, spins and predictions go to the record only (records_to_arrays): the
        // positions stay in the arrays too, where the pair loop's reach test reads them.
        const auto record = [&] {
          return HotBody{.position = x,
                         .predicted_velocity = v + dv,
                         .predicted_spin = w + dw,
                         .velocity = v,
                         .spin = w,
                         .radius = radius[p],
                         .mass = mass[p]};
        };
        const HotBody* body = &hot[p];
        HotBody streamed;
        if (stream_records) {
          // start_totals then reads the local copy: a load from a line just streamed waits for
          // the line to reach memory.
          streamed = record();
          stream_record(&hot[p], streamed);
          body = &streamed;
        } else {
          hot[p] = record();
        }
        // The base wall's histories are read only for the bottom layer's particles, a few lines
        // in each column of cells: too sparse for the hardware's prefetcher to find, so each was
        // a miss to memory on large beds (perf: half the drift's samples on the 139392 bed).
        if (prefetch_wall_states && p + kWallPrefetchAhead < n &&
            loads.wall_engaged[p + kWallPrefetchAhead]) {
          const char* const history =
              reinterpret_cast<const char*>(&loads.wall_states[p + kWallPrefetchAhead]);
          __builtin_prefetch(history);
          __builtin_prefetch(history + 64);
          __builtin_prefetch(history + sizeof(ContactState<double>) - 1);
        }
        // After the old force was read: the totals of the new step begin here.
        start_totals(loads, wall_evaluate, p, *body);
        if (check_moves) move_squared = std::max(move_squared, (x - built_at[p]).squaredNorm());
      }
      // The streamed records reach memory before the other thread's pair loop reads them (the
      // loop has no barrier of its own: the region's ends it).
      if (stream_records) stream_fence();
      closed_finite = thread_finite;
    }
    largest_move_squared = move_squared;
    finite = closed_finite;
  });
  arrays_behind_records_ = true;
  // The last step's closing kick gave a non-finite velocity: reported at that step's end time.
  if (!finite) throw Error(unstable_message(time_));
  time_ += dt;
  ++steps_;
  // Verlet list: valid while no particle moved more than half the skin (as pairs_valid()).
  // The forces at the new positions; the closing half kick v += dt/2 a(t + dt) is left open.
  compute_forces(dt, list_built && largest_move_squared <= 0.25 * skin_ * skin_, true, true, half);
  if (physics_.lateral_relaxation > 0.0) relax_lateral_stress();
  if (timing) {
    // The fastest step of each loop: a step that rebuilt the pair list or was slowed by the
    // machine does not count against its loop.
    double& fastest = trial.fastest[trial.block % 2];
    fastest = std::min(fastest, omp_get_wtime() - started);
    if (++trial.step == PairLoopTrial::kSteps) {
      trial.step = 0;
      if (++trial.block == PairLoopTrial::kBlocks) {
        trial.decided = true;
        trial.packs = trial.fastest[1] < trial.fastest[0];
      }
    }
  }
}

// A laterally stress-free layer (Berendsen-like, on the box side only): the box and the x, y of
// every particle are scaled by 1 + dt sigma d / (k tau_L), with d the mean diameter and k the pair
// stiffness m_ij (pi / t_c)^2, so that a layer of stiffness ~k/d relaxes its lateral stress in
// about tau_L. Images and the Verlet reference scale alike, so the pair list stays valid.
void Bed::relax_lateral_stress() {
  auto& P = particles_;
  const std::size_t n = P.size();
  if (n == 0 || pairs_.size() == 0) return;
  double mean_radius = 0.0, mean_mass = 0.0;
  for (std::size_t p = 0; p < n; ++p) {
    mean_radius += P.radius[p] / static_cast<double>(n);
    mean_mass += P.mass[p] / static_cast<double>(n);
  }
  const double stiffness = 0.5 * mean_mass * std::pow(std::numbers::pi / collision_time_, 2);
  const double strain =
      dt_ * lateral_stress() * 2.0 * mean_radius / (stiffness * physics_.lateral_relaxation);
  const double scale = 1.0 + strain;
  box_ *= scale;
  auto stretch = [&](Vec3<double>& x) {
    x.x() *= scale;
    x.y() *= scale;
  };
  for (auto& x : P.position) stretch(x);
  for (auto& x : built_at_) stretch(x);
  // The pairs' image shifts are multiples of the box side (ImageShifts): they follow it.
  indenter_centre_.x() *= scale;
  indenter_centre_.y() *= scale;
}

double Bed::lateral_stress() const {
  double virial = 0.0;
  for (std::size_t k = 0; k < pairs_.size(); ++k) virial += pairs_.virial[k];
  const double volume = box_ * box_ * layer_thickness();
  return volume > 0.0 ? virial / (2.0 * volume) : 0.0;
}

double Bed::kinetic_energy() const {
  close_step();
  const auto& P = particles_;
  double energy = 0.0;
  for (std::size_t p = 0; p < P.size(); ++p)
    energy += 0.5 * P.mass[p] * P.velocity[p].squaredNorm() +
              0.5 * P.spin[p].squaredNorm() / P.inverse_inertia[p];
  return energy;
}

Vec3<double> Bed::momentum() const {
  close_step();
  Vec3<double> total = Vec3<double>::Zero();
  for (std::size_t p = 0; p < particles_.size(); ++p)
    total += particles_.mass[p] * particles_.velocity[p];
  return total;
}

ContactGeometry<double> Bed::pair_geometry(std::size_t k) const {
  const auto& P = particles_;
  const std::uint32_t i = pairs_.i[k], j = pairs_.j[k];
  const Vec3<double> image = P.position[j] + ImageShifts(box_).shift[pairs_.image[k]];
  return sphere_sphere_geometry(P.position[i], P.radius[i], P.mass[i], image, P.radius[j],
                                P.mass[j]);
}

ContactGeometry<double> Bed::wall_geometry(std::size_t p) const {
  const auto& P = particles_;
  return base_wall_geometry(P.position[p], P.radius[p], P.mass[p]);
}

double Bed::largest_overlap_ratio() const {
  const auto& P = particles_;
  double largest = 0.0;
  for (std::size_t k = 0; k < pairs_.size(); ++k)
    largest = std::max(largest, pair_geometry(k).overlap /
                                    std::min(P.radius[pairs_.i[k]], P.radius[pairs_.j[k]]));
  if (base_wall_)
    for (std::size_t p = 0; p < P.size(); ++p)
      largest = std::max(largest, wall_geometry(p).overlap / P.radius[p]);
  return largest;
}

Bed::NeckStatistics Bed::neck_statistics() const {
  const auto* plastic = std::get_if<LudingPlasticNormal<double>>(&pair_model_.normal);
  NeckStatistics out;
  double sum = 0.0, sum_squares = 0.0, plastic_sum = 0.0, reference_sum = 0.0;
  std::size_t capped = 0, reference_count = 0;
  for (std::size_t k = 0; k < pairs_.size(); ++k) {
    // The contact's own geometry: x = sqrt(r_bar delta) as the sinter law sees it.
    const auto g = pair_geometry(k);
    if (!(g.overlap > 0.0)) continue;
    const double neck = g.neck_radius();
    if (std::binary_search(neck_reference_.begin(), neck_reference_.end(), id_key(k))) {
      reference_sum += neck;
      ++reference_count;
    }
    sum += neck;
    sum_squares += neck * neck;
    ++out.contacts;
    if (plastic) {
      const double plastic_overlap = pairs_.state.rest[k].plastic_overlap;
      plastic_sum += plastic_overlap / plastic->delta_max;
      if (plastic_overlap >= plastic->delta_max * (1.0 - 1e-9)) ++capped;
    }
  }
  if (reference_count > 0) out.mean_of_reference = reference_sum / static_cast<double>(reference_count);
  if (out.contacts == 0) return out;
  const double count = static_cast<double>(out.contacts);
  out.mean = sum / count;
  out.spread = std::sqrt(std::max(0.0, sum_squares / count - out.mean * out.mean));
  out.plastic_fraction = plastic_sum / count;
  out.capped_fraction = static_cast<double>(capped) / count;
  return out;
}

std::uint64_t Bed::id_key(std::size_t k) const {
  const std::uint32_t a = particles_.id[pairs_.i[k]], b = particles_.id[pairs_.j[k]];
  return (std::uint64_t{std::min(a, b)} << 32) | std::max(a, b);
}

void Bed::mark_neck_reference() {
  neck_reference_.clear();
  for (std::size_t k = 0; k < pairs_.size(); ++k)
    if (pair_geometry(k).overlap > 0.0) neck_reference_.push_back(id_key(k));
  std::sort(neck_reference_.begin(), neck_reference_.end());
}

std::vector<int> Bed::contacts_per_particle() const {
  std::vector<int> contacts(particles_.size(), 0);
  for (std::size_t k = 0; k < pairs_.size(); ++k)
    if (pair_geometry(k).overlap > 0.0) {
      ++contacts[pairs_.i[k]];
      ++contacts[pairs_.j[k]];
    }
  return contacts;
}

double Bed::coordination_number() const {
  if (particles_.size() == 0) return 0.0;
  double sum = 0.0;
  for (int c : contacts_per_particle()) sum += c;
  return sum / static_cast<double>(particles_.size());
}

double Bed::layer_thickness() const {
  if (particles_.size() == 0) return 0.0;
  double sum = 0.0;
  for (const auto& x : particles_.position) sum += x.z();
  return 2.0 * sum / static_cast<double>(particles_.size());
}

double Bed::first_touch_height(double x, double y, double radius) const {
  const auto& P = particles_;
  double highest = 0.0;
  const Vec3<double> above(x, y, 0.0);
  for (std::size_t p = 0; p < P.size(); ++p) {
    const Vec3<double> image = P.position[p] + periodic_offset(above, P.position[p]);
    const double lateral2 = (image - above).head<2>().squaredNorm();
    const double reach = radius + P.radius[p];
    if (lateral2 < reach * reach)
      highest = std::max(highest, image.z() + std::sqrt(reach * reach - lateral2));
  }
  return highest;
}

// ---- restart state ---------------------------------------------------------------------------

using namespace binary_io;

void Bed::save_state(std::vector<char>& out) const {
  close_step();
  put(out, time_);
  put(out, box_);
  put(out, static_cast<std::uint64_t>(steps_));
  put(out, static_cast<std::uint64_t>(rebuilds_));
  put(out, physics_);
  put(out, static_cast<std::uint8_t>(base_wall_ | (indenter_ << 1) | (forces_ready_ << 2)));
  put(out, indenter_radius_);
  put(out, indenter_centre_);
  put(out, indenter_velocity_);
  const auto& P = particles_;
  for (const auto* v : {&P.position, &P.velocity, &P.spin, &P.force, &P.torque,
                        &P.predicted_velocity, &P.predicted_spin})
    put_vector(out, *v);
  for (const auto* v : {&P.radius, &P.mass, &P.inverse_mass, &P.inverse_inertia}) put_vector(out, *v);
  put_vector(out, P.id);
  put_vector(out, pairs_.i);
  put_vector(out, pairs_.j);
  {
    // The shifts as vectors, as before they were coded (the file format is kept).
    const ImageShifts shifts(box_);
    std::vector<Vec3<double>> offsets(pairs_.size());
    for (std::size_t k = 0; k < offsets.size(); ++k) offsets[k] = shifts.shift[pairs_.image[k]];
    put_vector(out, offsets);
  }
  // The histories as whole ContactStates, as before they were split (the file format is kept).
  std::vector<ContactState<double>> histories(pairs_.state.size());
  for (std::size_t k = 0; k < histories.size(); ++k) histories[k] = pairs_.state.get(k);
  put_vector(out, histories);
  // The particles' totals above hold the pair forces of the last evaluation; of them per pair
  // only what lateral_stress() reads.
  put_vector(out, pairs_.virial);
  put_vector(out, pairs_.first_entry);
  put_vector(out, pairs_.entries);
  put_vector(out, built_at_);
  put_vector(out, wall_states_);
  put_vector(out, indenter_contacts_.state);
  put_vector(out, indenter_contacts_.force);
  put_vector(out, indenter_contacts_.torque);
  put_vector(out, neck_reference_);
}

void Bed::load_state(binary_io::Reader& in) {
  step_open_ = false;  // the file holds a closed step
  arrays_behind_records_ = false;
  get(in, time_);
  get(in, box_);
  if (!(box_ > 0.0) || !std::isfinite(box_)) throw InputError("restart file is inconsistent (box side)");
  std::uint64_t count = 0;
  get(in, count);
  steps_ = count;
  get(in, count);
  rebuilds_ = count;
  StagePhysics physics;
  get(in, physics);
  set_physics(physics);
  std::uint8_t flags = 0;
  get(in, flags);
  base_wall_ = flags & 1u;
  indenter_ = flags & 2u;
  get(in, indenter_radius_);
  get(in, indenter_centre_);
  get(in, indenter_velocity_);
  auto& P = particles_;
  for (auto* v : {&P.position, &P.velocity, &P.spin, &P.force, &P.torque, &P.predicted_velocity,
                  &P.predicted_spin})
    get_vector(in, *v);
  for (auto* v : {&P.radius, &P.mass, &P.inverse_mass, &P.inverse_inertia}) get_vector(in, *v);
  get_vector(in, P.id);
  get_vector(in, pairs_.i);
  get_vector(in, pairs_.j);
  std::vector<Vec3<double>> offsets;
  get_vector(in, offsets);
  pairs_.image.resize(offsets.size());
  for (std::size_t k = 0; k < offsets.size(); ++k) {
    pairs_.image[k] = ImageShifts::code_of(offsets[k], box_);
    if (pairs_.image[k] == ImageShifts::kCodes)
      throw InputError("restart file is inconsistent (pair " + std::to_string(k) +
                       "'s periodic image shift is (" + detail::format_number(offsets[k].x()) +
                       ", " + detail::format_number(offsets[k].y()) + ", " +
                       detail::format_number(offsets[k].z()) + ") m; expected -L, 0 or L in x and " +
                       "y and 0 in z, with the box side L = " + detail::format_number(box_) + " m)");
  }
  {
    std::vector<ContactState<double>> histories;
    get_vector(in, histories);
    pairs_.state.resize(histories.size());
    for (std::size_t k = 0; k < histories.size(); ++k) pairs_.state.set(k, histories[k]);
  }
  get_vector(in, pairs_.virial);
  get_vector(in, pairs_.first_entry);
  get_vector(in, pairs_.entries);
  get_vector(in, built_at_);
  get_vector(in, wall_states_);
  wall_engaged_.resize(wall_states_.size());
  for (std::size_t p = 0; p < wall_states_.size(); ++p) wall_engaged_[p] = wall_states_[p].in_contact;
  get_vector(in, indenter_contacts_.state);
  get_vector(in, indenter_contacts_.force);
  get_vector(in, indenter_contacts_.torque);
  get_vector(in, neck_reference_);
  const std::size_t n = P.size();
  // A bed saved before its first pair list has no entries yet: none per particle.
  if (pairs_.size() == 0 && pairs_.first_entry.empty()) pairs_.first_entry.assign(n + 1, 0);
  if (P.velocity.size() != n || wall_states_.size() != n || indenter_contacts_.state.size() != n ||
      indenter_contacts_.force.size() != n || indenter_contacts_.torque.size() != n ||
      pairs_.first_entry.size() != n + 1 ||
      pairs_.j.size() != pairs_.size() || pairs_.image.size() != pairs_.size() ||
      pairs_.state.size() != pairs_.size() || pairs_.virial.size() != pairs_.size())
    throw InputError("restart file is inconsistent (array sizes differ)");
  for (std::size_t k = 0; k < pairs_.size(); ++k)
    if (pairs_.i[k] >= n || pairs_.j[k] >= n || pairs_.i[k] == pairs_.j[k])
      throw InputError("restart file is inconsistent (a pair of particles that do not exist)");
  if (!pairs_.index_slots())
    throw InputError("restart file is inconsistent (the per-particle pair entries)");
  pairs_.engaged.resize(pairs_.size());
  pairs_.load.assign(2 * pairs_.size(), PairList::Load{Vec3<double>::Zero(), Vec3<double>::Zero()});
  for (std::size_t k = 0; k < pairs_.size(); ++k) {
    pairs_.engaged[k] = pairs_.state.sliding[k].in_contact;
    if (!pairs_.engaged[k]) pairs_.virial[k] = 0.0;  // as the force loop leaves it
  }
  forces_ready_ = flags & 4u;
  pair_share_rebuild_ = std::numeric_limits<std::size_t>::max();  // another list: rebalanced
}

}  // namespace contactcal::dem
