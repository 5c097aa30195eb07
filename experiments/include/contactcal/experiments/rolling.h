// Protocol `rolling`: a free particle between the surface (below) and a flat indenter (above),
// pressed with a constant normal load while the indenter moves laterally (chapter, "Rolling
// Tests", Fig. 7 middle and Fig. 9). The two contacts have their own parameters: the surface's
// (--params) and the indenter's (--indenter; the particle section of --params is used for both).
// Output: the indenter's lateral force vs displacement and its mean, to compare with Eq. 14.
//
// Time scaling: none. Inertia is dropped (quasi-static steps: force and torque balance on the
// particle at every step) in real time, so rolling dashpots see the real rolling speed; the steady
// rolling force does not depend on `steps`.
#pragma once

#include <string_view>

#include "contactcal/contact/curve.h"
#include "contactcal/contact/parameter_set.h"
#include "contactcal/experiments/flat_indenter_settings.h"

namespace contactcal {

struct RollingConfig : FlatIndenterSettings {
  using Scalar = double;
  static constexpr std::string_view model_name = "rolling";
};

inline constexpr std::string_view kRollingScaling = kFlatIndenterScaling;

// Columns and results: see drive_flat_indenter (protocol_support.h). The substrate contact is
// contact 0, the indenter contact contact 1.
Curve simulate_rolling(const ParameterSet& substrate, const ParameterSet& indenter,
                       const RollingConfig& config);

}  // namespace contactcal
