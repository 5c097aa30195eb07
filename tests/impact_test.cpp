#include "contactcal/experiments/impact.h"

#include <gtest/gtest.h>

#include "test_helpers.h"

namespace contactcal {

ParameterSet glass_on_silicon() {
  ParameterSet p;
  p.particle = testing::borosilicate();
  p.surface = testing::silicon_100();
  return p;
}

class LinearImpact : public ::testing::TestWithParam<double> {};

TEST_P(LinearImpact, CollisionTimeAndRestitutionMatchTheClosedForms) {
  // Luding 2008 Eq. 4-5: t_c = pi / sqrt(k/m - eta^2), e = exp(-eta t_c). Tolerance 0.5% (issue 2);
  // the time step t_c/50 and the interpolated touch/release times keep the error well below it.
  const double e = GetParam(), tc = 1e-7;
  ParameterSet p = glass_on_silicon();
  const auto sd = spring_dashpot_from_collision(tc, e, p.particle.mass());
  p.contact.normal = LinearNormal<double>{sd.stiffness, sd.damping};
  const Curve c = simulate_impact(p, testing::with_defaults<ImpactConfig>());
  EXPECT_NEAR(c.result("normal_restitution").value / e, 1.0, 0.005);
  EXPECT_NEAR(c.result("contact_duration").value / tc, 1.0, 0.005);
}

INSTANTIATE_TEST_SUITE_P(Restitutions, LinearImpact, ::testing::Values(0.1, 0.5, 0.9));

class HertzImpact : public ::testing::TestWithParam<ImpactTarget> {};

TEST_P(HertzImpact, MaximumOverlapForceAndDurationMatchHertzTheory) {
  // Chung & Ooi 2011 tests 1-2: elastic normal impact; Johnson 1985 Sec. 11.4 closed forms.
  // Tolerance 1% (issue 2); the step t_c/50 resolves the peak to ~0.05%.
  ParameterSet p = glass_on_silicon();
  p.contact.normal = HertzNormal<double>{kRequired, 1.0, kRequired};
  ImpactConfig config = testing::with_defaults<ImpactConfig>();
  config.target = GetParam();
  config.normal_speed = 0.5;
  const Curve c = simulate_impact(p, config);
  const bool wall = GetParam() == ImpactTarget::wall;
  const double e_star = wall ? effective_modulus(p.particle.material, p.surface)
                             : effective_modulus(p.particle.material, p.particle.material);
  const double r_star = wall ? p.particle.radius : p.particle.radius / 2;
  const double m_star = wall ? p.particle.mass() : p.particle.mass() / 2;
  const double delta_max = hertz_max_overlap(e_star, r_star, m_star, 0.5);
  const double force_max = 4.0 / 3.0 * e_star * std::sqrt(r_star) * std::pow(delta_max, 1.5);
  const double duration = hertz_contact_duration(e_star, r_star, m_star, 0.5);
  EXPECT_NEAR(c.result("max_overlap").value / delta_max, 1.0, 0.01);
  EXPECT_NEAR(c.result("max_normal_force").value / force_max, 1.0, 0.01);
  EXPECT_NEAR(c.result("contact_duration").value / duration, 1.0, 0.01);
  EXPECT_NEAR(c.result("normal_restitution").value, 1.0, 1e-3);
}

INSTANTIATE_TEST_SUITE_P(WallAndSphere, HertzImpact,
                         ::testing::Values(ImpactTarget::wall, ImpactTarget::sphere));

TEST(HertzImpact, TsujiDampingGivesTheRequestedRestitutionAtAnySpeed) {
  // The Tsuji dashpot's restitution is speed independent; alpha(e) is solved from the dimensionless
  // collision, so e is met to the integration accuracy: 0.5%.
  ParameterSet p = glass_on_silicon();
  p.contact.normal = HertzNormal<double>{kRequired, 0.5, kRequired};
  for (double speed : {0.05, 0.5, 5.0}) {
    ImpactConfig config = testing::with_defaults<ImpactConfig>();
    config.normal_speed = speed;
    const Curve c = simulate_impact(p, config);
    EXPECT_NEAR(c.result("normal_restitution").value / 0.5, 1.0, 0.005) << speed << " m/s";
  }
}

TEST(ObliqueImpact, GrossSlidingChangesVelocityAndSpinByTheCoulombImpulse) {
  // Chung & Ooi 2011 test 6 regime: the contact slides throughout, so the tangential impulse is
  // mu times the normal one: dv_t = -mu (1 + e) v_n and d omega = (5/2) mu (1 + e) v_n / r for a
  // solid sphere. Elastic normal law: with a dashpot the normal force turns tensile just before
  // release, where Eq. 11a gives no friction, and the friction impulse exceeds mu times the normal
  // impulse by ~1% (measured at e = 0.7). 0.5%: the lever arm is r - delta/2, not r (delta/r ~ 1e-3),
  // and the step resolves the impulse to ~1e-3.
  ParameterSet p = glass_on_silicon();
  p.contact.normal = HertzNormal<double>{kRequired, 1.0, kRequired};
  p.contact.sliding = MindlinSliding<double>{kRequired, 0.0, 0.23};
  ImpactConfig config = testing::with_defaults<ImpactConfig>();
  config.normal_speed = 0.2;
  config.tangential_speed = 2.0;  // far beyond the sticking limit
  const Curve c = simulate_impact(p, config);
  const double e = c.result("normal_restitution").value;
  const double dv = -0.23 * (1 + e) * 0.2;
  EXPECT_NEAR((c.result("rebound_tangential_velocity").value - 2.0) / dv, 1.0, 0.005);
  // Friction at the bottom of the sphere (force along -x) spins it about +y.
  EXPECT_NEAR(c.result("rebound_spin").value / (2.5 * 0.23 * (1 + e) * 0.2 / p.particle.radius), 1.0,
              0.005);
}

}  // namespace contactcal
