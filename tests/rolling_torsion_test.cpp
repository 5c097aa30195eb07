#include "contactcal/contact/rolling_torsion.h"

#include <gtest/gtest.h>

#include "test_helpers.h"

namespace contactcal {

using V = Vec3<double>;

class TorqueSaturation : public ::testing::TestWithParam<LengthScale> {};

TEST_P(TorqueSaturation, RollingTorqueSaturatesAtMuLambdaLoadAndOpposesTheSpin) {
  // Eq. 11b: |M^ro| <= mu^ro lambda (f^n + f_a); exactly at the limit once yielded.
  LinearRolling<double> law{1000.0, 0.0, 7.9e-4, GetParam()};
  const auto g = testing::wall_contact(8.5e-6, 4e-9);
  const double lambda = GetParam() == LengthScale::radius ? 8.5e-6 : std::sqrt(8.5e-6 * 4e-9);
  const double load = 500e-6 + 571.4e-6;  // Table 2, untreated Si: rolling adhesion
  ContactState<double> state;
  // The particle spins about +y relative to the wall: v^ro = R* (omega x n).
  const V spin(0, 50.0, 0);
  const double dt = 1e-6;
  V torque;
  for (int i = 0; i < 2000; ++i) {
    const V v = g.reduced_radius * spin.cross(g.normal);
    torque = law.torque(g, v, V(v * dt), load, state.rolling_spring);
  }
  EXPECT_NEAR(torque.norm(), 7.9e-4 * lambda * load, 1e-12 * torque.norm());
  EXPECT_LT(torque.dot(spin), 0.0);  // resists the spin
}

TEST_P(TorqueSaturation, TorsionTorqueSaturatesAtMuLambdaLoadAndOpposesTheTwist) {
  LinearTorsion<double> law{1000.0, 0.0, 5.6e-3, GetParam()};
  const auto g = testing::wall_contact(8.5e-6, 4e-9);
  const double lambda = GetParam() == LengthScale::radius ? 8.5e-6 : std::sqrt(8.5e-6 * 4e-9);
  const double load = 300e-6;
  const V spin(0, 0, -20.0);
  // The torsion law runs on signed lengths along the normal: rate R* (omega . n), the spring's
  // length along n.
  double twist = 0.0;
  V torque;
  for (int i = 0; i < 2000; ++i) {
    const double rate = g.reduced_radius * spin.dot(g.normal);
    torque = law.torque(g, rate, rate * 1e-6, load, twist);
  }
  EXPECT_NEAR(torque.norm(), 5.6e-3 * lambda * load, 1e-12 * torque.norm());
  EXPECT_LT(torque.dot(spin), 0.0);
  EXPECT_NEAR(torque.cross(g.normal).norm(), 0.0, 1e-30);  // along the normal
}

INSTANTIATE_TEST_SUITE_P(BothLengthScales, TorqueSaturation,
                         ::testing::Values(LengthScale::radius, LengthScale::contact_radius));

TEST(Rolling, ElasticRangeHasStiffnessKTimesLambdaTimesRStar) {
  // Before yield: M = lambda k xi with xi = R* omega t: dM/d(angle) = lambda k R*.
  LinearRolling<double> law{1000.0, 0.0, 1.0, LengthScale::radius};
  const auto g = testing::wall_contact(1e-5, 1e-9);
  ContactState<double> state;
  const V spin(0, 1.0, 0);
  const V rate = g.reduced_radius * spin.cross(g.normal);
  const V torque = law.torque(g, rate, V(rate * 1e-6), 1.0, state.rolling_spring);
  EXPECT_NEAR(torque.y(), -1e-5 * 1000.0 * 1e-5 * 1e-6, 1e-25);
}

}  // namespace contactcal
