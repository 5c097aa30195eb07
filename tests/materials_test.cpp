#include "contactcal/contact/materials.h"

#include <gtest/gtest.h>

#include "test_helpers.h"

namespace contactcal {

TEST(Materials, ShearModulusOfBorosilicateOnSiliconMatchesTheChapter) {
  // Reading notes: (2 - nu) gives G* = 11.80 GPa for Table 1's borosilicate on Si(100); the chapter
  // quotes 11.87 GPa. 1% covers the chapter's rounding (11.80 vs 11.87 is 0.6%).
  const double g_star =
      effective_shear_modulus(testing::borosilicate().material, testing::silicon_100());
  EXPECT_NEAR(g_star, 11.80e9, 0.005e9);  // our own closed form to 4 digits
  EXPECT_NEAR(g_star / 11.87e9, 1.0, 0.01);
}

TEST(Materials, EffectiveModulusIsTheHertzCombination) {
  // 1/E* = (1-0.17^2)/71 GPa + (1-0.25^2)/179 GPa = 1/(52.868 GPa), evaluated by hand.
  const double e_star = effective_modulus(testing::borosilicate().material, testing::silicon_100());
  EXPECT_NEAR(e_star, 1.0 / ((1 - 0.0289) / 71e9 + (1 - 0.0625) / 179e9), 1e-6 * e_star);
  EXPECT_NEAR(e_star, 52.868e9, 0.001e9);
  // Identical materials: E* = E / (2 (1 - nu^2)).
  const Material glass{71e9, 0.17};
  EXPECT_NEAR(effective_modulus(glass, glass), 71e9 / (2 * (1 - 0.0289)), 1.0);
}

TEST(Materials, ShearModulusIsEOverTwoOnePlusNu) {
  // G = E / (2 (1 + nu)), not MercuryDPM's E/2*(1+nu).
  EXPECT_DOUBLE_EQ((Material{71e9, 0.17}.shear_modulus()), 71e9 / 2.34);
}

}  // namespace contactcal
