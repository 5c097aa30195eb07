// Export of a parameter set to the DEM codes users run when they outgrow one machine.
//
//   ExportResult r = export_parameters(parameters, ExportTarget::lammps, /*strict=*/false);
//   // r.text: the pair_coeff and fix wall/gran lines; r.warnings: what the target cannot express
//   // (ExportTarget::mercurydpm: a C++ function building the matching species)
//
// Conventions are converted so that the same contact gives the same force (the mapping is in
// docs/export.md). What a target cannot express is never approximated silently: each such slot
// gives a warning naming it and the substitute used, and strict export refuses instead.
#pragma once

#include <string>
#include <vector>

#include "contactcal/contact/parameter_set.h"

namespace contactcal {

enum class ExportTarget { json, lammps, liggghts, mercurydpm };

struct ExportResult {
  std::string text;
  std::vector<std::string> warnings;
};

// Throws InputError for an unknown target name.
ExportTarget export_target(const std::string& name);

ExportResult export_parameters(const ParameterSet& parameters, ExportTarget target, bool strict);

// A runnable LAMMPS input deck of the impact protocol (a particle dropped on a wall at
// `normal_speed` [m/s] with `tangential_speed` along x, `spin` about y and `spin_normal` about z),
// which writes the normal force, velocity and spins of every step to impact_history.txt so that a
// test can compare them with `calibrate simulate impact`. `steps_per_collision` sets the time
// step as for simulate.
ExportResult lammps_impact_deck(const ParameterSet& parameters, double normal_speed,
                                double tangential_speed, double spin, double spin_normal,
                                double steps_per_collision, bool strict);

// A runnable LAMMPS deck of the rolling protocol (`calibrate simulate rolling` with this parameter
// file for the substrate and the indenter): the particle between the wall z = 0 and a flat
// indenter above it, sheared along x at `speed` [m/s] over `travel` [m]. The gap is fixed where
// each contact carries `normal_load` [N] (solved on the contact law at rest), since LAMMPS cannot
// load-control a wall/gran plane; in steady rolling the overlaps, and so the load, stay constant.
// The time step is `steps_per_collision` per normal collision time at that load. Writes
// rolling_history.txt (indenter displacement, lateral force on the indenter, normal load,
// particle x, spin about y) every `output_interval` steps. LAMMPS integrates inertia where
// calibrate's protocol is quasi-static: a warning says when travel / speed is too short for that.
ExportResult lammps_rolling_deck(const ParameterSet& parameters, double normal_load, double travel,
                                 double speed, double steps_per_collision, long output_interval,
                                 bool strict);

// The particle layer of `calibrate bed` at insertion, for the LAMMPS deposit deck.
struct BedDeckSetup {
  double box_side = 0.0;  // [m], periodic in x and y
  double height = 0.0;    // [m], top of the simulation box (the base wall is z = 0)
  std::vector<Vec3<double>> centres;  // [m]
  std::vector<double> radii;          // [m]
  double density = 0.0;               // [kg/m^3], with the bed's mass scale
  double gravity = 0.0;               // [m/s^2] along -z
  double drag_rate = 0.0;             // [1/s]: drag force -m drag_rate v
  double time_step = 0.0;             // [s]
  long steps = 0;
  double skin = 0.0;  // [m] neighbour skin
};

// A runnable LAMMPS deck of the bed's deposit stage: the same particles, contact law (pair
// granular for the pairs, fix wall/gran granular for the base), gravity, drag and time step. At the
// end it writes bed_result.txt with the particle count and the layer thickness (twice the mean
// centre height, as `calibrate bed`). Runs on any number of MPI ranks.
ExportResult lammps_bed_deck(const ParameterSet& parameters, const BedDeckSetup& bed, bool strict);

// The impact deck for LIGGGHTS 3.8 (Debian's `liggghts`): the same protocol and output file as
// lammps_impact_deck; hertz normal law only.
ExportResult liggghts_impact_deck(const ParameterSet& parameters, double normal_speed,
                                  double tangential_speed, double spin, double spin_normal,
                                  double steps_per_collision, bool strict);

// LAMMPS's Tsuji damping takes a restitution e and turns it into alpha with a polynomial fit
// (pair granular docs); contactcal solves alpha(e) exactly. The restitution to give LAMMPS so that
// its alpha equals `alpha`.
double lammps_tsuji_restitution_for(double alpha);

}  // namespace contactcal
