// Reading JSON input files: every reader (scenes, parameters, networks, GA checkpoints, reports)
// goes through these, so one fault has one wording in every file: "<file>: <field>: <problem>",
// e.g. "ck.json: options.seed: missing" or "net.json: constants.c1: 20 is out of range [0.1, 15]".
// Readers name fields in their own way (a JSON path, "robot 7: start"); the problems are shared.
#pragma once

#include <cstdint>
#include <initializer_list>
#include <span>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "scenes/foundation/input_error.hpp"

namespace multinav {

/// "a string", "an integer", "a non-integer number", "an array", ... (for "expected X, got Y").
std::string json_type_name(const nlohmann::json& value);

/// Shortest text that reads back as the same double ("0.5", "1e+300").
std::string number_text(double value);

/// The problem text for a value outside its limits: "<value> is out of range <allowed>", where
/// `allowed` names the limits ("[0.1, 120]", "(0, 1e6]").
std::string out_of_range_problem(std::string_view value, std::string_view allowed);

/// The problem text for a name that is not one of the choices: "\"x\" is not one of a, b".
std::string not_one_of_problem(std::string_view name, std::string_view choices);

/// Reads values of one input file; every failure throws InputError naming the file.
class JsonReader {
 public:
  explicit JsonReader(std::string source) : source_(std::move(source)) {}

  const std::string& source() const { return source_; }

  /// Throws InputError(source, field, problem). An empty field names the whole document.
  [[noreturn]] void fail(const std::string& field, const std::string& problem) const;

  /// Throws "<source>: invalid JSON: NUL byte at offset N" if `text` has one.
  void reject_nul(const std::string& text) const;
  /// Parses `text` strictly (no NUL byte, which would end nlohmann's parse early and let what
  /// follows it through; no number beyond the double range). "<source>: invalid JSON: ...".
  nlohmann::json parse(const std::string& text) const;

  /// Throws "<field>: missing" unless `object` has `key`; `field` is the key's path.
  const nlohmann::json& required(const nlohmann::json& object, std::string_view key,
                                 const std::string& field) const;
  /// The value of `key`, or nullptr.
  static const nlohmann::json* optional(const nlohmann::json& object, std::string_view key);
  /// Throws "<where>: unknown key "k" (allowed keys: a, b)" for a key not in `known`.
  void only_keys(const nlohmann::json& object, std::span<const std::string_view> known,
                 const std::string& where) const;
  void only_keys(const nlohmann::json& object, std::initializer_list<std::string_view> known,
                 const std::string& where) const;
  /// The document's "format" member, which must be `expected`.
  void format(const nlohmann::json& document, std::string_view expected) const;

  const nlohmann::json& object(const nlohmann::json& value, const std::string& field) const;
  const nlohmann::json& array(const nlohmann::json& value, const std::string& field) const;
  std::string string(const nlohmann::json& value, const std::string& field) const;
  bool boolean(const nlohmann::json& value, const std::string& field) const;
  /// A finite number.
  double number(const nlohmann::json& value, const std::string& field) const;
  /// A finite number in [lo, hi].
  double number_in(const nlohmann::json& value, const std::string& field, double lo,
                   double hi) const;
  /// An integer in [lo, hi]; `allowed` names the limits if "[lo, hi]" does not say it best.
  std::int64_t integer_in(const nlohmann::json& value, const std::string& field, std::int64_t lo,
                          std::int64_t hi, std::string_view allowed = {}) const;
  /// An integer in [0, 2^64 - 1].
  std::uint64_t unsigned_integer(const nlohmann::json& value, const std::string& field) const;

 private:
  std::string source_;
};

}  // namespace multinav
