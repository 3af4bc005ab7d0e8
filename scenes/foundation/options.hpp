// Declared options: a plain struct's options as rows of a table, each with its name (in files and
// on the command line), unit, limits, meaning and member. Validation, reading from JSON, writing to
// JSON, the command lines built from options and the docs tables all walk the rows, so an option
// and its limits are written in exactly one place (issue 16). The scene parameters
// (scenes/params.cpp), the GA's (planners/ga.cpp) and training's
// (planners/training_options.cpp) are such tables.
#pragma once

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <variant>

#include <nlohmann/json.hpp>

#include "scenes/foundation/json_input.hpp"

namespace multinav::options {

/// What a table row says about its option besides the field itself.
struct OptionInfo {
  std::string_view name;
  std::string_view unit;
  std::string_view doc;
  /// The one planner that reads it (e.g. "orca"); empty: read by all.
  std::string_view planner = {};
};

/// A real-valued option in [lo, hi]; an open end excludes the bound. `hi_name` names another
/// option whose value is the real upper limit (a relation the owner's check tests); `hi` is then
/// the widest value that other option allows.
template <typename S>
struct Real {
  double S::*member;
  double lo;
  double hi;
  bool lo_open = false;
  bool hi_open = false;
  std::string_view hi_name = {};
};

/// An integer option in [lo, hi] (`hi_name` as for Real).
template <typename S>
struct Integer {
  int S::*member;
  int lo;
  int hi;
  std::string_view hi_name = {};
};

/// Any unsigned 64-bit integer (seeds).
template <typename S>
struct Unsigned {
  std::uint64_t S::*member;
};

template <typename S>
struct Flag {
  bool S::*member;
};

/// One of named values; `names` lists every value of the enum with its name.
template <typename S, typename E>
struct Choice {
  E S::*member;
  std::span<const std::pair<E, std::string_view>> names;
};

template <typename S, typename... Enums>
struct Option {
  OptionInfo info;
  std::variant<Real<S>, Integer<S>, Unsigned<S>, Flag<S>, Choice<S, Enums>...> field;
};

// --- text ---

/// A limit as the docs write it: "0.005", "100000", "1e6" (powers of ten from 1e6 on).
inline std::string limit_text(double v) {
  if (v >= 1e6 && v == std::pow(10.0, std::round(std::log10(v)))) {
    return "1e" + std::to_string(static_cast<int>(std::round(std::log10(v))));
  }
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.15g", v);
  std::string s = buf;
  const std::size_t e = s.find('e');
  if (e != std::string::npos) {  // "1e+06" -> "1e6"
    std::string exponent = s.substr(e + 1);
    if (exponent.front() == '+') exponent.erase(0, 1);
    while (exponent.size() > 1 && exponent.front() == '0') exponent.erase(0, 1);
    s = s.substr(0, e + 1) + exponent;
  }
  return s;
}

template <typename S>
std::string allowed_text(const Real<S>& f) {
  const std::string hi = f.hi_name.empty() ? limit_text(f.hi) : std::string(f.hi_name);
  return std::string(f.lo_open ? "(" : "[") + limit_text(f.lo) + ", " + hi +
         (f.hi_open ? ")" : "]");
}
template <typename S>
std::string allowed_text(const Integer<S>& f) {
  const std::string hi = f.hi_name.empty() ? limit_text(f.hi) : std::string(f.hi_name);
  return "[" + limit_text(f.lo) + ", " + hi + "]";
}
template <typename S>
std::string allowed_text(const Unsigned<S>&) {
  return "[0, 2^64 - 1]";
}
template <typename S>
std::string allowed_text(const Flag<S>&) {
  return "true|false";
}
template <typename S, typename E>
std::string allowed_text(const Choice<S, E>& f) {
  std::string out;
  for (const auto& [e, name] : f.names) out += (out.empty() ? "" : "|") + std::string(name);
  return out;
}

/// The allowed values of a row, as the docs and the help show them: "[0.1, 120]", "(0, 10]",
/// "[0, a_max]", "tangent|sampled|scored", "true|false".
template <typename S, typename... Enums>
std::string allowed_text(const Option<S, Enums...>& row) {
  return std::visit([](const auto& f) { return allowed_text(f); }, row.field);
}

template <typename E>
std::string_view choice_name(std::span<const std::pair<E, std::string_view>> names, E value) {
  for (const auto& [e, name] : names) {
    if (e == value) return name;
  }
  return "?";
}

// --- one field ---

template <typename S>
bool in_range(const Real<S>& f, double v) {
  if (!std::isfinite(v)) return false;
  if (f.lo_open ? !(v > f.lo) : !(v >= f.lo)) return false;
  if (f.hi_open ? !(v < f.hi) : !(v <= f.hi)) return false;
  return true;
}

inline std::string out_of_range(const std::string& value, const std::string& allowed) {
  return out_of_range_problem(value, allowed);
}

template <typename S>
std::string set_field(S& s, const Real<S>& f, const nlohmann::json& value) {
  if (!value.is_number()) return "expected a number, got " + json_type_name(value);
  const double v = value.get<double>();
  if (!std::isfinite(v)) return "expected a finite number";
  if (!in_range(f, v)) return out_of_range(number_text(v), allowed_text(f));
  s.*f.member = v;
  return {};
}

template <typename S>
std::string set_field(S& s, const Integer<S>& f, const nlohmann::json& value) {
  if (!value.is_number_integer() && !value.is_number_unsigned()) {
    // An integer beyond 64 bits (10**30) arrives as a float: it is out of range, not fractional.
    if (value.is_number_float() && std::isfinite(value.get<double>()) &&
        std::abs(value.get<double>()) >= 0x1p63) {
      return out_of_range(number_text(value.get<double>()), allowed_text(f));
    }
    return "expected an integer, got " + json_type_name(value);
  }
  if (value.is_number_unsigned()) {
    const auto v = value.get<std::uint64_t>();
    // nlohmann stores every non-negative integer as unsigned, so the lower limit applies here too.
    if (v < static_cast<std::uint64_t>(f.lo) || v > static_cast<std::uint64_t>(f.hi)) {
      return out_of_range(std::to_string(v), allowed_text(f));
    }
    s.*f.member = static_cast<int>(v);
    return {};
  }
  const auto v = value.get<std::int64_t>();
  if (v < f.lo || v > f.hi) return out_of_range(std::to_string(v), allowed_text(f));
  s.*f.member = static_cast<int>(v);
  return {};
}

template <typename S>
std::string set_field(S& s, const Unsigned<S>& f, const nlohmann::json& value) {
  if (!value.is_number_unsigned()) {
    return "expected an unsigned integer, got " +
           (value.is_number_integer() ? std::string("a negative integer") : json_type_name(value));
  }
  s.*f.member = value.get<std::uint64_t>();
  return {};
}

template <typename S>
std::string set_field(S& s, const Flag<S>& f, const nlohmann::json& value) {
  if (!value.is_boolean()) return "expected true or false, got " + json_type_name(value);
  s.*f.member = value.get<bool>();
  return {};
}

template <typename E>
std::string choices_text(std::span<const std::pair<E, std::string_view>> names) {
  std::string out;
  for (const auto& [e, name] : names) out += (out.empty() ? "" : ", ") + std::string(name);
  return out;
}

template <typename S, typename E>
std::string set_field(S& s, const Choice<S, E>& f, const nlohmann::json& value) {
  if (!value.is_string()) {
    return "expected a string (one of " + choices_text(f.names) + "), got " + json_type_name(value);
  }
  const auto& text = value.get_ref<const std::string&>();
  for (const auto& [e, name] : f.names) {
    if (text == name) {
      s.*f.member = e;
      return {};
    }
  }
  return not_one_of_problem(text, choices_text(f.names));
}

/// A number or a flag as it is; a choice by its name (the overload below, the more specialised).
template <typename S, typename Field>
nlohmann::json get_field(const S& s, const Field& f) {
  return s.*f.member;
}
template <typename S, typename E>
nlohmann::json get_field(const S& s, const Choice<S, E>& f) {
  return std::string(choice_name(f.names, s.*f.member));
}

/// Range check of a value already in the struct (which code may have set directly).
template <typename S>
std::string check_field(const S& s, const Real<S>& f) {
  const double v = s.*f.member;
  return in_range(f, v) ? std::string() : out_of_range(number_text(v), allowed_text(f));
}
template <typename S>
std::string check_field(const S& s, const Integer<S>& f) {
  const int v = s.*f.member;
  return v >= f.lo && v <= f.hi ? std::string() : out_of_range(std::to_string(v), allowed_text(f));
}
template <typename S>
std::string check_field(const S&, const Unsigned<S>&) {
  return {};
}
template <typename S>
std::string check_field(const S&, const Flag<S>&) {
  return {};
}
template <typename S, typename E>
std::string check_field(const S& s, const Choice<S, E>& f) {
  return choice_name(f.names, s.*f.member) == "?" ? "invalid enum value" : std::string();
}

// --- a whole table ---

template <typename S, typename... Enums>
const Option<S, Enums...>* find(std::span<const Option<S, Enums...>> rows, std::string_view name) {
  for (const auto& row : rows) {
    if (row.info.name == name) return &row;
  }
  return nullptr;
}

/// Sets one option from a JSON value; on a wrong type or range the message (without the option's
/// name: the caller says where the value came from), on success an empty string. The name must be
/// a row's (see find).
template <typename S, typename... Enums>
std::string apply(const Option<S, Enums...>& row, S& s, const nlohmann::json& value) {
  return std::visit([&](const auto& f) { return set_field(s, f, value); }, row.field);
}

/// The first option out of its limits, as "name: value is out of range: allowed [lo, hi]"; empty
/// when every option is within its own limits (relations between options are the owner's check).
template <typename S, typename... Enums>
std::string check(std::span<const Option<S, Enums...>> rows, const S& s) {
  for (const auto& row : rows) {
    const std::string problem =
        std::visit([&](const auto& f) { return check_field(s, f); }, row.field);
    if (!problem.empty()) return std::string(row.info.name) + ": " + problem;
  }
  return {};
}

template <typename S, typename... Enums>
nlohmann::json value_of(const Option<S, Enums...>& row, const S& s) {
  return std::visit([&](const auto& f) { return get_field(s, f); }, row.field);
}

/// Every option as a JSON object, keyed by name.
template <typename S, typename... Enums>
nlohmann::json to_json(std::span<const Option<S, Enums...>> rows, const S& s) {
  nlohmann::json out = nlohmann::json::object();
  for (const auto& row : rows) out[std::string(row.info.name)] = value_of(row, s);
  return out;
}

/// A command line's text as the JSON value apply() takes: a number for numeric rows (text that is
/// not one stays a string, which apply() then rejects naming the expected type), true/false for
/// flags, the text itself for choices.
template <typename S, typename... Enums>
nlohmann::json from_text(const Option<S, Enums...>& row, const std::string& text) {
  const bool numeric = std::holds_alternative<Real<S>>(row.field) ||
                       std::holds_alternative<Integer<S>>(row.field) ||
                       std::holds_alternative<Unsigned<S>>(row.field);
  if (numeric) {
    const nlohmann::json value = nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false);
    return value.is_number() ? value : nlohmann::json(text);
  }
  if (std::holds_alternative<Flag<S>>(row.field) && (text == "true" || text == "false")) {
    return text == "true";
  }
  return text;
}

/// The value as a command line writes it: 0.5, 120, safe, true.
inline std::string command_text(const nlohmann::json& value) {
  return value.is_string() ? value.get<std::string>() : value.dump();
}

}  // namespace multinav::options
