// Self-describing parameters of the contact sub-models.
//
// Every sub-model is a small struct template on the scalar type with a static
// `visit(self, visitor)` that shows each parameter to the visitor together with its
// ParameterInfo (name in files, SI unit, meaning, default, admissible range), and each
// named choice (an enum) with its ChoiceInfo. One table per sub-model serves reading a
// parameter file, validation, the documentation table and the conversion of a double model
// to a ceres::Jet model, so the four can never disagree.
#pragma once

#include <cmath>
#include <limits>
#include <map>
#include <span>
#include <sstream>
#include <string>
#include <string_view>
#include <type_traits>
#include <variant>
#include <vector>

#include "contactcal/contact/error.h"
#include "contactcal/contact/scalar.h"

namespace contactcal {

inline constexpr double kRequired = std::numeric_limits<double>::quiet_NaN();
inline constexpr double kInfinity = std::numeric_limits<double>::infinity();

// Admissible interval of a parameter, with open or closed ends.
struct Range {
  double lower = -kInfinity;
  double upper = kInfinity;
  bool lower_inclusive = false;
  bool upper_inclusive = false;

  bool contains(double x) const {
    if (std::isnan(x)) return false;
    const bool above = lower_inclusive ? x >= lower : x > lower;
    const bool below = upper_inclusive ? x <= upper : x < upper;
    return above && below;
  }
  std::string describe() const;
};

inline constexpr Range kPositive{0.0, kInfinity, false, false};
inline constexpr Range kNonNegative{0.0, kInfinity, true, false};
inline constexpr Range kRestitution{0.0, 1.0, false, true};  // (0, 1]
inline constexpr Range kAnyReal{-kInfinity, kInfinity, false, false};

struct ParameterInfo {
  std::string_view name;         // snake_case, as in parameter files
  std::string_view unit;         // SI unit, "1" for dimensionless
  std::string_view description;  // one line: what it is, with its symbol and source
  double default_value = kRequired;  // kRequired (NaN): must be given unless `derived`
  Range range = kAnyReal;
  // A derived parameter may be left out: the model then computes it (e.g. E* from the materials).
  bool derived = false;
};

struct ChoiceInfo {
  std::string_view name;
  std::string_view description;
  std::span<const std::string_view> options;  // index = enum value
  int default_index = 0;
};

// What a parameter file says about one slot: numbers and named choices, with where they came from.
struct NamedValues {
  std::map<std::string, double> numbers;
  std::map<std::string, std::string> choices;
  std::string source;  // e.g. "params.json, key \"normal\"" for error messages
};

namespace detail {

inline std::string format_number(double x) {
  std::ostringstream out;
  out.precision(6);
  out << x;
  return out.str();
}

inline std::string join(std::span<const std::string_view> items) {
  std::string out;
  for (std::size_t i = 0; i < items.size(); ++i) {
    if (i) out += ", ";
    out += items[i];
  }
  return out;
}

}  // namespace detail

// Sets every parameter of `model` to its default (NaN for required ones).
template <class Model>
void set_defaults(Model& model) {
  Model::visit(model, [](const auto& info, auto& field) {
    using Info = std::decay_t<decltype(info)>;
    if constexpr (std::is_same_v<Info, ParameterInfo>) {
      field = typename Model::Scalar(info.default_value);
    } else {
      field = static_cast<std::decay_t<decltype(field)>>(info.default_index);
    }
  });
}

// Checks every parameter against its range, then the model's own cross-parameter checks.
// `where` names the slot for the message, e.g. "normal".
template <class Model>
void validate(const Model& model, std::string_view where) {
  // "normal.linear.stiffness" names the slot and its model; a settings block whose name is its
  // model's ("bed") is named once: "bed.sinter_time", the key users write.
  const std::string prefix = where == Model::model_name
                                 ? std::string(where) + "."
                                 : std::string(where) + "." + std::string(Model::model_name) + ".";
  Model::visit(model, [&](const auto& info, const auto& field) {
    using Info = std::decay_t<decltype(info)>;
    if constexpr (std::is_same_v<Info, ParameterInfo>) {
      const double x = value_of(field);
      if (std::isnan(x) && info.derived) return;
      if (std::isnan(x))
        throw InputError(prefix + std::string(info.name) + " is required (" + std::string(info.unit) +
                         "): " + std::string(info.description));
      if (!info.range.contains(x))
        throw InputError(prefix + std::string(info.name) + " = " + detail::format_number(x) +
                         (info.unit == "1" ? "" : " " + std::string(info.unit)) +
                         " is out of range: expected " +
                         info.range.describe());
    }
  });
  if constexpr (requires { model.check(where); }) model.check(where);
}

// Builds a Model<double> from the values a file gave for it; refuses unknown names.
template <class Model>
Model configure(const NamedValues& values, std::string_view where) {
  Model model;
  set_defaults(model);
  std::map<std::string, bool> used;
  std::vector<std::string_view> known;
  Model::visit(model, [&](const auto& info, auto& field) {
    using Info = std::decay_t<decltype(info)>;
    known.push_back(info.name);
    const std::string key(info.name);
    if constexpr (std::is_same_v<Info, ParameterInfo>) {
      if (auto it = values.numbers.find(key); it != values.numbers.end()) {
        field = it->second;
        used[key] = true;
      }
      if (values.choices.count(key))
        throw InputError(values.source + ": " + std::string(where) + "." + key +
                         " must be a number in " + std::string(info.unit) + ", found text \"" +
                         values.choices.at(key) + "\"");
    } else {
      if (auto it = values.choices.find(key); it != values.choices.end()) {
        bool found = false;
        for (std::size_t i = 0; i < info.options.size(); ++i)
          if (info.options[i] == it->second) {
            field = static_cast<std::decay_t<decltype(field)>>(i);
            found = true;
          }
        if (!found)
          throw InputError(values.source + ": " + std::string(where) + "." + key +
                           " must be one of " + detail::join(info.options) + ", found \"" +
                           it->second + "\"");
        used[key] = true;
      }
      if (values.numbers.count(key))
        throw InputError(values.source + ": " + std::string(where) + "." + key +
                         " must be one of " + detail::join(info.options) + ", found a number");
    }
  });
  auto check_known = [&](const std::string& key) {
    if (!used.count(key))
      throw InputError(values.source + ": " + std::string(where) + " model \"" +
                       std::string(Model::model_name) + "\" has no parameter \"" + key +
                       "\"; it has: " + detail::join(known));
  };
  for (const auto& [key, unused] : values.numbers) check_known(key);
  for (const auto& [key, unused] : values.choices) check_known(key);
  try {
    validate(model, where);
  } catch (const InputError& error) {
    throw InputError(values.source + ": " + error.what());
  }
  return model;
}

// Copies a model to another scalar type (double -> ceres::Jet for fits, and back).
template <class To, class Model>
typename Model::template Rebind<To> cast_model(const Model& source) {
  std::vector<double> numbers;
  std::vector<int> choices;
  Model::visit(source, [&](const auto& info, const auto& field) {
    if constexpr (std::is_same_v<std::decay_t<decltype(info)>, ParameterInfo>)
      numbers.push_back(value_of(field));
    else
      choices.push_back(static_cast<int>(field));
  });
  using Target = typename Model::template Rebind<To>;
  Target target;
  std::size_t n = 0, c = 0;
  Target::visit(target, [&](const auto& info, auto& field) {
    if constexpr (std::is_same_v<std::decay_t<decltype(info)>, ParameterInfo>)
      field = To(numbers[n++]);
    else
      field = static_cast<std::decay_t<decltype(field)>>(choices[c++]);
  });
  return target;
}

// Sub-model of a slot variant, chosen by its name in a parameter file.
template <class Variant, std::size_t I = 0>
Variant make_by_name(std::string_view name, const NamedValues& values, std::string_view slot) {
  if constexpr (I < std::variant_size_v<Variant>) {
    using Alternative = std::variant_alternative_t<I, Variant>;
    if (Alternative::model_name == name) return Variant(configure<Alternative>(values, slot));
    return make_by_name<Variant, I + 1>(name, values, slot);
  } else {
    std::vector<std::string_view> names;
    [&]<std::size_t... J>(std::index_sequence<J...>) {
      (names.push_back(std::variant_alternative_t<J, Variant>::model_name), ...);
    }(std::make_index_sequence<std::variant_size_v<Variant>>());
    throw InputError(values.source + ": " + std::string(slot) + " model must be one of " +
                     detail::join(names) + ", found \"" + std::string(name) + "\"");
  }
}

// The SI unit of the number parameter `parameter` of the alternative of Variant named `name`;
// empty when there is no such alternative or number parameter (a choice, a typo).
template <class Variant, std::size_t I = 0>
std::string_view number_unit_by_name(std::string_view name, std::string_view parameter) {
  if constexpr (I < std::variant_size_v<Variant>) {
    using Alternative = std::variant_alternative_t<I, Variant>;
    if (Alternative::model_name != name)
      return number_unit_by_name<Variant, I + 1>(name, parameter);
    std::string_view unit;
    Alternative model;
    Alternative::visit(model, [&](const auto& info, const auto&) {
      if constexpr (std::is_same_v<std::decay_t<decltype(info)>, ParameterInfo>)
        if (info.name == parameter) unit = info.unit;
    });
    return unit;
  } else {
    return {};
  }
}

template <class Variant>
std::string_view model_name_of(const Variant& slot) {
  return std::visit([](const auto& model) { return std::decay_t<decltype(model)>::model_name; },
                    slot);
}

}  // namespace contactcal
