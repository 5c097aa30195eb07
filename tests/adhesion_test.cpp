#include "contactcal/contact/adhesion.h"

#include <gtest/gtest.h>

#include <numbers>

#include "test_helpers.h"

namespace contactcal {

TEST(LinearReversibleAdhesion, FollowsEq9IncludingTheTensileTail) {
  LinearReversibleAdhesion<double> law{3.2e-6, 1000.0};  // f_pull 3.2 uN (Table 2), k_c 1 kN/m
  using testing::wall_contact;
  EXPECT_DOUBLE_EQ(law.force(wall_contact(1e-5, 1e-9)), 3.2e-6);   // delta >= 0
  EXPECT_DOUBLE_EQ(law.force(wall_contact(1e-5, 0.0)), 3.2e-6);
  // -f_pull/k_c <= delta < 0: k_c delta + f_pull (the gap of -1.6 nm halves it).
  EXPECT_NEAR(law.force(wall_contact(1e-5, -1.6e-9)), 1.6e-6, 1e-18);
  EXPECT_DOUBLE_EQ(law.force(wall_contact(1e-5, -3.3e-9)), 0.0);   // beyond the range
  EXPECT_DOUBLE_EQ(law.range(), 3.2e-9);
}

TEST(DmtAdhesion, PullOffIsTwoPiWReducedRadius) {
  DmtAdhesion<double> law{0.1};  // w = 0.1 J/m^2
  const auto g = testing::wall_contact(8.5e-6, 1e-9);
  EXPECT_NEAR(law.force(g), 2 * std::numbers::pi * 0.1 * 8.5e-6, 1e-18);
  EXPECT_EQ(law.force(testing::wall_contact(8.5e-6, -1e-12)), 0.0);
}

}  // namespace contactcal
