#include "contactcal/contact/sinter.h"

#include <gtest/gtest.h>

#include "contactcal/experiments/integrator.h"
#include "test_helpers.h"

namespace contactcal {

namespace {

// An unloaded particle on a wall, held by adhesion alone (f_ep = f_a at rest), sintering by Eq. 13.
// Radius 1.5 um and f_a = 1.8 uN as in the chapter's bed; delta_* = r/6; k_max = 10 k1. The mass is
// scaled up so that t_c = 1e-6 tau (reading notes: mass scaling leaves the neck curve unchanged
// without gravity). The closed forms hold in the quasi-static, stiff limit, which sets two
// conditions measured here: the dashpot force gamma d(delta)/dt must be small against f_a (it
// delays the approach), and the elastic part f_a/k small against delta_p (it enters the neck
// radius x for n != 1).
struct SinterRun {
  std::vector<double> time, plastic_overlap;
  double harmonic_mean_radius = 0.0, delta_star = 0.0;
};

SinterRun run_sinter(double n, double tau, double end_time, double k1, double restitution) {
  const double radius = 1.5e-6, f_pull = 1.8e-6;
  const double delta_star = radius / 6.0, collision_time = 1e-6 * tau;
  ContactModel<double> model;
  auto plastic = testing::luding(k1, 10 * k1, delta_star, 1.0);
  const double mass = 10 * k1 * std::pow(collision_time / std::numbers::pi, 2);
  plastic.damping = spring_dashpot_from_collision(collision_time, restitution, mass).damping;
  model.normal = plastic;
  model.adhesion = LinearReversibleAdhesion<double>{f_pull, k1};
  model.sinter = PowerLawSinter<double>{tau, n};
  model.resolve(Material{}, Material{});

  TwoBodySystem<double> system;
  Sphere<double> ball;
  ball.radius = radius;
  ball.mass = mass;
  ball.moment_of_inertia = 0.4 * mass * radius * radius;
  ball.position = Vec3<double>(0, 0, radius - f_pull / k1);  // at rest: k1 delta = f_a
  const auto i = system.add_sphere(ball);
  const auto wall = system.add_plane(Plane<double>::fixed(Vec3<double>::Zero(), Vec3<double>::UnitZ()));
  system.add_contact(i, wall, true, model);
  system.set_time_step(collision_time / 50);
  SinterRun run;
  run.harmonic_mean_radius = 2 * radius;  // wall: r_bar = 2 r
  run.delta_star = delta_star;
  while (system.time() < end_time) {
    system.step();
    run.time.push_back(system.time());
    run.plastic_overlap.push_back(system.contacts()[0].state.plastic_overlap);
  }
  return run;
}

double at(const SinterRun& run, double t) {
  for (std::size_t k = 0; k < run.time.size(); ++k)
    if (run.time[k] >= t) return run.plastic_overlap[k];
  return run.plastic_overlap.back();
}

}  // namespace

TEST(Sinter, ViscousSinteringGrowsLinearlyInTimeUntilDeltaStar) {
  // Reading notes: n = 1, f_n = f_a: delta_p / r_bar = t / tau; on a wall (r_bar = 2 r) the plateau
  // delta_p = delta_* = r/6 comes at t = tau/12. 1%: for n = 1 the rate does not depend on x, and
  // gamma d(delta)/dt is 0.1% of f_a.
  const double tau = 1.0;
  const auto run = run_sinter(1.0, tau, tau / 8, 600.0, 0.5);
  for (double t : {tau / 48, tau / 24, tau / 14}) {
    const double u = at(run, t) / run.harmonic_mean_radius;
    EXPECT_NEAR(u / (t / tau), 1.0, 0.01) << "at t = " << t << " s";
  }
  EXPECT_DOUBLE_EQ(at(run, tau / 10), run.delta_star);  // plateau
  EXPECT_DOUBLE_EQ(run.plastic_overlap.back(), run.delta_star);
}

TEST(Sinter, SurfaceSinteringFollowsTheNEqualsThreeClosedForm) {
  // Reading notes: u = ((n+1) t / (2 n tau))^(2/(n+1)); for n = 3, u = sqrt(2 t / (3 tau)), not the
  // printed (t/tau)^(1/3). 1%: f_a/k1 = 3e-10 m is 0.35% of delta_p at the first check, and the
  // weak dashpot (e = 0.99) keeps gamma d(delta)/dt below 0.3% of f_a.
  const double tau = 1.0;
  const auto run = run_sinter(3.0, tau, tau / 100, 6000.0, 0.99);
  for (double t : {tau / 800, tau / 400, tau / 150}) {
    const double u = at(run, t) / run.harmonic_mean_radius;
    EXPECT_NEAR(u / std::sqrt(2 * t / (3 * tau)), 1.0, 0.01) << "at t = " << t << " s";
  }
}

TEST(Sinter, WlfShiftsTheTimeScaleWithTemperature) {
  // WLF: log10(tau/tau_ref) = -C1 (T - T_ref) / (C2 + T - T_ref); universal C1 = 17.44, C2 = 51.6 K.
  WlfPowerLawSinter<double> law{666.0, 383.15, 17.44, 51.6, 1.0};
  EXPECT_DOUBLE_EQ(value_of(law.time_scale(383.15)), 666.0);
  EXPECT_NEAR(value_of(law.time_scale(393.15)), 666.0 * std::pow(10.0, -17.44 * 10 / 61.6), 1e-9);
  EXPECT_TRUE(std::isinf(value_of(law.time_scale(383.15 - 60.0))));  // below T_ref - C2: frozen
}

}  // namespace contactcal
