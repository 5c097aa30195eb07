#include "contactcal/data/parameter_file.h"

#include <gtest/gtest.h>

namespace contactcal {

const char* kFile = R"({
  "particle": {"radius": 8.5e-6, "density": 2230, "youngs_modulus": 71e9, "poisson_ratio": 0.17},
  "surface": {"youngs_modulus": 179e9, "poisson_ratio": 0.25},
  "normal": {"model": "luding_plastic", "k1": 1000, "k_max": 10000, "delta_max": 1e-7, "psi": 1,
             "form": "chapter"},
  "adhesion": {"model": "linear_reversible", "f_pull": {"value": 3.2e-6, "stderr": 0.3e-6}},
  "sliding": {"model": "mindlin", "mu": 0.23},
  "rolling": {"model": "linear", "stiffness": 100, "mu": 7.9e-4, "lambda": "contact_radius"}
})";

std::string message_of(const std::string& text, const std::vector<std::string>& overrides = {}) {
  try {
    ParameterDocument doc = parse_parameter_json(text, "p.json");
    for (const auto& o : overrides) apply_override(doc, o);
    build_parameter_set(doc);
  } catch (const InputError& error) {
    return error.what();
  }
  return "";
}

TEST(ParameterFile, ReadsEverySlotWithFittedValuesAndDerivesTheRest) {
  ParameterDocument doc = parse_parameter_json(kFile, "p.json");
  EXPECT_DOUBLE_EQ(doc.stderrs["adhesion"]["f_pull"], 0.3e-6);
  const ParameterSet set = build_parameter_set(doc);
  EXPECT_DOUBLE_EQ(set.particle.radius, 8.5e-6);
  const auto model = set.particle_wall();
  const auto& adhesion = std::get<LinearReversibleAdhesion<double>>(model.adhesion);
  EXPECT_DOUBLE_EQ(adhesion.f_pull, 3.2e-6);
  EXPECT_DOUBLE_EQ(adhesion.k_c, 1000.0);  // k_c = k1 (chapter, after Eq. 9)
  EXPECT_NEAR(std::get<MindlinSliding<double>>(model.sliding).shear_modulus, 11.80e9, 0.005e9);
  EXPECT_EQ(std::get<LinearRolling<double>>(model.rolling).lambda, LengthScale::contact_radius);
}

TEST(ParameterFile, OverridesApplyOnTopAndSwitchModels) {
  ParameterDocument doc = parse_parameter_json(kFile, "p.json");
  apply_override(doc, "normal.k1=1200");
  apply_override(doc, "particle.radius=9e-6");
  apply_override(doc, "sliding.model=linear");
  apply_override(doc, "sliding.stiffness=2219");
  apply_override(doc, "sliding.mu=0.3");
  const ParameterSet set = build_parameter_set(doc);
  EXPECT_DOUBLE_EQ(std::get<LudingPlasticNormal<double>>(set.contact.normal).k1, 1200.0);
  EXPECT_DOUBLE_EQ(set.particle.radius, 9e-6);
  EXPECT_DOUBLE_EQ(std::get<LinearSliding<double>>(set.contact.sliding).stiffness, 2219.0);
}

TEST(ParameterFile, OverridesTakeAUnitAsProtocolSettingsDo) {
  // Each value converted to SI by the parameter's own unit; to the last bits of the prefixes
  // (1.2 x 1e3 is 1200 exactly, 9 x 1e-6 is not 9e-6), hence the relative 1e-15.
  ParameterDocument doc = parse_parameter_json(kFile, "p.json");
  apply_override(doc, "normal.k1=1.2kN/m");
  apply_override(doc, "normal.delta_max=100nm");
  apply_override(doc, "particle.radius=9um");
  apply_override(doc, "particle.density=2.23g/cm^3");
  const ParameterSet set = build_parameter_set(doc);
  const auto& normal = std::get<LudingPlasticNormal<double>>(set.contact.normal);
  EXPECT_NEAR(normal.k1 / 1200.0, 1.0, 1e-15);
  EXPECT_NEAR(normal.delta_max / 100e-9, 1.0, 1e-15);
  EXPECT_NEAR(set.particle.radius / 9e-6, 1.0, 1e-15);
  EXPECT_NEAR(set.particle.density / 2230.0, 1.0, 1e-15);
  // A unit of another dimension is refused; a choice stays a choice.
  EXPECT_EQ(message_of(kFile, {"normal.k1=5um"}),
            "--set normal.k1=5um: unit \"um\" (m) does not match the expected \"N/m\" (kg s^-2)");
  EXPECT_EQ(message_of(kFile, {"normal.form=luding2008"}), "");
}

TEST(ParameterFile, RoundTripsThroughItsCanonicalJson) {
  const ParameterSet set = build_parameter_set(parse_parameter_json(kFile, "p.json"));
  const std::string json = parameter_set_to_json(set);
  const ParameterSet again = build_parameter_set(parse_parameter_json(json, "canonical.json"));
  EXPECT_EQ(parameter_set_to_json(again), json);
}

TEST(ParameterFile, BadInputGetsOneClearMessage) {
  EXPECT_EQ(message_of("{\"normal\": {\"model\": \"linear\", \"stiffness\": 10,}}"),
            "p.json: line 1, column 48: not valid JSON: syntax error while parsing object key - "
            "unexpected '}'; expected string literal");
  EXPECT_EQ(message_of("[1, 2]"),
            "p.json: expected a JSON object with keys particle, surface, normal, adhesion, "
            "sliding, rolling, torsion, sinter, found array");
  EXPECT_EQ(message_of("{\"normal\": {\"model\": \"linear\", \"stiffness\": \"stiff\"}}"),
            "p.json: normal.stiffness must be a number in N/m, found text \"stiff\"");
  EXPECT_EQ(message_of("{\"normal\": {\"model\": \"linear\", \"stiffness\": [1]}}"),
            "p.json: normal.stiffness: expected a number in SI units (or {\"value\": v, "
            "\"stderr\": s}), found array [1]");
  EXPECT_EQ(message_of("{\"normal\": {\"stiffness\": 1}}"),
            "p.json: \"normal\": expected a \"model\" name (text), found none");
  EXPECT_EQ(message_of("{\"sliding\": {\"model\": \"linear\", \"stiffness\": 1, \"mu\": 0.1}}"),
            "p.json: no \"normal\" slot; a parameter file needs at least {\"normal\": {\"model\": "
            "\"linear\" | \"hertz\" | \"luding_plastic\", ...}}");
  EXPECT_EQ(message_of("{\"normal\": {\"model\": \"linear\", \"stiffness\": 1}, \"frictoin\": {}}"),
            "p.json: unknown key \"frictoin\"; expected one of particle, surface, normal, "
            "adhesion, sliding, rolling, torsion, sinter (or a comment key starting with _)");
  EXPECT_EQ(message_of("{\"particle\": {\"radius\": -1}, \"normal\": {\"model\": \"linear\", "
                       "\"stiffness\": 1}}"),
            "p.json: particle.radius = -1 m: expected > 0");
  EXPECT_EQ(message_of(kFile, {"normal.k1"}),
            "--set normal.k1: expected SLOT.NAME=VALUE, e.g. normal.k1=1200");
  EXPECT_EQ(message_of(kFile, {"particle.radius=big"}),
            "--set particle.radius=big: expected a number (with an optional unit, e.g. 100uN), "
            "found \"big\"");
  EXPECT_EQ(message_of(kFile, {"normal.k_max=10"}),
            "p.json with --set normal.k_max=10: normal.luding_plastic.k_max = 10 N/m must exceed "
            "k1 = 1000 N/m");
}

TEST(ParameterFile, MissingFileIsAnInputError) {
  try {
    read_parameter_file("/nonexistent/params.json");
    FAIL();
  } catch (const InputError& error) {
    EXPECT_STREQ(error.what(),
                 "/nonexistent/params.json: cannot open the parameter file (missing or unreadable)");
  }
}

}  // namespace contactcal
