#include "contactcal/data/parameter_file.h"

#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <vector>

#include "contactcal/data/json_document.h"
#include "contactcal/data/units.h"

namespace contactcal {

namespace {

using nlohmann::json;

std::string type_name(const json& value) { return value.type_name(); }

// A number, or {"value": v, "stderr": s}.
double read_number(const json& value, const std::string& where, double* stderr_out) {
  if (value.is_number()) return value.get<double>();
  if (value.is_object() && value.contains("value") && value["value"].is_number()) {
    for (const auto& [key, unused] : value.items())
      if (key != "value" && key != "stderr" && key != "unit")
        throw InputError(where + ": unexpected key \"" + key +
                         "\"; a fitted value is {\"value\": v, \"stderr\": s}");
    if (value.contains("stderr")) {
      if (!value["stderr"].is_number())
        throw InputError(where + ".stderr: expected a number, found " + type_name(value["stderr"]));
      const double error = value["stderr"].get<double>();
      if (!(error >= 0.0))
        throw InputError(where + ".stderr: expected a standard error >= 0, found " +
                         detail::format_number(error));
      if (stderr_out) *stderr_out = error;
    }
    return value["value"].get<double>();
  }
  throw InputError(where + ": expected a number in SI units (or {\"value\": v, \"stderr\": s}), found " +
                   type_name(value) + " " + value.dump());
}

std::map<std::string, double> read_numbers(const json& object, const std::string& where,
                                           const std::vector<std::string>& allowed) {
  if (!object.is_object())
    throw InputError(where + ": expected an object, found " + type_name(object));
  std::map<std::string, double> out;
  for (const auto& [key, value] : object.items()) {
    if (std::find(allowed.begin(), allowed.end(), key) == allowed.end()) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      throw InputError(where + ": unknown key \"" + key + "\"; expected one of " + list);
    }
    out[key] = read_number(value, where + "." + key, nullptr);
  }
  return out;
}

const std::vector<std::string> kParticleKeys{"radius", "density", "youngs_modulus",
                                             "poisson_ratio"};
const std::vector<std::string> kSurfaceKeys{"youngs_modulus", "poisson_ratio"};
// The SI unit of each of those keys (for an override given with a unit).
std::string_view material_key_unit(std::string_view key) {
  if (key == "radius") return "m";
  if (key == "density") return "kg/m^3";
  if (key == "youngs_modulus") return "Pa";
  return "1";  // poisson_ratio
}

bool is_slot(const std::string& key) {
  for (auto slot : kSlotNames)
    if (slot == key) return true;
  return false;
}

std::string known_top_level() {
  std::string list = "particle, surface";
  for (auto slot : kSlotNames) list += ", " + std::string(slot);
  return list;
}

}  // namespace

// Line and column (1-based) of a byte offset, for parse errors.
std::string text_position(const std::string& text, std::size_t byte) {
  std::size_t line = 1, column = 1;
  for (std::size_t i = 0; i < byte && i < text.size(); ++i) {
    if (text[i] == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
  }
  return "line " + std::to_string(line) + ", column " + std::to_string(column);
}


nlohmann::json parse_json_document(const std::string& text, const std::string& source) {
  // A key given twice in one object: JSON readers keep one of the values (nlohmann the last), so
  // {"stiffness": 10, "stiffness": 20} would run with 20 without a word.
  struct Open {
    bool is_object = false;
    std::string name, key;  // the object's own name; its last key
    std::set<std::string> keys;
  };
  std::vector<Open> open_values;
  const auto name_of_next = [&] {
    if (open_values.empty()) return std::string();
    return open_values.back().is_object ? open_values.back().key : open_values.back().name + "[]";
  };
  const json::parser_callback_t refuse_repeated_keys = [&](int, json::parse_event_t event,
                                                           json& parsed) {
    switch (event) {
      case json::parse_event_t::object_start:
      case json::parse_event_t::array_start:
        open_values.push_back({event == json::parse_event_t::object_start, name_of_next(), {}, {}});
        break;
      case json::parse_event_t::object_end:
      case json::parse_event_t::array_end:
        if (!open_values.empty()) open_values.pop_back();
        break;
      case json::parse_event_t::key: {
        Open& object = open_values.back();
        object.key = parsed.get<std::string>();
        if (!object.keys.insert(object.key).second)
          throw InputError(
              source + ": the key \"" + object.key + "\" appears twice in " +
              (object.name.empty() ? "the top-level object" : "\"" + object.name + "\"") +
              ": expected each key once (a JSON reader keeps only one of the values)");
        break;
      }
      case json::parse_event_t::value:
        break;
    }
    return true;
  };
  try {
    return json::parse(text, refuse_repeated_keys);
  } catch (const json::parse_error& error) {
    std::string message = error.what();
    if (auto p = message.find("syntax error"); p != std::string::npos) message = message.substr(p);
    throw InputError(source + ": " + text_position(text, error.byte > 0 ? error.byte - 1 : 0) +
                     ": not valid JSON: " + message);
  } catch (const json::exception& error) {
    // A number beyond the range of double: nlohmann names the number, not its place.
    std::string message = error.what();
    std::string at = "";
    if (const auto open = message.find("parsing '"); open != std::string::npos) {
      const std::string number = message.substr(open + 9, message.rfind('\'') - open - 9);
      if (const auto place = text.find(number); place != std::string::npos)
        at = text_position(text, place) + ": ";
      message = "a number beyond the range of a double, found " +
                (number.size() > 40 ? number.substr(0, 40) + "..." : number);
    }
    throw InputError(source + ": " + at + "not valid JSON: " + message);
  }
}

ParameterDocument parse_parameter_json(const std::string& text, const std::string& source) {
  const json root = parse_json_document(text, source);
  if (!root.is_object())
    throw InputError(source + ": expected a JSON object with keys " + known_top_level() +
                     ", found " + type_name(root));
  ParameterDocument doc;
  doc.source = source;
  for (const auto& [key, value] : root.items()) {
    const std::string where = source + ": \"" + key + "\"";
    if (key == "particle") {
      doc.particle = read_numbers(value, source + ": particle", kParticleKeys);
    } else if (key == "surface") {
      doc.surface = read_numbers(value, source + ": surface", kSurfaceKeys);
    } else if (is_slot(key)) {
      if (!value.is_object())
        throw InputError(where + ": expected an object {\"model\": NAME, ...}, found " +
                         type_name(value));
      if (!value.contains("model") || !value["model"].is_string())
        throw InputError(where + ": expected a \"model\" name (text), found " +
                         (value.contains("model") ? type_name(value["model"]) : "none"));
      doc.slot_models[key] = value["model"].get<std::string>();
      NamedValues values;
      values.source = source;
      for (const auto& [name, field] : value.items()) {
        if (name == "model") continue;
        if (field.is_string()) {
          values.choices[name] = field.get<std::string>();
        } else {
          double stderr_value = std::numeric_limits<double>::quiet_NaN();
          values.numbers[name] = read_number(field, source + ": " + key + "." + name, &stderr_value);
          if (!std::isnan(stderr_value)) doc.stderrs[key][name] = stderr_value;
        }
      }
      doc.slot_values[key] = values;
    } else if (key.rfind("_", 0) == 0 || key == "description" || key == "provenance") {
      // Comments: "_note", "description", "provenance".
    } else {
      throw InputError(source + ": unknown key \"" + key + "\"; expected one of " +
                       known_top_level() + " (or a comment key starting with _)");
    }
  }
  return doc;
}

ParameterDocument read_parameter_document(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw InputError(path.string() + ": cannot open the parameter file (missing or unreadable)");
  std::ostringstream text;
  text << in.rdbuf();
  return parse_parameter_json(text.str(), path.string());
}

void apply_override(ParameterDocument& doc, const std::string& assignment) {
  const auto equals = assignment.find('=');
  const auto dot = assignment.find('.');
  if (equals == std::string::npos || dot == std::string::npos || dot > equals)
    throw InputError("--set " + assignment + ": expected SLOT.NAME=VALUE, e.g. normal.k1=1200");
  const std::string group = assignment.substr(0, dot);
  const std::string name = assignment.substr(dot + 1, equals - dot - 1);
  const std::string text = assignment.substr(equals + 1);
  const std::string where = "--set " + assignment;
  if (group == "particle" || group == "surface") {
    const auto& allowed = group == "particle" ? kParticleKeys : kSurfaceKeys;
    if (std::find(allowed.begin(), allowed.end(), name) == allowed.end())
      throw InputError(where + ": " + group + " has no \"" + name + "\"");
    // A unit as protocol and bed settings take one (8.5um); a bare number is SI.
    (group == "particle" ? doc.particle : doc.surface)[name] =
        parse_quantity(text, material_key_unit(name), where);
    return;
  }
  if (!is_slot(group))
    throw InputError(where + ": unknown group \"" + group + "\"; expected " + known_top_level());
  auto& values = doc.slot_values[group];
  values.source = doc.source + " with --set " + assignment;
  if (name == "model") {
    if (doc.slot_models[group] != text) values = NamedValues{{}, {}, values.source};
    doc.slot_models[group] = text;
    return;
  }
  if (!doc.slot_models.count(group))
    throw InputError(where + ": slot " + group + " has no model yet; set " + group +
                     ".model=NAME first");
  if (double value = 0.0; parse_double(text, value)) {
    values.numbers[name] = value;
    values.choices.erase(name);
    return;
  }
  // A number parameter given with a unit (5GPa, 1.2kN/m), as protocol settings take one.
  if (const std::string_view unit = number_parameter_unit(group, doc.slot_models[group], name);
      !unit.empty()) {
    values.numbers[name] = parse_quantity(text, unit, where);
    values.choices.erase(name);
    return;
  }
  values.choices[name] = text;
  values.numbers.erase(name);
}

ParameterSet build_parameter_set(const ParameterDocument& doc) {
  ParameterSet set;
  auto get = [](const std::map<std::string, double>& m, const char* key) {
    auto it = m.find(key);
    return it == m.end() ? kRequired : it->second;
  };
  set.particle.radius = get(doc.particle, "radius");
  set.particle.density = get(doc.particle, "density");
  set.particle.material.youngs_modulus = get(doc.particle, "youngs_modulus");
  set.particle.material.poisson_ratio = get(doc.particle, "poisson_ratio");
  set.surface.youngs_modulus = get(doc.surface, "youngs_modulus");
  set.surface.poisson_ratio = get(doc.surface, "poisson_ratio");
  if (!doc.slot_models.count("normal"))
    throw InputError(doc.source + ": no \"normal\" slot; a parameter file needs at least "
                     "{\"normal\": {\"model\": \"linear\" | \"hertz\" | \"luding_plastic\", ...}}");
  for (const auto& [slot, model] : doc.slot_models) {
    NamedValues values = doc.slot_values.count(slot) ? doc.slot_values.at(slot) : NamedValues{};
    if (values.source.empty()) values.source = doc.source;
    set_slot(set.contact, slot, model, values);
  }
  try {
    set.check();
  } catch (const InputError& error) {
    const std::string message = error.what();
    if (message.rfind(doc.source, 0) == 0) throw;
    throw InputError(doc.source + ": " + message);
  }
  return set;
}

ParameterSet read_parameter_file(const std::filesystem::path& path,
                                 const std::vector<std::string>& overrides) {
  ParameterDocument doc = read_parameter_document(path);
  for (const auto& assignment : overrides) apply_override(doc, assignment);
  return build_parameter_set(doc);
}

std::string parameter_set_to_json(const ParameterSet& parameters) {
  json root = json::object();
  auto number_or_null = [](double x) { return std::isnan(x) ? json(nullptr) : json(x); };
  root["particle"] = {{"radius", number_or_null(parameters.particle.radius)},
                      {"density", number_or_null(parameters.particle.density)},
                      {"youngs_modulus", number_or_null(parameters.particle.material.youngs_modulus)},
                      {"poisson_ratio", number_or_null(parameters.particle.material.poisson_ratio)}};
  root["surface"] = {{"youngs_modulus", number_or_null(parameters.surface.youngs_modulus)},
                     {"poisson_ratio", number_or_null(parameters.surface.poisson_ratio)}};
  for (const auto& slot : describe(parameters.contact)) {
    json object = {{"model", slot.model}};
    // Derived parameters that are still unresolved are left out (the reader derives them again).
    for (const auto& [name, value] : slot.numbers)
      if (!std::isnan(value)) object[name] = value;
    for (const auto& [name, value] : slot.choices) object[name] = value;
    root[slot.slot] = object;
  }
  // Drop empty particle/surface entries so the file reads back.
  for (const char* group : {"particle", "surface"})
    for (auto it = root[group].begin(); it != root[group].end();)
      it = it->is_null() ? root[group].erase(it) : std::next(it);
  return root.dump(2) + "\n";
}

}  // namespace contactcal
