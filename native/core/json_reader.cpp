// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/json_reader.h"

#include <fmt/format.h>

#include <cmath>
#include <vector>

#include "core/error.h"

namespace pencilvox {

void fail_at(const std::string& path, const std::string& message) {
  throw InputError(path.empty() ? message : path + ": " + message);
}

namespace {

std::string type_name(const Json& v) {
  if (v.is_null()) return "null";
  if (v.is_boolean()) return "a boolean";
  if (v.is_number()) return "a number";
  if (v.is_string()) return "a string";
  if (v.is_array()) return "an array";
  return "an object";
}

std::string describe(double v) {
  if (std::isnan(v)) return "NaN";
  if (std::isinf(v)) return v > 0 ? "Infinity" : "-Infinity";
  return fmt::format("{}", v);
}

std::string bound_text(const Range& r) {
  const bool has_lo = r.lo > -1e299, has_hi = r.hi < 1e299;
  if (has_lo && has_hi)
    return fmt::format("must be in {}{}, {}{}", r.lo_open ? "(" : "[", r.lo, r.hi, r.hi_open ? ")" : "]");
  if (has_lo) return fmt::format("must be {} {}", r.lo_open ? ">" : ">=", r.lo);
  return fmt::format("must be {} {}", r.hi_open ? "<" : "<=", r.hi);
}

// Finds duplicate keys and non-finite numbers while parsing; nlohmann keeps
// the last duplicate silently and turns 1e999 into infinity.
struct StrictCallback {
  std::vector<std::vector<std::string>>* keys;
  std::string* problem;
  bool operator()(int depth, Json::parse_event_t event, Json& parsed) const {
    (void)depth;
    switch (event) {
      case Json::parse_event_t::object_start: keys->emplace_back(); break;
      case Json::parse_event_t::object_end: if (!keys->empty()) keys->pop_back(); break;
      case Json::parse_event_t::key: {
        const std::string k = parsed.get<std::string>();
        auto& seen = keys->back();
        for (const auto& s : seen)
          if (s == k && problem->empty()) *problem = fmt::format("duplicate key '{}'", k);
        seen.push_back(k);
        break;
      }
      case Json::parse_event_t::value:
        if (parsed.is_number_float() && !std::isfinite(parsed.get<double>()) && problem->empty())
          *problem = "a number is too large to represent (infinite)";
        break;
      default: break;
    }
    return true;
  }
};

}  // namespace

Json parse_json_text(const std::string& text, const std::string& what) {
  std::vector<std::vector<std::string>> keys;
  std::string problem;
  Json j;
  try {
    j = Json::parse(text, StrictCallback{&keys, &problem}, /*allow_exceptions=*/true, /*ignore_comments=*/false);
  } catch (const Json::exception& e) {
    // e.what() is "[json.exception.parse_error.101] parse error at line 1, column 5: ..."
    std::string msg = e.what();
    const auto pos = msg.find("] ");
    if (pos != std::string::npos) msg = msg.substr(pos + 2);
    throw InputError(fmt::format("{}: invalid JSON: {}", what, msg));
  }
  if (!problem.empty()) throw InputError(fmt::format("{}: {}", what, problem));
  return j;
}

double check_number(const Json& v, const std::string& path, Range r) {
  if (!v.is_number()) fail_at(path, fmt::format("must be a number, got {}", type_name(v)));
  const double x = v.get<double>();
  if (!std::isfinite(x)) fail_at(path, fmt::format("must be finite, got {}", describe(x)));
  const bool lo_ok = r.lo_open ? x > r.lo : x >= r.lo;
  const bool hi_ok = r.hi_open ? x < r.hi : x <= r.hi;
  if (!lo_ok || !hi_ok) fail_at(path, fmt::format("{}, got {}", bound_text(r), describe(x)));
  return x;
}

std::int64_t check_integer(const Json& v, const std::string& path, Range r) {
  if (!v.is_number()) fail_at(path, fmt::format("must be an integer, got {}", type_name(v)));
  if (v.is_number_float()) {
    const double x = v.get<double>();
    if (!std::isfinite(x) || x != std::floor(x) || std::fabs(x) > 9.0e15)
      fail_at(path, fmt::format("must be an integer, got {}", describe(x)));
  }
  if (v.is_number_unsigned() && v.get<std::uint64_t>() > static_cast<std::uint64_t>(INT64_MAX))
    fail_at(path, fmt::format("{}, got {}", bound_text(r), v.dump()));
  const std::int64_t x = v.is_number_float() ? static_cast<std::int64_t>(v.get<double>()) : v.get<std::int64_t>();
  const double d = static_cast<double>(x);
  const bool lo_ok = r.lo_open ? d > r.lo : d >= r.lo;
  const bool hi_ok = r.hi_open ? d < r.hi : d <= r.hi;
  if (!lo_ok || !hi_ok) fail_at(path, fmt::format("{}, got {}", bound_text(r), x));
  return x;
}

JsonObjectReader::JsonObjectReader(const Json& value, std::string path) : value_(value), path_(std::move(path)) {
  if (!value_.is_object())
    fail_at(path_.empty() ? "document" : path_, fmt::format("must be an object, got {}", type_name(value_)));
}

std::string JsonObjectReader::field_path(const std::string& key) const {
  return path_.empty() ? key : path_ + "." + key;
}

bool JsonObjectReader::has(const std::string& key) const { return value_.contains(key); }

const Json& JsonObjectReader::raw(const std::string& key) {
  read_.insert(key);
  return value_.at(key);
}

double JsonObjectReader::number(const std::string& key, double fallback, Range range) {
  return optional_number(key, range).value_or(fallback);
}

std::optional<double> JsonObjectReader::optional_number(const std::string& key, Range range) {
  read_.insert(key);
  if (!has(key)) return std::nullopt;
  return check_number(value_.at(key), field_path(key), range);
}

std::int64_t JsonObjectReader::integer(const std::string& key, std::int64_t fallback, Range range) {
  return optional_integer(key, range).value_or(fallback);
}

std::optional<std::int64_t> JsonObjectReader::optional_integer(const std::string& key, Range range) {
  read_.insert(key);
  if (!has(key)) return std::nullopt;
  return check_integer(value_.at(key), field_path(key), range);
}

std::string JsonObjectReader::string(const std::string& key, const std::string& fallback) {
  return optional_string(key).value_or(fallback);
}

std::optional<std::string> JsonObjectReader::optional_string(const std::string& key) {
  read_.insert(key);
  if (!has(key)) return std::nullopt;
  const Json& v = value_.at(key);
  if (!v.is_string()) fail_at(field_path(key), fmt::format("must be a string, got {}", type_name(v)));
  return v.get<std::string>();
}

std::vector<double> JsonObjectReader::numbers(const std::string& key, std::size_t n, Range range) {
  read_.insert(key);
  if (!has(key)) fail_at(path_.empty() ? "document" : path_, fmt::format("missing field '{}'", key));
  const Json& v = value_.at(key);
  const std::string p = field_path(key);
  if (!v.is_array() || v.size() != n)
    fail_at(p, fmt::format("must be an array of {} numbers, got {}", n,
                           v.is_array() ? fmt::format("{} items", v.size()) : type_name(v)));
  std::vector<double> out;
  for (std::size_t i = 0; i < n; ++i) out.push_back(check_number(v[i], fmt::format("{}[{}]", p, i), range));
  return out;
}

void JsonObjectReader::done() const {
  for (auto it = value_.begin(); it != value_.end(); ++it)
    if (!read_.count(it.key())) fail_at(path_.empty() ? "document" : path_, fmt::format("unknown field '{}'", it.key()));
}

}  // namespace pencilvox
