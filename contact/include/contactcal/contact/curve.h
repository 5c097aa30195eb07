// Curve: a protocol's output - named columns with SI units, plus named scalar results.
// Shared by experiments/ (which fills it), fit/ (which compares it with data) and data/ (which
// writes it as CSV with the units in the header).
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

#include "contactcal/contact/error.h"

namespace contactcal {

struct Quantity {
  std::string name;
  double value = 0.0;
  std::string unit;  // SI, "1" for dimensionless
  std::string description;
};

struct Column {
  std::string name;
  std::string unit;  // SI, "1" for dimensionless
  std::vector<double> values;
};

struct Curve {
  std::string protocol;
  std::vector<Column> columns;
  std::vector<Quantity> results;    // e.g. maximum overlap, restitution
  std::vector<std::string> notes;   // warnings and the protocol's scaling, for the file header

  std::size_t add_column(std::string name, std::string unit) {
    columns.push_back({std::move(name), std::move(unit), {}});
    return columns.size() - 1;
  }
  const Column& column(const std::string& name) const {
    for (const auto& c : columns)
      if (c.name == name) return c;
    throw Error("curve " + protocol + " has no column " + name);
  }
  const Quantity& result(const std::string& name) const {
    for (const auto& q : results)
      if (q.name == name) return q;
    throw Error("curve " + protocol + " has no result " + name);
  }
  std::size_t rows() const { return columns.empty() ? 0 : columns.front().values.size(); }
};

}  // namespace contactcal
