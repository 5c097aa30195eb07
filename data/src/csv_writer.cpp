#include "contactcal/data/csv_writer.h"

#include <cstdio>
#include <sstream>

#include "contactcal/data/atomic_file.h"

namespace contactcal {

namespace {
std::string format(double x) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.10g", x);
  return buffer;
}
}  // namespace

std::string curve_to_csv(const Curve& curve) {
  std::ostringstream out;
  out << "# protocol: " << curve.protocol << "\n";
  for (const auto& note : curve.notes) out << "# note: " << note << "\n";
  for (const auto& q : curve.results)
    out << "# " << q.name << "[" << q.unit << "]: " << format(q.value) << "\n";
  for (std::size_t c = 0; c < curve.columns.size(); ++c)
    out << (c ? "," : "") << curve.columns[c].name << "[" << curve.columns[c].unit << "]";
  out << "\n";
  for (std::size_t r = 0; r < curve.rows(); ++r) {
    for (std::size_t c = 0; c < curve.columns.size(); ++c)
      out << (c ? "," : "") << format(curve.columns[c].values[r]);
    out << "\n";
  }
  return out.str();
}

void write_curve_csv(const std::filesystem::path& path, const Curve& curve) {
  write_file_atomically(path, curve_to_csv(curve));
}

}  // namespace contactcal
