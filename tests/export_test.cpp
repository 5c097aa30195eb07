// The exporters, and the exported LAMMPS deck run by Debian's lmp against `simulate impact`.
#include "contactcal/data/export.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <unistd.h>

#include "contactcal/data/parameter_file.h"
#include "contactcal/experiments/impact.h"
#include "contactcal/experiments/protocol_support.h"
#include "contactcal/experiments/rolling.h"
#include "test_helpers.h"

namespace contactcal {
namespace {

ParameterSet bundled(const char* name) {
  return read_parameter_file(std::string(CONTACTCAL_SOURCE_DIR) + "/data/sets/params/" + name, {});
}

TEST(Export, JsonIsTheCanonicalParameterFile) {
  const ParameterSet p = bundled("glass_sphere_on_si_rolling.json");
  const ExportResult r = export_parameters(p, ExportTarget::json, true);
  EXPECT_TRUE(r.warnings.empty());
  const ParameterSet back = build_parameter_set(parse_parameter_json(r.text, "exported"));
  EXPECT_EQ(parameter_set_to_json(back), r.text);
}

TEST(Export, LammpsTsujiRestitutionGivesContactcalsAlpha) {
  // LAMMPS pair granular docs: alpha = 1.2728 - 4.2783 e + 11.087 e^2 - 22.348 e^3 + 27.467 e^4
  // - 18.022 e^5 + 4.8218 e^6. Our exact alpha(0.9) put through that polynomial: to 1e-9.
  const double alpha = tsuji_alpha_for(0.9);
  const double e = lammps_tsuji_restitution_for(alpha);
  const double c[] = {1.2728, -4.2783, 11.087, -22.348, 27.467, -18.022, 4.8218};
  double polynomial = 0.0, power = 1.0;
  for (double k : c) {
    polynomial += k * power;
    power *= e;
  }
  EXPECT_NEAR(polynomial, alpha, 1e-9);
}

TEST(Export, WhatLammpsCannotExpressIsNamedAndStrictRefuses) {
  const ParameterSet p = bundled("polystyrene_sinter.json");
  const ExportResult r = export_parameters(p, ExportTarget::lammps, false);
  ASSERT_EQ(r.warnings.size(), 3u);
  EXPECT_EQ(r.warnings[0].rfind("normal.luding_plastic: LAMMPS pair granular has no elasto-plastic "
                                "normal law; substitute: hooke with the loading stiffness k1 = 307.2 N/m", 0),
            0u);
  EXPECT_NE(r.text.find("pair_coeff * * hooke 307.2 0.2057 tangential linear_history 87.8 0 0.5 "
                        "damping velocity"),
            std::string::npos)
      << r.text;
  EXPECT_THROW(export_parameters(p, ExportTarget::lammps, true), InputError);
}

struct Rebound {
  double max_force, vx, vz, spin, spin_normal;
};

// Runs the exported impact deck with Debian's lmp (or liggghts); false if it is not installed.
bool run_lammps(const ParameterSet& p, const ImpactConfig& c, Rebound& out,
                const std::string& engine = "lmp") {
  if (std::system(("command -v " + engine + " > /dev/null 2>&1").c_str()) != 0) return false;
  // One directory per test process: ctest runs the LAMMPS cases in parallel.
  const auto dir = std::filesystem::path(::testing::TempDir()) /
                   ("contactcal_" + engine + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const auto make_deck = engine == "lmp" ? lammps_impact_deck : liggghts_impact_deck;
  const ExportResult deck = make_deck(p, c.normal_speed, c.tangential_speed, c.spin, c.spin_normal,
                                      c.steps_per_collision, true);
  std::ofstream(dir / "in.impact") << deck.text;
  const std::string command =
      "cd " + dir.string() + " && " + engine + " -in in.impact -log none -screen none";
  EXPECT_EQ(std::system(command.c_str()), 0) << command;
  std::ifstream history(dir / "impact_history.txt");
  std::string line;
  out = {0, 0, 0, 0, 0};
  while (std::getline(history, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream row(line);
    double fz, vx, vz, wy, wz;
    row >> fz >> vx >> vz >> wy >> wz;
    out.max_force = std::max(out.max_force, fz);
    out.vx = vx;
    out.vz = vz;
    out.spin = wy;
    out.spin_normal = wz;
  }
  return true;
}

// Peak normal force and normal rebound velocity of an engine's impact against simulate, 1%.
void expect_normal_impact_agrees(const Rebound& engine, const Curve& ours, const ImpactConfig& config) {
  EXPECT_NEAR(engine.max_force / ours.result("max_normal_force").value, 1.0, 0.01);
  EXPECT_NEAR(engine.vz / (ours.result("normal_restitution").value * config.normal_speed), 1.0, 0.01);
}

// The impact protocol's defaults at t_c/200, the resolution every engine comparison uses.
ImpactConfig impact_at_200_steps() {
  ImpactConfig config = testing::with_defaults<ImpactConfig>();
  config.steps_per_collision = 200;
  return config;
}

class LammpsImpact : public ::testing::TestWithParam<bool> {};

TEST_P(LammpsImpact, ExportedDeckMatchesSimulateWithinOnePercent) {
  // Issue 6: rebound velocities, angular velocity and peak force within 1% of `calibrate
  // simulate impact` on the same protocol. Hertz with Tsuji damping (e = 0.9) and Mindlin sliding
  // (mu = 0.23); both at t_c/200.
  const ParameterSet p = bundled("glass_sphere_on_si_hertz.json");
  ImpactConfig config = impact_at_200_steps();
  if (GetParam()) {
    config.tangential_speed = 0.1;
    config.spin = 5000.0;
  }
  Rebound lammps;
  if (!run_lammps(p, config, lammps)) GTEST_SKIP() << "lmp (Debian package lammps) is not installed";
  const Curve ours = simulate_impact(p, config);
  expect_normal_impact_agrees(lammps, ours, config);
  if (GetParam()) {
    EXPECT_NEAR(lammps.vx / ours.result("rebound_tangential_velocity").value, 1.0, 0.01);
    EXPECT_NEAR(lammps.spin / ours.result("rebound_spin").value, 1.0, 0.01);
  }
}

INSTANTIATE_TEST_SUITE_P(NormalAndOblique, LammpsImpact, ::testing::Values(false, true));

class LiggghtsImpact : public ::testing::TestWithParam<bool> {};

TEST_P(LiggghtsImpact, ExportedDeckMatchesSimulateWithinOnePercent) {
  // Issue 6, "the same for LIGGGHTS where its models allow": Hertz with the Tsuji dashpot mapped
  // onto LIGGGHTS's restitution (|beta| = alpha / sqrt(5)) and Mindlin sliding (tangential
  // history, no tangential damping), at t_c/200. Oblique without initial spin: LIGGGHTS 3.8
  // cannot set one; friction spins the particle up.
  const ParameterSet p = bundled("glass_sphere_on_si_hertz.json");
  ImpactConfig config = impact_at_200_steps();
  if (GetParam()) config.tangential_speed = 0.1;
  Rebound liggghts;
  if (!run_lammps(p, config, liggghts, "liggghts"))
    GTEST_SKIP() << "liggghts (Debian package liggghts) is not installed";
  const Curve ours = simulate_impact(p, config);
  expect_normal_impact_agrees(liggghts, ours, config);
  if (GetParam()) {
    EXPECT_NEAR(liggghts.vx / ours.result("rebound_tangential_velocity").value, 1.0, 0.01);
    EXPECT_NEAR(liggghts.spin / ours.result("rebound_spin").value, 1.0, 0.01);
    EXPECT_GT(ours.result("rebound_spin").value, 1000.0) << "friction did not act";
  }
}

INSTANTIATE_TEST_SUITE_P(NormalAndOblique, LiggghtsImpact, ::testing::Values(false, true));

TEST(LiggghtsExport, WhatLiggghtsCannotExpressIsNamed) {
  const ExportResult r = export_parameters(bundled("glass_sphere_on_si_rolling.json"),
                                           ExportTarget::liggghts, false);
  auto named = [&](const std::string& slot) {
    for (const auto& w : r.warnings)
      if (w.rfind(slot, 0) == 0) return true;
    return false;
  };
  EXPECT_TRUE(named("adhesion.linear_reversible"));
  EXPECT_TRUE(named("rolling.linear"));
  EXPECT_TRUE(named("torsion.linear"));
  EXPECT_THROW(export_parameters(bundled("glass_sphere_on_si_rolling.json"), ExportTarget::liggghts,
                                 true),
               InputError);
  EXPECT_THROW(export_parameters(bundled("polystyrene_sinter.json"), ExportTarget::liggghts, false),
               InputError);  // luding_plastic: not mapped, refused
}

TEST(LammpsImpact, RollingResistanceAndTwistingMatchSimulateWithinOnePercent) {
  // Issue 6: rolling with rolling resistance and twisting. An oblique impact with spin about y
  // (rolling) and about z (twisting) on Hertz-Mindlin with linear rolling and torsion (lambda = r,
  // Table 2's mu_ro and mu_to) and stiff springs, so both yield during the contact; at t_c/200
  // as the other cases.
  ParameterSet p = bundled("glass_sphere_on_si_hertz.json");
  p.contact.rolling = LinearRolling<double>{5e4, 0.0, 7.9e-4, LengthScale::radius};
  p.contact.torsion = LinearTorsion<double>{5e4, 0.0, 5.6e-3, LengthScale::radius};
  ImpactConfig config = impact_at_200_steps();
  config.tangential_speed = 0.05;
  config.spin = 2e4;
  config.spin_normal = 3e4;
  Rebound lammps;
  if (!run_lammps(p, config, lammps)) GTEST_SKIP() << "lmp (Debian package lammps) is not installed";
  const Curve ours = simulate_impact(p, config);
  EXPECT_NEAR(lammps.max_force / ours.result("max_normal_force").value, 1.0, 0.01);
  EXPECT_NEAR(lammps.vx / ours.result("rebound_tangential_velocity").value, 1.0, 0.01);
  EXPECT_NEAR(lammps.spin / ours.result("rebound_spin").value, 1.0, 0.01);
  EXPECT_NEAR(lammps.spin_normal / ours.result("rebound_spin_normal").value, 1.0, 0.01);
  // The torques did act: the spins changed by more than the 1% tolerance.
  EXPECT_LT(ours.result("rebound_spin_normal").value, 0.98 * config.spin_normal);
}

TEST(LammpsImpact, DmtAdhesionMatchesSimulateWithinOnePercent) {
  // Hertz with DMT adhesion (w = 0.05 J/m^2: f_a = 2 pi w R* = 2.7 uN, a third of the peak force)
  // exported as LAMMPS's dmt normal model (gamma = w / 2, E = 2 E* with nu = 0, docs/export.md):
  // a normal impact at 0.1 m/s, t_c/200. Peak force and rebound velocity within 1% (measured
  // 0.03% and 0.01%).
  ParameterSet p = bundled("glass_sphere_on_si_hertz.json");
  p.contact.sliding = NoSliding<double>{};
  p.contact.adhesion = DmtAdhesion<double>{0.05};
  ImpactConfig config = impact_at_200_steps();
  config.normal_speed = 0.1;
  Rebound lammps;
  if (!run_lammps(p, config, lammps)) GTEST_SKIP() << "lmp (Debian package lammps) is not installed";
  const Curve ours = simulate_impact(p, config);
  expect_normal_impact_agrees(lammps, ours, config);
  // Adhesion did act: the restitution is below the adhesion-free 0.9 by more than 1%.
  EXPECT_LT(ours.result("normal_restitution").value, 0.89);
}

TEST(LammpsRolling, ExportedRollingDeckMatchesSimulateRollingWithinOnePercent) {
  // Issue 6: the rolling protocol deck. Hertz-Mindlin with Table 2's rolling resistance (lambda =
  // r) and twisting, no adhesion (LAMMPS has no linear_reversible). LAMMPS integrates inertia:
  // at 3 cm/s the 10 um travel lasts ~1.4e4 collision times (50 steps each, as the CLI's deck),
  // and the lateral oscillation the indenter's start excites (undamped springs) averages out of
  // the mean (measured 0.2%; at 25 steps per collision time 0.7%). Compared over the protocol's
  // central half: lateral force (the rolling resistance, ~mu_ro f_n), spin and the normal load
  // the fixed gap carries, each within 1%.
  ParameterSet p = bundled("glass_sphere_on_si_rolling.json");
  p.contact.adhesion = NoAdhesion<double>{};
  RollingConfig config = testing::with_defaults<RollingConfig>();
  config.speed = 0.03;
  if (std::system("command -v lmp > /dev/null 2>&1") != 0)
    GTEST_SKIP() << "lmp (Debian package lammps) is not installed";
  const auto dir = std::filesystem::path(::testing::TempDir()) /
                   ("contactcal_rolling_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const ExportResult deck =
      lammps_rolling_deck(p, config.normal_load, config.travel, config.speed, 50.0, 100, true);
  std::ofstream(dir / "in.rolling") << deck.text;
  const std::string command = "cd " + dir.string() + " && lmp -in in.rolling -log none -screen none";
  ASSERT_EQ(std::system(command.c_str()), 0) << command;
  std::ifstream history(dir / "rolling_history.txt");
  const double low = 0.5 * (1.0 - config.averaging_fraction) * config.travel, high = config.travel - low;
  double lateral = 0, load = 0, spin = 0;
  int rows = 0;
  for (std::string line; std::getline(history, line);) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream row(line);
    double d, f, n, x, w;
    row >> d >> f >> n >> x >> w;
    if (d < low || d > high) continue;
    lateral += f;
    load += n;
    spin += w;
    ++rows;
  }
  ASSERT_GT(rows, 100);
  const Curve ours = simulate_rolling(p, p, config);
  const auto& x = ours.column("displacement").values;
  const double our_spin = path_mean(x, ours.column("particle_spin_y").values, low, high);
  std::cout << "LAMMPS rolling: lateral " << lateral / rows << " N, load " << load / rows
            << " N, spin " << spin / rows << " rad/s; calibrate: "
            << ours.result("mean_lateral_force").value << " N, spin " << our_spin << " rad/s\n";
  EXPECT_NEAR(lateral / rows / ours.result("mean_lateral_force").value, 1.0, 0.01);
  EXPECT_NEAR(load / rows / config.normal_load, 1.0, 0.01);
  EXPECT_NEAR(spin / rows / our_spin, 1.0, 0.01);
  // The rolling resistance did act: the lateral force is mu_ro f_n to within the overlap's share.
  EXPECT_NEAR(ours.result("mean_lateral_force").value / (7.9e-4 * config.normal_load), 1.0, 0.01);
}

// ---- MercuryDPM -------------------------------------------------------------------------------

std::string golden(const std::string& name) {
  std::ifstream in(std::string(CONTACTCAL_SOURCE_DIR) + "/tests/golden/" + name);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

ParameterSet bed_file(const std::vector<std::string>& overrides = {}) {
  return read_parameter_file(
      std::string(CONTACTCAL_SOURCE_DIR) + "/data/sets/params/polystyrene_sinter.json", overrides);
}

TEST(MercuryDpmExport, FragmentsMatchTheGoldenFiles) {
  // The golden files were written by this exporter and checked by hand against MercuryDPM's
  // Kernel/Species headers (class and setter names) and its Sinter and Friction interactions
  // (conventions); any change to the fragments must be looked at and the files rewritten.
  const struct {
    const char* golden;
    ParameterSet parameters;
  } cases[] = {
      {"mercurydpm_polystyrene_sinter.cpp.txt", bed_file()},
      {"mercurydpm_colloid_probe_plastic.cpp.txt",
       read_parameter_file(std::string(CONTACTCAL_SOURCE_DIR) +
                           "/data/sets/params/colloid_probe_plastic.json")},
      {"mercurydpm_glass_sphere_hertz_mindlin.cpp.txt", bundled("glass_sphere_on_si_hertz.json")},
      {"mercurydpm_polystyrene_rolling_torsion.cpp.txt",
       bed_file({"sinter.model=none", "rolling.model=linear", "rolling.stiffness=87.8",
                 "rolling.mu=0.01", "rolling.damping=1e-3", "torsion.model=linear",
                 "torsion.stiffness=50", "torsion.mu=0.02"})},
  };
  for (const auto& c : cases) {
    const ExportResult r = export_parameters(c.parameters, ExportTarget::mercurydpm, false);
    EXPECT_EQ(r.text, golden(c.golden)) << c.golden;
  }
}

TEST(MercuryDpmExport, ConventionsAreConverted) {
  const ExportResult sinter = export_parameters(bed_file(), ExportTarget::mercurydpm, false);
  // CONSTANT_RATE: d(delta_p)/dt = 2 f_ep rate / a with f_a = a D, against Eq. 13 (n = 1)
  // f_ep r_bar / (f_a tau), r_bar = D: a = f_a / D (D = r = 1.5 um for the pair: 1.2 N/m, 3 um for
  // the wall: 0.6 N/m) and rate = 1 / (2 tau) = 1 / 1332 s.
  EXPECT_NE(sinter.text.find("particle.setSinterAdhesion(1.2)"), std::string::npos) << sinter.text;
  EXPECT_NE(sinter.text.find("wallContact->setSinterAdhesion(0.6)"), std::string::npos);
  EXPECT_NE(sinter.text.find("setSinterRate(0.0007507507508)"), std::string::npos);
  // delta_* = phi D: 0.25 um / 1.5 um for the pair.
  EXPECT_NE(sinter.text.find("setPlasticParameters(307.2, 3072, 0.0, 0.1666666667)"),
            std::string::npos);
  // Rolling: MercuryDPM's velocity and arm use D = 2 R*, so k / 4 and mu / 2 give our torque.
  const ExportResult rolling = export_parameters(
      bed_file({"sinter.model=none", "rolling.model=linear", "rolling.stiffness=80", "rolling.mu=0.01"}),
      ExportTarget::mercurydpm, false);
  EXPECT_NE(rolling.text.find("setRollingStiffness(20)"), std::string::npos) << rolling.text;
  EXPECT_NE(rolling.text.find("setRollingFrictionCoefficient(0.005)"), std::string::npos);
  // What MercuryDPM cannot express is named; --strict refuses.
  bool named = false;
  for (const auto& w : sinter.warnings) named = named || w.find("friction limits with adhesion") != std::string::npos;
  EXPECT_TRUE(named);
  EXPECT_THROW(export_parameters(bed_file(), ExportTarget::mercurydpm, true), InputError);
  // Hertz: MercuryDPM's E is our E* and its dissipation our Tsuji alpha; Mindlin: its force is
  // (2/3) 8 G a xi, so G = 3/2 G*. For glass on Si (Table 1) E* = 52.87 GPa and G* = 11.80 GPa
  // (the chapter's value, 1%).
  const ParameterSet glass = bundled("glass_sphere_on_si_hertz.json");
  const ExportResult hertz = export_parameters(glass, ExportTarget::mercurydpm, true);
  const auto wall = glass.particle_wall();
  const auto& wall_hertz = std::get<HertzNormal<double>>(wall.normal);
  const auto& wall_mindlin = std::get<MindlinSliding<double>>(wall.sliding);
  EXPECT_NEAR(wall_hertz.effective_modulus / 52.87e9, 1.0, 1e-3);
  EXPECT_NEAR(wall_mindlin.shear_modulus / 11.8e9, 1.0, 0.01);
  auto printed = [](double x) {
    std::ostringstream out;
    out << std::setprecision(10) << x;
    return out.str();
  };
  EXPECT_NE(hertz.text.find("wallContact->setElasticModulus(" + printed(wall_hertz.effective_modulus) + ")"),
            std::string::npos) << hertz.text;
  EXPECT_NE(hertz.text.find("wallContact->setDissipation(" + printed(wall_hertz.tsuji_alpha) + ")"),
            std::string::npos);
  EXPECT_NE(hertz.text.find("wallContact->setShearModulus(" + printed(1.5 * wall_mindlin.shear_modulus) + ")"),
            std::string::npos);
  EXPECT_NE(hertz.text.find("HertzianViscoelasticMindlinSpecies particle;"), std::string::npos);
  // Not mapped: refused with the slot named, never approximated (no Mindlin species with
  // adhesion in MercuryDPM).
  try {
    export_parameters(bundled("glass_sphere_on_si_rolling.json"), ExportTarget::mercurydpm, false);
    FAIL() << "mindlin with adhesion exported";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("sliding.mindlin with an adhesion"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace contactcal
