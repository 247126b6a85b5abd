// The key tables' parser of values and their text (config_table.hpp).
#include "config_table.hpp"

#include "ssrbias/io/text.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace ssrbias::io::config_detail {
namespace {

std::size_t EditDistance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = up;
    }
  }
  return row[b.size()];
}

// " (did you mean estimation.block_period_s?)" for a close misspelling.
std::string Suggestion(const std::string& name, const Handlers& handlers, const std::string& prefix) {
  std::string best;
  std::size_t best_distance = 3;  // suggest only close misspellings
  for (const auto& entry : handlers) {
    const std::size_t d = EditDistance(name, entry.first);
    if (d < best_distance) {
      best_distance = d;
      best = entry.first;
    }
  }
  if (best.empty()) return {};
  return " (did you mean " + (prefix.empty() ? best : prefix + "." + best) + "?)";
}

}  // namespace

// Value as written, for messages: scalars verbatim when plain and short,
// else quoted and escaped (a newline or an ESC never reaches the log).
std::string Describe(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Null:
      return "(empty)";
    case YAML::NodeType::Scalar: {
      const std::string& s = node.Scalar();
      if (s.empty()) return "\"\"";
      const bool printable = std::all_of(s.begin(), s.end(), [](char c) {
        return static_cast<unsigned char>(c) >= 0x20 && static_cast<unsigned char>(c) < 0x7f && c != '\\';
      });
      if (printable && s.size() <= 60) return s;
      return QuoteForMessage(s, 60);
    }
    case YAML::NodeType::Sequence:
      return "(a list)";
    case YAML::NodeType::Map:
      return "(a mapping)";
    case YAML::NodeType::Undefined:
      break;
  }
  return "(missing)";
}

// Shortest round-trip text, but whole numbers as integers ("100000", not
// "1e+05"): this is text people read.
std::string Num(double v) {
  if (std::isfinite(v) && v == std::trunc(v) && std::fabs(v) < 1e15) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.0f", v);
    return buf;
  }
  return FormatDouble(v);
}

// Degrees text whose parse (× kDegToRad) gives back exactly `rad`: the plain
// conversion can be one ulp off, which would break the round trip.
std::string DegreesFor(double rad) {
  const double deg = rad * kRadToDeg;
  if (deg * kDegToRad == rad) return Num(deg);
  double up = deg;
  double down = deg;
  for (int i = 0; i < 8; ++i) {
    up = std::nextafter(up, HUGE_VAL);
    if (up * kDegToRad == rad) return Num(up);
    down = std::nextafter(down, -HUGE_VAL);
    if (down * kDegToRad == rad) return Num(down);
  }
  return Num(deg);  // not reachable for a value that came from degrees
}

// YAML double-quoted string.
std::string Quoted(const std::string& s) {
  static constexpr char kHex[] = "0123456789abcdef";
  std::string out = "\"";
  for (const char ch : s) {
    const auto c = static_cast<unsigned char>(ch);
    if (c == '"' || c == '\\') {
      out += '\\';
      out += ch;
    } else if (c < 0x20 || c == 0x7f) {
      out += "\\x";
      out += kHex[c >> 4];
      out += kHex[c & 0xf];
    } else {
      out += ch;  // UTF-8 passes through
    }
  }
  return out + "\"";
}

void Parser::Fail(const std::string& key, const YAML::Node& value, const std::string& rule) const {
  throw ConfigError(file_ + ": " + key + " = " + Describe(value) + ": " + rule);
}

void Parser::FailKey(const std::string& key, const std::string& rule) const {
  throw ConfigError(file_ + ": " + key + ": " + rule);
}

std::set<std::string> Parser::Map(const YAML::Node& node, const std::string& prefix, const Handlers& handlers) const {
  std::set<std::string> seen;
  if (node.IsNull()) return seen;  // "estimation:" with nothing below: all defaults
  if (!node.IsMap()) Fail(prefix, node, "must be a mapping");
  for (auto it = node.begin(); it != node.end(); ++it) {
    if (!it->first.IsScalar()) FailKey(prefix + "." + Describe(it->first), "keys must be plain names");
    const std::string name = it->first.Scalar();
    const std::string shown = EscapeForMessage(name);
    const std::string key = prefix.empty() ? shown : prefix + "." + shown;
    if (!seen.insert(name).second) FailKey(key, "duplicate key");
    const auto h =
        std::find_if(handlers.begin(), handlers.end(), [&](const auto& entry) { return entry.first == name; });
    if (h == handlers.end()) FailKey(key, "unknown key" + Suggestion(name, handlers, prefix));
    h->second(it->second, key);
  }
  return seen;
}

double Parser::Number(const YAML::Node& node, const std::string& key) const {
  if (!node.IsScalar()) Fail(key, node, "must be a number");
  double v = 0.0;
  switch (ParseDouble(Trim(node.Scalar()), &v)) {
    case NumberParse::kOk:
      return v;
    case NumberParse::kNotFinite:
      Fail(key, node, "must be a finite number");
    case NumberParse::kNotANumber:
      break;
  }
  Fail(key, node, "must be a number");
}

double Parser::Real(const YAML::Node& node, const std::string& key, const Range& range) const {
  const double v = Number(node, key);
  if (!range.Contains(v)) Fail(key, node, range.Rule());
  return v;
}

int Parser::Integer(const YAML::Node& node, const std::string& key, const Range& range, bool check_range) const {
  std::int64_t v = 0;
  if (!node.IsScalar() || !ParseInt64(Trim(node.Scalar()), &v)) Fail(key, node, "must be an integer");
  // Beyond an int is beyond every range: refused here even when the range is Validate()'s.
  const bool fits = v >= std::numeric_limits<int>::min() && v <= std::numeric_limits<int>::max();
  if (!fits || (check_range && !range.Contains(static_cast<double>(v)))) Fail(key, node, range.Rule());
  return static_cast<int>(v);
}

bool Parser::Bool(const YAML::Node& node, const std::string& key) const {
  bool v = false;
  if (!node.IsScalar() || !YAML::convert<bool>::decode(node, v)) Fail(key, node, "must be true or false");
  return v;
}

std::string Parser::String(const YAML::Node& node, const std::string& key) const {
  if (!node.IsScalar()) Fail(key, node, "must be a string");
  return node.Scalar();
}

std::string Parser::NonEmptyString(const YAML::Node& node, const std::string& key) const {
  std::string s = String(node, key);
  if (s.empty()) Fail(key, node, "must not be empty");
  return s;
}

// ---- row info -------------------------------------------------------------------------

std::string RangeText(const Range& range) {
  const std::string rule = range.Rule();
  const std::string lead = "must be in ";
  return rule.rfind(lead, 0) == 0 ? rule.substr(lead.size()) : rule;
}

std::string OtherInRange(const Range& range, double current, bool integer) {
  if (!range.lo_open && range.lo != current) return Num(range.lo);
  if (range.hi != current) return Num(range.hi);
  const double mid = 0.5 * (range.lo + range.hi);
  return Num(integer ? std::floor(mid) : mid);
}

std::vector<std::string> OutOfRange(const Range& range, bool integer) {
  std::vector<std::string> out{"[1, 2]", integer ? "2.5" : "x"};
  out.push_back(Num(range.lo_open ? range.lo : range.lo - 1.0));
  out.push_back(Num(range.hi + std::max(1.0, std::fabs(range.hi))));
  return out;
}

KeyInfo NumberInfo(const Range& range, double current, bool integer) {
  return KeyInfo{integer ? "integer" : "number", RangeText(range), OtherInRange(range, current, integer),
                 OutOfRange(range, integer), {}, false};
}

}  // namespace ssrbias::io::config_detail
