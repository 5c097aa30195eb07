#include "contactcal/experiments/integrator.h"

#include <gtest/gtest.h>

#include "test_helpers.h"

namespace contactcal {

using V = Vec3<double>;

ContactModel<double> elastic_linear(double stiffness) {
  ContactModel<double> m;
  m.normal = LinearNormal<double>{stiffness, 0.0};
  m.resolve(Material{}, Material{});
  return m;
}

constexpr double kStepsPerCollision = 200.0;

TEST(Integrator, ElasticCollisionConservesEnergy) {
  // Velocity Verlet on a linear spring is symplectic inside the contact; the energy error left after
  // the collision comes from the two steps that straddle touch and release. Measured: 8.6e-6 at
  // t_c/50 (the default step), 9.0e-7 at t_c/100, 7.2e-8 at t_c/200. Issue 2's 1e-6 bound therefore
  // holds from t_c/100 on; this test runs at t_c/200 for margin against the phase of the crossing.
  TwoBodySystem<double> system;
  Sphere<double> ball = Sphere<double>::from(testing::borosilicate(), V(0, 0, 8.6e-6), V(0.3, 0, -0.2));
  ball.spin = V(0, 1e4, 0);
  const auto i = system.add_sphere(ball);
  const auto wall = system.add_plane(Plane<double>::fixed(V::Zero(), V::UnitZ()));
  system.add_contact(i, wall, true, elastic_linear(1e3));
  system.collision_time_step(0.2, kStepsPerCollision);
  const double before = system.kinetic_energy();
  while (system.time() < 3e-6) system.step();
  ASSERT_GT(system.spheres()[0].velocity.z(), 0.0);  // rebounded
  const double drift = std::abs(system.kinetic_energy() - before) / before;
  RecordProperty("relative_energy_error", std::to_string(drift));
  std::printf("relative energy error %.3g at t_c/%g\n", drift, kStepsPerCollision);
  EXPECT_LT(drift, 1e-6);
}

TEST(Integrator, TwoFreeSpheresConserveMomentum) {
  // Newton's third law in the integrator: total linear and angular momentum (about the origin) of
  // two free spheres in a frictional, rolling contact are conserved to round-off.
  ContactModel<double> m;
  m.normal = LinearNormal<double>{1e3, 1e-5};
  m.sliding = LinearSliding<double>{500.0, 0.0, 0.4};
  m.rolling = LinearRolling<double>{200.0, 0.0, 0.1, LengthScale::radius};
  m.torsion = LinearTorsion<double>{200.0, 0.0, 0.1, LengthScale::radius};
  m.resolve(Material{}, Material{});
  TwoBodySystem<double> system;
  const auto p = testing::borosilicate();
  Sphere<double> a = Sphere<double>::from(p, V(0, 0, 17.05e-6), V(0.05, 0.02, -0.2));
  a.spin = V(3e4, -1e4, 2e4);
  Sphere<double> b = Sphere<double>::from(p, V(1e-6, 0, 0), V(-0.01, 0, 0.05));
  const auto i = system.add_sphere(a), j = system.add_sphere(b);
  system.add_contact(i, j, false, m);
  system.collision_time_step(0.2);
  auto momentum = [&]() { return V(a.mass * (system.spheres()[0].velocity + system.spheres()[1].velocity)); };
  auto angular = [&]() {
    V l = V::Zero();
    for (const auto& s : system.spheres())
      l += s.mass * s.position.cross(s.velocity) + s.moment_of_inertia * s.spin;
    return l;
  };
  const V p0 = momentum(), l0 = angular();
  bool touched = false;
  while (system.time() < 4e-6) {
    system.step();
    touched = touched || system.contacts()[0].geometry.overlap > 0;
  }
  ASSERT_TRUE(touched);
  // Linear momentum: each step adds +F and -F, so only round-off (1e-12). Angular momentum: the
  // orbital part r x m v is updated with positions at t and forces at t + dt; velocity Verlet keeps
  // it to round-off times the ~1e3 steps of the run, hence 1e-10.
  EXPECT_LT((momentum() - p0).norm(), 1e-12 * p0.norm());
  EXPECT_LT((angular() - l0).norm(), 1e-10 * l0.norm());
}

TEST(Integrator, TimeStepRuleIsAFiftiethOfTheCollisionTimeAndWarnsAboveATenth) {
  TwoBodySystem<double> system;
  const auto i = system.add_sphere(Sphere<double>::from(testing::borosilicate(), V(0, 0, 1e-5)));
  const auto wall = system.add_plane(Plane<double>::fixed(V::Zero(), V::UnitZ()));
  system.add_contact(i, wall, true, elastic_linear(1e3));
  const double m = testing::borosilicate().mass();
  const double tc = std::numbers::pi * std::sqrt(m / 1e3);  // undamped linear spring
  EXPECT_NEAR(system.collision_time_step(1.0), tc / 50, 1e-12 * tc);
  EXPECT_TRUE(system.warnings().empty());
  system.collision_time_step(1.0, 8.0);
  ASSERT_EQ(system.warnings().size(), 1u);
  EXPECT_NE(system.warnings()[0].find("above t_c/10"), std::string::npos);
}

TEST(Integrator, LoadControlledIndenterSettlesAtTheRequestedLoad) {
  // A flat indenter under load control presses a sphere onto a substrate: at rest the contact
  // force equals the load (static equilibrium, no gravity), to 1e-6 relative after settling.
  TwoBodySystem<double> system;
  ContactModel<double> m;
  m.normal = LinearNormal<double>{1e3, 5e-5};
  m.resolve(Material{}, Material{});
  const auto p = testing::borosilicate();
  const auto ball = system.add_sphere(Sphere<double>::from(p, V(0, 0, p.radius)));
  const auto floor = system.add_plane(Plane<double>::fixed(V::Zero(), V::UnitZ()));
  Plane<double> top = Plane<double>::fixed(V(0, 0, 2 * p.radius), -V::UnitZ());
  top.load = [](double) { return 100e-6; };  // 100 uN
  top.servo_mass = p.mass();
  top.servo_damping = 4e-4;
  const auto indenter = system.add_plane(top);
  system.add_contact(ball, floor, true, m);
  system.add_contact(ball, indenter, true, m);
  system.collision_time_step(0.0);
  while (system.time() < 2e-4) system.step();
  // After ~800 collision times the damped oscillation has decayed far below 1e-6 of the load.
  EXPECT_NEAR(system.contacts()[1].last.normal_force, 100e-6, 1e-6 * 100e-6);
  EXPECT_NEAR(system.contacts()[0].last.normal_force, 100e-6, 1e-6 * 100e-6);
}

TEST(Integrator, UnstableRunsStopWithAClearError) {
  TwoBodySystem<double> system;
  const auto i = system.add_sphere(Sphere<double>::from(testing::borosilicate(), V(0, 0, 8.6e-6), V(0, 0, -5)));
  const auto wall = system.add_plane(Plane<double>::fixed(V::Zero(), V::UnitZ()));
  system.add_contact(i, wall, true, elastic_linear(1e-3));  // far too soft: overlap > radius
  system.set_time_step(1e-8);
  try {
    for (int k = 0; k < 100000; ++k) system.step();
    FAIL() << "no error";
  } catch (const Error& error) {
    EXPECT_NE(std::string(error.what()).find("overlap exceeds the particle radius"), std::string::npos);
  }
}

}  // namespace contactcal
