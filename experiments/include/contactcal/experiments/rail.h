// Protocol `rail`: a free particle in a V-rail whose two walls are inclined by alpha, pressed by a
// flat indenter from above and rolled along the rail by moving the indenter (chapter, "Combined
// Rolling and Torsion Tests", Fig. 7 right and Fig. 11). Three contacts: two rail walls (--params)
// and the indenter (--indenter). Output: the lateral force and its rolling and torsion parts.
//
// Energy balance (reading notes), quasi-static and without slip: the particle rolls about the
// line through its two rail contacts, at distance r cos(alpha) below its centre, so the indenter
// moves r (1 + cos alpha) per radian. Each rail contact turns about an axis at alpha to its
// tangent plane: rolling at omega cos(alpha), torsion at omega sin(alpha). Power balance:
//   f^l r (1 + cos a) = M^ro_top + sum_k (M^ro_k cos a + M^to_k sin a),
// with M = mu lambda (f^n + f_a) at yield (Eq. 11b). The chapter takes the rail-contact loads as
// f^n_k = F / (2 cos a), which holds without friction; with sliding springs the wedge carries part
// of the load tangentially (for Hertz-Mindlin at 45 deg the normal loads come out about 18% lower),
// so the protocol reports the simulated loads (results rail_normal_load, indenter_normal_load).
//
// Time scaling: none (quasi-static steps, real time), as for `rolling`.
#pragma once

#include <string_view>

#include "contactcal/contact/curve.h"
#include "contactcal/contact/parameter_set.h"
#include "contactcal/experiments/flat_indenter_settings.h"

namespace contactcal {

struct RailConfig : FlatIndenterSettings {
  using Scalar = double;
  static constexpr std::string_view model_name = "rail";
  double rail_angle = 0.7853981633974483;  // [rad] (45 deg)

  template <class Self, class V>
  static void visit(Self& self, V&& visitor) {
    visitor(ParameterInfo{"rail_angle", "rad",
                          "inclination alpha of each rail wall (e.g. 45deg); 0 is a flat surface",
                          0.7853981633974483, Range{0.0, 1.5707963267948966, true, false}},
            self.rail_angle);
    FlatIndenterSettings::visit(self, visitor);
  }
};

inline constexpr std::string_view kRailScaling = kFlatIndenterScaling;

// Contacts 0 and 1 are the rail walls (y < 0 and y > 0), contact 2 the indenter. Columns and
// results: see drive_flat_indenter (protocol_support.h).
Curve simulate_rail(const ParameterSet& rail, const ParameterSet& indenter,
                    const RailConfig& config);

}  // namespace contactcal
