// Fit quality on the bundled reconstructions (data/sets/) and on synthetic data: recovery of the
// chapter's Table 2, honest error bars, and derivatives checked against numeric differences.
#include <ceres/gradient_checker.h>
#include <gsl/gsl_cdf.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <numbers>
#include <random>
#include <sstream>

#include "contactcal/data/parameter_file.h"
#include "contactcal/experiments/friction_loop.h"
#include "contactcal/experiments/indent.h"
#include "contactcal/experiments/sinter.h"
#include "contactcal/fit/models.h"
#include "contactcal/fit/residuals.h"
#include "test_helpers.h"

namespace contactcal {
namespace {

FitOutput fit_bundled(const std::string& model, const std::string& file, const std::string& lambda = "r") {
  FitSettings settings;
  settings.lambda = lambda;
  return fit_model(model, {read_table(std::string(CONTACTCAL_SOURCE_DIR) + "/data/sets/" + file)},
                   settings);
}

FitOutput fit_bundled_with(const std::string& model, const std::string& file,
                           const FitSettings& settings) {
  return fit_model(model, {read_table(std::string(CONTACTCAL_SOURCE_DIR) + "/data/sets/" + file)},
                   settings);
}

struct Stated {
  const char* surface;
  double mu, mu_stderr, adhesion, adhesion_stderr;  // adhesion in N
};

TEST(FitTable2, SlidingSetsRecoverMuAndAdhesionWithMatchingErrors) {
  // Issue 4: within twice the stated uncertainty, fitted standard errors within a factor 1.5.
  const Stated table2[] = {{"untreated", 0.23, 0.005, 12.00e-6, 1.20e-6},
                           {"etched_1600W", 0.53, 0.005, 4.45e-6, 0.55e-6},
                           {"etched_1800W", 0.65, 0.014, 7.76e-6, 1.17e-6}};
  for (const auto& s : table2) {
    const FitResult r = fit_bundled("coulomb", std::string("sliding_") + s.surface + ".csv").result;
    ASSERT_TRUE(r.converged) << s.surface;
    EXPECT_NEAR(r.value("mu"), s.mu, 2.0 * s.mu_stderr) << s.surface;
    EXPECT_NEAR(r.value("f_adhesion"), s.adhesion, 2.0 * s.adhesion_stderr) << s.surface;
    EXPECT_NEAR(std::log(r.stderr_of("mu") / s.mu_stderr), 0.0, std::log(1.5)) << s.surface;
    EXPECT_NEAR(std::log(r.stderr_of("f_adhesion") / s.adhesion_stderr), 0.0, std::log(1.5)) << s.surface;
  }
}

TEST(FitTable2, RollingSetsRecoverBothLengthScales) {
  // lambda = r: as for sliding. (With iid scatter the third surface's adhesion error cannot be
  // below 1.22 of the stated one at these loads - se(f_a) >= se(mu) (mean load + f_a) / mu - and
  // is expected at 1.64 for this load design; the bundled realisation gives 1.47.)
  // lambda = a: within twice Table 2's stated lambda = a uncertainties.
  const Stated lambda_r[] = {{"untreated", 7.9e-4, 0.3e-4, 571.4e-6, 56.1e-6},
                             {"etched_1600W", 4.6e-4, 0.2e-4, 1398.0e-6, 82.7e-6},
                             {"etched_1800W", 3.5e-4, 0.3e-4, 2029.4e-6, 149.2e-6}};
  const Stated lambda_a[] = {{"untreated", 7.6e-3, 1.0e-3, 2.6e-3, 0.6e-3},
                             {"etched_1600W", 1.8e-3, 0.7e-3, 13.5e-3, 5.6e-3},
                             {"etched_1800W", 1.7e-3, 1.3e-3, 12.6e-3, 11.0e-3}};
  for (int k = 0; k < 3; ++k) {
    const std::string file = std::string("rolling_") + lambda_r[k].surface + ".csv";
    const FitResult r = fit_bundled("rolling", file, "r").result;
    const auto& s = lambda_r[k];
    EXPECT_NEAR(r.value("mu_rolling"), s.mu, 2.0 * s.mu_stderr) << s.surface;
    EXPECT_NEAR(r.value("f_adhesion_rolling"), s.adhesion, 2.0 * s.adhesion_stderr) << s.surface;
    EXPECT_NEAR(std::log(r.stderr_of("mu_rolling") / s.mu_stderr), 0.0, std::log(1.5)) << s.surface;
    EXPECT_NEAR(std::log(r.stderr_of("f_adhesion_rolling") / s.adhesion_stderr), 0.0, std::log(1.5))
        << s.surface;
    const FitResult a = fit_bundled("rolling", file, "a").result;
    const auto& t = lambda_a[k];
    EXPECT_NEAR(a.value("mu_rolling"), t.mu, 2.0 * t.mu_stderr) << t.surface;
    EXPECT_NEAR(a.value("f_adhesion_rolling"), t.adhesion, 2.0 * t.adhesion_stderr) << t.surface;
  }
}

TEST(FitTable2, RailSlopesAndTheTorsionCoefficientOfEquation15) {
  // Table 2's rail coefficients within 2 stated sigma, standard errors within a factor 1.5.
  const FitResult rail = fit_bundled("rail", "rail.csv").result;
  const double mu[] = {1.58e-3, 2.42e-3, 3.34e-3}, se[] = {0.02e-3, 0.09e-3, 0.19e-3};
  const char* names[] = {"mu_rail_25deg", "mu_rail_45deg", "mu_rail_60deg"};
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(rail.value(names[k]), mu[k], 2.0 * se[k]) << names[k];
    EXPECT_NEAR(std::log(rail.stderr_of(names[k]) / se[k]), 0.0, std::log(1.5)) << names[k];
  }
  // Eq. 15a: mu_to = 0.0056 for lambda = r, within 10% (issue 4), from the rail slopes minus the
  // rolling part the chapter's roughness fits predict (fit_torsion's energy balance).
  const FitOutput torsion_r = fit_bundled("torsion", "rail.csv", "r");
  EXPECT_NEAR(torsion_r.result.value("mu_torsion") / 0.0056, 1.0, 0.10);
  // Eq. 15b (lambda = a): reported beside the chapter's 0.064 with the contact radius it used;
  // it depends on the loads, so only its consistency with the chapter's +-0.012 is asserted
  // (within 2 of its stated errors).
  const FitOutput torsion_a = fit_bundled("torsion", "rail.csv", "a");
  EXPECT_NEAR(torsion_a.result.value("mu_torsion"), 0.064, 2.0 * 0.012);
  ASSERT_EQ(torsion_a.notes.size(), 2u);
  EXPECT_NE(torsion_a.notes[1].find("Hertz contact radius of each rail contact"), std::string::npos);
}

TEST(FitTable2, RoughnessFitReproducesThePrintedCoefficientsAndContainsTheChaptersFit) {
  const FitResult r = fit_bundled("roughness", "rolling_roughness.csv").result;
  ASSERT_TRUE(r.converged);
  const double b = r.value("b"), c = r.value("c"), d = r.value("d");
  // Table 2's printed values, to their printed digits (half a unit of 0.1e-4).
  const double rms[] = {0.3e-9, 1.5e-9, 2.7e-9}, printed[] = {7.9e-4, 4.6e-4, 3.5e-4};
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(b + c * std::exp(-rms[k] / d), printed[k], 0.05e-4);
  // The chapter's b, c, d lie inside the 95% intervals.
  const double chapter[] = {0.0002859, 0.0006475, 1.1548e-9};
  for (int k = 0; k < 3; ++k) {
    EXPECT_GE(chapter[k], r.interval_low[k]) << r.parameters[k].name;
    EXPECT_LE(chapter[k], r.interval_high[k]) << r.parameters[k].name;
  }
}

// The bundled colloid probe on fused quartz (Fig. 6), drawn with E* = 36.556482 GPa for R = 9 um
// (its header) and a scatter of 5 uN (0.5% of 1 mN).
std::string fused_quartz_with(const std::string& metadata) {
  std::ifstream in(std::string(CONTACTCAL_SOURCE_DIR) + "/data/sets/indent_fused_quartz.csv");
  std::stringstream text;
  text << in.rdbuf();
  std::string csv = text.str();
  const std::string radius_line = "# radius[um]: 9\n";
  const std::size_t at = csv.find(radius_line);
  EXPECT_NE(at, std::string::npos);
  csv.replace(at, radius_line.size(), metadata);
  const std::string path = ::testing::TempDir() + "fused_quartz_" +
                           std::to_string(std::hash<std::string>{}(metadata)) + ".csv";
  std::ofstream(path) << csv;
  return path;
}

TEST(FitHertz, TheProbeOnFusedQuartzGivesTheModulusOrTheRadiusOfItsHeader) {
  // E* with R fixed: the generating 36.556482 GPa within three standard errors, and the rmse
  // the drawn scatter of 5 uN within 30% (58 degrees of freedom: the rmse scatters by 9%).
  const FitOutput modulus = fit_bundled("hertz", "indent_fused_quartz.csv");
  ASSERT_TRUE(modulus.result.converged);
  ASSERT_EQ(modulus.result.parameters.front().name, "effective_modulus");
  const double e = modulus.result.values[0], e_stderr = modulus.result.stderrs[0];
  EXPECT_LT(std::abs(e - 36.556482e9), 3.0 * e_stderr);
  EXPECT_NEAR(modulus.result.rmse / 5e-6, 1.0, 0.3);
  // R with E* fixed at the generating value: the law holds E* sqrt(R) alone, so the fit finds the
  // same product, R = 9 um (E*_fit / E*)^2, with twice E*'s relative error. Both fits stop at
  // Ceres's tolerances on the same data: 1e-9 relative (3e-12 measured).
  FitSettings settings;
  const FitOutput radius = fit_model(
      "hertz", {read_table(fused_quartz_with("# effective_modulus[GPa]: 36.556482\n"))}, settings);
  ASSERT_TRUE(radius.result.converged);
  ASSERT_EQ(radius.result.parameters.front().name, "radius");
  const double ratio = e / 36.556482e9;
  EXPECT_NEAR(radius.result.values[0] / (9e-6 * ratio * ratio), 1.0, 1e-9);
  EXPECT_NEAR((radius.result.stderrs[0] / radius.result.values[0]) / (2.0 * e_stderr / e), 1.0,
              1e-9);
  EXPECT_LT(std::abs(radius.result.values[0] - 9e-6), 3.0 * radius.result.stderrs[0]);
  // E* from the chapter's materials (E = 71 GPa, nu = 0.17 for both bodies): E/(2(1 - nu^2)) =
  // 36.5565 GPa: the radius scales as 1 / E*^2, as above.
  const FitOutput from_materials =
      fit_model("hertz",
                {read_table(fused_quartz_with(
                    "# particle_youngs_modulus[GPa]: 71\n# particle_poisson_ratio[1]: "
                    "0.17\n# substrate_youngs_modulus[GPa]: 71\n"
                    "# substrate_poisson_ratio[1]: 0.17\n"))},
                settings);
  ASSERT_TRUE(from_materials.result.converged);
  const double e_materials = 71e9 / (2.0 * (1.0 - 0.17 * 0.17));
  EXPECT_NEAR(from_materials.result.values[0] /
                  (radius.result.values[0] * std::pow(36.556482e9 / e_materials, 2)),
              1.0, 1e-9);
  // A radius beside part of the materials (documentation, say) fits E* as before, without a
  // comparison; part of them without a radius names what is missing.
  const FitOutput partial = fit_model(
      "hertz",
      {read_table(fused_quartz_with("# radius[um]: 9\n# particle_youngs_modulus[GPa]: 71\n"))},
      settings);
  EXPECT_EQ(partial.result.values[0], e);
  EXPECT_EQ(partial.notes,
            std::vector<std::string>{"E* fitted with the radius R = 9 um fixed (metadata radius)"});
  const std::string partial_file = fused_quartz_with("# particle_youngs_modulus[GPa]: 71\n");
  try {
    fit_model("hertz", {read_table(partial_file)}, settings);
    ADD_FAILURE() << "part of the materials fitted a radius";
  } catch (const InputError& error) {
    EXPECT_EQ(std::string(error.what()),
              partial_file +
                  ": missing metadata line \"# substrate_youngs_modulus[UNIT]: VALUE\" "
                  "(Pa or a prefixed unit)");
  }
  // A non-positive E* given is refused at its line.
  const std::string negative_file = fused_quartz_with("# effective_modulus[GPa]: -36\n");
  try {
    fit_model("hertz", {read_table(negative_file)}, settings);
    ADD_FAILURE() << "a negative E* fitted a radius";
  } catch (const InputError& error) {
    EXPECT_EQ(std::string(error.what()),
              negative_file +
                  ":3:1: hertz: E* from metadata effective_modulus: expected > 0, "
                  "found -3.6e+10 Pa");
  }
  // Both given: the radius is the fixed one, and the note compares the fit with the given E*.
  const FitOutput both = fit_model(
      "hertz",
      {read_table(fused_quartz_with("# radius[um]: 9\n# effective_modulus[GPa]: 36.556482\n"))},
      settings);
  ASSERT_EQ(both.result.parameters.front().name, "effective_modulus");
  EXPECT_EQ(both.result.values[0], e);
  ASSERT_EQ(both.notes.size(), 1u);
  EXPECT_NE(both.notes[0].find("E* from metadata effective_modulus: 36.5565 GPa, fitted / that = " +
                               detail::format_number(e / 36.556482e9)),
            std::string::npos)
      << both.notes[0];
}

TEST(FitReplay, FrictionLoopRecoversStiffnessAndFriction) {
  // Bundled loop: linear sliding k = 2219 N/m, mu = 0.23 at 100 uN, 2% noise. Within 2 stderr.
  const FitResult r = fit_bundled("friction_loop", "friction_loop_untreated_100uN.csv").result;
  ASSERT_TRUE(r.converged);
  EXPECT_NEAR(r.value("k_sliding"), 2219.0, 2.0 * r.stderr_of("k_sliding"));
  EXPECT_NEAR(r.value("mu_sliding"), 0.23, 2.0 * r.stderr_of("mu_sliding"));
}

TEST(FitReplay, IndentationRecoversThePlasticLaw) {
  // Synthetic load-unload-reload past the plateau, k1 = 1e4, k_max = 5e4 N/m, delta_* = 100 nm,
  // 1 uN noise: each within 2 stderr.
  const FitResult r = fit_bundled("indent", "indent_plastic_synthetic.csv").result;
  ASSERT_TRUE(r.converged);
  EXPECT_FALSE(r.rank_deficient);
  EXPECT_NEAR(r.value("k1"), 1e4, 2.0 * r.stderr_of("k1"));
  EXPECT_NEAR(r.value("k_max"), 5e4, 2.0 * r.stderr_of("k_max"));
  EXPECT_NEAR(r.value("delta_max"), 1e-7, 2.0 * r.stderr_of("delta_max"));
}

TEST(FitReplay, NeckGrowthRecoversTau) {
  // Bundled neck radii at 110 degC from tau = 666 s, 2% noise: within 5% (issue 4).
  const FitResult r = fit_bundled("sinter_replay", "neck_radius_110C.csv").result;
  ASSERT_TRUE(r.converged);
  EXPECT_NEAR(r.value("tau") / 666.0, 1.0, 0.05);
}

// Modified Frenkel (Pokluda et al. 1997): our quadrature and inversion against the paper's rate
// equation and its geometry.
TEST(FitModifiedFrenkel, AngleFollowsPokludasRateEquation) {
  // d theta / d(t / tau) by central differences (step 1e-4 s: truncation ~1e-9 relative) against
  // Eq. 14 printed form, at small, middle and large angles. 1e-7: round-off of the differences.
  for (const double s : {0.01, 0.5, 2.0, 6.0}) {
    const double h = 1e-4 * s;
    const double numeric = (pokluda_angle(s + h) - pokluda_angle(s - h)) / (2.0 * h);
    EXPECT_NEAR(numeric / pokluda_angle_rate(pokluda_angle(s)), 1.0, 1e-7) << "t/tau = " << s;
  }
  // Small angles: theta^2 = t / tau (the Frenkel line), to the next order ~ theta^2 = 1e-6.
  EXPECT_NEAR(std::pow(pokluda_angle(1e-6), 2) / 1e-6, 1.0, 1e-5);
  // Growth stalls at 90 degrees: the angle stays below pi/2 and approaches it.
  EXPECT_LT(pokluda_angle(50.0), std::numbers::pi / 2);
  EXPECT_NEAR(pokluda_angle(50.0), std::numbers::pi / 2, 1e-6);
}

TEST(FitModifiedFrenkel, NeckConservesVolumeAndStartsOnTheFrenkelLine) {
  const double a0 = 1.5e-6, tau = 666.0, uncapped = std::numeric_limits<double>::infinity();
  for (const double t : {10.0, 300.0, 3000.0}) {
    const double theta = pokluda_angle(t / tau), x = modified_frenkel_neck_radius(tau, t, a0, uncapped);
    // Each particle is a sphere of radius a = x / sin(theta) minus a cap of height a (1 - cos):
    // its volume stays 4/3 pi a0^3 (Pokluda's volume condition), to round-off.
    const double a = x / std::sin(theta), h = a * (1.0 - std::cos(theta));
    const double volume = 4.0 / 3.0 * std::numbers::pi * a * a * a - std::numbers::pi * h * h * (3.0 * a - h) / 3.0;
    EXPECT_NEAR(volume / (4.0 / 3.0 * std::numbers::pi * a0 * a0 * a0), 1.0, 1e-12) << "t = " << t;
  }
  // Early on x / a0 = sqrt(t / tau) (Frenkel with the same tau), within the next order, 1e-4.
  EXPECT_NEAR(modified_frenkel_neck_radius(tau, 1e-4 * tau, a0, uncapped) / (a0 * 1e-2), 1.0, 1e-4);
  // At full coalescence the neck is the final radius 2^(1/3) a0.
  EXPECT_NEAR(modified_frenkel_neck_radius(tau, 50.0 * tau, a0, uncapped) / (std::cbrt(2.0) * a0), 1.0, 1e-6);
}

TEST(FitModifiedFrenkel, FitRecoversTauAndIsComparedWithFrenkelOnTheChaptersSet) {
  // Noise-free neck radii of the model at the chapter's times, tau = 666 s, a0 = 1.5 um: the fit
  // recovers tau to the solver's tolerance (1e-6). (Before the solver's gradient tolerance was
  // made relative, such fits of residuals ~1e-9 m stopped 0.5% short.)
  std::ostringstream csv;
  csv.precision(17);
  csv << "# harmonic_mean_radius[um]: 1.5\ntime[s],neck_radius[m]\n";
  for (int t = 20; t <= 180; t += 10)
    csv << t << "," << modified_frenkel_neck_radius(666.0, t, 1.5e-6, 1.0) << "\n";
  const FitResult r = fit_model("modified_frenkel", {parse_table(csv.str(), "synthetic")}, {}).result;
  ASSERT_TRUE(r.converged);
  EXPECT_NEAR(r.value("tau") / 666.0, 1.0, 1e-6);
  // On the bundled set (made with the chapter's power law, n = 1, 2% scatter) the laws are fitted
  // side by side. Pokluda's neck grows slower than Frenkel's line at the same tau (x / (a0
  // sqrt(t / tau)) = 0.96 at t / tau = 0.17, where the plateau starts), so its tau comes out
  // smaller; the shapes differ by at most 4% before the plateau, so 17 points with 2% scatter
  // cannot decide between them: AIC within 2.
  const FitResult frenkel = fit_bundled("frenkel", "neck_radius_110C.csv").result;
  const FitResult modified = fit_bundled("modified_frenkel", "neck_radius_110C.csv").result;
  ASSERT_TRUE(modified.converged);
  EXPECT_LT(modified.value("tau"), frenkel.value("tau"));
  EXPECT_LT(std::abs(frenkel.aic - modified.aic), 2.0);
}

TEST(FitOptions, StartAndBoundsReplaceTheModelsAndANonConvergedFitNamesItsParameter) {
  const Table neck = read_table(std::string(CONTACTCAL_SOURCE_DIR) + "/data/sets/neck_radius_110C.csv");
  FitSettings settings;
  // Unbounded, Frenkel's tau is 642 s on this set; bounded to [700, 800] it stops on 700 exactly
  // and says that the bound, not the data, holds it there.
  settings.options.bounds["tau"] = {700.0, 800.0};
  FitResult r = fit_model("frenkel", {neck}, settings).result;
  EXPECT_EQ(r.value("tau"), 700.0);
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_EQ(r.warnings[0],
            "frenkel: tau = 700 s sits on the bound you gave it: the bound holds it "
            "there, not the data; its standard error is not meaningful");
  // A dimensionless parameter's messages give no unit after the number (they read "0.3 1").
  FitSettings bounded_mu;
  bounded_mu.options.bounds["mu"] = {0.3, 1.0};
  const FitResult coulomb =
      fit_model(
          "coulomb",
          {read_table(std::string(CONTACTCAL_SOURCE_DIR) + "/data/sets/sliding_untreated.csv")},
          bounded_mu)
          .result;
  ASSERT_FALSE(coulomb.warnings.empty());
  EXPECT_EQ(coulomb.warnings[0].substr(0, 52),
            "coulomb: mu = 0.3 sits on the bound you gave it: the");
  // A start outside the bounds, and a name the model lacks, are input errors.
  settings.options.start["tau"] = 900.0;
  EXPECT_THROW(fit_model("frenkel", {neck}, settings), InputError);
  FitSettings typo;
  typo.options.start["tau2"] = 1.0;
  EXPECT_THROW(fit_model("frenkel", {neck}, typo), InputError);
  // One iteration from a start 3x too high does not converge: the diagnosis names the parameter
  // that moved furthest (in units of the model's own start), its start and where it went, and
  // what to give. Frenkel has tau only; in the power law tau and n are 0.96 correlated, and n
  // moves furthest (1 -> 2.02).
  FitSettings short_run;
  short_run.options.start["tau"] = 2000.0;
  short_run.options.max_iterations = 1;
  r = fit_model("frenkel", {neck}, short_run).result;
  EXPECT_FALSE(r.converged);
  EXPECT_EQ(r.diagnosis.rfind("tau moved furthest, from 2000 to ", 0), 0u) << r.diagnosis;
  EXPECT_NE(r.diagnosis.find("--start tau=VALUE"), std::string::npos);
  r = fit_model("sinter", {neck}, short_run).result;
  EXPECT_FALSE(r.converged);
  EXPECT_EQ(r.diagnosis.rfind("n moved furthest, from 1 to ", 0), 0u) << r.diagnosis;
  // From that start without the cap on iterations it converges to the default fit's values.
  short_run.options.max_iterations = 200;
  const FitResult from_far = fit_model("sinter", {neck}, short_run).result;
  const FitResult plain = fit_model("sinter", {neck}, FitSettings{}).result;
  ASSERT_TRUE(from_far.converged);
  EXPECT_NEAR(from_far.value("tau") / plain.value("tau"), 1.0, 1e-6);
  EXPECT_NEAR(from_far.value("n") / plain.value("n"), 1.0, 1e-6);
}

TEST(FitUncertainty, SixtyEightPercentIntervalsCoverTheTrueMuAsOftenAsTheyShould) {
  // 200 noise realisations of a Coulomb set (mu = 0.3, f_a = 10 uN, 40 loads 5..100 uN, sigma
  // 1 uN, unweighted). A 68% interval that covers 60..76% of the time: the binomial standard
  // deviation of the count is sqrt(200 0.68 0.32) = 6.6, so 60..76% is +-1.8 of it.
  std::mt19937_64 random(7);
  std::normal_distribution<double> noise(0.0, 1e-6);
  int covered = 0;
  for (int trial = 0; trial < 200; ++trial) {
    std::ostringstream csv;
    csv << "normal_load[N],lateral_force[N]\n";
    for (int k = 0; k < 40; ++k) {
      const double f = 5e-6 + 95e-6 * k / 39.0;
      csv << f << "," << coulomb_line(0.3, 10e-6, f) + noise(random) << "\n";
    }
    const FitResult r = fit_model("coulomb", {parse_table(csv.str(), "synthetic")}, {}).result;
    const double half = gsl_cdf_tdist_Pinv(0.84, r.dof) * r.stderr_of("mu");
    if (std::abs(r.value("mu") - 0.3) <= half) ++covered;
  }
  EXPECT_GE(covered, 120);
  EXPECT_LE(covered, 152);
}

TEST(FitWeights, ASigmaOfAnotherColumnThanTheFittedOneIsNamedAsUnused) {
  // The fits weight by the fitted quantity's uncertainty: the load's is not used, and says so;
  // the lateral force's is, and draws no warning (its 0.08 uN matches the points' scatter: the
  // reduced chi^2 is near 1).
  const Table table = parse_table(
      "normal_load[uN],normal_load_sigma[uN],lateral_force[uN],lateral_force_sigma[uN]\n"
      "10,1,3.1,0.08\n20,1,5.4,0.08\n30,1,7.7,0.08\n40,1,10.2,0.08\n",
      "loads.csv");
  const FitResult r = fit_model("coulomb", {table}, {}).result;
  EXPECT_TRUE(r.weighted);
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_EQ(r.warnings[0],
            "loads.csv: normal_load_sigma is not used: the coulomb fit weights by "
            "the uncertainty of lateral_force only");
}

TEST(FitRobustLoss, HuberAndCauchyWithTheirDefaultScaleResistOutliersThatMoveLeastSquares) {
  // A Coulomb set (mu = 0.3, f_a = 10 uN, 200 loads 5..100 uN, normal errors of sigma = 1 uN)
  // with a spike of +30 uN on every twentieth point from the 8th (ten glitches of the sensor).
  // The same set without the spikes gives the standard errors (mu about 0.0026, f_a 0.5 uN).
  // Least squares on the spiked set moves f_a by more than six of them. Huber and Cauchy, with
  // the scale from the data (1.345 and 2.385 times the 1.4826 MAD of the residuals, re-estimated
  // from each robust fit until it settles), give mu and f_a within three of the truth. With the
  // scale of 1 N the fits once used by default they were least squares to the digit. (Outliers
  // bunched at the largest loads, points of high leverage, tilt Huber's line too: an M-estimator
  // bounds a residual's influence, not a point's leverage.)
  std::mt19937_64 random(11);
  std::normal_distribution<double> noise(0.0, 1e-6);
  std::ostringstream clean_csv, spiked_csv;
  clean_csv << "normal_load[N],lateral_force[N]\n";
  spiked_csv << "normal_load[N],lateral_force[N]\n";
  for (int k = 0; k < 200; ++k) {
    const double f = 5e-6 + 95e-6 * k / 199.0;
    const double lateral = coulomb_line(0.3, 10e-6, f) + noise(random);
    clean_csv << f << "," << lateral << "\n";
    spiked_csv << f << "," << lateral + (k % 20 == 7 ? 30e-6 : 0.0) << "\n";
  }
  const FitResult clean = fit_model("coulomb", {parse_table(clean_csv.str(), "clean")}, {}).result;
  const double mu_error = clean.stderr_of("mu"), adhesion_error = clean.stderr_of("f_adhesion");
  const Table data = parse_table(spiked_csv.str(), "glitches");
  const FitResult plain = fit_model("coulomb", {data}, {}).result;
  EXPECT_GT(std::abs(plain.value("f_adhesion") - 10e-6), 6.0 * adhesion_error)
      << plain.value("f_adhesion");
  for (const RobustLoss loss : {RobustLoss::huber, RobustLoss::cauchy}) {
    FitSettings settings;
    settings.options.loss = loss;
    const FitOutput robust = fit_model("coulomb", {data}, settings);
    ASSERT_TRUE(robust.result.converged);
    EXPECT_LT(std::abs(robust.result.value("mu") - 0.3), 3.0 * mu_error)
        << robust.result.value("mu");
    EXPECT_LT(std::abs(robust.result.value("f_adhesion") - 10e-6), 3.0 * adhesion_error)
        << robust.result.value("f_adhesion");
    // Its standard errors are those of a fit to the clean set, within 20% (Huber's and Cauchy's
    // efficiency at normal errors is 95%: 1.03 times; the factor's own scatter over 200 points
    // is a few percent). Scaled by the sum of squares, as least squares is (and these fits were
    // until now), the spikes made them 6.9 times as large.
    EXPECT_NEAR(robust.result.stderr_of("mu") / mu_error, 1.0, 0.2);
    EXPECT_NEAR(robust.result.stderr_of("f_adhesion") / adhesion_error, 1.0, 0.2);
    // The scale: c times the errors' sigma of 1 uN, to the MAD's scatter over 200 points (its
    // relative standard error 1.17 / sqrt(200) = 8%; 25% is three of them).
    const double c = loss == RobustLoss::huber ? 1.345 : 2.385;
    EXPECT_NEAR(robust.result.loss_scale / (c * 1e-6), 1.0, 0.25);
    ASSERT_FALSE(robust.notes.empty());
    EXPECT_NE(robust.notes.back().find("x the robust scatter, 1.4826 MAD, of the least-squares"),
              std::string::npos)
        << robust.notes.back();
  }
  // A given scale is used as given, and a replay fit refuses a robust loss (one residual block).
  FitSettings given;
  given.options.loss = RobustLoss::huber;
  given.options.loss_scale = 3e-6;
  EXPECT_EQ(fit_model("coulomb", {data}, given).result.loss_scale, 3e-6);
  FitSettings replay;
  replay.options.loss = RobustLoss::huber;
  EXPECT_THROW(fit_bundled_with("friction_loop", "friction_loop_untreated_100uN.csv", replay),
               InputError);
}

// Ceres's GradientChecker: the automatic derivative of a closed-form residual against numeric
// differences, at a point away from kinks, in the scaled parameters the fits optimise (p / |p0|;
// numeric steps on raw values like 1e-9 m would be meaningless). Relative precision 1e-6: central
// differences with Ceres's default step are accurate to about 1e-8 for these smooth functions.
template <int N, class Residual>
void expect_gradient_agrees(const Residual& residual, std::array<double, N> physical, std::size_t point) {
  std::array<double, N> scale, at;
  for (int k = 0; k < N; ++k) {
    scale[k] = std::abs(physical[k]);
    at[k] = physical[k] / scale[k];
  }
  ceres::AutoDiffCostFunction<ScaledPointCost<N, Residual>, 1, N> cost(
      new ScaledPointCost<N, Residual>{&residual, point, 1.0, scale});
  ceres::NumericDiffOptions options;
  const std::vector<const ceres::Manifold*>* no_manifolds = nullptr;
  ceres::GradientChecker checker(&cost, no_manifolds, options);
  ceres::GradientChecker::ProbeResults results;
  const double* parameters[] = {at.data()};
  EXPECT_TRUE(checker.Probe(parameters, 1e-6, &results)) << results.error_log;
}

TEST(FitGradients, AutomaticDerivativesOfEveryClosedFormAgreeWithNumericDifferences) {
  const std::vector<double> load = {50e-6}, lateral = {1e-5};
  expect_gradient_agrees<2>(LineResidual{&load, &lateral}, {0.3, 1e-5}, 0);
  expect_gradient_agrees<2>(RollingContactRadiusResidual{&load, &lateral, {0.03}}, {1e-3, 5e-4}, 0);
  const std::vector<double> rms = {1.5e-9}, value = {4.6e-4};
  expect_gradient_agrees<3>(RoughnessResidual{&rms, &value}, {3e-4, 6e-4, 1.1e-9}, 0);
  const std::vector<double> depth = {20e-9}, force = {1e-4};
  expect_gradient_agrees<3>(HertzResidual<true>{&depth, &force, 9e-6}, {3.6e10, 1e-9, 1e-6}, 0);
  expect_gradient_agrees<3>(HertzResidual<true>{&depth, &force, 3.6e10, true}, {9e-6, 1e-9, 1e-6},
                            0);
  const std::vector<double> time = {60.0}, neck = {4e-7};
  expect_gradient_agrees<2>(SinterClosedResidual<false>{&time, &neck, 1.5e-6, 2.5e-7}, {666.0, 1.0}, 0);
  expect_gradient_agrees<1>(SinterClosedResidual<true>{&time, &neck, 1.5e-6, 2.5e-7}, {666.0}, 0);
  expect_gradient_agrees<1>(ModifiedFrenkelResidual{&time, &neck, 1.5e-6, 2.5e-7}, {666.0}, 0);
}

// Replay residuals have no automatic derivative (replay.h says why); the fits take central
// differences with Ceres's default relative step 1e-6 of each parameter. Equivalent check: that
// derivative agrees with one taken with a step ten times larger, which holds only if the replayed
// curve is smooth in the parameter at that scale (a jittery replay - e.g. a solver tolerance
// showing through - would fail it). Compared as the norm of each Jacobian column, within 1%.
template <class Replay>
void expect_smooth_replay(const Replay& replay, std::vector<double> at, const char* what) {
  for (std::size_t k = 0; k < at.size(); ++k) {
    auto column = [&](double relative) {
      std::vector<double> up = at, down = at;
      up[k] *= 1.0 + relative;
      down[k] *= 1.0 - relative;
      const auto a = replay(up), b = replay(down);
      double norm = 0.0;
      for (std::size_t i = 0; i < a.size(); ++i) {
        const double d = (a[i] - b[i]) / (2.0 * relative * at[k]);
        norm += d * d;
      }
      return std::sqrt(norm);
    };
    const double fine = column(1e-6), coarse = column(1e-5);
    EXPECT_GT(fine, 0.0) << what << " parameter " << k;
    EXPECT_NEAR(fine / coarse, 1.0, 0.01) << what << " parameter " << k;
  }
}

TEST(FitGradients, ReplayDerivativesAreStableAtTheFitsStep) {
  ParameterSet loop;
  loop.particle = testing::borosilicate();
  loop.surface = testing::silicon_100();
  loop.contact.normal = LinearNormal<double>{1e4, 0.0};
  FrictionLoopConfig config = testing::with_defaults<FrictionLoopConfig>();
  config.step_length = 5e-9;
  std::vector<double> path;
  // Forward, then back through the elastic part after the reversal (mu f_n / k = 10 nm, sampled
  // every 0.7 nm, where the force depends on k) and on to the start.
  for (int k = 0; k <= 40; ++k) path.push_back(2e-6 * k / 40.0);
  for (int k = 1; k <= 12; ++k) path.push_back(2e-6 - 0.7e-9 * k);
  for (int k = 1; k <= 40; ++k) path.push_back(2e-6 - 8.4e-9 - (2e-6 - 8.4e-9) * k / 40.0);
  expect_smooth_replay(
      [&](const std::vector<double>& q) {
        ParameterSet p = loop;
        p.contact.sliding = LinearSliding<double>{q[0], 0.0, q[1]};
        return friction_loop_along(p, config, path);
      },
      {2219.0, 0.23}, "friction_loop");
  ParameterSet probe = loop;
  std::vector<double> depth;
  for (int k = 1; k <= 30; ++k) depth.push_back(150e-9 * k / 30.0);
  for (int k = 1; k <= 10; ++k) depth.push_back(150e-9 - 60e-9 * k / 10.0);
  expect_smooth_replay(
      [&](const std::vector<double>& q) {
        ParameterSet p = probe;
        p.contact.normal = LudingPlasticNormal<double>{q[0], q[1], q[2], 1.0, 0.0, PlasticForm::chapter};
        return indent_along(p, depth);
      },
      {1e4, 5e4, 1e-7}, "indent");
  const ParameterSet bed = read_parameter_file(
      std::string(CONTACTCAL_SOURCE_DIR) + "/data/sets/params/polystyrene_sinter.json", {});
  SinterConfig sinter = testing::with_defaults<SinterConfig>();
  sinter.start_temperature = sinter.end_temperature = sinter.hold_temperature;
  sinter.hold_time = 100.0;  // before the plateau at tau / 6 = 111 s
  sinter.output_interval = 10.0;
  expect_smooth_replay(
      [&](const std::vector<double>& q) {
        ParameterSet p = bed;
        p.contact.sinter = PowerLawSinter<double>{q[0], q[1]};
        return simulate_sinter(p, sinter).column("neck_radius").values;
      },
      {666.0, 1.0}, "sinter");
}

}  // namespace
}  // namespace contactcal
