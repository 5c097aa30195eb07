// The settings shared by the protocols that roll a particle with a flat indenter (`rolling`,
// `rail`): one table, so the two cannot drift apart.
#pragma once

#include <cmath>

#include "contactcal/contact/parameters.h"

namespace contactcal {

struct FlatIndenterSettings {
  double normal_load = 1e-3;        // [N]
  double travel = 10e-6;            // [m]
  double speed = 1e-6;              // [m/s]
  double steps = 1000;              // [1]
  double averaging_fraction = 0.5;  // [1] central part of the travel averaged

  template <class Self, class V>
  static void visit(Self& self, V&& visitor) {
    visitor(ParameterInfo{"normal_load", "N", "constant normal load on the indenter", 1e-3,
                          kPositive},
            self.normal_load);
    visitor(ParameterInfo{"travel", "m", "travel of the indenter", 10e-6, kPositive}, self.travel);
    visitor(ParameterInfo{"speed", "m/s", "speed of the indenter", 1e-6, kPositive}, self.speed);
    visitor(ParameterInfo{"steps", "1", "quasi-static steps over the travel", 1000,
                          Range{10.0, 1e7, true, true}},
            self.steps);
    visitor(ParameterInfo{"averaging_fraction", "1", "central fraction of the travel averaged",
                          0.5, Range{0.0, 1.0, false, true}},
            self.averaging_fraction);
  }
  int step_count() const { return static_cast<int>(std::lround(steps)); }
};

inline constexpr std::string_view kFlatIndenterScaling =
    "none: inertia dropped (force and torque balance of the particle at every step) in real "
    "time; protocol.steps sets the resolution only";

}  // namespace contactcal
