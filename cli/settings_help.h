// A table of a settings or parameter struct (name, unit, default, meaning), for --help and docs.
#pragma once

#include <sstream>
#include <string>

#include "contactcal/contact/parameters.h"

namespace contactcal::cli {

template <class Model>
std::string settings_table(const std::string& prefix) {
  std::ostringstream out;
  Model model;
  set_defaults(model);
  Model::visit(model, [&](const auto& info, const auto&) {
    using Info = std::decay_t<decltype(info)>;
    out << "  " << prefix << info.name;
    if constexpr (std::is_same_v<Info, ParameterInfo>) {
      out << " [" << info.unit << "]";
      if (std::isnan(info.default_value))
        out << (info.derived ? " (derived)" : " (required)");
      else
        out << " = " << detail::format_number(info.default_value);
      out << "  " << info.description << ", " << info.range.describe() << "\n";
    } else {
      out << " = " << info.options[static_cast<std::size_t>(info.default_index)] << "  "
          << info.description << " {" << detail::join(info.options) << "}\n";
    }
  });
  return out.str();
}

}  // namespace contactcal::cli
