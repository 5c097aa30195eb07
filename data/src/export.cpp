#include "contactcal/data/export.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>
#include <numbers>

#include "contactcal/contact/error.h"
#include "contactcal/data/parameter_file.h"

namespace contactcal {
namespace {

std::string number(double x) {
  std::ostringstream out;
  out << std::setprecision(10) << x;
  return out.str();
}

// LAMMPS pair granular, damping tsuji: alpha = 1.2728 - 4.2783 e + 11.087 e^2 - 22.348 e^3
// + 27.467 e^4 - 18.022 e^5 + 4.8218 e^6.
double lammps_tsuji_alpha(double e) {
  const double c[] = {1.2728, -4.2783, 11.087, -22.348, 27.467, -18.022, 4.8218};
  double value = 0.0, power = 1.0;
  for (double coefficient : c) {
    value += coefficient * power;
    power *= e;
  }
  return value;
}

struct Collector {
  bool strict;
  std::vector<std::string> warnings;
  void cannot(const std::string& what) {
    if (strict) throw InputError("export --strict: " + what);
    if (std::find(warnings.begin(), warnings.end(), what) == warnings.end()) warnings.push_back(what);
  }
};

// The LAMMPS granular model words of a particle-wall contact model (resolved).
std::string lammps_model(const ContactModel<double>& m, double reduced_radius, Collector& c) {
  std::ostringstream out;
  double normal_damping = 0.0;  // N s/m for damping velocity
  bool tsuji = false;
  if (const auto* linear = std::get_if<LinearNormal<double>>(&m.normal)) {
    // hooke: F = k_n delta - eta_n v_n with damping velocity: eta_n = gamma^n.
    out << "hooke " << number(linear->stiffness) << " " << number(linear->damping);
    normal_damping = linear->damping;
  } else if (const auto* hertz = std::get_if<HertzNormal<double>>(&m.normal)) {
    const double restitution =
        hertz->tsuji_alpha > 0.0 ? lammps_tsuji_restitution_for(hertz->tsuji_alpha) : 1.0;
    if (const auto* dmt = std::get_if<DmtAdhesion<double>>(&m.adhesion)) {
      // dmt E eta nu gamma: F = (4/3) E_eff R^(1/2) delta^(3/2) - 4 pi gamma R in contact, the
      // same law as hertz + our DMT (2 pi w R*) with gamma = w / 2. LAMMPS forms E_eff from E and
      // nu (E / (2 (1 - nu^2)) for a pair, E / (2 (1 - nu)) in this version's wall/gran): with
      // nu = 0 both give E / 2, so E = 2 E*.
      out << "dmt " << number(2.0 * hertz->effective_modulus) << " " << number(restitution)
          << " 0 " << number(0.5 * dmt->work_of_adhesion);
      if (m.sliding.index() != 0 || m.rolling.index() != 0 || m.torsion.index() != 0)
        c.cannot("adhesion.dmt with friction: LAMMPS's Coulomb limits use F_ne + 2 F_pulloff = "
                 "f_ep + f_a, ours f_ep (Eq. 11a); its limits are higher by mu f_a");
    } else {
      // hertz: F = k_n R^(1/2) delta^(3/2) with k_n = (4/3) E*; Tsuji damping eta = alpha
      // sqrt(m_eff k_n a) is ours exactly once LAMMPS's alpha polynomial is given the matching e.
      out << "hertz " << number(4.0 / 3.0 * hertz->effective_modulus) << " " << number(restitution);
    }
    tsuji = true;
  } else {
    const auto& plastic = std::get<LudingPlasticNormal<double>>(m.normal);
    c.cannot("normal.luding_plastic: LAMMPS pair granular has no elasto-plastic normal law; "
             "substitute: hooke with the loading stiffness k1 = " + number(plastic.k1) +
             " N/m and the same damping (no plastic overlap, no unloading stiffening)");
    out << "hooke " << number(plastic.k1) << " " << number(plastic.damping);
    normal_damping = plastic.damping;
  }
  const bool dmt_exported = std::holds_alternative<HertzNormal<double>>(m.normal) &&
                            std::holds_alternative<DmtAdhesion<double>>(m.adhesion);
  if (m.adhesion.index() != 0 && !dmt_exported)
    c.cannot("adhesion." + std::string(model_name_of(m.adhesion)) +
             ": not exported (LAMMPS's adhesive laws are dmt and jkr on Hertz; Eq. 9 and DMT on a "
             "linear or plastic law have no counterpart); the exported contact is not adhesive");
  if (m.sinter.index() != 0)
    c.cannot("sinter." + std::string(model_name_of(m.sinter)) +
             ": LAMMPS has no sinter law; the exported contact does not sinter");
  // Tangential: LAMMPS's tangential damping is x_gamma_t times the normal damping.
  auto damping_ratio = [&](double tangential_damping, const char* slot) {
    if (tangential_damping == 0.0) return 0.0;
    if (tsuji || normal_damping == 0.0) {
      c.cannot(std::string(slot) + ".damping: LAMMPS scales tangential damping with the normal "
               "one, which is not a constant here; substitute: no tangential damping");
      return 0.0;
    }
    return tangential_damping / normal_damping;
  };
  if (std::holds_alternative<NoSliding<double>>(m.sliding)) {
    out << " tangential linear_nohistory 0 0";
  } else if (const auto* linear = std::get_if<LinearSliding<double>>(&m.sliding)) {
    out << " tangential linear_history " << number(linear->stiffness) << " "
        << number(damping_ratio(linear->damping, "sliding")) << " " << number(linear->mu);
  } else if (const auto* mindlin = std::get_if<MindlinSliding<double>>(&m.sliding)) {
    // mindlin: F_t = k_t a xi, so k_t = 8 G* (chapter Eq. 12).
    out << " tangential mindlin " << number(8.0 * mindlin->shear_modulus) << " "
        << number(damping_ratio(mindlin->damping, "sliding")) << " " << number(mindlin->mu);
  } else {
    const auto& md = std::get<MindlinDeresiewiczSliding<double>>(m.sliding);
    c.cannot("sliding.mindlin_deresiewicz: not in LAMMPS; substitute: tangential mindlin with "
             "the same G* (no stiffness reduction towards sliding)");
    out << " tangential mindlin " << number(8.0 * md.shear_modulus) << " 0 " << number(md.mu);
  }
  // Rolling: LAMMPS sds takes the same pseudo-force on xi_roll = int R_eff (omega_ij x n) dt and
  // the torque R_eff n x F_roll, so with lambda = R* the coefficients carry over.
  if (const auto* rolling = std::get_if<LinearRolling<double>>(&m.rolling)) {
    if (rolling->lambda == LengthScale::radius)
      out << " rolling sds " << number(rolling->stiffness) << " " << number(rolling->damping) << " "
          << number(rolling->mu);
    else
      c.cannot("rolling.linear with lambda = contact_radius: LAMMPS's rolling torque arm is R_eff; "
               "not exported");
  }
  // Torsion: LAMMPS sds twists by the angle theta and torque -k theta - gamma Omega, capped at
  // mu F_n; ours has the spring on R* theta and the torque R* f, so k = k^to R*^2,
  // gamma = gamma^to R*^2 and mu = mu^to R* (a length). R* is this contact's reduced radius:
  // exact for the parameter file's radius, i.e. a monodisperse bed.
  if (const auto* torsion = std::get_if<LinearTorsion<double>>(&m.torsion)) {
    if (torsion->lambda == LengthScale::radius)
      out << " twisting sds " << number(torsion->stiffness * reduced_radius * reduced_radius) << " "
          << number(torsion->damping * reduced_radius * reduced_radius) << " "
          << number(torsion->mu * reduced_radius);
    else
      c.cannot("torsion.linear with lambda = contact_radius: LAMMPS's twisting limit is a fixed "
               "length; not exported");
  }
  out << " damping " << (tsuji ? "tsuji" : "velocity");
  return out.str();
}

// ---- MercuryDPM ---------------------------------------------------------------------------------

// The MercuryDPM species class of a contact model (Kernel/Species/*.h): normal, friction and
// adhesion parts, or the sinter species.
std::string mercury_species(const ContactModel<double>& m) {
  if (m.sinter.index() != 0) return "SinterFrictionSpecies";
  std::string name = std::holds_alternative<LinearNormal<double>>(m.normal)  ? "LinearViscoelastic"
                     : std::holds_alternative<HertzNormal<double>>(m.normal) ? "HertzianViscoelastic"
                                                                             : "LinearPlasticViscoelastic";
  const bool torques = m.rolling.index() != 0 || m.torsion.index() != 0;
  if (std::holds_alternative<MindlinSliding<double>>(m.sliding)) name += "Mindlin";
  else if (torques) name += "Friction";
  else if (m.sliding.index() != 0) name += "SlidingFriction";
  if (m.adhesion.index() != 0) name += "ReversibleAdhesive";
  return name + "Species";
}

// Refuses what this exporter does not map (yet), naming the slot.
void check_mercury_supported(const ContactModel<double>& m) {
  auto refuse = [](const std::string& what) {
    throw InputError("--to mercurydpm: " + what + " is not exported to MercuryDPM yet; use "
                     "--to json or --to lammps (docs/export.md)");
  };
  if (std::holds_alternative<MindlinDeresiewiczSliding<double>>(m.sliding))
    refuse("sliding.mindlin_deresiewicz");
  if (std::holds_alternative<MindlinSliding<double>>(m.sliding)) {
    // MercuryDPM has no Mindlin species with adhesion, and its MindlinRollingTorsion species
    // takes no rolling or torsion stiffness.
    if (m.adhesion.index() != 0) refuse("sliding.mindlin with an adhesion");
    if (m.rolling.index() != 0 || m.torsion.index() != 0) refuse("sliding.mindlin with rolling or torsion");
  }
  if (!std::holds_alternative<NoAdhesion<double>>(m.adhesion) &&
      !std::holds_alternative<LinearReversibleAdhesion<double>>(m.adhesion))
    refuse("adhesion." + std::string(model_name_of(m.adhesion)));
  if (m.sinter.index() != 0 && m.adhesion.index() == 0)
    throw InputError("--to mercurydpm: the sinter species needs an adhesion (its rate divides by "
                     "the sinter adhesion): set adhesion.model=linear_reversible");
}

// The setter calls of one contact, on `var` (an object or a pointer, per `call`), with the
// conventions converted: MercuryDPM's rolling and torsion use the diameter D = 2 R* for the
// relative velocity and the lever arm, so its spring, dashpot and force are ours times 2 and 1/2,
// giving k = k^ro / 4, gamma = gamma^ro / 4 and mu = mu^ro / 2 for the same torque (our lambda = R*).
void mercury_setters(std::ostringstream& out, const std::string& call, const ContactModel<double>& m,
                     double reduced_radius, Collector& c) {
  const double diameter = 2.0 * reduced_radius;  // MercuryDPM's effective diameter D = 2 r_eff
  auto set = [&](const std::string& setter, const std::string& args, const std::string& comment) {
    out << "    " << call << setter << "(" << args << ");  // " << comment << "\n";
  };
  if (const auto* linear = std::get_if<LinearNormal<double>>(&m.normal)) {
    set("setStiffness", number(linear->stiffness), "k^n [N/m]");
    set("setDissipation", number(linear->damping), "gamma^n [N s/m]");
  } else if (const auto* hertz = std::get_if<HertzNormal<double>>(&m.normal)) {
    // HertzianViscoelasticInteraction: f = k delta - D sqrt(m_eff k) v_n with k = (4/3) E
    // sqrt(R_eff delta): E is our E*, and D sqrt(m k) is our Tsuji dashpot with D = alpha.
    set("setElasticModulus", number(hertz->effective_modulus), "E* [Pa] of this contact");
    set("setDissipation", number(hertz->tsuji_alpha),
        "Tsuji alpha [1] (restitution " + number(hertz->restitution) + ")");
  } else {
    const auto& plastic = std::get<LudingPlasticNormal<double>>(m.normal);
    if (plastic.psi != 1.0)
      c.cannot("normal.luding_plastic psi = " + number(plastic.psi) + ": MercuryDPM's stiffness is "
               "linear in the overlap (psi = 1); substitute psi = 1");
    double phi = plastic.delta_max / diameter;
    if (m.sinter.index() != 0) {
      // SinterNormalSpecies: delta_* = phi D caps delta_p, k2 = k1 (1 + (k2max/k1 - 1) delta_p /
      // delta_*), our chapter form with psi = 1; its loading branch takes k2 from the overlap.
      if (plastic.form == PlasticForm::luding2008) {
        c.cannot("normal.luding_plastic form luding2008: MercuryDPM's sinter species caps the "
                 "plastic overlap at phi D; substitute: delta_* = delta_max (1 - k1/k_max)");
        phi *= 1.0 - plastic.k1 / plastic.k_max;
      } else {
        c.cannot("normal.luding_plastic form chapter: MercuryDPM's sinter species takes k2 from "
                 "the overlap on loading, so plastic deformation starts at once (ours is elastic "
                 "up to delta_y = k1 delta_* / (k_max - k1)); the unloading branch and the cap "
                 "delta_* are the same");
      }
    } else if (plastic.form == PlasticForm::chapter) {
      // LinearPlasticViscoelastic is Luding 2008: k2 from the maximum overlap, reaching k2max at
      // delta_max* = k2max / (k2max - k1) phi D, where delta_p = phi D: the same plateau delta_*.
      c.cannot("normal.luding_plastic form chapter: MercuryDPM's LinearPlasticViscoelastic is the "
               "Luding 2008 form (plastic from the first loading); substitute: the same k1, k_max "
               "and plastic cap delta_* (phi = delta_* / D)");
    } else {
      // luding2008: our delta_max is the maximum overlap delta_max* of k2max.
      phi *= (plastic.k_max - plastic.k1) / plastic.k_max;
    }
    set("setPlasticParameters",
        number(plastic.k1) + ", " + number(plastic.k_max) + ", 0.0, " + number(phi),
        "k1 [N/m], k2max [N/m], kc = 0 [N/m] (adhesion is its own slot), phi = delta_*/D [1], D = " +
            number(diameter) + " m");
    set("setDissipation", number(plastic.damping), "gamma^n [N s/m]");
  }
  if (const auto* power = std::get_if<PowerLawSinter<double>>(&m.sinter)) {
    if (power->n != 1.0)
      c.cannot("sinter.power_law n = " + number(power->n) + ": MercuryDPM's CONSTANT_RATE sinter "
               "law is viscous (n = 1); substitute n = 1 with the same tau");
  }
  if (m.sinter.index() != 0) {
    double tau = 0.0;
    if (const auto* power = std::get_if<PowerLawSinter<double>>(&m.sinter)) tau = power->tau;
    if (const auto* wlf = std::get_if<WlfPowerLawSinter<double>>(&m.sinter)) {
      c.cannot("sinter.power_law_wlf: MercuryDPM's sinter rate does not follow temperature; "
               "substitute: tau at the reference temperature");
      tau = wlf->tau_ref;
    }
    const auto& adhesion = std::get<LinearReversibleAdhesion<double>>(m.adhesion);
    c.cannot("adhesion.linear_reversible with sintering: MercuryDPM's sinter adhesion acts only in "
             "contact (no tensile tail k_c)");
    // Eq. 13 (n = 1): d(delta_p)/dt = f_ep r_bar / (f_a tau) with r_bar = D; MercuryDPM's
    // CONSTANT_RATE: 2 f_ep rate / a with f_a = a D, so a = f_a / D and rate = 1 / (2 tau).
    set("setSinterType", "SINTERTYPE::CONSTANT_RATE", "Eq. 13 with n = 1");
    set("setSinterAdhesion", number(adhesion.f_pull / diameter), "f_a / D [N/m], f_a = " +
                                                                  number(adhesion.f_pull) + " N");
    set("setSinterRate", number(0.5 / tau), "1 / (2 tau) [1/s], tau = " + number(tau) + " s");
  } else if (const auto* adhesion = std::get_if<LinearReversibleAdhesion<double>>(&m.adhesion)) {
    set("setAdhesionForceMax", number(adhesion->f_pull), "f_pull [N] (Eq. 9)");
    set("setAdhesionStiffness", number(adhesion->k_c), "k_c [N/m], tensile tail");
  }
  if (m.adhesion.index() != 0 && (m.sliding.index() != 0 || m.rolling.index() != 0 ||
                                  m.torsion.index() != 0))
    c.cannot("friction limits with adhesion: MercuryDPM's Coulomb limits use |f_n| without the "
             "adhesion, ours f_n + f_a (Eq. 11); its limits are lower by mu f_a");
  if (const auto* mindlin = std::get_if<MindlinSliding<double>>(&m.sliding)) {
    // MindlinInteraction: f_t = -(2/3) 8 G sqrt(R_eff delta) xi (Di Renzo & Di Maio 2005), ours
    // -8 G* a xi (Eq. 12): G = 3/2 G*. Its dashpot D sqrt(m_eff 8 G a) is not our constant one.
    set("setShearModulus", number(1.5 * mindlin->shear_modulus),
        "3/2 G* [Pa], G* = " + number(mindlin->shear_modulus) + " Pa");
    if (mindlin->damping != 0.0)
      c.cannot("sliding.mindlin damping = " + number(mindlin->damping) + " N s/m: MercuryDPM's "
               "Mindlin dashpot scales with sqrt(m k_t); substitute: none");
    set("setSlidingDissipation", "0.0", "no tangential dashpot");
    set("setSlidingFrictionCoefficient", number(mindlin->mu), "mu^l [1]");
  }
  if (const auto* sliding = std::get_if<LinearSliding<double>>(&m.sliding)) {
    set("setSlidingStiffness", number(sliding->stiffness), "k^l [N/m]");
    set("setSlidingDissipation", number(sliding->damping), "gamma^l [N s/m]");
    set("setSlidingFrictionCoefficient", number(sliding->mu), "mu^l [1]");
  }
  // Rolling and torsion: the same conversion for both (see above).
  auto torque_slot = [&](const auto& law, const std::string& slot, const std::string& setter,
                         const std::string& symbol) {
    if (law.lambda != LengthScale::radius) {
      c.cannot(slot + ".linear with lambda = contact_radius: MercuryDPM's " + slot +
               " arm is D; not exported");
      return;
    }
    set("set" + setter + "Stiffness", number(law.stiffness / 4.0), "k^" + symbol + " / 4 [N/m]");
    set("set" + setter + "Dissipation", number(law.damping / 4.0),
        "gamma^" + symbol + " / 4 [N s/m]");
    set("set" + setter + "FrictionCoefficient", number(law.mu / 2.0), "mu^" + symbol + " / 2 [1]");
  };
  if (const auto* rolling = std::get_if<LinearRolling<double>>(&m.rolling))
    torque_slot(*rolling, "rolling", "Rolling", "ro");
  if (const auto* torsion = std::get_if<LinearTorsion<double>>(&m.torsion))
    torque_slot(*torsion, "torsion", "Torsion", "to");
}

ExportResult mercurydpm_fragment(const ParameterSet& parameters, bool strict) {
  Collector c{strict, {}};
  const ContactModel<double> pair = parameters.particle_particle();
  const ContactModel<double> wall = parameters.particle_wall();
  check_mercury_supported(pair);
  const std::string species = mercury_species(pair);
  const double r = parameters.particle.radius;
  std::ostringstream out;
  out << "// contactcal export for MercuryDPM (targeted: MercuryDPM master as of 2023, Kernel/Species;\n"
      << "// SI units). The particle-particle contact is the species, the particle-wall contact its\n"
      << "// mixed species with the walls' species. Stiffness and dissipation are set directly:\n"
      << "// setCollisionTimeAndRestitutionCoefficient and setStiffnessAndRestitutionCoefficient would\n"
      << "// reset k2max to k1, and setSinterForceAndTime / setParhamiMcKeeping set values the sinter\n"
      << "// interaction does not read. Mass scaling (calibrate bed) is not included: scale the density.\n"
      << "//\n"
      << "// Use in setupInitialConditions(): auto species = addContactcalSpecies(speciesHandler);\n"
      << "//   particle->setSpecies(species.first); wall->setSpecies(species.second);\n"
      << "#include <utility>\n#include \"Species/" << species << ".h\"\n\n"
      << "inline std::pair<ParticleSpecies*, ParticleSpecies*> addContactcalSpecies("
         "SpeciesHandler& speciesHandler) {\n"
      << "    " << species << " particle;\n"
      << "    particle.setDensity(" << number(parameters.particle.density) << ");  // [kg/m^3]\n"
      << "    // particle-particle: r = " << number(r) << " m, R* = " << number(0.5 * r) << " m\n";
  mercury_setters(out, "particle.", pair, 0.5 * r, c);
  out << "    auto* particleSpecies = speciesHandler.copyAndAddObject(particle);\n"
      << "    auto* wallSpecies = speciesHandler.copyAndAddObject(particle);\n"
      << "    auto* wallContact = speciesHandler.getMixedObject(particleSpecies, wallSpecies);\n"
      << "    // particle-wall: R* = r = " << number(r) << " m\n";
  mercury_setters(out, "wallContact->", wall, r, c);
  out << "    return {particleSpecies, wallSpecies};\n}\n";
  return {out.str(), c.warnings};
}

// The impact decks' start and time steps: the particle starts 0.1% of r above the wall, the time
// step is the wall contact's collision time / steps_per_collision, and the run lasts until three
// collision times after the first touch.
struct ImpactTiming {
  double time_step, start;
  long steps;
};
ImpactTiming impact_timing(const ParameterSet& parameters, double normal_speed,
                           double steps_per_collision) {
  const double radius = parameters.particle.radius;
  const double tc = parameters.particle_wall().collision_time(parameters.particle.mass(), radius,
                                                              normal_speed);
  const double dt = tc / steps_per_collision;
  const double start = 1.001 * radius;
  return {dt, start,
          std::lround(std::ceil((start - radius) / normal_speed / dt + 3.0 * steps_per_collision))};
}

// ---- LIGGGHTS ----------------------------------------------------------------------------------

// LIGGGHTS's hertz damping |gamma_n| = 2 sqrt(5/6) |beta| sqrt(2 E* a m), beta = ln e /
// sqrt(ln^2 e + pi^2) (LIGGGHTS normal_model_hertz), against Tsuji's alpha sqrt((4/3) E* a m):
// equal for |beta| = alpha / sqrt(5), i.e. e = exp(-pi |beta| / sqrt(1 - beta^2)).
double liggghts_restitution_for(double alpha) {
  const double beta = alpha / std::sqrt(5.0);
  if (!(beta < 1.0)) return 0.0;
  return std::exp(-std::numbers::pi * beta / std::sqrt(1.0 - beta * beta));
}

// The pair style and material tables of LIGGGHTS for a particle (type 1) and a wall (type 2):
// fills `models` with the gran model words and `tables` with the fix property/global lines.
void liggghts_model(const ParameterSet& p, std::string& models, std::string& tables, Collector& c) {
  const ContactModel<double> pair = p.particle_particle();
  const ContactModel<double> wall = p.particle_wall();
  const auto* hertz_pair = std::get_if<HertzNormal<double>>(&pair.normal);
  const auto* hertz_wall = std::get_if<HertzNormal<double>>(&wall.normal);
  if (!hertz_pair || !hertz_wall)
    throw InputError("--to liggghts: normal." + std::string(model_name_of(pair.normal)) +
                     " is not exported to LIGGGHTS yet (only hertz); use --to lammps or --to json");
  // LIGGGHTS takes E and nu per atom type and forms E* and G* itself, as resolve() does: an E*
  // set explicitly in the file cannot be expressed.
  const double pair_modulus = effective_modulus(p.particle.material, p.particle.material);
  const double wall_modulus = effective_modulus(p.particle.material, p.surface);
  if (std::abs(hertz_pair->effective_modulus / pair_modulus - 1.0) > 1e-9 ||
      std::abs(hertz_wall->effective_modulus / wall_modulus - 1.0) > 1e-9)
    c.cannot("normal.hertz effective_modulus: LIGGGHTS derives E* from the materials' E and nu; "
             "substitute: the materials' E* (" + number(pair_modulus) + " Pa pair, " +
             number(wall_modulus) + " Pa wall)");
  std::string tangential = "tangential no_history";
  double mu_pair = 0.0, mu_wall = 0.0;
  if (const auto* mindlin = std::get_if<MindlinSliding<double>>(&pair.sliding)) {
    // tangential history with the hertz model: k_t = 8 G* a on the total displacement, our Eq. 12.
    tangential = "tangential history";
    mu_pair = mindlin->mu;
    mu_wall = std::get<MindlinSliding<double>>(wall.sliding).mu;
    if (mindlin->damping != 0.0)
      c.cannot("sliding.mindlin damping: LIGGGHTS's tangential damping follows the normal "
               "restitution; substitute: none (tangential_damping off)");
  } else if (pair.sliding.index() != 0) {
    c.cannot("sliding." + std::string(model_name_of(pair.sliding)) + ": LIGGGHTS's hertz model "
             "has the Mindlin stiffness 8 G* a; substitute: tangential history (Mindlin)");
    tangential = "tangential history";
  }
  if (pair.adhesion.index() != 0)
    c.cannot("adhesion." + std::string(model_name_of(pair.adhesion)) + ": LIGGGHTS's cohesion "
             "models (sjkr, easo) differ from Eq. 9; not exported");
  if (pair.rolling.index() != 0)
    c.cannot("rolling.linear: LIGGGHTS's rolling_friction epsd2 derives its stiffness from k_n "
             "and cdt has no spring; not exported");
  if (pair.torsion.index() != 0)
    c.cannot("torsion.linear: LIGGGHTS has no torsion resistance; not exported");
  if (pair.sinter.index() != 0) c.cannot("sinter: LIGGGHTS has no sinter law; not exported");
  models = "model hertz " + tangential + " tangential_damping off";
  auto e_of = [](const HertzNormal<double>& h) {
    return h.tsuji_alpha > 0.0 ? liggghts_restitution_for(h.tsuji_alpha) : 1.0;
  };
  std::ostringstream t;
  t << "fix m1 all property/global youngsModulus peratomtype "
    << number(p.particle.material.youngs_modulus) << " " << number(p.surface.youngs_modulus) << "\n"
    << "fix m2 all property/global poissonsRatio peratomtype "
    << number(p.particle.material.poisson_ratio) << " " << number(p.surface.poisson_ratio) << "\n"
    << "# restitution such that LIGGGHTS's hertz damping equals the Tsuji dashpot (docs/export.md)\n"
    << "fix m3 all property/global coefficientRestitution peratomtypepair 2 " << number(e_of(*hertz_pair))
    << " " << number(e_of(*hertz_wall)) << " " << number(e_of(*hertz_wall)) << " 1\n"
    << "fix m4 all property/global coefficientFriction peratomtypepair 2 " << number(mu_pair) << " "
    << number(mu_wall) << " " << number(mu_wall) << " 0\n";
  tables = t.str();
}

}  // namespace

ExportResult liggghts_impact_deck(const ParameterSet& parameters, double normal_speed,
                                  double tangential_speed, double spin, double spin_normal,
                                  double steps_per_collision, bool strict) {
  if (spin != 0.0 || spin_normal != 0.0)
    throw InputError("--deck impact --to liggghts: LIGGGHTS 3.8's set command cannot give an atom "
                     "a spin; set protocol.spin = 0 and protocol.spin_normal = 0 (the tangential "
                     "speed still spins the particle up through friction)");
  Collector c{strict, {}};
  std::string models, tables;
  liggghts_model(parameters, models, tables, c);
  // fix wall/gran wants the model keywords after the primitive.
  const auto keywords_at = models.find(" tangential_damping");
  const std::string wall_models = models.substr(0, keywords_at);
  const std::string wall_keywords = models.substr(keywords_at);
  const ImpactTiming timing = impact_timing(parameters, normal_speed, steps_per_collision);
  const double radius = parameters.particle.radius, dt = timing.time_step, start = timing.start;
  const long steps = timing.steps;
  std::ostringstream out;
  out << "# contactcal impact protocol for LIGGGHTS: a particle (type 1) dropped on the wall z = 0 "
         "(type 2)\n"
      << "atom_style granular\natom_modify map array\nboundary p p f\nnewton off\n"
      << "communicate single vel yes\nunits si\n"
      << "# LIGGGHTS refuses E > 1 GPa in SI units unless told that the particles are hard\n"
      << "hard_particles yes\n"
      << "region box block " << number(-4 * radius) << " " << number(4 * radius) << " "
      << number(-4 * radius) << " " << number(4 * radius) << " 0 " << number(8 * radius)
      << " units box\ncreate_box 2 box\n"
      << "neighbor " << number(0.1 * radius) << " bin\nneigh_modify delay 0\n" << tables
      << "pair_style gran " << models << "\npair_coeff * *\n"
      << "timestep " << number(dt) << "\n"
      << "fix wall all wall/gran " << wall_models << " primitive type 2 zplane 0.0"
      << wall_keywords << "\n"
      << "create_atoms 1 single 0 0 " << number(start) << " units box\n"
      << "set atom 1 diameter " << number(2 * radius) << " density "
      << number(parameters.particle.density) << "\n"
      << "velocity all set " << number(tangential_speed) << " 0 " << number(-normal_speed)
      << " units box\n"
      << "fix move all nve/sphere\n"
      << "variable fz equal fz[1]\nvariable vx equal vx[1]\nvariable vz equal vz[1]\n"
      << "compute spin all property/atom omegay omegaz\nvariable wy equal c_spin[1][1]\n"
      << "variable wz equal c_spin[1][2]\nthermo 0\n"
      << "fix track all print 1 \"${fz} ${vx} ${vz} ${wy} ${wz}\" file impact_history.txt "
      << "screen no title \"# fz[N] vx[m/s] vz[m/s] omega_y[rad/s] omega_z[rad/s]\"\n"
      << "run " << steps << "\n";
  return {out.str(), c.warnings};
}

ExportTarget export_target(const std::string& name) {
  if (name == "json") return ExportTarget::json;
  if (name == "lammps") return ExportTarget::lammps;
  if (name == "mercurydpm") return ExportTarget::mercurydpm;
  if (name == "liggghts") return ExportTarget::liggghts;
  throw InputError("--to " + name + ": expected json, lammps, liggghts or mercurydpm");
}

double lammps_tsuji_restitution_for(double alpha) {
  // The polynomial decreases from 1.2728 at e = 0 to 0 at e = 1: bisection.
  double lo = 0.0, hi = 1.0;
  for (int k = 0; k < 100; ++k) {
    const double mid = 0.5 * (lo + hi);
    if (lammps_tsuji_alpha(mid) > alpha) lo = mid; else hi = mid;
  }
  return 0.5 * (lo + hi);
}

ExportResult export_parameters(const ParameterSet& parameters, ExportTarget target, bool strict) {
  ExportResult result;
  if (target == ExportTarget::json) {
    result.text = parameter_set_to_json(parameters);
    return result;
  }
  if (target == ExportTarget::mercurydpm) return mercurydpm_fragment(parameters, strict);
  if (target == ExportTarget::liggghts) {
    Collector c{strict, {}};
    std::string models, tables;
    liggghts_model(parameters, models, tables, c);
    result.text = "# contactcal export for LIGGGHTS 3.8 (units si, atom_style granular; atom type 1 "
                  "the particles, type 2 the walls)\nhard_particles yes\n" + tables + "pair_style gran " + models +
                  "\npair_coeff * *\n# the wall: the primitive comes before the model keywords\n"
                  "fix wall all wall/gran " + models.substr(0, models.find(" tangential_damping")) +
                  " primitive type 2 zplane 0.0" +
                  models.substr(models.find(" tangential_damping")) + "\n";
    result.warnings = c.warnings;
    return result;
  }
  Collector c{strict, {}};
  const ContactModel<double> wall = parameters.particle_wall();
  const ContactModel<double> pair = parameters.particle_particle();
  std::ostringstream out;
  out << "# contactcal export for LAMMPS (units si, atom_style sphere, pair_style granular)\n"
      << "pair_style granular\n"
      << "pair_coeff * * " << lammps_model(pair, 0.5 * parameters.particle.radius, c) << "\n"
      << "# the wall: add the region or plane arguments, e.g. zplane 0.0 NULL\n"
      << "fix wall all wall/gran granular " << lammps_model(wall, parameters.particle.radius, c)
      << " zplane 0.0 NULL\n";
  result.text = out.str();
  result.warnings = c.warnings;
  return result;
}

ExportResult lammps_impact_deck(const ParameterSet& parameters, double normal_speed,
                                double tangential_speed, double spin, double spin_normal,
                                double steps_per_collision, bool strict) {
  Collector c{strict, {}};
  const ImpactTiming timing = impact_timing(parameters, normal_speed, steps_per_collision);
  const double radius = parameters.particle.radius, dt = timing.time_step, start = timing.start;
  const long steps = timing.steps;
  const ContactModel<double> wall = parameters.particle_wall();
  std::ostringstream out;
  out << "# contactcal impact protocol for LAMMPS: a particle dropped on the wall z = 0\n"
      << "units si\natom_style sphere\natom_modify map array\nboundary p p f\ncomm_modify vel yes\n"
      << "region box block " << number(-4 * radius) << " " << number(4 * radius) << " "
      << number(-4 * radius) << " " << number(4 * radius) << " 0 " << number(8 * radius) << "\n"
      << "create_box 1 box\ncreate_atoms 1 single 0 0 " << number(start) << "\n"
      << "set atom 1 diameter " << number(2 * radius) << " density "
      << number(parameters.particle.density) << "\n"
      << "velocity all set " << number(tangential_speed) << " 0 " << number(-normal_speed) << "\n"
      << "set atom 1 omega 0 " << number(spin) << " " << number(spin_normal) << "\n"
      << "pair_style granular\npair_coeff * * " << lammps_model(wall, radius, c) << "\n"
      << "fix wall all wall/gran granular " << lammps_model(wall, radius, c) << " zplane 0.0 NULL\n"
      << "fix move all nve/sphere\n"
      << "variable fz equal fz[1]\n"
      << "variable vx equal vx[1]\nvariable vz equal vz[1]\n"
      << "compute spin all property/atom omegay omegaz\nvariable wy equal c_spin[1][1]\n"
      << "variable wz equal c_spin[1][2]\n"
      << "timestep " << number(dt) << "\nthermo 0\n"
      << "# every step: normal force, velocity x and z, spin about y and z (the last line: rebound)\n"
      << "fix track all print 1 \"${fz} ${vx} ${vz} ${wy} ${wz}\" file impact_history.txt "
      << "screen no title \"# fz[N] vx[m/s] vz[m/s] omega_y[rad/s] omega_z[rad/s]\"\n"
      << "run " << steps << "\n";
  return {out.str(), c.warnings};
}

namespace {
// The particle-wall normal force at overlap `delta` with everything at rest, on virgin loading.
double static_wall_force(const ContactModel<double>& wall, const ParameterSet& p, double delta) {
  const double radius = p.particle.radius;
  const auto g = sphere_wall_geometry<double>(Vec3<double>(0, 0, radius - delta), radius,
                                              p.particle.mass(), Vec3<double>::Zero(),
                                              Vec3<double>::UnitZ());
  ContactState<double> state;
  const ContactKinematics<double> still;
  return wall.evaluate(g, still, state, 0.0).normal_force;
}
}  // namespace

ExportResult lammps_rolling_deck(const ParameterSet& parameters, double normal_load, double travel,
                                 double speed, double steps_per_collision, long output_interval,
                                 bool strict) {
  Collector c{strict, {}};
  const double radius = parameters.particle.radius, mass = parameters.particle.mass();
  const ContactModel<double> wall = parameters.particle_wall();
  // The overlap that carries the load: bisection on the monotonic loading branch, to 1e-14 of r.
  double low = 0.0, high = radius;
  if (!(static_wall_force(wall, parameters, high) > normal_load))
    throw InputError("--deck rolling: protocol.normal_load = " + detail::format_number(normal_load) +
                     " N needs an overlap beyond the particle radius");
  while (high - low > 1e-14 * radius) {
    const double mid = 0.5 * (low + high);
    (static_wall_force(wall, parameters, mid) < normal_load ? low : high) = mid;
  }
  const double overlap = 0.5 * (low + high);
  // Collision time of the particle between the two contacts, linearised at that overlap:
  // pi sqrt(m / (2 k)), k = dF/d(delta) by central differences.
  const double h = 1e-4 * overlap;
  const double stiffness = (static_wall_force(wall, parameters, overlap + h) -
                            static_wall_force(wall, parameters, overlap - h)) / (2.0 * h);
  const double tc = std::numbers::pi * std::sqrt(mass / (2.0 * stiffness));
  const double dt = tc / steps_per_collision;
  const double duration = travel / speed;
  const long steps = std::lround(std::ceil(duration / dt));
  if (duration < 1000.0 * tc)
    c.warnings.push_back("deck rolling: travel / speed = " + detail::format_number(duration) +
                         " s is less than 1000 collision times (" + detail::format_number(tc) +
                         " s): LAMMPS's inertia will show; calibrate's protocol is quasi-static");
  if (steps > 100000000)
    c.warnings.push_back("deck rolling: " + std::to_string(steps) +
                         " steps; raise protocol.speed (the protocol stays quasi-static while "
                         "travel / speed exceeds about 1000 collision times, " +
                         detail::format_number(1000.0 * tc) + " s)");
  const double gap = 2.0 * (radius - overlap);
  std::ostringstream out;
  out << "# contactcal rolling protocol for LAMMPS: the particle between the substrate z = 0 and a\n"
      << "# flat indenter at z = " << number(gap) << " m sheared along x at " << number(speed)
      << " m/s; each contact carries " << number(normal_load) << " N at overlap "
      << number(overlap) << " m\n"
      << "units si\natom_style sphere\natom_modify map array\nboundary p p f\ncomm_modify vel yes\n"
      << "region box block " << number(-4 * radius) << " " << number(4 * radius) << " "
      << number(-4 * radius) << " " << number(4 * radius) << " " << number(-radius) << " "
      << number(3 * radius) << "\n"
      << "create_box 1 box\ncreate_atoms 1 single 0 0 " << number(radius - overlap) << "\n"
      << "set atom 1 diameter " << number(2 * radius) << " density "
      << number(parameters.particle.density) << "\n"
      << "pair_style granular\npair_coeff * * " << lammps_model(wall, radius, c) << "\n"
      << "fix substrate all wall/gran granular " << lammps_model(wall, radius, c)
      << " zplane 0.0 NULL contacts\n"
      << "fix indenter all wall/gran granular " << lammps_model(wall, radius, c) << " zplane NULL "
      << number(gap) << " shear x " << number(speed) << " contacts\n"
      << "fix move all nve/sphere\n"
      << "# columns 2 and 4 of the contacts array: the indenter's force on the particle, x and z\n"
      << "compute on_particle all reduce sum f_indenter[2] f_indenter[4]\n"
      << "variable displacement equal " << number(speed) << "*time\n"
      << "variable lateral equal c_on_particle[1]\nvariable load equal -c_on_particle[2]\n"
      << "variable x equal x[1]\ncompute spin all property/atom omegay\n"
      << "variable wy equal c_spin[1]\n"
      << "timestep " << number(dt) << "\nthermo 0\n"
      << "fix track all print " << output_interval
      << " \"${displacement} ${lateral} ${load} ${x} ${wy}\" file rolling_history.txt screen no "
      << "title \"# displacement[m] lateral_force[N] normal_load[N] particle_x[m] omega_y[rad/s]\"\n"
      << "run " << steps << "\n";
  return {out.str(), c.warnings};
}

ExportResult lammps_bed_deck(const ParameterSet& parameters, const BedDeckSetup& bed, bool strict) {
  Collector c{strict, {}};
  const std::size_t n = bed.radii.size();
  if (n == 0 || bed.centres.size() != n) throw InputError("lammps bed deck: no particles");
  double mean_radius = 0.0;
  for (double r : bed.radii) mean_radius += r / static_cast<double>(n);
  const double r_min = *std::min_element(bed.radii.begin(), bed.radii.end());
  const double r_max = *std::max_element(bed.radii.begin(), bed.radii.end());
  // fix viscous applies -gamma v with one gamma per atom type: the radii are binned into types
  // whose gamma is drag_rate times the bin's mean mass (mass ~ r^3 varies by < 1% within a bin).
  const int types = r_max > r_min ? 16 : 1;
  auto type_of = [&](double r) {
    return types == 1 ? 1
                      : 1 + std::min(types - 1, static_cast<int>((r - r_min) / (r_max - r_min) * types));
  };
  std::vector<double> bin_mass(types, 0.0);
  std::vector<int> bin_count(types, 0);
  for (double r : bed.radii) {
    bin_mass[type_of(r) - 1] += bed.density * 4.0 / 3.0 * std::numbers::pi * r * r * r;
    ++bin_count[type_of(r) - 1];
  }
  for (int t = 0; t < types; ++t)
    if (bin_count[t] > 0) bin_mass[t] /= bin_count[t];
  const double reference_mass = *std::max_element(bin_mass.begin(), bin_mass.end());

  const ContactModel<double> pair = parameters.particle_particle();
  const ContactModel<double> wall = parameters.particle_wall();
  std::ostringstream out;
  out << "# contactcal bed, deposit stage, for LAMMPS (" << n << " particles; SI units)\n"
      << "# masses carry the bed's mass scale (density " << number(bed.density) << " kg/m^3)\n"
      << "units si\natom_style sphere\natom_modify map array\nboundary p p f\nnewton off\n"
      << "comm_modify vel yes\n"
      << "region box block 0 " << number(bed.box_side) << " 0 " << number(bed.box_side) << " 0 "
      << number(bed.height) << "\ncreate_box " << types << " box\n";
  for (std::size_t p = 0; p < n; ++p)
    out << "create_atoms " << type_of(bed.radii[p]) << " single " << number(bed.centres[p].x())
        << " " << number(bed.centres[p].y()) << " " << number(bed.centres[p].z()) << " units box\n";
  for (std::size_t p = 0; p < n; ++p)
    out << "set atom " << p + 1 << " diameter " << number(2.0 * bed.radii[p]) << " density "
        << number(bed.density) << "\n";
  out << "pair_style granular\npair_coeff * * " << lammps_model(pair, 0.5 * mean_radius, c) << "\n"
      << "fix base all wall/gran granular " << lammps_model(wall, mean_radius, c)
      << " zplane 0.0 NULL\n"
      << "neighbor " << number(bed.skin) << " bin\nneigh_modify delay 0 every 1 check yes\n"
      << "fix move all nve/sphere\n"
      << "fix weight all gravity " << number(bed.gravity) << " vector 0 0 -1\n";
  if (bed.drag_rate > 0.0) {
    out << "fix drag all viscous " << number(bed.drag_rate * reference_mass);
    for (int t = 0; t < types; ++t)
      if (bin_count[t] > 0) out << " scale " << t + 1 << " " << number(bin_mass[t] / reference_mass);
    out << "\n";
  }
  out << "timestep " << number(bed.time_step) << "\nthermo 10000\nrun " << bed.steps << "\n"
      << "# layer thickness: twice the mean centre height (as calibrate bed)\n"
      << "compute height all property/atom z\ncompute mean_height all reduce ave c_height\n"
      << "variable particles equal count(all)\nvariable thickness equal 2*c_mean_height\n"
      << "thermo_style custom step v_particles v_thickness\nrun 0\n"
      << "print \"${particles} ${thickness}\" file bed_result.txt screen no\n";
  return {out.str(), c.warnings};
}

}  // namespace contactcal
