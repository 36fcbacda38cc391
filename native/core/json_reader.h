// SPDX-License-Identifier: GPL-3.0-or-later
/// @file json_reader.h
/// @brief Strict reading of one JSON object: typed fields with defaults and
/// ranges, unknown fields refused, every error naming its JSON path.
#pragma once

#include <nlohmann/json.hpp>

#include <cstdint>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace pencilvox {

using Json = nlohmann::json;

/// A closed or open numeric bound, for messages like "must be > 0, got -3".
struct Range {
  double lo = -1e300, hi = 1e300;
  bool lo_open = false, hi_open = false;
  static Range at_least(double v) { return {v, 1e300, false, false}; }
  static Range above(double v) { return {v, 1e300, true, false}; }
  static Range closed(double a, double b) { return {a, b, false, false}; }
  static Range half_open(double a, double b) { return {a, b, true, false}; }  ///< (a, b]
  static Range any() { return {}; }
};

/// Throws InputError("<path>: <message>").
[[noreturn]] void fail_at(const std::string& path, const std::string& message);

/// Parses JSON text strictly: duplicate keys and non-finite numbers are
/// errors, and the message gives the line and column of a syntax error.
Json parse_json_text(const std::string& text, const std::string& what);

/// Reads the fields of one JSON object. Call done() last: it refuses the
/// fields nobody asked for.
class JsonObjectReader {
 public:
  JsonObjectReader(const Json& value, std::string path);

  const std::string& path() const { return path_; }
  std::string field_path(const std::string& key) const;
  bool has(const std::string& key) const;
  /// The raw value of a field (marks it as read). Requires has(key).
  const Json& raw(const std::string& key);

  double number(const std::string& key, double fallback, Range range);
  std::optional<double> optional_number(const std::string& key, Range range);
  std::int64_t integer(const std::string& key, std::int64_t fallback, Range range);
  std::optional<std::int64_t> optional_integer(const std::string& key, Range range);
  std::string string(const std::string& key, const std::string& fallback);
  std::optional<std::string> optional_string(const std::string& key);
  /// An array of exactly n numbers within the range.
  std::vector<double> numbers(const std::string& key, std::size_t n, Range range);

  void done() const;

 private:
  const Json& value_;
  std::string path_;
  std::set<std::string> read_;
};

/// Checks a number against a range; throws naming the path.
double check_number(const Json& v, const std::string& path, Range range);
std::int64_t check_integer(const Json& v, const std::string& path, Range range);

}  // namespace pencilvox
