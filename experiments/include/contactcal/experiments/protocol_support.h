// Helpers shared by the protocols: drive histories, reductions of a recorded curve, and the split
// of the dissipated power into sliding, rolling and torsion shares.
#pragma once

#include <cmath>
#include <string>
#include <string_view>
#include <vector>

#include "contactcal/contact/curve.h"
#include "contactcal/experiments/flat_indenter_settings.h"
#include "contactcal/experiments/integrator.h"

namespace contactcal {

// Mean of y over the part of the path where x lies in [low, high], weighted by |dx| (trapezoids
// on each segment, clipped to the window). x may run forwards or backwards. NaN if the window is
// never crossed.
double path_mean(const std::vector<double>& x, const std::vector<double>& y, double low,
                 double high);

// Least-squares slope dy/dx over the points [first, last).
double least_squares_slope(const std::vector<double>& x, const std::vector<double>& y,
                           std::size_t first, std::size_t last);

// Power dissipated (> 0) in the sliding, rolling and torsion parts of every contact at the last
// evaluation [W]: -f^l . v^l, -M^ro . omega_rel, -M^to . omega_rel. Quasi-statically and in steady
// motion their sum equals the power the driver puts in, which splits a measured lateral force into
// its sources.
struct DissipationRates {
  double sliding = 0.0;
  double rolling = 0.0;
  double torsion = 0.0;
};
DissipationRates dissipation_rates(const TwoBodySystem<double>& system);

// A flat indenter (plane `indenter`, normal pointing down onto the particle, load-controlled)
// pressed onto a free particle with `normal_load` (ramped over the first 10 steps without lateral
// motion) and then moved by `travel` along +x at `speed` in `steps` quasi-static steps. Records
// time, displacement, lateral_force (what drives the indenter), the sliding, rolling and torsion
// shares of it (dissipated power / speed), the particle's x and spin about y, and the accumulated
// slip at every contact. Adds the results mean_lateral_force and mean_*_share over the central
// `averaging_fraction` of the travel, and max_slip_ratio (largest contact slip / travel).
void drive_flat_indenter(TwoBodySystem<double>& system, std::size_t indenter,
                         const FlatIndenterSettings& drive, Curve& curve);

// Prescribed values take SI numbers; a protocol names the offending setting in its messages.
std::string setting_name(const std::string& protocol, const std::string& name);

// The curve note "time scaling: <how the protocol scaled its time>" every protocol writes.
std::string time_scaling_note(std::string_view scaling);

}  // namespace contactcal
