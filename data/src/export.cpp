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
    // hertz: F = k_n R^(1/2) delta^(3/2) with k_n = (4/3) E*; Tsuji damping eta = alpha
    // sqrt(m_eff k_n a) is ours exactly once LAMMPS's alpha polynomial is given the matching e.
    out << "hertz " << number(4.0 / 3.0 * hertz->effective_modulus) << " "
        << number(hertz->tsuji_alpha > 0.0 ? lammps_tsuji_restitution_for(hertz->tsuji_alpha) : 1.0);
    tsuji = true;
  } else {
    const auto& plastic = std::get<LudingPlasticNormal<double>>(m.normal);
    c.cannot("normal.luding_plastic: LAMMPS pair granular has no elasto-plastic normal law; "
             "substitute: hooke with the loading stiffness k1 = " + number(plastic.k1) +
             " N/m and the same damping (no plastic overlap, no unloading stiffening)");
    out << "hooke " << number(plastic.k1) << " " << number(plastic.damping);
    normal_damping = plastic.damping;
  }
  if (m.adhesion.index() != 0)
    c.cannot("adhesion." + std::string(model_name_of(m.adhesion)) +
             ": not exported (LAMMPS's dmt and jkr are tied to hertz/material and differ from "
             "Eq. 9); the exported contact is not adhesive");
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

}  // namespace

ExportTarget export_target(const std::string& name) {
  if (name == "json") return ExportTarget::json;
  if (name == "lammps") return ExportTarget::lammps;
  throw InputError("--to " + name + ": expected json or lammps (liggghts and mercurydpm are not "
                   "implemented yet)");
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
  const ContactModel<double> wall = parameters.particle_wall();
  const double radius = parameters.particle.radius;
  const double tc = wall.collision_time(parameters.particle.mass(), radius, normal_speed);
  const double dt = tc / steps_per_collision;
  const double start = 1.001 * radius;
  const long steps = std::lround(std::ceil((start - radius) / normal_speed / dt + 3.0 * steps_per_collision));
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
  ExportResult r;
  r.text = out.str();
  r.warnings = c.warnings;
  return r;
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
  ExportResult r;
  r.text = out.str();
  r.warnings = c.warnings;
  return r;
}

}  // namespace contactcal
