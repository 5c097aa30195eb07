#include "contactcal/contact/parameters.h"

#include <gtest/gtest.h>

#include "contactcal/contact/contact_model.h"

namespace contactcal {

// Builds `model` of `slot` from numbers and expects an InputError containing `expected`.
void expect_refused(std::string_view slot, std::string_view model,
                    std::map<std::string, double> numbers, std::map<std::string, std::string> choices,
                    const std::string& expected) {
  ContactModel<double> m;
  NamedValues values{std::move(numbers), std::move(choices), "test.json"};
  try {
    set_slot(m, slot, model, values);
    FAIL() << "accepted " << slot << " " << model << "; expected: " << expected;
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find(expected), std::string::npos)
        << "message: " << error.what() << "\nexpected to contain: " << expected;
  }
}

TEST(Parameters, EveryStructRefusesInvalidValuesNamingTheParameter) {
  expect_refused("normal", "linear", {{"stiffness", -5.0}}, {},
                 "normal.linear.stiffness = -5 N/m is out of range: expected > 0");
  expect_refused("normal", "linear", {}, {}, "normal.linear.stiffness is required (N/m)");
  expect_refused("normal", "hertz", {{"restitution", 1.2}}, {},
                 "normal.hertz.restitution = 1.2 is out of range: expected (0, 1]");
  expect_refused("normal", "hertz", {{"restitution", 0.0}}, {},
                 "normal.hertz.restitution = 0 is out of range: expected (0, 1]");
  expect_refused("normal", "luding_plastic", {{"k1", 10.0}, {"k_max", 100.0}, {"delta_max", 0.0}},
                 {}, "normal.luding_plastic.delta_max = 0 m is out of range: expected > 0");
  expect_refused("normal", "luding_plastic", {{"k1", 10.0}, {"k_max", 5.0}, {"delta_max", 1e-7}},
                 {}, "normal.luding_plastic.k_max = 5 N/m must exceed k1 = 10 N/m");
  expect_refused("normal", "luding_plastic",
                 {{"k1", 10.0}, {"k_max", 50.0}, {"delta_max", 1e-7}, {"psi", -1.0}}, {},
                 "normal.luding_plastic.psi = -1 is out of range: expected >= 0");
  expect_refused("normal", "luding_plastic", {{"k1", 10.0}, {"k_max", 50.0}, {"delta_max", 1e-7}},
                 {{"form", "mercury"}}, "normal.form must be one of chapter, luding2008, found \"mercury\"");
  expect_refused("sliding", "linear", {{"stiffness", 10.0}, {"mu", -0.1}}, {},
                 "sliding.linear.mu = -0.1 is out of range: expected >= 0");
  expect_refused("sliding", "linear", {{"stiffness", 10.0}, {"mu", 0.1}, {"stifness", 3.0}}, {},
                 "sliding model \"linear\" has no parameter \"stifness\"; it has: stiffness, damping, mu");
  expect_refused("rolling", "linear", {{"stiffness", 10.0}, {"mu", 0.1}}, {{"lambda", "r"}},
                 "rolling.lambda must be one of radius, contact_radius, found \"r\"");
  expect_refused("adhesion", "linear_reversible", {{"f_pull", -1e-6}}, {},
                 "adhesion.linear_reversible.f_pull = -1e-06 N is out of range: expected >= 0");
  expect_refused("sinter", "power_law", {{"tau", 0.0}}, {},
                 "sinter.power_law.tau = 0 s is out of range: expected > 0");
  expect_refused("sinter", "power_law", {{"tau", 666.0}, {"n", -1.0}}, {},
                 "sinter.power_law.n = -1 is out of range: expected > 0");
  expect_refused("normal", "spring", {}, {},
                 "normal model must be one of linear, hertz, luding_plastic, found \"spring\"");
  expect_refused("friction", "linear", {}, {}, "unknown slot \"friction\"");
  expect_refused("normal", "linear", {}, {{"stiffness", "soft"}},
                 "normal.stiffness must be a number in N/m, found text \"soft\"");
}

TEST(Parameters, IncompatibleSlotChoicesAreRefused) {
  ContactModel<double> m;
  m.normal = HertzNormal<double>{1e9, 1.0, 0.0};
  m.adhesion = LinearReversibleAdhesion<double>{1e-6, 100.0};
  m.sinter = PowerLawSinter<double>{666.0, 1.0};
  try {
    m.resolve(Material{}, Material{});
    FAIL() << "sinter on a Hertz contact accepted";
  } catch (const InputError& error) {
    EXPECT_STREQ(error.what(),
                 "sinter model power_law acts on the plastic overlap of Eq. 13 and needs normal "
                 "model luding_plastic with form chapter; found normal model hertz");
  }
  m.normal = LudingPlasticNormal<double>{10.0, 100.0, 1e-7, 1.0, 0.0, PlasticForm::chapter};
  m.adhesion = NoAdhesion<double>{};
  EXPECT_THROW(m.resolve(Material{}, Material{}), InputError);
  // Hertz without a modulus and without materials cannot derive E*.
  ContactModel<double> h;
  h.normal = HertzNormal<double>{kRequired, 1.0, kRequired};
  try {
    h.resolve(Material{}, Material{});
    FAIL();
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("normal.hertz.effective_modulus is not given"),
              std::string::npos);
  }
}

TEST(Parameters, DerivedValuesAreFilledFromMaterialsAndTheNormalSlot) {
  ContactModel<double> m;
  m.normal = LudingPlasticNormal<double>{120.0, 1200.0, 1e-7, 1.0, 0.0, PlasticForm::chapter};
  m.adhesion = LinearReversibleAdhesion<double>{1e-6, kRequired};
  m.sliding = MindlinSliding<double>{kRequired, 0.0, 0.3};
  m.resolve(Material{71e9, 0.17}, Material{179e9, 0.25});
  EXPECT_EQ(std::get<LinearReversibleAdhesion<double>>(m.adhesion).k_c, 120.0);  // k_c = k1
  EXPECT_NEAR(std::get<MindlinSliding<double>>(m.sliding).shear_modulus, 11.80e9, 0.005e9);
}

}  // namespace contactcal
