#include "contactcal/contact/normal.h"

#include <gtest/gtest.h>

#include "test_helpers.h"

namespace contactcal {

using testing::luding;
using testing::wall_contact;

// Drives one contact through a list of overlaps and returns f_ep at each.
std::vector<double> drive(const LudingPlasticNormal<double>& law, const std::vector<double>& path,
                          ContactState<double>& state) {
  std::vector<double> forces;
  for (double delta : path) forces.push_back(law.repulsion(wall_contact(1.0, delta), state));
  return forces;
}

TEST(LinearNormal, CollisionTimeAndRestitutionRoundTrip) {
  // Luding 2008 Eq. 4-5 and their inverse agree to round-off.
  for (double e : {0.1, 0.5, 0.9, 1.0}) {
    const auto sd = spring_dashpot_from_collision(1e-3, e, 2.5);
    EXPECT_NEAR(linear_collision_time(sd.stiffness, sd.damping, 2.5), 1e-3, 1e-15);
    EXPECT_NEAR(linear_restitution(sd.stiffness, sd.damping, 2.5), e, 1e-12);
  }
}

TEST(LudingPlastic, ChapterFormIsElasticUpToTheYieldOverlap) {
  // Reading notes: psi = 1 gives delta_p = delta - delta_y above delta_y = k1 delta_*/(k_* - k1).
  const double k1 = 100, k_max = 500, delta_star = 0.02;
  const double delta_y = k1 * delta_star / (k_max - k1);  // 0.005
  const auto law = luding(k1, k_max, delta_star, 1.0);
  ContactState<double> state;
  drive(law, {0.001, 0.003, 0.0049}, state);
  EXPECT_EQ(state.plastic_overlap, 0.0);
  // Above yield: loading branch f = k1 delta, delta_p = delta - delta_y (exact up to round-off).
  const auto f = drive(law, {0.008, 0.012}, state);
  EXPECT_NEAR(f[1], k1 * 0.012, 1e-12);
  EXPECT_NEAR(state.plastic_overlap, 0.012 - delta_y, 1e-15);
}

TEST(LudingPlastic, LoadUnloadReloadCycleFollowsEq7And8) {
  const double k1 = 100, k_max = 500, delta_star = 0.02, psi = 1.0;
  const auto law = luding(k1, k_max, delta_star, psi);
  ContactState<double> state;
  // Virgin loading to 0.015: f = k1 delta.
  auto f = drive(law, {0.005, 0.01, 0.015}, state);
  EXPECT_NEAR(f[2], 1.5, 1e-12);
  const double dp = state.plastic_overlap;
  const double k_unload = k1 + (k_max - k1) * dp / delta_star;  // Eq. 7
  // Unloading: f = k(delta_p) (delta - delta_p), delta_p fixed.
  f = drive(law, {0.014, 0.012}, state);
  EXPECT_NEAR(f[1], k_unload * (0.012 - dp), 1e-12);
  EXPECT_EQ(state.plastic_overlap, dp);
  // Reloading below the previous maximum stays on the unloading branch...
  f = drive(law, {0.0145}, state);
  EXPECT_NEAR(f[0], k_unload * (0.0145 - dp), 1e-12);
  // ... and joins the loading line k1 delta beyond it.
  f = drive(law, {0.017}, state);
  EXPECT_NEAR(f[0], k1 * 0.017, 1e-12);
  // Unloading below delta_p: no force, delta_p follows delta down (Eq. 8, second case).
  f = drive(law, {0.004}, state);
  EXPECT_EQ(f[0], 0.0);
  EXPECT_DOUBLE_EQ(state.plastic_overlap, 0.004);
}

TEST(LudingPlastic, PlateauOnceThePlasticOverlapReachesDeltaStar) {
  // At delta_p = delta_*: k = k_*, f = k_* (delta - delta_*); reached at delta = k_* delta_*/(k_*-k1).
  const double k1 = 100, k_max = 500, delta_star = 0.02;
  const auto law = luding(k1, k_max, delta_star, 1.0);
  ContactState<double> state;
  const double delta_plateau = k_max * delta_star / (k_max - k1);  // 0.025
  auto f = drive(law, {0.01, 0.02, delta_plateau, 0.03, 0.04}, state);
  EXPECT_DOUBLE_EQ(state.plastic_overlap, delta_star);
  EXPECT_NEAR(f[2], k1 * delta_plateau, 1e-12);  // continuous at the plateau
  EXPECT_NEAR(f[4], k_max * (0.04 - delta_star), 1e-12);
  f = drive(law, {0.03}, state);  // elastic with k_* on unloading too
  EXPECT_NEAR(f[0], k_max * (0.03 - delta_star), 1e-12);
}

TEST(LudingPlastic, PsiZeroIsWaltonsConstantUnloadingStiffness) {
  // psi = 0: k = k_* at once, delta_p = (1 - k1/k_*) delta_max (Walton & Braun 1986).
  const auto law = luding(100, 400, 1.0, 0.0);
  ContactState<double> state;
  auto f = drive(law, {0.1, 0.2}, state);
  EXPECT_NEAR(state.plastic_overlap, 0.75 * 0.2, 1e-15);
  EXPECT_NEAR(f[1], 100 * 0.2, 1e-12);
  f = drive(law, {0.18}, state);
  EXPECT_NEAR(f[0], 400 * (0.18 - 0.15), 1e-12);
}

TEST(LudingPlastic, GeneralPsiSolvesTheLargestRootOfEq8) {
  // For psi = 2 the loading branch must still give f = k1 delta, and the root must satisfy
  // k(delta_p)(delta - delta_p) = k1 delta with delta_p > 0 (not the trivial root 0).
  for (double psi : {0.5, 2.0, 3.0}) {
    const double k1 = 100, k_max = 1000, delta_star = 0.02;
    const auto law = luding(k1, k_max, delta_star, psi);
    ContactState<double> state;
    std::vector<double> path;
    for (int i = 1; i <= 200; ++i) path.push_back(0.02 * i / 200.0);
    const auto f = drive(law, path, state);
    const double p = state.plastic_overlap;
    ASSERT_GT(p, 0.0) << "psi " << psi;
    EXPECT_LT(p, delta_star);
    // The Newton root is converged to 1e-15 delta_*; 1e-9 relative leaves room for the psi powers.
    EXPECT_NEAR(law.unloading_stiffness(p) * (0.02 - p), k1 * 0.02, 1e-9 * k1 * 0.02);
    EXPECT_NEAR(f.back(), k1 * 0.02, 1e-9 * k1 * 0.02);
  }
}

TEST(LudingPlastic, Luding2008FormMatchesItsClosedForm) {
  // Luding 2008 Eq. 7-8: k2 = k1 + (k2max - k1) delta_max/delta_max*, delta_0 = (1 - k1/k2) delta_max.
  const double k1 = 100, k2max = 500, delta_max_star = 0.04;
  const auto law = luding(k1, k2max, delta_max_star, 1.0, PlasticForm::luding2008);
  ContactState<double> state;
  auto f = drive(law, {0.005, 0.01}, state);
  // Plastic at once: no elastic range in this form.
  const double k2 = k1 + (k2max - k1) * 0.01 / delta_max_star;
  EXPECT_NEAR(state.plastic_overlap, (1 - k1 / k2) * 0.01, 1e-15);
  EXPECT_NEAR(f[1], k1 * 0.01, 1e-12);
  f = drive(law, {0.008, 0.002}, state);
  EXPECT_NEAR(f[0], k2 * (0.008 - (1 - k1 / k2) * 0.01), 1e-12);
  EXPECT_EQ(f[1], 0.0);  // below delta_0
  // Beyond delta_max*: k2 = k2max.
  f = drive(law, {0.05, 0.045}, state);
  EXPECT_NEAR(f[1], k2max * (0.045 - (1 - k1 / k2max) * 0.05), 1e-12);
}

TEST(Hertz, ForceIsFourThirdsEStarRootRDeltaToThreeHalves) {
  HertzNormal<double> law;
  set_defaults(law);
  law.effective_modulus = 5e9;
  ContactState<double> state;
  const auto g = wall_contact(1e-5, 2e-8);
  EXPECT_NEAR(law.repulsion(g, state), 4.0 / 3.0 * 5e9 * std::sqrt(1e-5) * std::pow(2e-8, 1.5),
              1e-15);
}

}  // namespace contactcal
