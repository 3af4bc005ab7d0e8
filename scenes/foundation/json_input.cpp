#include "scenes/foundation/json_input.hpp"

#include <cmath>

namespace multinav {

InputError::InputError(std::string source, std::string field, std::string problem)
    : std::invalid_argument(source + ": " + (field.empty() ? "" : field + ": ") + problem),
      source_(std::move(source)),
      field_(std::move(field)),
      problem_(std::move(problem)) {}

InputError::InputError(const std::string& message)
    : std::invalid_argument(message), problem_(message) {}

std::string json_type_name(const nlohmann::json& value) {
  if (value.is_number_float()) return "a non-integer number";
  if (value.is_number()) return "an integer";
  if (value.is_string()) return "a string";
  if (value.is_boolean()) return "a boolean";
  if (value.is_null()) return "null";
  if (value.is_array()) return "an array";
  if (value.is_object()) return "an object";
  return value.type_name();
}

std::string number_text(double value) {
  return nlohmann::json(value).dump();
}

std::string out_of_range_problem(std::string_view value, std::string_view allowed) {
  return std::string(value) + " is out of range " + std::string(allowed);
}

std::string not_one_of_problem(std::string_view name, std::string_view choices) {
  return "\"" + std::string(name) + "\" is not one of " + std::string(choices);
}

void JsonReader::fail(const std::string& field, const std::string& problem) const {
  throw InputError(source_, field, problem);
}

void JsonReader::reject_nul(const std::string& text) const {
  // JSON text never contains one (control characters in strings must be escaped).
  if (const std::size_t nul = text.find('\0'); nul != std::string::npos) {
    fail("", "invalid JSON: NUL byte at offset " + std::to_string(nul));
  }
}

nlohmann::json JsonReader::parse(const std::string& text) const {
  reject_nul(text);
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {         // parse_error, or out_of_range for 1e999
    fail("", std::string("invalid JSON: ") + e.what());  // nlohmann names the line and column
  }
}

const nlohmann::json& JsonReader::required(const nlohmann::json& object, std::string_view key,
                                           const std::string& field) const {
  const auto it = object.find(key);
  if (it == object.end()) fail(field, "missing");
  return *it;
}

const nlohmann::json* JsonReader::optional(const nlohmann::json& object, std::string_view key) {
  const auto it = object.find(key);
  return it == object.end() ? nullptr : &*it;
}

void JsonReader::only_keys(const nlohmann::json& object, std::span<const std::string_view> known,
                           const std::string& where) const {
  for (const auto& [key, value] : object.items()) {
    bool is_known = false;
    for (std::string_view k : known) is_known = is_known || key == k;
    if (is_known) continue;
    std::string list;
    for (std::string_view k : known) list += (list.empty() ? "" : ", ") + std::string(k);
    fail(where, "unknown key \"" + key + "\" (allowed keys: " + list + ")");
  }
}

void JsonReader::only_keys(const nlohmann::json& object,
                           std::initializer_list<std::string_view> known,
                           const std::string& where) const {
  only_keys(object, std::span<const std::string_view>(known.begin(), known.size()), where);
}

void JsonReader::format(const nlohmann::json& document, std::string_view expected) const {
  const std::string name = string(required(document, "format", "format"), "format");
  if (name != expected) {
    fail("format", "\"" + name + "\" is not a format this version reads (expected \"" +
                       std::string(expected) + "\")");
  }
}

const nlohmann::json& JsonReader::object(const nlohmann::json& value,
                                         const std::string& field) const {
  if (!value.is_object()) fail(field, "expected an object, got " + json_type_name(value));
  return value;
}

const nlohmann::json& JsonReader::array(const nlohmann::json& value,
                                        const std::string& field) const {
  if (!value.is_array()) fail(field, "expected an array, got " + json_type_name(value));
  return value;
}

std::string JsonReader::string(const nlohmann::json& value, const std::string& field) const {
  if (!value.is_string()) fail(field, "expected a string, got " + json_type_name(value));
  return value.get<std::string>();
}

bool JsonReader::boolean(const nlohmann::json& value, const std::string& field) const {
  if (!value.is_boolean()) fail(field, "expected true or false, got " + json_type_name(value));
  return value.get<bool>();
}

double JsonReader::number(const nlohmann::json& value, const std::string& field) const {
  if (!value.is_number()) fail(field, "expected a number, got " + json_type_name(value));
  const double x = value.get<double>();
  // JSON has no NaN or infinity and the parser rejects overflowing literals; a second line of
  // defence should a parser ever map them to infinity.
  if (!std::isfinite(x)) fail(field, "expected a finite number");
  return x;
}

double JsonReader::number_in(const nlohmann::json& value, const std::string& field, double lo,
                             double hi) const {
  const double x = number(value, field);
  if (!(x >= lo && x <= hi)) {
    fail(field, out_of_range_problem(number_text(x),
                                     "[" + number_text(lo) + ", " + number_text(hi) + "]"));
  }
  return x;
}

std::int64_t JsonReader::integer_in(const nlohmann::json& value, const std::string& field,
                                    std::int64_t lo, std::int64_t hi,
                                    std::string_view allowed) const {
  if (!value.is_number_integer()) {
    fail(field, "expected an integer, got " + json_type_name(value));
  }
  // An unsigned value above INT64_MAX would wrap in get<int64_t>.
  bool in_range = false;
  if (value.is_number_unsigned()) {
    const std::uint64_t x = value.get<std::uint64_t>();
    in_range = hi >= 0 && x <= static_cast<std::uint64_t>(hi) && static_cast<std::int64_t>(x) >= lo;
  } else {
    const std::int64_t x = value.get<std::int64_t>();
    in_range = x >= lo && x <= hi;
  }
  if (!in_range) {
    const std::string limits = "[" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
    fail(field, out_of_range_problem(value.dump(), allowed.empty() ? limits : allowed));
  }
  return value.get<std::int64_t>();
}

std::uint64_t JsonReader::unsigned_integer(const nlohmann::json& value,
                                           const std::string& field) const {
  if (!value.is_number_unsigned()) {
    fail(field, "expected an integer in [0, 2^64 - 1], got " +
                    (value.is_number_integer() ? value.dump() : json_type_name(value)));
  }
  return value.get<std::uint64_t>();
}

}  // namespace multinav
