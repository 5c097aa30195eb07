// The contact law on packs of contacts (pack.h, packed_law.h) against the same law one contact at
// a time: the pack is evaluate_contact with T = Pack, so each lane must give that contact's numbers.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <map>
#include <string>

#include "contactcal/contact/packed_law.h"

namespace contactcal {
namespace {

using V = Vec3<double>;

ContactModel<double> chapter_law(double psi) {
  ContactModel<double> m;
  m.normal = LudingPlasticNormal<double>{1e3, 1e4, 1e-7, psi, 1e-6, PlasticForm::chapter};
  m.adhesion = LinearReversibleAdhesion<double>{3e-6, 1e3};
  m.sliding = LinearSliding<double>{2219.0, 1e-6, 0.23};
  m.rolling = LinearRolling<double>{500.0, 1e-7, 7.9e-4, LengthScale::radius};
  m.torsion = LinearTorsion<double>{500.0, 1e-7, 5.6e-3, LengthScale::contact_radius};
  m.sinter = PowerLawSinter<double>{1e-3, 1.0};
  m.resolve(Material{}, Material{});
  return m;
}

ContactModel<double> linear_law() {
  ContactModel<double> m;
  m.normal = LinearNormal<double>{1e3, 1e-6};
  m.sliding = LinearSliding<double>{2219.0, 1e-6, 0.23};
  m.resolve(Material{}, Material{});
  return m;
}

// Four contacts that each go through approach, loading past yield (and the plateau), sliding
// past Coulomb, rolling and twisting as the normal turns, unloading into the adhesive tail and
// out of range, at different phases, so that a pack holds lanes in every regime at once.
struct Motion {
  double radius = 8.5e-6, mass = 1e-11;
  V centre(int lane, int step) const {
    const double t = 1e-3 * step, phase = 1.7 * lane;
    // Centre distance swings from 2r - 0.5 um (deep overlap) to 2r + 0.1 um (out of range).
    const double distance = 2 * radius - 0.2e-6 + 0.3e-6 * std::cos(3.0 * t + phase);
    const double tilt = 0.3 * std::sin(2.0 * t + lane), turn = 0.5 * t + lane;
    return distance * V(std::sin(tilt) * std::cos(turn), std::sin(tilt) * std::sin(turn),
                        std::cos(tilt));
  }
  V velocity(int lane, int step) const { return (centre(lane, step + 1) - centre(lane, step)) / 1e-6; }
  V spin(int lane, int step) const {
    return V(30.0 * std::sin(0.01 * step + lane), -20.0, 50.0 * std::cos(0.02 * step));
  }
};

// How often the run met each regime (lane-steps; packs for mixed_packs), so that a test can check
// it met them all.
struct Regimes {
  int out_of_range = 0, mixed_packs = 0, yielded = 0, plateau = 0;
};

// Compares lane by lane; returns the largest difference over every force, torque and history
// field, relative to that field's largest magnitude over the run.
template <class Law>
double largest_lane_difference(const Law& law, int steps, Regimes* regimes) {
  const auto packed = packed_law(law);
  const Motion motion;
  std::array<ContactState<double>, kPackLanes> one{};
  ContactState<Pack> pack;
  std::map<std::string, std::pair<double, double>> fields;  // largest difference, magnitude
  auto compare = [&](const std::string& name, double a, double b) {
    auto& [difference, magnitude] = fields[name];
    difference = std::max(difference, std::abs(a - b));
    magnitude = std::max(magnitude, std::abs(b));
  };
  auto compare3 = [&](const std::string& name, const V& a, const V& b) {
    for (int i = 0; i < 3; ++i) compare(name, a[i], b[i]);
  };
  *regimes = Regimes{};
  const double dt = 1e-6;
  for (int step = 0; step < steps; ++step) {
    const auto centre = vector_pack_of([&](int lane) { return motion.centre(lane, step); });
    const auto velocity = vector_pack_of([&](int lane) { return motion.velocity(lane, step); });
    const auto spin = vector_pack_of([&](int lane) { return motion.spin(lane, step); });
    std::array<ContactForces<double>, kPackLanes> expected;
    for (int lane = 0; lane < kPackLanes; ++lane) {
      const V c = motion.centre(lane, step), v = motion.velocity(lane, step),
              w = motion.spin(lane, step);
      const auto g = sphere_sphere_geometry<double>(c, motion.radius, motion.mass, V::Zero(),
                                                    motion.radius, motion.mass);
      const auto k = law.kinematics(g, v, w, V::Zero(), V::Zero());
      expected[lane] = law(g, k, one[lane], dt, 293.15, nullptr);
    }
    const Pack radius(motion.radius), mass(motion.mass);
    const Vec3<Pack> origin = Vec3<Pack>::Zero();
    const auto g = sphere_sphere_geometry<Pack>(centre, radius, mass, origin, radius, mass);
    const auto k = packed.kinematics(g, velocity, spin, origin, origin);
    const auto f = packed(g, k, pack, dt, 293.15, nullptr);
    if (any_lane(f.active) && !all_lanes(f.active)) ++regimes->mixed_packs;
    for (int lane = 0; lane < kPackLanes; ++lane) {
      const auto& e = expected[lane];
      EXPECT_EQ(f.active.lane(lane), e.active) << "step " << step << " lane " << lane;
      EXPECT_EQ(pack.in_contact.lane(lane), one[lane].in_contact);
      EXPECT_EQ(pack.sliding_yielded.lane(lane), one[lane].sliding_yielded);
      if (!e.active) ++regimes->out_of_range;
      if (one[lane].sliding_yielded) ++regimes->yielded;
      // On the plateau: delta_p at the cap delta_* of Eq. 13 (infinite without the plastic law).
      if (one[lane].plastic_overlap >= (1.0 - 1e-9) * detail::sinter_cap<double>(law.normal))
        ++regimes->plateau;
      compare3("force_on_i", lane_of(f.force_on_i, lane), e.force_on_i);
      compare3("torque_on_i", lane_of(f.torque_on_i, lane), e.torque_on_i);
      compare3("torque_on_j", lane_of(f.torque_on_j, lane), e.torque_on_j);
      compare("normal_load", f.normal_load.lane(lane), e.normal_load);
      compare("sinter_rate", f.sinter_rate.lane(lane), e.sinter_rate);
      compare("plastic_overlap", pack.plastic_overlap.lane(lane), one[lane].plastic_overlap);
      compare3("sliding_spring", lane_of(pack.sliding_spring, lane), one[lane].sliding_spring);
      compare3("rolling_spring", lane_of(pack.rolling_spring, lane), one[lane].rolling_spring);
      compare3("torsion_spring", lane_of(pack.torsion_spring, lane), one[lane].torsion_spring);
    }
  }
  double worst = 0.0;
  for (const auto& [name, field] : fields) {
    const auto [difference, magnitude] = field;
    std::cout << name << ": " << difference << " of " << magnitude << "\n";
    if (magnitude > 0) worst = std::max(worst, difference / magnitude);
  }
  return worst;
}

template <class F>
void with_compiled_law(const ContactModel<double>& model, F&& f) {
  ASSERT_TRUE(model.has_compiled_form());
  model.with_fixed_slots([&](const auto& law) {
    if constexpr (has_packed_form<std::decay_t<decltype(law)>>) f(law);
  });
}

// Each lane is the one-contact law's arithmetic, operation for operation, apart from the order in
// which Eigen sums a dot product's three terms (pack.h): round-off, 1e-12 of the field's scale
// after 3000 steps of carried history, where a wrong branch in one lane would differ at order 1.
TEST(Pack, FullChapterLawOnFourLanesEqualsItOneContactAtATime) {
  for (double psi : {1.0, 0.5}) {
    bool ran = false;
    with_compiled_law(chapter_law(psi), [&](const auto& law) {
      ran = true;
      Regimes met;
      EXPECT_LT(largest_lane_difference(law, 3000, &met), 1e-12) << "psi " << psi;
      // The run must take lanes through every regime, and packs with lanes in and out of range.
      EXPECT_GT(met.out_of_range, 100);
      EXPECT_GT(met.mixed_packs, 100);
      EXPECT_GT(met.yielded, 100);
      EXPECT_GT(met.plateau, 100) << "delta_p must reach delta_* (1e-7 m)";
    });
    EXPECT_TRUE(ran);
  }
}

// This file is compiled with the bed's pack options (AVX2, or the AVX-512 set with the -mfma that
// Eigen requires: top-level CMakeLists.txt), ContactModel::evaluate in contact/ with the baseline
// x86-64 options. The one-contact law compiled here must round as there, to the bit, or the bed
// would not give the baseline build's numbers: -ffp-contract=off must keep every product and sum
// apart, and nothing in Eigen may fuse them. (Compiled with -ffp-contract=fast, GCC fused 1639
// products and sums in this file, and the test failed at step 276 of the first lane: checked.)
// Both sides take the geometry and kinematics computed in this file, so their rounding is not
// compared here: Build.PackedObjectsHoldNoFusedMultiplyAdd checks that this object fuses nothing
// (GCC 12 had fused 24 multiply-add-subtracts into the kinematics despite -ffp-contract=off).
// In a build without pack options (the sanitizers') it compares the baseline with itself at -O1.
TEST(Pack, PackOptionsRoundTheOneContactLawAsTheBaselineBuild) {
  const Motion motion;
  for (const ContactModel<double>& model : {chapter_law(0.5), linear_law()}) {
    bool ran = false;
    with_compiled_law(model, [&](const auto& law) {
      ran = true;
      for (int lane = 0; lane < kPackLanes; ++lane) {
        ContactState<double> baseline, here;
        int touching = 0;
        for (int step = 0; step < 3000; ++step) {
          const auto g = sphere_sphere_geometry<double>(motion.centre(lane, step), motion.radius,
                                                        motion.mass, V::Zero(), motion.radius,
                                                        motion.mass);
          const V v = motion.velocity(lane, step), w = motion.spin(lane, step);
          const auto k = contact_kinematics<double>(g, v, w, V::Zero(), V::Zero());
          const auto a = model.evaluate(g, k, baseline, 1e-6, 400.0);
          const auto b = law(g, law.kinematics(g, v, w, V::Zero(), V::Zero()), here, 1e-6, 400.0,
                             nullptr);
          touching += a.active;
          for (int c = 0; c < 3; ++c) {
            ASSERT_EQ(a.force_on_i[c], b.force_on_i[c]) << "lane " << lane << " step " << step;
            ASSERT_EQ(a.torque_on_i[c], b.torque_on_i[c]) << "lane " << lane << " step " << step;
            ASSERT_EQ(a.torque_on_j[c], b.torque_on_j[c]) << "lane " << lane << " step " << step;
            ASSERT_EQ(baseline.sliding_spring[c], here.sliding_spring[c]) << "step " << step;
            ASSERT_EQ(baseline.rolling_spring[c], here.rolling_spring[c]) << "step " << step;
            ASSERT_EQ(baseline.torsion_spring[c], here.torsion_spring[c]) << "step " << step;
          }
          ASSERT_EQ(a.normal_load, b.normal_load) << "lane " << lane << " step " << step;
          ASSERT_EQ(a.sinter_rate, b.sinter_rate) << "lane " << lane << " step " << step;
          ASSERT_EQ(baseline.plastic_overlap, here.plastic_overlap) << "step " << step;
          ASSERT_EQ(baseline.max_overlap, here.max_overlap) << "step " << step;
        }
        EXPECT_GT(touching, 1000) << "lane " << lane << ": too few steps in contact to compare";
      }
    });
    EXPECT_TRUE(ran);
  }
}

TEST(Pack, LinearLawOnFourLanesEqualsItOneContactAtATime) {
  bool ran = false;
  with_compiled_law(linear_law(), [&](const auto& law) {
    ran = true;
    Regimes met;
    EXPECT_LT(largest_lane_difference(law, 3000, &met), 1e-12);
    EXPECT_GT(met.out_of_range, 100);
    EXPECT_GT(met.mixed_packs, 100);
    EXPECT_GT(met.yielded, 100);
  });
  EXPECT_TRUE(ran);
}

// A history whose every value is distinct across fields and lanes (lane l: 100 (l + 1) + 1 ..
// + 17), with the flags differing between lanes: a value in the wrong field or lane shows.
ContactState<double> numbered_history(int lane) {
  ContactState<double> s;
  const double base = 100.0 * (lane + 1);
  s.plastic_overlap = base + 1;
  s.max_overlap = base + 2;
  s.sliding_spring = V(base + 3, base + 4, base + 5);
  s.rolling_spring = V(base + 6, base + 7, base + 8);
  s.torsion_spring = V(base + 9, base + 10, base + 11);
  s.tangential_force = V(base + 12, base + 13, base + 14);
  s.reversal_force = V(base + 15, base + 16, base + 17);
  s.virgin_tangential_loading = lane != 1;
  s.sliding_yielded = lane % 2 == 1;
  s.in_contact = lane != 2;
  return s;
}

TEST(Pack, TransposeAndHistoryGatherMoveEveryLanesValues) {
  // transposed and vector_pack_at read four doubles per row (pack.h); gather_states reads each
  // history vector with the field after it. A lane or element mixed up would put another
  // contact's value in a lane: every value here is distinct, so equality must be exact.
  double rows[kPackLanes][4];
  for (int lane = 0; lane < kPackLanes; ++lane)
    for (int e = 0; e < 4; ++e) rows[lane][e] = 10.0 * lane + e + 0.5;
  const std::array<Pack, 4> t = transposed({rows[0], rows[1], rows[2], rows[3]});
  for (int lane = 0; lane < kPackLanes; ++lane)
    for (int e = 0; e < 4; ++e) EXPECT_EQ(t[e].lane(lane), rows[lane][e]) << lane << " " << e;

  bool ran = false;
  with_compiled_law(chapter_law(0.5), [&](const auto& law) {
    using Law = std::decay_t<decltype(law)>;
    // The lambda is compiled for every law with_fixed_slots can hold; this one runs.
    if constexpr (HistoryFields<Law>::plastic && HistoryFields<Law>::largest_overlap &&
                  HistoryFields<Law>::rolling && HistoryFields<Law>::torsion) {
      ran = true;
      std::array<ContactState<double>, kPackLanes> states, back;
      std::array<ContactState<double>*, kPackLanes> from, to;
      for (int lane = 0; lane < kPackLanes; ++lane) {
        states[lane] = numbered_history(lane);
        from[lane] = &states[lane];
        to[lane] = &back[lane];
      }
      const ContactState<Pack> pack = gather_states<Law>(from);
      scatter_states<Law>(pack, to);
      for (int lane = 0; lane < kPackLanes; ++lane) {
        EXPECT_EQ(pack.plastic_overlap.lane(lane), states[lane].plastic_overlap);
        EXPECT_EQ(lane_of(pack.sliding_spring, lane), states[lane].sliding_spring);
        EXPECT_EQ(lane_of(pack.rolling_spring, lane), states[lane].rolling_spring);
        EXPECT_EQ(lane_of(pack.torsion_spring, lane), states[lane].torsion_spring);
        EXPECT_EQ(back[lane].plastic_overlap, states[lane].plastic_overlap);
        EXPECT_EQ(back[lane].sliding_spring, states[lane].sliding_spring);
        EXPECT_EQ(back[lane].rolling_spring, states[lane].rolling_spring);
        EXPECT_EQ(back[lane].torsion_spring, states[lane].torsion_spring);
        EXPECT_EQ(back[lane].sliding_yielded, states[lane].sliding_yielded);
        EXPECT_EQ(back[lane].in_contact, states[lane].in_contact);
        // The plastic law's history (either form) carries the largest overlap too.
        EXPECT_EQ(pack.max_overlap.lane(lane), states[lane].max_overlap);
        EXPECT_EQ(back[lane].max_overlap, states[lane].max_overlap);
      }
    }
  });
  EXPECT_TRUE(ran);
}

TEST(Pack, ScatterWritesTheLawsFieldsAndNothingElse) {
  // store_transposed writes three doubles per row with a masked store; scatter_states writes each
  // history vector so. The linear law's history is the sliding spring and the flags: every other
  // field, the rolling spring right after the sliding spring first, must keep what it held.
  double rows[kPackLanes][4];
  for (int lane = 0; lane < kPackLanes; ++lane)
    for (int e = 0; e < 4; ++e) rows[lane][e] = -1.0 - lane;
  const Pack e0 = pack_of([](int lane) { return 10.0 * lane + 0.5; });
  const Pack e1 = pack_of([](int lane) { return 10.0 * lane + 1.5; });
  const Pack e2 = pack_of([](int lane) { return 10.0 * lane + 2.5; });
  store_transposed(e0, e1, e2, {rows[0], rows[1], rows[2], rows[3]});
  for (int lane = 0; lane < kPackLanes; ++lane) {
    for (int e = 0; e < 3; ++e) EXPECT_EQ(rows[lane][e], 10.0 * lane + e + 0.5) << lane << " " << e;
    EXPECT_EQ(rows[lane][3], -1.0 - lane) << lane;
  }
  bool ran = false;
  with_compiled_law(linear_law(), [&](const auto& law) {
    using Law = std::decay_t<decltype(law)>;
    if constexpr (!HistoryFields<Law>::plastic && !HistoryFields<Law>::rolling) {
      ran = true;
      std::array<ContactState<double>, kPackLanes> records;
      std::array<ContactState<double>*, kPackLanes> to;
      ContactState<Pack> pack;
      for (int lane = 0; lane < kPackLanes; ++lane) {
        records[lane] = numbered_history(lane);
        to[lane] = &records[lane];
      }
      pack.sliding_spring = Vec3<Pack>(e0, e1, e2);
      pack.sliding_yielded = mask_of([](int lane) { return lane % 2 == 0; });
      pack.in_contact = mask_of([](int lane) { return lane == 2; });
      scatter_states<Law>(pack, to);
      for (int lane = 0; lane < kPackLanes; ++lane) {
        const ContactState<double>& r = records[lane];
        const ContactState<double> before = numbered_history(lane);
        EXPECT_EQ(r.sliding_spring, V(10.0 * lane + 0.5, 10.0 * lane + 1.5, 10.0 * lane + 2.5));
        EXPECT_EQ(r.sliding_yielded, lane % 2 == 0);
        EXPECT_EQ(r.in_contact, lane == 2);
        EXPECT_EQ(r.plastic_overlap, before.plastic_overlap);
        EXPECT_EQ(r.max_overlap, before.max_overlap);
        EXPECT_EQ(r.rolling_spring, before.rolling_spring);
        EXPECT_EQ(r.torsion_spring, before.torsion_spring);
        EXPECT_EQ(r.tangential_force, before.tangential_force);
        EXPECT_EQ(r.reversal_force, before.reversal_force);
        EXPECT_EQ(r.virgin_tangential_loading, before.virgin_tangential_loading);
      }
    }
  });
  EXPECT_TRUE(ran);
}

}  // namespace
}  // namespace contactcal
