// Writes a Curve as CSV: '#' comment lines with the protocol, its notes and its results (with
// units), then a header naming each column with its unit in brackets, `overlap[m]`, then the rows.
#pragma once

#include <filesystem>
#include <string>

#include "contactcal/contact/curve.h"

namespace contactcal {

std::string curve_to_csv(const Curve& curve);
void write_curve_csv(const std::filesystem::path& path, const Curve& curve);

}  // namespace contactcal
