#include "contactcal/experiments/rail.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "contactcal/data/parameter_file.h"
#include "test_helpers.h"

namespace contactcal {
namespace {

constexpr double kMuRolling = 7.9e-4, kMuTorsion = 5.6e-3, kPullOff = 3.2e-6, kLoad = 1e-3;

ParameterSet rail_contact(const Material& surface) {
  ParameterSet p;
  p.particle = testing::borosilicate();
  p.surface = surface;
  p.contact.normal = HertzNormal<double>{kRequired, 1.0, kRequired};
  p.contact.adhesion = LinearReversibleAdhesion<double>{kPullOff, 1e3};
  p.contact.sliding = MindlinSliding<double>{kRequired, 0.0, 0.23};
  p.contact.rolling = LinearRolling<double>{1e3, 0.0, kMuRolling, LengthScale::radius};
  p.contact.torsion = LinearTorsion<double>{1e3, 0.0, kMuTorsion, LengthScale::radius};
  return p;
}

Curve run_rail(double degrees) {
  RailConfig config = testing::with_defaults<RailConfig>();
  config.rail_angle = degrees * std::numbers::pi / 180.0;
  config.normal_load = kLoad;
  return simulate_rail(rail_contact(testing::silicon_100()), rail_contact({1140e9, 0.07}), config);
}

// The rolling and torsion shares of the lateral force by the energy balance (reading notes /
// rail.h): f^l r (1 + cos a) = M^ro_top + sum_k (M^ro_k cos a + M^to_k sin a), M = mu r (f^n +
// f_a) at yield (Eq. 11b, lambda = r), with the rail contacts' simulated normal loads (the wedge
// carries part of the load in friction), for rails at `alpha` [rad] and a pull-off `pull_off` [N].
struct Shares {
  double rolling, torsion;
};
Shares energy_balance(const Curve& c, double alpha, double pull_off) {
  const double top = c.result("indenter_normal_load").value + pull_off;
  const double rail = c.result("rail_normal_load").value + pull_off;
  return {(kMuRolling * top + 2.0 * std::cos(alpha) * kMuRolling * rail) / (1.0 + std::cos(alpha)),
          2.0 * std::sin(alpha) * kMuTorsion * rail / (1.0 + std::cos(alpha))};
}

class RailAngles : public ::testing::TestWithParam<double> {};

TEST_P(RailAngles, LateralForceMatchesTheEnergyBalance) {
  // The energy balance above. Issue: within 2%.
  const Curve c = run_rail(GetParam());
  const auto [rolling, torsion] = energy_balance(c, GetParam() * std::numbers::pi / 180.0, kPullOff);
  EXPECT_NEAR(c.result("mean_lateral_force").value / (rolling + torsion), 1.0, 0.02);
  EXPECT_NEAR(c.result("mean_rolling_share").value / rolling, 1.0, 0.02);
  EXPECT_NEAR(c.result("mean_torsion_share").value / torsion, 1.0, 0.02);
  // The particle rolls about the line through its rail contacts: no sliding anywhere.
  EXPECT_LT(c.result("max_slip_ratio").value, 1e-3);
}

INSTANTIATE_TEST_SUITE_P(ChapterAngles, RailAngles, ::testing::Values(25.0, 45.0, 60.0));
// Where the quasi-static solve had stalled near 1e-8 of the forces, its difference step far longer
// than the Newton step it was to serve (integrator.h): found on the bundled glass-on-Si set; with
// this test's contacts both angles threw on that solver too.
INSTANTIATE_TEST_SUITE_P(ShallowAndSteepAngles, RailAngles, ::testing::Values(10.0, 80.0));

// The bundled glass-on-Si set (data/sets/params/glass_sphere_on_si_rolling.json, the indenter of
// the same file, as `calibrate simulate rail --params` has it) on steep rails under fast
// indenters. There one iteration of the quasi-static solve found no step that lowered the
// residual, its sigma grew by 4^60 to 1e40 and beyond, and every later iteration took a null step
// until the solve threw at 1.05..2.2x its tolerance (45 of 240 swept cases, docs/performance.md).
// Each case here threw on that solver. The lateral force: the energy balance above, within 2%.
struct SteepRail {
  double degrees, speed;
  bool adhesion;
};
class BundledSteepRail : public ::testing::TestWithParam<SteepRail> {};

TEST_P(BundledSteepRail, ConvergesToTheEnergyBalance) {
  const SteepRail& c = GetParam();
  std::vector<std::string> overrides;
  if (!c.adhesion) overrides.push_back("adhesion.model=none");
  const ParameterSet set = read_parameter_file(
      CONTACTCAL_SOURCE_DIR "/data/sets/params/glass_sphere_on_si_rolling.json", overrides);
  RailConfig config = testing::with_defaults<RailConfig>();
  config.rail_angle = c.degrees * std::numbers::pi / 180.0;
  config.speed = c.speed;
  // The energy balance below takes this file's rolling and torsion mu (lambda = r) and pull-off
  // force as this test's constants: a changed file must fail here, not in the balance.
  ASSERT_EQ(std::get<LinearRolling<double>>(set.contact.rolling).mu, kMuRolling);
  ASSERT_EQ(std::get<LinearTorsion<double>>(set.contact.torsion).mu, kMuTorsion);
  if (c.adhesion) {
    ASSERT_EQ(std::get<LinearReversibleAdhesion<double>>(set.contact.adhesion).f_pull, kPullOff);
  }
  const Curve curve = simulate_rail(set, set, config);
  const auto [rolling, torsion] =
      energy_balance(curve, config.rail_angle, c.adhesion ? kPullOff : 0.0);
  EXPECT_NEAR(curve.result("mean_lateral_force").value / (rolling + torsion), 1.0, 0.02);
}

INSTANTIATE_TEST_SUITE_P(
    FastIndenters, BundledSteepRail,
    ::testing::Values(SteepRail{80.0, 1e-4, true}, SteepRail{80.0, 0.1, true},
                      SteepRail{85.0, 1e-2, false}, SteepRail{85.0, 0.1, false},
                      SteepRail{88.0, 1e-5, true}, SteepRail{88.0, 3e-2, false}));

TEST(Rail, TorsionShareGrowsWithTheAngleAndVanishesOnAFlat) {
  const double flat = run_rail(0.0).result("mean_torsion_share").value;
  double previous = flat;
  for (const double degrees : {25.0, 45.0, 60.0}) {
    const double share = run_rail(degrees).result("mean_torsion_share").value;
    EXPECT_GT(share, previous) << degrees << " deg";
    previous = share;
  }
  // sin(0) = 0: no torsion on a flat, to round-off of the torques (1e-12 of the 60 deg share).
  EXPECT_LT(std::abs(flat), 1e-12 * previous);
}

TEST(Rail, HalvingTheStepChangesTheMeanForceByLessThanOnePercent) {
  RailConfig coarse = testing::with_defaults<RailConfig>();
  RailConfig fine = coarse;
  fine.steps = 2 * coarse.steps;
  const ParameterSet rail = rail_contact(testing::silicon_100());
  const ParameterSet indenter = rail_contact({1140e9, 0.07});
  EXPECT_NEAR(simulate_rail(rail, indenter, coarse).result("mean_lateral_force").value /
                  simulate_rail(rail, indenter, fine).result("mean_lateral_force").value,
              1.0, 0.01);
}

}  // namespace
}  // namespace contactcal
