#include "contactcal/experiments/rolling.h"

#include <gtest/gtest.h>

#include <cmath>

#include "test_helpers.h"

namespace contactcal {
namespace {

constexpr double kMuRolling = 7.9e-4;  // Table 2, untreated Si, lambda = r
constexpr double kPullOff = 3.2e-6;    // Table 2, AFM pull-off, untreated Si

ParameterSet rolling_contact(const Material& surface, LengthScale lambda) {
  ParameterSet p;
  p.particle = testing::borosilicate();
  p.surface = surface;
  p.contact.normal = HertzNormal<double>{kRequired, 1.0, kRequired};
  p.contact.adhesion = LinearReversibleAdhesion<double>{kPullOff, 1e3};
  p.contact.sliding = MindlinSliding<double>{kRequired, 0.0, 0.23};
  p.contact.rolling = LinearRolling<double>{1e3, 0.0, kMuRolling, lambda};
  return p;
}

const Material kDiamond{1140e9, 0.07};  // Table 1, flat-end indenter

struct RollingCase {
  double load;
  LengthScale lambda;
};

class RollingLoads : public ::testing::TestWithParam<RollingCase> {};

TEST_P(RollingLoads, MeanLateralForceFollowsEquation14WithoutSliding) {
  const auto [load, lambda] = GetParam();
  const ParameterSet substrate = rolling_contact(testing::silicon_100(), lambda);
  const ParameterSet indenter = rolling_contact(kDiamond, lambda);
  RollingConfig config = testing::with_defaults<RollingConfig>();
  config.normal_load = load;
  const Curve c = simulate_rolling(substrate, indenter, config);
  // Eq. 14 with the torque balance f^l 2r = M_top + M_bottom (reading notes), M = mu lambda
  // (f^n + f_a) per contact (Eq. 11b): lambda = r gives mu (f^n + f_a); lambda = a uses each
  // contact's Hertz radius a = (3 (f^n + f_a) R / (4 E*))^(1/3) (Johnson 1985 Eq. 4.22).
  const double r = 8.5e-6, elastic_load = load + kPullOff;
  double expected = kMuRolling * elastic_load;
  if (lambda == LengthScale::contact_radius) {
    auto a = [&](const ParameterSet& s) {
      const double e = std::get<HertzNormal<double>>(s.particle_wall().normal).effective_modulus;
      return std::cbrt(3.0 * elastic_load * r / (4.0 * e));
    };
    expected = kMuRolling * (a(substrate) + a(indenter)) / (2.0 * r) * elastic_load;
  }
  // Issue: within 2%.
  EXPECT_NEAR(c.result("mean_lateral_force").value / expected, 1.0, 0.02);
  // Rolls without sliding: the contact slip is elastic only, far below the travel.
  EXPECT_LT(c.result("max_slip_ratio").value, 1e-3);
  EXPECT_LT(std::abs(c.result("mean_sliding_share").value), 1e-3 * expected);
}

INSTANTIATE_TEST_SUITE_P(
    ChapterLoads, RollingLoads,
    ::testing::Values(RollingCase{100e-6, LengthScale::radius}, RollingCase{1e-3, LengthScale::radius},
                      RollingCase{3e-3, LengthScale::radius},
                      RollingCase{100e-6, LengthScale::contact_radius},
                      RollingCase{1e-3, LengthScale::contact_radius},
                      RollingCase{3e-3, LengthScale::contact_radius}));

TEST(Rolling, HalvingTheStepChangesTheMeanForceByLessThanOnePercent) {
  const ParameterSet substrate = rolling_contact(testing::silicon_100(), LengthScale::radius);
  const ParameterSet indenter = rolling_contact(kDiamond, LengthScale::radius);
  RollingConfig coarse = testing::with_defaults<RollingConfig>();
  RollingConfig fine = coarse;
  fine.steps = 2 * coarse.steps;
  EXPECT_NEAR(simulate_rolling(substrate, indenter, coarse).result("mean_lateral_force").value /
                  simulate_rolling(substrate, indenter, fine).result("mean_lateral_force").value,
              1.0, 0.01);
}

TEST(Rolling, QuasiStaticSolveFindsTheStickWindowBetweenTwoSlidingStates) {
  // Silicon against silicon, no adhesion, 1 mN. The speed sets only the step's duration here
  // (quasi-static, no dashpots), that is the round-off of the increments: at 5 cm/s (and at
  // 3 cm/s after a change of round-off in the yield law) the solve had swung for 300 iterations
  // between the particle rolled back, the top contact sliding one way, and rolled on, sliding the
  // other, and failed. Each speed now gives Eq. 14's mu_ro f_n (lambda = r) within 1%, rolling:
  // the same law as the 2% test above, with no adhesion the only departure is the lever's
  // shortening by the overlap (delta / r, about 0.3% at 1 mN).
  ParameterSet contact = rolling_contact(testing::silicon_100(), LengthScale::radius);
  contact.contact.adhesion = NoAdhesion<double>{};
  RollingConfig config = testing::with_defaults<RollingConfig>();
  config.normal_load = 1e-3;
  for (const double speed : {0.01, 0.03, 0.05, 0.1}) {
    config.speed = speed;
    const Curve c = simulate_rolling(contact, contact, config);
    EXPECT_NEAR(c.result("mean_lateral_force").value / (kMuRolling * config.normal_load), 1.0, 0.01)
        << "speed " << speed << " m/s";
    EXPECT_LT(c.result("max_slip_ratio").value, 1e-3) << "speed " << speed << " m/s";
  }
}

}  // namespace
}  // namespace contactcal
