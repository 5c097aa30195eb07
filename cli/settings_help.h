// A table of a settings or parameter struct (name, unit, default, meaning), for --help and docs.
#pragma once

#include <sstream>
#include <string>

#include <map>
#include <vector>

#include "contactcal/contact/error.h"
#include "contactcal/contact/parameters.h"
#include "contactcal/data/units.h"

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

// Splits --set values into settings (PREFIX.NAME=VALUE, e.g. protocol.NAME=VALUE, a number with an optional unit
// converted to the setting's SI unit, or a choice) and parameter-file overrides.
template <class Config>
NamedValues protocol_settings(const std::vector<std::string>& sets,
                              std::vector<std::string>& parameter_overrides,
                              const std::string& prefix = "protocol.") {
  std::map<std::string, std::string> units;
  Config defaults;
  Config::visit(defaults, [&](const auto& info, const auto&) {
    if constexpr (std::is_same_v<std::decay_t<decltype(info)>, ParameterInfo>)
      units[std::string(info.name)] = std::string(info.unit);
  });
  NamedValues values;
  values.source = "--set";
  for (const auto& assignment : sets) {
    if (assignment.rfind(prefix, 0) != 0) {
      parameter_overrides.push_back(assignment);
      continue;
    }
    const auto equals = assignment.find('=');
    if (equals == std::string::npos)
      throw InputError("--set " + assignment + ": expected " + prefix + "NAME=VALUE");
    const std::string name = assignment.substr(prefix.size(), equals - prefix.size());
    const std::string text = assignment.substr(equals + 1);
    const auto unit = units.find(name);
    if (unit == units.end())
      values.choices[name] = text;  // a choice, or an unknown name configure() reports
    else
      values.numbers[name] = parse_quantity(text, unit->second, "--set " + assignment);
  }
  return values;
}

}  // namespace contactcal::cli
