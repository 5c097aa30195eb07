#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstring>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <random>
#include <thread>

#include <omp.h>
#include <unistd.h>

#include "contactcal/data/parameter_file.h"
#include "contactcal/dem/stages.h"
#include "contactcal/experiments/sinter.h"
#include "stream_record.h"
#include "test_helpers.h"

namespace contactcal::dem {
namespace {

// The chapter's bed contact (data/sets/params/polystyrene_sinter.json): plastic, adhesive,
// tau = 666 s unless overridden.
ParameterSet bed_contact(const std::vector<std::string>& overrides = {}) {
  return read_parameter_file(std::string(CONTACTCAL_SOURCE_DIR) +
                                 "/data/sets/params/polystyrene_sinter.json",
                             overrides);
}

std::filesystem::path scratch(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("contactcal_bed_test_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  return dir;
}

// The whole content of `file`.
std::string bytes_of(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

BedConfig small_bed(double particles) {
  BedConfig config = testing::with_defaults<BedConfig>();
  config.particles = particles;
  config.threads = 1;  // ctest runs tests side by side on the two cores
  return config;
}

double last(const Curve& c, const std::string& column) { return c.column(column).values.back(); }

// The single-contact sinter protocol held at its hold temperature for `hold_time`, every 0.5 s.
Curve isothermal_sinter(const ParameterSet& p, double hold_time) {
  SinterConfig protocol = testing::with_defaults<SinterConfig>();
  protocol.start_temperature = protocol.end_temperature = protocol.hold_temperature;
  protocol.hold_time = hold_time;
  protocol.time_step = 0.01;
  protocol.output_interval = 0.5;
  return simulate_sinter(p, protocol);
}

// Linear interpolation of y(x) at x0 (x increasing).
double interpolate(const std::vector<double>& x, const std::vector<double>& y, double x0) {
  for (std::size_t k = 1; k < x.size(); ++k)
    if (x0 <= x[k]) return y[k - 1] + (y[k] - y[k - 1]) * (x0 - x[k - 1]) / (x[k] - x[k - 1]);
  return y.back();
}

// A gas of `n` particles in a periodic box without walls or gravity, with random velocities of
// zero sum: collisions with adhesion and friction, nothing from outside.
Bed periodic_gas(std::size_t n, int threads, const std::vector<std::string>& overrides = {}) {
  BedConfig config = small_bed(static_cast<double>(n));
  config.threads = threads;
  Bed bed(bed_contact(overrides), config);
  bed.insert_random();
  bed.set_walls(false);
  StagePhysics physics;  // adhesion on, no gravity, no drag
  bed.set_physics(physics);
  std::mt19937_64 rng(7);
  std::normal_distribution<double> speed(0.0, 2e-5);  // [m/s]: overlaps of a few % of r
  const Particles& P = bed.particles();
  std::vector<Vec3<double>> velocity(n), spin(n);
  Vec3<double> sum = Vec3<double>::Zero();
  double mass = 0.0;
  for (std::size_t p = 0; p < n; ++p) {
    velocity[p] = Vec3<double>(speed(rng), speed(rng), speed(rng));
    spin[p] = Vec3<double>(speed(rng), speed(rng), speed(rng)) / P.radius[p];
    sum += P.mass[p] * velocity[p];
    mass += P.mass[p];
  }
  for (std::size_t p = 0; p < n; ++p) bed.set_motion(p, velocity[p] - sum / mass, spin[p]);
  return bed;
}

// Rolling and torsion on: the full chapter law (with the default bed law's plastic, adhesive and
// sintering slots).
const std::vector<std::string> kWithTorques = {
    "rolling.model=linear", "rolling.stiffness=87.8", "rolling.mu=0.01",
    "torsion.model=linear", "torsion.stiffness=87.8", "torsion.mu=0.01"};

TEST(Bed, PeriodicBoxConservesMomentum) {
  // Every pair force acts equally and oppositely; the sum can only carry round-off. Issue: 1e-12
  // relative to the sum of |m v|.
  for (const auto& overrides : {std::vector<std::string>{}, kWithTorques}) {
    Bed bed = periodic_gas(300, 1, overrides);
    const Vec3<double> start = bed.momentum();
    double scale = 0.0;
    for (std::size_t p = 0; p < bed.particles().size(); ++p)
      scale += bed.particles().mass[p] * bed.particles().velocity[p].norm();
    for (int s = 0; s < 3000; ++s) bed.step();
    EXPECT_GT(bed.coordination_number(), 0.0) << "no collisions: the test would prove nothing";
    EXPECT_GT(bed.rebuilds(), 1u) << "no pair-list rebuild crossed";
    EXPECT_LT((bed.momentum() - start).norm() / scale, 1e-12) << overrides.size() << " overrides";
  }
}

TEST(Bed, FreeFallFollowsTheClosedFormWhereverTheStepIsRead) {
  // One particle, no walls, gravity only: velocity Verlet is exact for a constant force, so
  // v_z = -g t and z = z0 - g t^2 / 2 after every step, to round-off (1e-12 relative: 250 steps'
  // rounding of a few ulps each). A step leaves its closing half kick to the next step's drift
  // (Bed::close_step); reading the particles closes it. Read after every 7th step, the steps
  // between are closed by the drift: a velocity left half a kick (g dt / 2) short, or kicked
  // twice, would miss by 1/(2 s) of g t at step s, far beyond the tolerance.
  Bed bed(bed_contact(), small_bed(200));
  const double z0 = 50e-6, g = 9.81;
  bed.add_particle(Vec3<double>(30e-6, 30e-6, z0), 1.5e-6);
  bed.set_walls(false);
  StagePhysics physics;
  physics.gravity = g;
  bed.set_physics(physics);
  const double mass = bed.particles().mass[0];
  for (int s = 1; s <= 250; ++s) {
    bed.step();
    if (s % 7 != 0) continue;
    const double t = bed.time();
    EXPECT_NEAR(bed.particles().velocity[0].z(), -g * t, 1e-12 * g * t) << "step " << s;
    EXPECT_NEAR(bed.particles().position[0].z(), z0 - 0.5 * g * t * t, 1e-12 * z0) << "step " << s;
    EXPECT_NEAR(bed.kinetic_energy(), 0.5 * mass * g * g * t * t, 1e-11 * 0.5 * mass * g * g * t * t)
        << "step " << s;
  }
}

TEST(Bed, AMotionSetBetweenStepsIsTheOneTheNextDriftMovesWith) {
  // The drift reads each particle's last half-step velocity and spin from the pair loop's
  // record (Bed::records_to_arrays), except after the arrays were brought up to date, which the
  // caller may then change. One free particle under gravity, stepped 40 times unread (the
  // records hold its motion), then given a new velocity and spin: velocity Verlet is exact for a
  // constant force, so v = v1 - g (t - t1) and x = x1 + v1 (t - t1) - g (t - t1)^2 / 2 after,
  // to round-off (1e-12 relative). A drift that kept the record's old velocity (12 mm/s down
  // against 2 mm/s up and 1 mm/s along x) misses by far more.
  Bed bed(bed_contact(), small_bed(200));
  const double g = 9.81;
  bed.add_particle(Vec3<double>(30e-6, 30e-6, 50e-6), 1.5e-6);
  bed.set_walls(false);
  StagePhysics physics;
  physics.gravity = g;
  bed.set_physics(physics);
  for (int s = 0; s < 40; ++s) bed.step();
  const Vec3<double> x1 = bed.particles().position[0], v1(1e-3, 0.0, 2e-3), w1(0.0, 50.0, 0.0);
  const double t1 = bed.time();
  bed.set_motion(0, v1, w1);
  for (int s = 1; s <= 30; ++s) {
    bed.step();
    const double t = bed.time() - t1;
    const Particles& P = bed.particles();
    EXPECT_NEAR(P.velocity[0].x(), v1.x(), 1e-12 * v1.x()) << "step " << s;
    // Relative to the larger of the two terms: v_z passes through zero at t = v1_z / g.
    EXPECT_NEAR(P.velocity[0].z(), v1.z() - g * t, 1e-12 * std::max(v1.z(), g * t))
        << "step " << s;
    EXPECT_NEAR(P.position[0].x(), x1.x() + v1.x() * t, 1e-12 * x1.x()) << "step " << s;
    EXPECT_NEAR(P.position[0].z(), x1.z() + v1.z() * t - 0.5 * g * t * t, 1e-12 * x1.z())
        << "step " << s;
    EXPECT_EQ(P.spin[0], w1) << "step " << s;
    // Unread for five steps after the first, so that the records carry the motion again.
    if (s == 1)
      for (int quiet = 0; quiet < 5; ++quiet) bed.step();
  }
}

TEST(Bed, ReadingTheParticlesBetweenStepsChangesNoBit) {
  // A step is left open (Bed::close_step: the closing half kick, and on two threads the sums of
  // the shared particles' stored sides). Closing it early, by reading the particles after every
  // step, must give the bits of closing it in the next drift, across pair-list rebuilds, on one
  // thread and on two. It also fails if a rebuild packs the records from predictions the drift
  // left only in the records (Bed::records_to_arrays left out of rebuild_pairs; checked).
  for (const int threads : {1, 2}) {
    Bed read = periodic_gas(300, threads, kWithTorques), unread = periodic_gas(300, threads, kWithTorques);
    for (int s = 0; s < 1500; ++s) {
      read.step();
      (void)read.particles();  // closes the step (Bed::close_step)
      unread.step();
    }
    EXPECT_GT(unread.rebuilds(), 2u) << "no pair-list rebuild crossed: the test would prove little";
    const Particles &a = read.particles(), &b = unread.particles();
    for (std::size_t p = 0; p < a.size(); ++p) {
      ASSERT_EQ(a.position[p], b.position[p]) << "particle " << p << ", " << threads << " threads";
      ASSERT_EQ(a.velocity[p], b.velocity[p]) << "particle " << p << ", " << threads << " threads";
      ASSERT_EQ(a.spin[p], b.spin[p]) << "particle " << p << ", " << threads << " threads";
      ASSERT_EQ(a.predicted_velocity[p], b.predicted_velocity[p]) << "particle " << p;
    }
  }
}

TEST(Bed, OneAndTwoThreadsGiveTheSameBed) {
  // Pair forces are computed independently and gathered per particle in pair order, so the
  // thread count cannot change a single bit (in packs too: a pair's lane does not depend on the
  // pairs beside it).
  for (const auto& overrides : {std::vector<std::string>{}, kWithTorques}) {
    Bed one = periodic_gas(300, 1, overrides), two = periodic_gas(300, 2, overrides);
    for (int s = 0; s < 2000; ++s) {
      one.step();
      two.step();
    }
    ASSERT_EQ(two.threads(), 2);
    for (std::size_t p = 0; p < one.particles().size(); ++p) {
      ASSERT_EQ(one.particles().position[p], two.particles().position[p]) << "particle " << p;
      ASSERT_EQ(one.particles().spin[p], two.particles().spin[p]) << "particle " << p;
    }
  }
}

TEST(Bed, FewerThreadsThanAskedForGiveTheSameBed) {
  // Called from inside another parallel region, the bed's regions get one thread where it asked
  // for two (nested regions are off): its first thread then takes the whole pair list, and the
  // step it leaves open has one share, whatever the pair owners (PairList::owner) held for the
  // two it asked for. Back on two threads, the owners are those of its own shares again. The bed
  // must stay the one-thread bed to the bit through both switches.
  ASSERT_EQ(omp_get_max_active_levels(), 1) << "nested regions would get threads: nothing tested";
  Bed one = periodic_gas(300, 1, kWithTorques), two = periodic_gas(300, 2, kWithTorques);
  for (int s = 0; s < 1500; ++s) {
    one.step();
    if (s % 500 < 250) {
#pragma omp parallel num_threads(2)
#pragma omp single
      two.step();
    } else {
      two.step();
    }
  }
  EXPECT_GT(two.rebuilds(), 2u) << "no pair-list rebuild crossed: the test would prove little";
  for (std::size_t p = 0; p < one.particles().size(); ++p) {
    ASSERT_EQ(one.particles().position[p], two.particles().position[p]) << "particle " << p;
    ASSERT_EQ(one.particles().spin[p], two.particles().spin[p]) << "particle " << p;
  }
}

TEST(Bed, ImageShiftsCodeTheNineNearestImagesAndNothingElse) {
  // The pair list keeps j's periodic image as one of nine codes (ImageShifts); a restart file
  // holds the shifts as vectors, read back through code_of.
  const double box = 6.0e-5;
  const ImageShifts shifts(box);
  for (std::uint8_t code = 0; code < ImageShifts::kCodes; ++code) {
    EXPECT_EQ(ImageShifts::code_of(shifts.shift[code], box), code);
    EXPECT_EQ(shifts.shift[code].z(), 0.0);
    // Each component exactly -L, 0 or L (as nearest_image_shift gives them: box * round(...)).
    EXPECT_EQ(shifts.shift[code].x(), box * (code % 3 - 1.0)) << int(code);
    EXPECT_EQ(shifts.shift[code].y(), box * (code / 3 - 1.0)) << int(code);
  }
  EXPECT_EQ(ImageShifts::code_of(Vec3<double>(-0.0, -0.0, 0.0), box), 4);  // box * round(-0.3)
  for (const Vec3<double>& not_an_image :
       {Vec3<double>(0.5 * box, 0.0, 0.0), Vec3<double>(2.0 * box, 0.0, 0.0),
        Vec3<double>(0.0, -box * (1.0 + 1e-15), 0.0), Vec3<double>(0.0, 0.0, box)})
    EXPECT_EQ(ImageShifts::code_of(not_an_image, box), ImageShifts::kCodes)
        << not_an_image.transpose();
}

TEST(Bed, StreamRecordWritesTheRecordsBytesAndNoOthers) {
  // A record of 17 doubles (the pair loop's) and one of 3, at a 16-byte aligned place and at one
  // 8 bytes off (every other record of 136 bytes): the same bytes as a copy, the guards around
  // untouched.
  const auto check = [](auto record, std::size_t offset) {
    using Record = decltype(record);
    double* const values = reinterpret_cast<double*>(&record);
    for (std::size_t d = 0; d < sizeof(Record) / sizeof(double); ++d)
      values[d] = 1.5 + static_cast<double>(d);
    alignas(64) unsigned char buffer[sizeof(Record) + 64];
    std::memset(buffer, 0xab, sizeof buffer);
    stream_record(reinterpret_cast<Record*>(buffer + offset), record);
    stream_fence();
    EXPECT_EQ(std::memcmp(buffer + offset, &record, sizeof(Record)), 0)
        << sizeof(Record) << " bytes at offset " << offset;
    for (std::size_t b = 0; b < sizeof buffer; ++b) {
      if (b < offset || b >= offset + sizeof(Record)) {
        ASSERT_EQ(buffer[b], 0xab) << "byte " << b << " of a guard written, offset " << offset;
      }
    }
  };
  struct Seventeen { double d[17]; };
  struct Three { double d[3]; };
  for (std::size_t offset : {0, 8, 16, 24}) {
    check(Seventeen{}, offset);
    check(Three{}, offset);
  }
}

TEST(Bed, RecordsStreamedPastTheCachesGiveTheSameBedOnOneAndTwoThreads) {
  // Above 1 MB of pair-loop records (7711 particles) the drift writes them with non-temporal
  // stores (stream_record), which the other thread's pair loop reads after the fence and the
  // region's barrier: the two threads' bed must still be the one thread's to the bit, across
  // rebuilds. (Without the fence it passed too: the barrier's locked instructions order the
  // stores on x86 as well.)
  constexpr std::size_t kParticles = 8000;
  Bed one = periodic_gas(kParticles, 1), two = periodic_gas(kParticles, 2);
  for (int s = 0; s < 300; ++s) {
    one.step();
    two.step();
  }
  ASSERT_EQ(two.threads(), 2);
  EXPECT_GT(one.rebuilds(), 1u) << "no pair-list rebuild crossed: the test would prove little";
  for (std::size_t p = 0; p < kParticles; ++p) {
    ASSERT_EQ(one.particles().position[p], two.particles().position[p]) << "particle " << p;
    ASSERT_EQ(one.particles().velocity[p], two.particles().velocity[p]) << "particle " << p;
  }
}

TEST(Bed, PackedPairLoopGivesTheOneContactLoopsBed) {
  // The packed loop is evaluate_contact on packs of pairs (contact/pack.h); each lane does the
  // one-contact arithmetic in the same order (dot products summed as dot_of does), so the two
  // loops give the same bits, which lets Bed::PairLoop::timed pick either by speed without
  // changing a result. A lane mixed up with another would move a particle by the order of an
  // overlap; a single different rounding would grow through 2000 steps of collisions to about
  // 1e-13 radii (session 14 measured 8e-14 when the dot products were summed differently).
  // The linear law, the chapter's bed law (plastic, adhesive, sintering) and the full law.
  if (!Bed::has_packed_pair_loop()) GTEST_SKIP() << "built without the packed pair loop";
  const std::vector<std::string> linear = {"normal.model=linear", "normal.stiffness=307.2",
                                           "normal.damping=0.2057", "adhesion.model=none",
                                           "sinter.model=none"};
  for (const auto& overrides : {linear, std::vector<std::string>{}, kWithTorques}) {
    Bed packed = periodic_gas(300, 1, overrides), one = periodic_gas(300, 1, overrides);
    // Sintering on (the bed's sinter stage); its rate at tau = 666 s is small but computed.
    StagePhysics sintering;
    sintering.sinter = overrides != linear;
    packed.set_physics(sintering);
    one.set_physics(sintering);
    packed.set_pair_loop(Bed::PairLoop::packed);
    one.set_pair_loop(Bed::PairLoop::one_contact);
    for (int s = 0; s < 2000; ++s) {
      packed.step();
      one.step();
    }
    ASSERT_TRUE(packed.pairs_in_packs()) << "the packed loop was not taken";
    ASSERT_FALSE(one.pairs_in_packs());
    EXPECT_GT(packed.coordination_number(), 0.0) << "no contacts: the test would prove nothing";
    const Particles& P = packed.particles();
    const Particles& O = one.particles();
    for (std::size_t p = 0; p < P.size(); ++p) {
      ASSERT_EQ(P.position[p], O.position[p]) << "particle " << p << ", " << overrides.size();
      ASSERT_EQ(P.velocity[p], O.velocity[p]) << "particle " << p << ", " << overrides.size();
      ASSERT_EQ(P.spin[p], O.spin[p]) << "particle " << p << ", " << overrides.size();
    }
  }
}

TEST(Bed, TimedPairLoopSettlesOnOneLoopAndKeepsTheBits) {
  // PairLoop::timed tries both loops on the first steps of a law and keeps the faster; the bed
  // is the same bits as with either loop throughout, and a new law (set_physics) times again.
  if (!Bed::has_packed_pair_loop()) GTEST_SKIP() << "built without the packed pair loop";
  Bed timed = periodic_gas(300, 1, {}), one = periodic_gas(300, 1, {});
  one.set_pair_loop(Bed::PairLoop::one_contact);
  bool took_packs = false, took_one = false;
  int steps = 0;
  for (; steps < 500 && !timed.pair_loop_chosen(); ++steps) {
    timed.step();
    one.step();
    (timed.pairs_in_packs() ? took_packs : took_one) = true;
  }
  EXPECT_TRUE(timed.pair_loop_chosen());
  EXPECT_TRUE(took_packs && took_one) << "the trial ran one loop only";
  EXPECT_EQ(steps, 64) << "16 blocks of 4 steps";
  for (int s = 0; s < 200; ++s) {
    timed.step();
    one.step();
  }
  for (std::size_t p = 0; p < one.particles().size(); ++p)
    ASSERT_EQ(timed.particles().position[p], one.particles().position[p]) << "particle " << p;
  timed.set_physics(StagePhysics{});
  EXPECT_FALSE(timed.pair_loop_chosen()) << "a new law is timed again";
}

TEST(Bed, DepositSettlesWithSmallOverlaps) {
  // Elastic law (linear spring-dashpot, the bed's k1 and restitution 0.5), 200 particles. Issue:
  // settled (rms speed below settle_speed = 5e-8 m/s, i.e. kinetic energy per particle below
  // 1/2 m v^2 = 1.9e-18 J for the mean particle) with the largest overlap below 1% of the radius.
  const ParameterSet elastic = bed_contact({"normal.model=linear", "normal.stiffness=307.2",
                                            "normal.damping=0.2057", "adhesion.model=none",
                                            "sinter.model=none"});
  BedRun run(elastic, small_bed(200), {Stage::deposit});
  BedRunOptions options;
  options.output = scratch("deposit");
  ASSERT_EQ(run_bed(run, options), BedRunStatus::finished);
  for (const auto& note : run.notes)
    ASSERT_EQ(note.find("not settled"), std::string::npos) << note;
  const Bed& bed = run.bed;
  double mass = 0.0;
  for (double m : bed.particles().mass) mass += m;
  const double mean_mass = mass / 200.0;
  const double threshold = 0.5 * mean_mass * std::pow(bed.config().settle_speed, 2);
  EXPECT_LT(bed.kinetic_energy() / 200.0, threshold);
  EXPECT_LT(bed.largest_overlap_ratio(), 0.01);
  EXPECT_GT(bed.coordination_number(), 3.0) << "not a packing";
  // The force loop skips the pairs of the skin that are not engaged (their forces are zero: an
  // evaluation out of range gives zero) and adds each pair to its particles' totals in pair
  // order: after a deposit, in which contacts opened and closed, the flag mirrors the histories,
  // every pair out of contact carries exactly zero virial, and each particle's span is its first
  // and last pair.
  const PairList& pairs = bed.pairs();
  std::size_t out_of_contact = 0;
  // The stored sides are in the per-particle entry order: slot must be the inverse of entries.
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    for (std::uint32_t side : {0u, 1u})
      ASSERT_EQ(pairs.entries[pairs.slot[2 * k + side]], 2 * k + side) << "pair " << k;
    ASSERT_EQ(pairs.engaged[k] != 0, pairs.state.sliding[k].in_contact) << "pair " << k;
    if (pairs.state.sliding[k].in_contact) continue;
    ++out_of_contact;
    ASSERT_EQ(pairs.virial[k], 0.0) << "pair " << k;
  }
  EXPECT_GT(out_of_contact, 0u) << "no pair of the skin out of contact: nothing was checked";
  for (std::size_t p = 0; p < bed.particles().size(); ++p) {
    std::uint32_t first = std::numeric_limits<std::uint32_t>::max(), last = 0;
    for (std::size_t k = 0; k < pairs.size(); ++k)
      if (pairs.i[k] == p || pairs.j[k] == p) {
        first = std::min(first, static_cast<std::uint32_t>(k));
        last = static_cast<std::uint32_t>(k);
      }
    ASSERT_EQ(pairs.span[p].first, first) << "particle " << p;
    ASSERT_EQ(pairs.span[p].last, last) << "particle " << p;
  }
  // The snapshot and the restart file of the stage are there.
  EXPECT_TRUE(std::filesystem::exists(options.output / "vtk" / "bed_0000.vtu"));
  EXPECT_TRUE(std::filesystem::exists(run.last_restart));
  std::filesystem::remove_all(options.output);
}

TEST(Bed, FreePairSintersAsTheSingleContactProtocol) {
  // Two equal particles alone in the bed (no wall, no gravity): the bed must reproduce the
  // quasi-static sinter protocol of the same contact. The bed is dynamic: it starts at zero
  // overlap and adhesion pulls the pair in within a few collision times (1.5 ms), which the
  // protocol skips; 1% covers that transient at t >= 0.5 s.
  const ParameterSet p = bed_contact({"sinter.tau=33.3"});
  BedConfig config = small_bed(2);
  config.min_radius = config.max_radius = p.particle.radius;
  config.reference_box = 60e-6 * std::sqrt(2178.0 / 2.0);  // any box wider than 3 cells
  Bed bed(p, config);
  bed.add_particle(Vec3<double>(10e-6, 10e-6, 10e-6), 1.5e-6);
  bed.add_particle(Vec3<double>(13e-6, 10e-6, 10e-6), 1.5e-6);
  bed.set_walls(false);
  StagePhysics sinter;
  sinter.sinter = true;
  sinter.temperature = 383.15;
  bed.set_physics(sinter);

  const Curve single = isothermal_sinter(p, 8.0);
  const auto& t = single.column("time").values;
  const auto& neck = single.column("neck_radius").values;
  double plateau = std::nan("");
  for (std::size_t row = 1; row < t.size(); ++row) {
    while (bed.time() < t[row] - 0.5 * bed.time_step()) {
      bed.step();
      if (std::isnan(plateau) && bed.neck_statistics().capped_fraction == 1.0) plateau = bed.time();
    }
    EXPECT_NEAR(bed.neck_statistics().mean / neck[row], 1.0, 0.01) << "t = " << t[row] << " s";
  }
  // Plateau: delta_p reaches delta_* = r/6 at tau delta_* / r_bar = 33.3 / 6 = 5.55 s (Eq. 13 at
  // f_ep = f_a); 1% as above.
  EXPECT_NEAR(plateau, 33.3 / 6.0, 0.01 * 33.3 / 6.0);
}

TEST(Bed, LateralStressIsThePairVirialOverTheVolume) {
  // Two particles pressed together along x, alone in the box (no wall, gravity or adhesion),
  // released at rest: after one step the lateral stress must be f_i . l_ij / (2 V) (bed.h), with
  // f_i the force of the same law evaluated afresh at the bed's geometry of the pair and at the
  // velocities its dashpot saw (the predicted ones), and V = box^2 x layer thickness. The overlap,
  // 0.01 r, is below the plastic law's yield overlap delta_* / 9 = 0.0185 r, so the fresh history
  // gives the same force: equal to round-off (1e-12).
  const ParameterSet p = bed_contact();
  BedConfig config = small_bed(2);
  config.min_radius = config.max_radius = p.particle.radius;
  config.reference_box = 60e-6 * std::sqrt(2178.0 / 2.0);
  Bed bed(p, config);
  const double r = p.particle.radius;
  bed.add_particle(Vec3<double>(10e-6, 10e-6, 10e-6), r);
  bed.add_particle(Vec3<double>(10e-6 + 1.99 * r, 10e-6, 10e-6), r);
  bed.set_walls(false);
  StagePhysics physics;
  physics.adhesion = false;
  bed.set_physics(physics);
  bed.step();
  ASSERT_EQ(bed.pairs().size(), 1u);
  const std::uint32_t i = bed.pairs().i[0], j = bed.pairs().j[0];
  const ContactGeometry<double> g = bed.pair_geometry(0);
  ASSERT_GT(g.overlap, 0.0);
  ContactModel<double> law = p.particle_particle();
  law.adhesion = NoAdhesion<double>{};
  ContactState<double> fresh;
  const Particles& P = bed.particles();
  const Vec3<double> zero = Vec3<double>::Zero();
  const auto motion = contact_kinematics<double>(g, P.predicted_velocity[i], zero,
                                                 P.predicted_velocity[j], zero);
  const auto f = law.evaluate(g, motion, fresh, 0.0);
  const Vec3<double> branch = P.position[i] - P.position[j];
  const double expected = (f.force_on_i.x() * branch.x() + f.force_on_i.y() * branch.y()) /
                          (2.0 * bed.box_side() * bed.box_side() * bed.layer_thickness());
  EXPECT_GT(expected, 0.0) << "a repulsion is compressive, > 0";
  EXPECT_NEAR(bed.lateral_stress() / expected, 1.0, 1e-12);
}

TEST(Bed, SinteredBedShrinksAndIndentsStiffer) {
  // The chapter's bed scaled to 200 particles (same thickness), tau = 33.3 s so that the plateau
  // (tau delta_*/r_bar ~ 5.5 s for a free contact) is reached in 8 s.
  const ParameterSet p = bed_contact({"sinter.tau=33.3"});
  BedConfig config = small_bed(200);
  config.sinter_time = 8.0;
  config.cool_time = 0.1;
  config.indenter_radius = 8e-6;  // the contact stays inside the 18 um box
  config.indent_depth = 1.5e-6;
  config.indent_speed = 5e-6;
  const auto dir = scratch("sinter");
  BedRunOptions options;
  options.output = dir;
  options.write_vtk = false;
  BedRun deposited(p, config, {Stage::deposit});
  ASSERT_EQ(run_bed(deposited, options), BedRunStatus::finished);

  BedRun loose = deposited;
  loose.stages.push_back(Stage::indent);
  ASSERT_EQ(run_bed(loose, options), BedRunStatus::finished);

  BedRun sintered = deposited;
  for (Stage s : {Stage::sinter, Stage::cool, Stage::indent}) sintered.stages.push_back(s);
  ASSERT_EQ(run_bed(sintered, options), BedRunStatus::finished);

  // The layer thickness decreases during sintering (the contacts close by up to delta_*).
  const auto& stage = sintered.timeseries.column("stage").values;
  const auto& thickness = sintered.timeseries.column("layer_thickness").values;
  const auto& plastic = sintered.timeseries.column("plastic_fraction").values;
  double at_start = std::nan(""), at_end = at_start, plastic_end = at_start;
  for (std::size_t r = 0; r < stage.size(); ++r)
    if (stage[r] == 1.0) {
      if (std::isnan(at_start)) at_start = thickness[r];
      at_end = thickness[r];
      plastic_end = plastic[r];
    }
  // A free contact closes by delta_* = r/6 at the plateau, a vertical strain of about
  // delta_* / (2 r) = 8% for a column of contacts; the bed shrinks sideways only where it can, so
  // at least 5% is asked (measured: 14%; adhesion switched on at the start of sintering adds to it).
  EXPECT_LT(at_end, at_start - 0.05 * at_start) << "less than 5% shrinkage";
  std::cout << "layer thickness: " << at_start << " m at the start of sintering, " << at_end
            << " m at the end\n";
  // 8 s is 1.4 times the free contact's plateau time; even at the bed's measured 70-80% of the
  // free rate (README) the mean delta_p is past half of delta_*.
  EXPECT_GT(plastic_end, 0.5) << "delta_p did not grow towards delta_*";

  // Fig. 13-14 trend: the sintered layer resists the indenter more. Measured as the work of the
  // loading branch (integral of force over depth up to the turning point), which averages over
  // the force jumps of single particles; the sintered bed must need at least 20% more (measured:
  // 3.5x).
  auto loading_work = [](const Curve& c) {
    const auto& d = c.column("depth").values;
    const auto& f = c.column("force").values;
    double work = 0.0;
    for (std::size_t r = 1; r < d.size() && d[r] > d[r - 1]; ++r)
      work += 0.5 * (f[r] + f[r - 1]) * (d[r] - d[r - 1]);
    return work;
  };
  const double w_loose = loading_work(loose.indentation);
  const double w_sintered = loading_work(sintered.indentation);
  EXPECT_GT(w_loose, 0.0);
  EXPECT_GT(w_sintered, 1.2 * w_loose) << "loose " << w_loose << " J, sintered " << w_sintered << " J";
  std::cout << "loading work: loose " << w_loose << " J, sintered " << w_sintered << " J\n";
  std::filesystem::remove_all(dir);
}

TEST(Bed, LaterallyFreeBedSintersAsTheSingleContactProtocol) {
  // Issue 5: the bed's mean neck against the single-contact sinter protocol before the plateau.
  // 200 particles, tau = 33.3 s (plateau of a free contact at 5.55 s), 4 s of sintering, in the
  // chapter's fixed periodic box and with the box following the layer (bed.lateral_relaxation =
  // 1e-4 s, one time step). The like-for-like statistic is the mean over the contacts that
  // touched when sintering began (as old as the protocol's contact); the mean over all contacts
  // also counts the young necks of contacts that close later (coordination 5.1 -> 6.2).
  const ParameterSet p = bed_contact({"sinter.tau=33.3"});
  const Curve single = isothermal_sinter(p, 4.0);
  const auto dir = scratch("lateral");
  BedRunOptions options;
  options.output = dir;
  options.write_vtk = false;
  BedConfig config = small_bed(200);
  config.sinter_time = 4.0;
  config.output_interval = 0.5;
  BedRun deposited(p, config, {Stage::deposit});
  ASSERT_EQ(run_bed(deposited, options), BedRunStatus::finished);
  double fixed_stress = 0.0, free_stress = 0.0;
  for (const double relaxation : {0.0, 1e-4}) {
    BedRun run = deposited;  // the same packing in both boxes
    run.bed.set_lateral_relaxation(relaxation);
    run.stages.push_back(Stage::sinter);
    ASSERT_EQ(run_bed(run, options), BedRunStatus::finished);
    const auto& stage = run.timeseries.column("stage").values;
    const auto& stage_time = run.timeseries.column("stage_time").values;
    const auto& neck = run.timeseries.column("neck_radius_mean").values;
    const auto& old_neck = run.timeseries.column("neck_radius_mean_since_sinter").values;
    const auto& stress = run.timeseries.column("lateral_stress").values;
    for (std::size_t r = 0; r < stage.size(); ++r) {
      if (stage[r] != 1.0 || stage_time[r] < 0.25) continue;
      const double expected = interpolate(single.column("time").values,
                                          single.column("neck_radius").values, stage_time[r]);
      std::cout << "lateral_relaxation " << relaxation << " s, t = " << stage_time[r]
                << " s: bed / single-contact neck, contacts since the start "
                << old_neck[r] / expected << ", all contacts " << neck[r] / expected
                << "; lateral stress " << stress[r] << " Pa\n";
      (relaxation > 0.0 ? free_stress : fixed_stress) += stress[r] / 8.0;  // mean of 8 rows
      if (relaxation > 0.0) {
        // Laterally free: within the 5% (measured: 1.2% at most).
        EXPECT_NEAR(old_neck[r] / expected, 1.0, 0.05) << "t = " << stage_time[r] << " s";
      } else {
        // Fixed box: sintering pulls the layer into lateral tension, which slows the necks
        // (Eq. 13's rate is f_ep / f_a): constrained sintering, measured 13-17% behind.
        EXPECT_LT(old_neck[r] / expected, 0.95) << "t = " << stage_time[r] << " s";
      }
    }
  }
  EXPECT_LT(fixed_stress, 0.0) << "the fixed box is not in lateral tension";
  EXPECT_LT(std::abs(free_stress), 0.1 * std::abs(fixed_stress));  // measured 1/38
  std::filesystem::remove_all(dir);
}

TEST(Bed, RestartedRunEqualsUninterruptedRun) {
  // A restart file holds the whole state (positions, velocities, forces, pair histories, the
  // run's progress); continuing it must reproduce the uninterrupted run exactly.
  const ParameterSet p = bed_contact();
  BedConfig config = small_bed(150);
  // A deposit that runs to its time limit (about 100k particle-steps per 0.1 s of bed time), long
  // enough for the interrupt below to land inside it on any machine.
  config.deposit_time_limit = 3.0;
  config.settle_speed = 1e-15;
  const auto dir = scratch("restart");
  BedRunOptions options;
  options.output = dir;
  options.write_vtk = false;
  // Uninterrupted, with a short sinter stage.
  BedConfig short_sinter = config;
  short_sinter.sinter_time = 0.2;
  short_sinter.lateral_relaxation = 1e-4;  // the box moves: its side must be in the file too
  BedRun uninterrupted(p, short_sinter, {Stage::deposit, Stage::sinter});
  ASSERT_EQ(run_bed(uninterrupted, options), BedRunStatus::finished);

  // Interrupted by a "signal" 50 ms into the run, then continued from the file. In-process, so
  // early is safe on a slow machine; each run took 0.5 s on session 19's VM, so 0.2 s left a
  // machine twice as fast little margin.
  volatile std::sig_atomic_t stop = 0;
  BedRunOptions interrupting = options;
  interrupting.stop = &stop;
  BedRun first(p, short_sinter, {Stage::deposit, Stage::sinter});
  std::thread timer([&stop]() {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    stop = 1;
  });
  const BedRunStatus status = run_bed(first, interrupting);
  timer.join();
  ASSERT_EQ(status, BedRunStatus::interrupted) << "the run finished before the interrupt";
  BedRun continued = read_restart(first.last_restart);
  EXPECT_EQ(continued.bed.steps(), first.bed.steps());
  ASSERT_EQ(run_bed(continued, options), BedRunStatus::finished);
  ASSERT_EQ(continued.bed.steps(), uninterrupted.bed.steps());
  for (std::size_t i = 0; i < continued.bed.particles().size(); ++i)
    ASSERT_EQ(continued.bed.particles().position[i], uninterrupted.bed.particles().position[i])
        << "particle " << i;
  EXPECT_EQ(continued.timeseries.rows(), uninterrupted.timeseries.rows());
  EXPECT_EQ(last(continued.timeseries, "neck_radius_mean"),
            last(uninterrupted.timeseries, "neck_radius_mean"));
  std::filesystem::remove_all(dir);
}

TEST(Bed, CheckpointsKeepOnlyTheLatestRestartAndNeverTheInput) {
  // With checkpoints due at every check (every 256 steps), a restart file exists while the run
  // goes, never more than one of this run's, and the one a run continued from is left alone.
  const ParameterSet p = bed_contact();
  BedConfig config = small_bed(150);
  config.deposit_time_limit = 3.0;  // runs to its limit: several progress reports long
  config.settle_speed = 1e-15;
  const auto dir = scratch("checkpoints");
  auto restart_files = [&dir]() {
    std::vector<std::filesystem::path> found;
    for (const auto& entry : std::filesystem::directory_iterator(dir))
      if (entry.path().filename().string().rfind("restart_", 0) == 0) found.push_back(entry.path());
    return found;
  };
  BedRunOptions options;
  options.output = dir;
  options.write_vtk = false;
  options.checkpoint_interval = 1e-9;
  std::size_t most_seen = 0, reports_with_one = 0;
  options.progress = [&](const BedProgress&) {
    const std::size_t count = restart_files().size();
    most_seen = std::max(most_seen, count);
    if (count == 1) ++reports_with_one;
  };
  BedRun first(p, config, {Stage::deposit});
  ASSERT_EQ(run_bed(first, options), BedRunStatus::finished);
  EXPECT_GT(reports_with_one, 0u) << "no checkpoint seen while the run went";
  EXPECT_EQ(most_seen, 1u);
  ASSERT_EQ(restart_files().size(), 1u);
  EXPECT_EQ(restart_files()[0], first.last_restart);

  // Continued and interrupted before its first step: the restart it would write is its input,
  // which is left as it was (not rewritten) and named as the file to continue from.
  const std::string input_bytes = bytes_of(first.last_restart);
  const auto input_time = std::filesystem::last_write_time(first.last_restart);
  {
    BedRun untouched = read_restart(first.last_restart);
    untouched.stages.push_back(Stage::cool);
    volatile std::sig_atomic_t stop = 1;
    BedRunOptions stopping = options;
    stopping.stop = &stop;
    ASSERT_EQ(run_bed(untouched, stopping), BedRunStatus::interrupted);
    EXPECT_EQ(untouched.last_restart, first.last_restart);
  }
  EXPECT_EQ(bytes_of(first.last_restart), input_bytes);
  EXPECT_EQ(std::filesystem::last_write_time(first.last_restart), input_time);

  // Continued (one more stage) into the same folder: its input survives, its own checkpoints
  // are pruned to the final file.
  BedRun continued = read_restart(first.last_restart);
  continued.stages.push_back(Stage::cool);
  ASSERT_EQ(run_bed(continued, options), BedRunStatus::finished);
  const auto files = restart_files();
  ASSERT_EQ(files.size(), 2u);
  EXPECT_TRUE(std::filesystem::exists(first.last_restart));
  EXPECT_TRUE(std::filesystem::exists(continued.last_restart));
  std::filesystem::remove_all(dir);
}

// The InputError message read_restart gives for `path` (a failure if it reads the file).
std::string restart_error(const std::filesystem::path& path) {
  try {
    read_restart(path);
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << path << " was read without an error";
  return "";
}

TEST(Bed, RestartFileErrorsNameTheFileAndWhatWasFound) {
  const auto dir = scratch("bad_restart");
  std::filesystem::create_directories(dir);
  const auto bad = dir / "restart.bin";
  { std::ofstream(bad) << "not a restart"; }
  const std::string garbage = restart_error(bad);
  EXPECT_NE(garbage.find(bad.string()), std::string::npos) << garbage;
  EXPECT_NE(garbage.find("CCBEDRS4"), std::string::npos) << garbage;
  // A file of the previous format (the pair loads per pair, session 13 and before) is named as
  // such, not as garbage.
  { std::ofstream(bad, std::ios::binary) << "CCBEDRS2" << std::string(64, '\0'); }
  EXPECT_EQ(restart_error(bad),
            bad.string() +
                ": a bed restart file of an earlier contactcal (format CCBEDRS2; "
                "this one reads CCBEDRS3 and CCBEDRS4): run its stages again from "
                "the start");
  // A header with no room for the checksum after it.
  { std::ofstream(bad, std::ios::binary) << "CCBEDRS4" << std::string(4, '\0'); }
  EXPECT_EQ(restart_error(bad),
            bad.string() +
                ": restart file is truncated at byte 12: expected the 8-byte header "
                "and an 8-byte checksum, found 12 bytes in all");
  // A restart file cut short or overwritten: its checksum no longer matches.
  BedRun run(bed_contact(), small_bed(20), {Stage::deposit});
  run.bed.insert_random();
  const auto good = dir / "good.bin";
  write_restart(good, run);
  const auto size = std::filesystem::file_size(good);
  std::filesystem::resize_file(good, size - 10);
  EXPECT_EQ(restart_error(good),
            good.string() + ": restart file is damaged (its checksum does not match its " +
                std::to_string(size - 10) +
                " bytes; truncated or overwritten): continue from "
                "another restart file of the run if there is one, or run its stages again");
  // Of format 3 (no checksum; sessions 14 and 15 wrote it): the same file without its last 8
  // bytes and with the old header is read as before; cut short, it says where.
  write_restart(good, run);
  std::string bytes = bytes_of(good);
  std::string old_format = bytes.substr(0, bytes.size() - 8);
  old_format[7] = '3';
  { std::ofstream(bad, std::ios::binary) << old_format; }
  const BedRun restored = read_restart(bad);
  ASSERT_EQ(restored.bed.particles().size(), run.bed.particles().size());
  for (std::size_t p = 0; p < run.bed.particles().size(); ++p)
    ASSERT_EQ(restored.bed.particles().position[p], run.bed.particles().position[p]);
  { std::ofstream(bad, std::ios::binary) << old_format.substr(0, old_format.size() - 10); }
  const std::string cut = restart_error(bad);
  EXPECT_NE(cut.find("truncated at byte"), std::string::npos) << cut;
  std::filesystem::remove_all(dir);
}

TEST(Bed, DamagedRestartFilesAreRefused) {
  // A restart file cut at any length, or with any byte overwritten (0xFF or 0x00), is refused
  // with InputError: the checksum catches what the structure does not (before it, 471 of 486
  // such files were read and the run would have gone on with a changed number). Without the
  // checksum (format 3), the reader throws nothing but InputError on the same files (a size read
  // as absurdly large would show as std::bad_alloc or std::length_error) and refuses some of
  // them; the sanitizer build checks that its reads stay in bounds.
  // A bed with pairs and wall contacts: every section of the file has content.
  BedConfig config = small_bed(150);
  BedRun run(bed_contact(), config, {Stage::deposit});
  run.bed.insert_random();
  StagePhysics physics;
  physics.gravity = config.deposit_acceleration;
  run.bed.set_physics(physics);
  for (int s = 0; s < 400; ++s) run.bed.step();
  ASSERT_GT(run.bed.pairs().size(), 0u);
  const auto dir = scratch("damaged_restart");
  std::filesystem::create_directories(dir);
  const auto good = dir / "good.bin";
  write_restart(good, run);
  std::string bytes = bytes_of(good);
  const auto damaged = dir / "damaged.bin";
  const auto outcome = [&](const std::string& content) {
    { std::ofstream(damaged, std::ios::binary) << content; }
    try {
      read_restart(damaged);
      return 0;
    } catch (const InputError&) {
      return 1;
    } catch (const std::exception& e) {
      ADD_FAILURE() << "not an InputError: " << e.what();
      return 2;
    }
  };
  const std::size_t stride = std::max<std::size_t>(1, bytes.size() / 400);
  for (std::size_t length = 0; length < bytes.size(); length += stride)
    EXPECT_EQ(outcome(bytes.substr(0, length)), 1) << "cut at " << length << " of " << bytes.size();
  std::string unchecked = bytes.substr(0, bytes.size() - 8);  // format 3: no checksum
  unchecked[7] = '3';
  ASSERT_EQ(outcome(unchecked), 0);
  int unchecked_refused = 0;
  for (std::size_t at = 0; at < bytes.size(); at += stride)
    for (char value : {'\xff', '\0'}) {
      std::string changed = bytes;
      if (changed[at] == value) continue;
      changed[at] = value;
      EXPECT_EQ(outcome(changed), 1) << "byte " << at << " set to " << int(value);
      if (at < unchecked.size() && at != 7 && unchecked[at] != value) {
        std::string changed_unchecked = unchecked;
        changed_unchecked[at] = value;
        unchecked_refused += outcome(changed_unchecked) == 1;
      }
    }
  EXPECT_GT(unchecked_refused, 0) << "the format-3 reader noticed nothing: was it exercised?";
  std::filesystem::remove_all(dir);
}

TEST(Bed, RestartFileWithAPairImageThatIsNoBoxSideIsRefusedWithTheShiftFound) {
  // A file without the checksum (format 3) in which one pair's periodic image shift is half a box
  // side: the reader names the pair, the shift found and what it expects (docs/errors.md).
  BedConfig config = small_bed(150);
  BedRun run(bed_contact(), config, {Stage::deposit});
  run.bed.insert_random();
  for (int s = 0; s < 10; ++s) run.bed.step();
  const std::size_t pairs = run.bed.pairs().size();
  ASSERT_GT(pairs, 0u);
  const double box = run.bed.box_side();
  const auto dir = scratch("pair_image");
  std::filesystem::create_directories(dir);
  const auto file = dir / "restart.bin";
  write_restart(file, run);
  std::string bytes = bytes_of(file);
  bytes.resize(bytes.size() - 8);  // format 3: no checksum
  bytes[7] = '3';
  // The shifts are saved as a count and one vector of three doubles a pair, each -L, 0 or L, z 0.
  const auto is_shift_vector = [&](std::size_t at) {
    std::uint64_t count = 0;
    std::memcpy(&count, bytes.data() + at, sizeof count);
    if (count != pairs || at + 8 + 24 * pairs > bytes.size()) return false;
    for (std::size_t c = 0; c < 3 * pairs; ++c) {
      double x = 0.0;
      std::memcpy(&x, bytes.data() + at + 8 + 8 * c, sizeof x);
      if (!(x == 0.0 || (c % 3 != 2 && std::abs(x) == box))) return false;
    }
    return true;
  };
  std::size_t at = 0;
  while (at + 8 <= bytes.size() && !is_shift_vector(at)) ++at;
  ASSERT_LT(at + 8, bytes.size()) << "the shifts were not found in the file";
  const double half = 0.5 * box;
  std::memcpy(bytes.data() + at + 8, &half, sizeof half);
  double y = 0.0;  // pair 0's y shift, left as it was
  std::memcpy(&y, bytes.data() + at + 16, sizeof y);
  { std::ofstream(file, std::ios::binary) << bytes; }
  try {
    read_restart(file);
    ADD_FAILURE() << "the file was read";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              file.string() + ": restart file is inconsistent (pair 0's periodic image shift is (" +
                  detail::format_number(half) + ", " + detail::format_number(y) +
                  ", 0) m; expected -L, 0 or L in x and y and 0 "
                  "in z, with the box side L = " + detail::format_number(box) + " m)");
  }
  std::filesystem::remove_all(dir);
}

TEST(Bed, BedSavedBeforeItsFirstStepRestartsOnTwoThreads) {
  // A restart file written before the first pair list has no per-particle entries (the first
  // step's rebuild makes them); the loaded bed must step as the one it was saved from, bit for
  // bit, on 2 threads (the force loop asks which thread holds each particle's pairs).
  BedConfig config = small_bed(150);
  config.threads = 2;
  BedRun run(bed_contact(), config, {Stage::deposit});
  run.bed.insert_random();
  StagePhysics physics;
  physics.gravity = config.deposit_acceleration;
  run.bed.set_physics(physics);
  const auto dir = scratch("first_step_restart");
  std::filesystem::create_directories(dir);
  write_restart(dir / "restart.bin", run);
  BedRun loaded = read_restart(dir / "restart.bin");
  ASSERT_EQ(loaded.bed.threads(), 2);
  for (int s = 0; s < 3000; ++s) {
    run.bed.step();
    loaded.bed.step();
  }
  EXPECT_GT(run.bed.coordination_number(), 0.0) << "no contacts: the test would prove nothing";
  for (std::size_t p = 0; p < run.bed.particles().size(); ++p)
    ASSERT_EQ(run.bed.particles().position[p], loaded.bed.particles().position[p]) << "particle " << p;
  std::filesystem::remove_all(dir);
}

TEST(Bed, PairSlotsInvertTheEntriesAndRefuseDamagedOnes) {
  // Three pairs, (0, 1), (2, 1) and (1, 3): particle 0 holds side 0 of pair 0 (entry 0),
  // particle 1 side 1 of pair 0, side 1 of pair 1 and side 0 of pair 2 (entries 1, 3, 4),
  // particle 2 side 0 of pair 1 (entry 2), particle 3 side 1 of pair 2 (entry 5).
  PairList pairs;
  pairs.i = {0, 2, 1};
  pairs.j = {1, 1, 3};
  pairs.first_entry = {0, 1, 4, 5, 6};
  pairs.entries = {0, 1, 3, 4, 2, 5};
  ASSERT_TRUE(pairs.index_slots());
  EXPECT_EQ(pairs.slot, (std::vector<std::uint32_t>{0, 1, 4, 2, 3, 5}));
  // Each particle's first and last pair, which decide whether one thread holds all its pairs.
  ASSERT_EQ(pairs.span.size(), 4u);
  EXPECT_EQ(pairs.span[0].first, 0u);
  EXPECT_EQ(pairs.span[0].last, 0u);
  EXPECT_EQ(pairs.span[1].first, 0u);
  EXPECT_EQ(pairs.span[1].last, 2u);
  EXPECT_EQ(pairs.span[3].first, 2u);
  EXPECT_EQ(pairs.span[3].last, 2u);
  // A damaged restart file: a side listed twice (and another not at all), a side beyond the
  // pairs, first_entry not ending at the number of sides, first_entry decreasing, a particle's
  // pairs out of pair order (the force loop adds them in pair order), a side on a particle that
  // is not in the pair.
  for (const auto& [entries, first_entry] :
       std::vector<std::pair<std::vector<std::uint32_t>, std::vector<std::uint32_t>>>{
           {{0, 1, 3, 3, 2, 5}, {0, 1, 4, 5, 6}},
           {{0, 1, 3, 6, 2, 5}, {0, 1, 4, 5, 6}},
           {{0, 1, 3, 4, 2, 5}, {0, 1, 4, 5, 5}},
           {{0, 1, 3, 4, 2, 5}, {0, 4, 1, 5, 6}},
           {{0, 3, 1, 4, 2, 5}, {0, 1, 4, 5, 6}},
           {{1, 0, 3, 4, 2, 5}, {0, 1, 4, 5, 6}}}) {
    pairs.entries = entries;
    pairs.first_entry = first_entry;
    EXPECT_FALSE(pairs.index_slots()) << "entries " << ::testing::PrintToString(entries)
                                      << ", first_entry " << ::testing::PrintToString(first_entry);
  }
}

TEST(Bed, PairOwnersFollowTheShareBoundariesAsTheyMove) {
  // PairList::owner decides whether a thread adds a pair's force to a particle's totals directly
  // (one share holds all its pairs) or stores it for the drift's sum (two shares hold some).
  // update_owners recomputes only the particles of the pairs a boundary moved over; after each
  // of 400 random moves of two boundaries (four in five by up to 3 pairs either way, the fifth
  // anywhere between its neighbours, a harder case than adjust_pair_shares' moves of up to 1% of
  // the pairs a step) every particle's owner must be what its pairs give, counted pair by pair.
  Bed bed = periodic_gas(300, 1, {});
  bed.step();
  PairList pairs = bed.pairs();
  const std::size_t count = pairs.size(), particles = pairs.span.size();
  ASSERT_GT(count, 50u);
  std::mt19937 random(7);
  std::vector<std::size_t> bounds{0, count / 3, 2 * count / 3, count};
  std::size_t shared_seen = 0;
  for (int move = 0; move < 400; ++move) {
    for (std::size_t t = 1; t <= 2; ++t) {
      const std::size_t low = bounds[t - 1], high = bounds[t + 1];
      if (move % 5 == 4)
        bounds[t] = low + random() % (high - low + 1);
      else
        bounds[t] = std::clamp<std::size_t>(bounds[t] + random() % 7, low + 3, high + 3) - 3;
    }
    pairs.update_owners(bounds);
    std::vector<int> share_of(particles, -1);  // -1: no pair yet, -2: two shares
    for (std::size_t k = 0; k < count; ++k) {
      const int t = k < bounds[1] ? 0 : k < bounds[2] ? 1 : 2;
      for (const std::uint32_t p : {pairs.i[k], pairs.j[k]})
        share_of[p] = share_of[p] == -1 || share_of[p] == t ? t : -2;
    }
    for (std::size_t p = 0; p < particles; ++p) {
      const PairList::Owner expected = share_of[p] == -1   ? PairList::kNoPairs
                                       : share_of[p] == -2 ? PairList::kSharedByTwo
                                                           : static_cast<PairList::Owner>(share_of[p]);
      ASSERT_EQ(pairs.owner[p], expected) << "particle " << p << " after move " << move;
      shared_seen += expected == PairList::kSharedByTwo;
    }
  }
  EXPECT_GT(shared_seen, 400u) << "no particle across a boundary: the test would prove little";
}

TEST(Bed, PairHistoriesCrossRebuildsOnBothSidesOfThePeriodicBoundary) {
  // rebuild_pairs carries each pair's history into the new list by the pair's key, and a pair
  // across the periodic boundary in y is keyed under its higher index, the others under their
  // lower one: a key formed differently for the old and the new list (a particle that crossed
  // y = L and was wrapped into the box at the rebuild, say) would restart that pair's history.
  // Under Luding 2008's plastic law the largest overlap of a contact never decreases while its
  // history lives: across every step that rebuilt the list, each pair in contact before and after
  // must keep a largest overlap at least the one it had, compared exactly (a maximum of doubles
  // does not round, so no tolerance is needed). The check has teeth where a restarted
  // history would show: the pair's overlap after the step below its largest one before (a
  // restart sets the largest overlap to the current one). Both kinds of pair are counted.
  Bed bed = periodic_gas(300, 1, {"normal.form=luding2008", "sinter.model=none"});
  const double box = bed.box_side();
  std::size_t rebuilds_seen = 0, checked_across = 0, checked_inside = 0;
  using Key = std::pair<std::uint32_t, std::uint32_t>;
  for (int s = 0; s < 6000 && (checked_across < 20 || checked_inside < 20); ++s) {
    const PairList& before = bed.pairs();
    const Particles& P0 = bed.particles();
    std::map<Key, std::pair<double, bool>> largest;  // ids -> (largest overlap, across y)
    for (std::size_t k = 0; k < before.size(); ++k) {
      if (!before.state.sliding[k].in_contact) continue;
      const std::uint32_t a = P0.id[before.i[k]], b = P0.id[before.j[k]];
      const bool across = std::abs(P0.position[before.i[k]].y() - P0.position[before.j[k]].y()) >
                          0.5 * box;
      largest[{std::min(a, b), std::max(a, b)}] = {before.state.rest[k].max_overlap, across};
    }
    const std::size_t rebuilds = bed.rebuilds();
    bed.step();
    if (bed.rebuilds() == rebuilds) continue;
    ++rebuilds_seen;
    const PairList& after = bed.pairs();
    const Particles& P = bed.particles();
    for (std::size_t k = 0; k < after.size(); ++k) {
      if (!after.state.sliding[k].in_contact) continue;
      const std::uint32_t a = P.id[after.i[k]], b = P.id[after.j[k]];
      const auto found = largest.find({std::min(a, b), std::max(a, b)});
      if (found == largest.end()) continue;
      const auto [largest_before, across] = found->second;
      ASSERT_GE(after.state.rest[k].max_overlap, largest_before)
          << "pair of particles " << a << " and " << b << (across ? " across" : " inside")
          << " the periodic boundary in y lost its history at rebuild " << bed.rebuilds();
      // The overlap now, with j's image nearest i.
      Vec3<double> d = P.position[after.i[k]] - P.position[after.j[k]];
      d.x() -= box * std::round(d.x() / box);
      d.y() -= box * std::round(d.y() / box);
      const double overlap = P.radius[after.i[k]] + P.radius[after.j[k]] - d.norm();
      if (overlap < largest_before) ++(across ? checked_across : checked_inside);
    }
  }
  EXPECT_GT(rebuilds_seen, 2u);
  EXPECT_GE(checked_across, 20u) << "too few contacts across the periodic boundary at rebuilds";
  EXPECT_GE(checked_inside, 20u) << "too few contacts inside the box at rebuilds";
}

TEST(Bed, PairListHoldsEveryPairWithinReachOnceInKeyOrder) {
  // rebuild_pairs searches the neighbour cells and, with five columns of cells or more, decides
  // cell by cell which particles a pair is listed under (docs/performance.md, session 27).
  // Against every pair of particles (O(n^2)): a pair is listed exactly when its surfaces, j's
  // nearest periodic image taken, are closer than list_margin(), in the order of key_of: (lower
  // index, higher) or, across the periodic side in y, (higher, lower). The distances are formed
  // with rebuild_pairs' operations, from the particle the pair is listed under to the other's
  // image, so the comparison is exact (no tolerance). Two bed sizes:
  // the per-particle test (four columns) and the per-cell one (seven); each searched on one
  // thread and in two parts on two.
  for (const auto& [particles, threads] :
       {std::pair{120.0, 1}, std::pair{500.0, 1}, std::pair{120.0, 2}, std::pair{500.0, 2}}) {
    SCOPED_TRACE(std::to_string(threads) + " thread(s)");
    Bed bed = periodic_gas(static_cast<std::size_t>(particles), threads);
    const double box = bed.box_side();
    double largest_radius = 0.0;
    for (const double r : bed.particles().radius) largest_radius = std::max(largest_radius, r);
    const int columns = static_cast<int>(box / (2.0 * largest_radius + bed.list_margin()));
    EXPECT_EQ(columns >= 5, particles > 200.0) << columns << " columns of cells";
    std::size_t rebuilds_checked = 0, across_y = 0;
    for (int s = 0; s < 4000 && rebuilds_checked < 3; ++s) {
      const std::size_t rebuilds = bed.rebuilds();
      bed.step();
      if (bed.rebuilds() == rebuilds) continue;
      ++rebuilds_checked;
      // The positions the list was built from: rebuild_pairs wraps them into the box and
      // records them (the particles moved by one step since).
      const std::vector<Vec3<double>>& x = bed.built_at();
      const std::vector<double>& radius = bed.particles().radius;
      const auto shift = [box](double d) { return box * std::round(d / box); };
      std::vector<std::uint64_t> expected;
      for (std::uint32_t a = 0; a < x.size(); ++a)
        for (std::uint32_t b = a + 1; b < x.size(); ++b) {
          // Across in y (shift(-d) is -shift(d)), the pair is listed under b and measured from b.
          const bool across = shift(x[a].y() - x[b].y()) != 0.0;
          const std::uint32_t from = across ? b : a, to = across ? a : b;
          const Vec3<double> image = x[to] + Vec3<double>(shift(x[from].x() - x[to].x()),
                                                          shift(x[from].y() - x[to].y()), 0.0);
          const double reach = radius[from] + radius[to] + bed.list_margin();
          if (!((x[from] - image).squaredNorm() < reach * reach)) continue;
          across_y += across;
          expected.push_back(across ? (std::uint64_t{b} << 32) | a : (std::uint64_t{a} << 32) | b);
        }
      std::sort(expected.begin(), expected.end());
      const PairList& list = bed.pairs();
      std::vector<std::uint64_t> listed;
      for (std::size_t k = 0; k < list.size(); ++k) {
        const std::uint64_t low = std::min(list.i[k], list.j[k]),
                            high = std::max(list.i[k], list.j[k]);
        const Vec3<double> d = x[list.i[k]] - x[list.j[k]];
        listed.push_back(shift(d.y()) != 0.0 ? (high << 32) | low : (low << 32) | high);
      }
      EXPECT_TRUE(std::is_sorted(listed.begin(), listed.end())) << "rebuild " << bed.rebuilds();
      ASSERT_EQ(listed, expected) << particles << " particles, rebuild " << bed.rebuilds();
    }
    EXPECT_EQ(rebuilds_checked, 3u);
    EXPECT_GT(across_y, 0u) << "no pair across the periodic side in y";
  }
}

TEST(Bed, NeckCurveChangesByUnderTwoPercentWithTheMassScale) {
  // The mass scale slows the dynamics (t_c ~ sqrt(m)), not the sintering: the same packing
  // sintered at mass_scale 1e11 and 4e11 (t_c twice as long) must give nearly the same mean neck
  // radius. Not exactly: the heavier mass gives slightly larger necks after 2 s, by an amount that
  // depends on the packing. 2% bounds what was measured on 8 packings (seeds 1-4, each deposited
  // by the code of c85b1fe and of b29b848, whose lever-arm kinematics differ at round-off, which
  // reshuffles the deposits): 0.06% to 1.09%, mean 0.52%, never smaller. This test's packing gave
  // 0.23% and 1.09% in those two builds.
  const ParameterSet p = bed_contact({"sinter.tau=33.3"});
  BedConfig config = small_bed(200);
  BedRun deposited(p, config, {Stage::deposit});
  BedRunOptions options;
  options.output = scratch("mass_scale");
  options.write_vtk = false;
  ASSERT_EQ(run_bed(deposited, options), BedRunStatus::finished);
  std::vector<double> necks;
  for (double scale : {1e11, 4e11}) {
    BedConfig scaled = config;
    scaled.mass_scale = scale;
    Bed bed(p, scaled);
    for (std::size_t q = 0; q < deposited.bed.particles().size(); ++q)
      bed.add_particle(deposited.bed.particles().position[q], deposited.bed.particles().radius[q]);
    StagePhysics sinter;
    sinter.sinter = true;
    sinter.gravity = scaled.gravity / scale;
    bed.set_physics(sinter);
    while (bed.time() < 2.0) bed.step();
    necks.push_back(bed.neck_statistics().mean);
  }
  EXPECT_GT(necks[0], 0.0);
  EXPECT_NEAR(necks[1] / necks[0], 1.0, 0.02) << necks[0] << " m vs " << necks[1] << " m";
  std::cout << "mean neck radius after 2 s: " << necks[0] << " m (mass x 1e11), " << necks[1]
            << " m (x 4e11)\n";
  std::filesystem::remove_all(options.output);
}

TEST(Bed, LateralRelaxationRefusesANegativeTime) {
  // The range BedConfig declares for a parameter file: [0, inf).
  Bed bed(bed_contact(), small_bed(2));
  for (const auto& [seconds, message] :
       {std::pair{-1e-4, "bed.lateral_relaxation = -0.0001 s is out of range: expected >= 0"},
        std::pair{kInfinity, "bed.lateral_relaxation = inf s is out of range: expected >= 0"}}) {
    try {
      bed.set_lateral_relaxation(seconds);
      ADD_FAILURE() << "no error for " << seconds << " s";
    } catch (const InputError& e) {
      EXPECT_STREQ(e.what(), message);
    }
  }
  EXPECT_EQ(bed.config().lateral_relaxation, 0.0) << "a refused value was kept";
  bed.set_lateral_relaxation(2e-4);
  EXPECT_EQ(bed.config().lateral_relaxation, 2e-4);
}

TEST(Bed, StageListsAreParsed) {
  EXPECT_EQ(parse_stages("deposit,indent"), (std::vector<Stage>{Stage::deposit, Stage::indent}));
  EXPECT_THROW(parse_stages("deposit,bake"), InputError);
}

}  // namespace
}  // namespace contactcal::dem
