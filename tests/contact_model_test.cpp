#include "contactcal/contact/contact_model.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <vector>

#include "contactcal/fit/jet.h"
#include "test_helpers.h"

namespace contactcal {

using V = Vec3<double>;

ContactModel<double> full_model() {
  ContactModel<double> m;
  m.normal = LudingPlasticNormal<double>{1e3, 5e3, 2e-3, 1.0, 0.5, PlasticForm::chapter};
  m.adhesion = LinearReversibleAdhesion<double>{0.05, 1e3};
  m.sliding = LinearSliding<double>{800.0, 0.1, 0.3};
  m.rolling = LinearRolling<double>{300.0, 0.05, 0.05, LengthScale::radius};
  m.torsion = LinearTorsion<double>{200.0, 0.05, 0.05, LengthScale::contact_radius};
  m.resolve(Material{}, Material{});
  return m;
}

struct PairState {
  V ri, rj, vi, vj, wi, wj;
};

// Steps a sphere-sphere contact 40 times with constant velocities and returns the last forces.
ContactForces<double> run_pair(const ContactModel<double>& model, PairState s) {
  ContactState<double> state;
  ContactForces<double> out;
  const double dt = 1e-4;
  for (int step = 0; step < 40; ++step) {
    const auto g = sphere_sphere_geometry<double>(s.ri, 1.0, 1.0, s.rj, 0.8, 2.0);
    const auto k = contact_kinematics<double>(g, s.vi, s.wi, s.vj, s.wj);
    out = model.evaluate(g, k, state, dt);
    s.ri += dt * s.vi;
    s.rj += dt * s.vj;
  }
  return out;
}

TEST(ContactModel, ObjectiveUnderAFiniteRotationAndTranslation) {
  // The same contact seen from a rotated and shifted frame gives the rotated forces and torques;
  // round-off only, so 1e-12 relative.
  const auto model = full_model();
  const PairState a{V(0.1, 0.2, 1.70), V(0, 0, 0), V(0.3, -0.1, -0.4), V(-0.2, 0.1, 0.3),
                    V(2.0, -1.0, 3.0), V(-1.0, 0.5, 0.2)};
  const Eigen::Matrix3d R = Eigen::AngleAxisd(2.1, V(1, -2, 0.5).normalized()).toRotationMatrix();
  const V shift(10, -3, 7);
  const PairState b{R * a.ri + shift, R * a.rj + shift, R * a.vi, R * a.vj, R * a.wi, R * a.wj};
  const auto fa = run_pair(model, a);
  const auto fb = run_pair(model, b);
  ASSERT_GT(fa.sliding_force.norm(), 0.0);
  ASSERT_GT(fa.rolling_torque.norm(), 0.0);
  ASSERT_GT(fa.torsion_torque.norm(), 0.0);
  const double scale = fa.force_on_i.norm() + fa.torque_on_i.norm();
  EXPECT_NEAR(fb.normal_force, fa.normal_force, 1e-12 * std::abs(fa.normal_force));
  EXPECT_LT((fb.force_on_i - R * fa.force_on_i).norm(), 1e-12 * scale);
  EXPECT_LT((fb.torque_on_i - R * fa.torque_on_i).norm(), 1e-12 * scale);
  EXPECT_LT((fb.torque_on_j - R * fa.torque_on_j).norm(), 1e-12 * scale);
  EXPECT_NEAR(fb.sliding_force.norm(), fa.sliding_force.norm(), 1e-12 * scale);
}

// with_fixed_slots compiles the law for its sub-models; it must be the same law, to the bit:
// the same expressions in the same order, only dispatched at compile time. Checked for a
// compiled-in combination (the chapter's law, sintering on), one with slots off (linear) and the
// run-time fallback (Hertz-Mindlin), over 40 steps that load, slide, roll and twist a contact.
// The compiled law is fed its own kinematics, as in the bed: for the linear law (rolling and
// torsion off) they leave out the rolling and torsion velocities, which must change nothing.
TEST(ContactModel, FixedSlotsGiveBitForBitTheForcesOfEvaluate) {
  ContactModel<double> sintering = full_model();
  sintering.sinter = PowerLawSinter<double>{20.0, 1.0};
  sintering.resolve(Material{}, Material{});
  ContactModel<double> linear;
  linear.normal = LinearNormal<double>{1e3, 0.5};
  linear.sliding = LinearSliding<double>{800.0, 0.1, 0.3};
  linear.resolve(Material{}, Material{});
  ContactModel<double> hertz_mindlin;
  hertz_mindlin.normal =
      HertzNormal<double>{1e5, 0.7, std::numeric_limits<double>::quiet_NaN()};
  hertz_mindlin.sliding = MindlinSliding<double>{4e4, 0.0, 0.3};
  hertz_mindlin.resolve(Material{}, Material{});
  const PairState start{V(0.1, 0.2, 1.70), V(0, 0, 0), V(0.3, -0.1, -0.4), V(-0.2, 0.1, 0.3),
                        V(2.0, -1.0, 3.0), V(-1.0, 0.5, 0.2)};
  // The first two take the compiled form, the third the run-time fallback.
  EXPECT_TRUE(sintering.has_compiled_form());
  EXPECT_TRUE(linear.has_compiled_form());
  EXPECT_FALSE(hertz_mindlin.has_compiled_form());
  std::vector<bool> reads_rolling_and_torsion;
  for (const ContactModel<double>* model : {&sintering, &linear, &hertz_mindlin}) {
    model->with_fixed_slots([&](const auto& fixed_law) {
      reads_rolling_and_torsion.push_back(fixed_law.uses_rolling_or_torsion);
      ContactState<double> dynamic_state, fixed_state;
      PairState s = start;
      for (int step = 0; step < 40; ++step) {
        const auto g = sphere_sphere_geometry<double>(s.ri, 1.0, 1.0, s.rj, 0.8, 2.0);
        const auto k = contact_kinematics<double>(g, s.vi, s.wi, s.vj, s.wj);
        const auto a = model->evaluate(g, k, dynamic_state, 1e-4, 400.0);
        const auto b = fixed_law(g, fixed_law.kinematics(g, s.vi, s.wi, s.vj, s.wj), fixed_state,
                                 1e-4, 400.0, nullptr);
        ASSERT_TRUE(a.active);
        for (int c = 0; c < 3; ++c) {
          ASSERT_EQ(a.force_on_i[c], b.force_on_i[c]) << "step " << step;
          ASSERT_EQ(a.torque_on_i[c], b.torque_on_i[c]) << "step " << step;
          ASSERT_EQ(a.torque_on_j[c], b.torque_on_j[c]) << "step " << step;
          ASSERT_EQ(dynamic_state.sliding_spring[c], fixed_state.sliding_spring[c]);
          ASSERT_EQ(dynamic_state.rolling_spring[c], fixed_state.rolling_spring[c]);
          ASSERT_EQ(dynamic_state.torsion_spring[c], fixed_state.torsion_spring[c]);
        }
        ASSERT_EQ(dynamic_state.plastic_overlap, fixed_state.plastic_overlap) << "step " << step;
        s.ri += 1e-4 * s.vi;
        s.rj += 1e-4 * s.vj;
      }
      // The run really loaded the contact sideways (so the comparison is not of zeros).
      EXPECT_GT(fixed_state.sliding_spring.norm(), 0.0);
    });
  }
  EXPECT_EQ(reads_rolling_and_torsion, (std::vector<bool>{true, false, true}));
}

TEST(ContactModel, ForcesAndTorquesObeyNewtonsThirdLaw) {
  // Linear momentum: j receives -force_on_i by construction. Angular momentum about any origin:
  // r_i x F + r_j x (-F) + M_i + M_j = 0, since the force acts at one contact point and rolling and
  // torsion are pure couples.
  const auto model = full_model();
  const PairState s{V(0.1, 0.2, 1.70), V(0, 0, 0), V(0.3, -0.1, -0.4), V(-0.2, 0.1, 0.3),
                    V(2.0, -1.0, 3.0), V(-1.0, 0.5, 0.2)};
  ContactState<double> state;
  const auto g = sphere_sphere_geometry<double>(s.ri, 1.0, 1.0, s.rj, 0.8, 2.0);
  const auto k = contact_kinematics<double>(g, s.vi, s.wi, s.vj, s.wj);
  ContactForces<double> f;
  for (int step = 0; step < 10; ++step) f = model.evaluate(g, k, state, 1e-4);
  const V total = s.ri.cross(f.force_on_i) + s.rj.cross(V(-f.force_on_i)) + f.torque_on_i + f.torque_on_j;
  EXPECT_LT(total.norm(), 1e-12 * (f.force_on_i.norm() + f.torque_on_i.norm()));
}

TEST(ContactModel, AutomaticDerivativeThroughThePlasticRootMatchesFiniteDifferences) {
  // psi = 2 goes through the Newton root of Eq. 8; the one T-step after the double solve must
  // carry d f / d k1. Central differences with h = 1e-6 k1 are accurate to ~1e-9 relative;
  // 1e-6 leaves room.
  using Jet = ceres::Jet<double, 1>;
  auto force_after_loading = [](auto k1) {
    using T = decltype(k1);
    LudingPlasticNormal<T> law{k1, T(5000.0), T(2e-3), T(2.0), T(0.0), PlasticForm::chapter};
    ContactState<T> state;
    for (int i = 1; i <= 50; ++i) {
      ContactGeometry<T> g;
      g.overlap = T(1.5e-3 * i / 50);
      g.reduced_radius = T(1.0);
      law.repulsion(g, state);
    }
    // Unload a little, so the force depends on k(delta_p), hence on the root.
    ContactGeometry<T> g;
    g.overlap = T(1.4e-3);
    g.reduced_radius = T(1.0);
    return law.repulsion(g, state);
  };
  const double k1 = 1000.0, h = 1e-6 * k1;
  const Jet result = force_after_loading(Jet(k1, 0));
  const double numeric = (force_after_loading(k1 + h) - force_after_loading(k1 - h)) / (2 * h);
  EXPECT_NEAR(result.a, force_after_loading(k1), 1e-15);
  EXPECT_NEAR(result.v[0], numeric, 1e-6 * std::abs(numeric));
  EXPECT_GT(std::abs(numeric), 0.0);
}

TEST(ContactModel, CastToJetAndBackKeepsEveryParameter) {
  const auto model = full_model();
  const auto back = model.cast<ceres::Jet<double, 2>>().cast<double>();
  const auto a = describe(model), b = describe(back);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].model, b[i].model);
    EXPECT_EQ(a[i].numbers, b[i].numbers);
    EXPECT_EQ(a[i].choices, b[i].choices);
  }
}

TEST(ContactModel, CoulombLimitUsesTheNonAdhesiveNormalForce) {
  // Eq. 11a: |f^l| <= mu (f^n + f_a); with f_ep = k delta and no damping that is mu k delta.
  ContactModel<double> m;
  m.normal = LinearNormal<double>{1e3, 0.0};
  m.adhesion = LinearReversibleAdhesion<double>{0.4, 1e3};
  m.sliding = LinearSliding<double>{1e3, 0.0, 0.5};
  m.resolve(Material{}, Material{});
  const auto g = testing::wall_contact(1.0, 1e-3);
  ContactState<double> state;
  ContactForces<double> f;
  for (int i = 0; i < 100; ++i)
    f = m.evaluate(g, contact_kinematics<double>(g, V(1, 0, 0), V::Zero(), V::Zero(), V::Zero()),
                   state, 1e-4);
  EXPECT_NEAR(f.normal_force, 1.0 - 0.4, 1e-12);        // f^n = f_ep - f_a
  EXPECT_NEAR(f.sliding_force.norm(), 0.5 * 1.0, 1e-12);  // mu (f^n + f_a)
}

}  // namespace contactcal
