#include "ssrbias/io/text.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <system_error>

namespace ssrbias::io {
namespace {

// For a syntactically valid decimal number that from_chars found out of
// range: true when its magnitude is huge (overflow), false when tiny.
bool DecimalExponentIsPositive(std::string_view text) {
  std::size_t i = 0;
  if (i < text.size() && (text[i] == '-' || text[i] == '+')) ++i;
  long long magnitude = 0;  // decimal exponent of the leading digit
  bool seen_nonzero = false;
  long long int_digits = 0;
  for (; i < text.size() && text[i] >= '0' && text[i] <= '9'; ++i) {
    if (text[i] != '0') seen_nonzero = true;
    if (seen_nonzero) ++int_digits;
  }
  if (seen_nonzero) {
    magnitude = int_digits - 1;
  } else {
    if (i < text.size() && text[i] == '.') ++i;
    long long zeros = 0;
    for (; i < text.size() && text[i] == '0'; ++i) ++zeros;
    magnitude = -(zeros + 1);
  }
  const std::size_t e = text.find_first_of("eE");
  if (e != std::string_view::npos) {
    long long exponent = 0;
    std::string_view digits = text.substr(e + 1);
    const bool negative = !digits.empty() && digits.front() == '-';
    if (!digits.empty() && (digits.front() == '-' || digits.front() == '+')) digits.remove_prefix(1);
    for (const char c : digits) {
      if (c < '0' || c > '9') break;
      if (exponent < 1000000000) exponent = exponent * 10 + (c - '0');
    }
    magnitude += negative ? -exponent : exponent;
  }
  return magnitude > 0;
}

}  // namespace

NumberParse ParseDouble(std::string_view text, double* value) {
  if (!text.empty() && text.front() == '+') {
    text.remove_prefix(1);
    // from_chars would take a sign after the one we strip ("+-1"): refuse.
    if (!text.empty() && (text.front() == '+' || text.front() == '-')) return NumberParse::kNotANumber;
  }
  if (text.empty()) return NumberParse::kNotANumber;
  const char* first = text.data();
  const char* last = first + text.size();
  double v = 0.0;
  const auto [ptr, ec] = std::from_chars(first, last, v, std::chars_format::general);
  if (ptr != last) return NumberParse::kNotANumber;
  if (ec == std::errc::result_out_of_range) {
    // from_chars leaves v untouched on overflow and underflow. Overflow is an
    // infinite value; underflow (|x| < 1e-308) a finite one close to zero.
    *value = DecimalExponentIsPositive(text) ? (text.front() == '-' ? -HUGE_VAL : HUGE_VAL) : 0.0;
    return std::isfinite(*value) ? NumberParse::kOk : NumberParse::kNotFinite;
  }
  if (ec != std::errc()) return NumberParse::kNotANumber;
  *value = v;
  return std::isfinite(v) ? NumberParse::kOk : NumberParse::kNotFinite;
}

bool ParseInt64(std::string_view text, std::int64_t* value) {
  if (!text.empty() && text.front() == '+') {
    text.remove_prefix(1);
    if (!text.empty() && (text.front() == '+' || text.front() == '-')) return false;
  }
  if (text.empty()) return false;
  const char* first = text.data();
  const char* last = first + text.size();
  std::int64_t v = 0;
  const auto [ptr, ec] = std::from_chars(first, last, v, 10);
  if (ec != std::errc() || ptr != last) return false;
  *value = v;
  return true;
}

bool IsHexDigits(std::string_view text, std::size_t digits) {
  if (text.size() != digits) return false;
  for (const char c : text) {
    const bool hex = (c >= '0' && c <= '9') || (c >= 'a' && c <= 'f') || (c >= 'A' && c <= 'F');
    if (!hex) return false;
  }
  return true;
}

bool ParseModeSAddress(std::string_view text, std::uint32_t* address) {
  if (!IsHexDigits(text, 6)) return false;
  std::uint32_t v = 0;
  for (const char c : text) v = v * 16 + static_cast<std::uint32_t>(c <= '9' ? c - '0' : (c | 0x20) - 'a' + 10);
  *address = v;
  return true;
}

bool ParseMode3ACode(std::string_view text, std::uint16_t* code) {
  if (!IsOctalDigits(text, 4)) return false;
  std::uint16_t v = 0;
  for (const char c : text) v = static_cast<std::uint16_t>(v * 8 + (c - '0'));
  *code = v;
  return true;
}

std::string FormatModeSAddress(std::uint32_t address) {
  char buf[8];
  std::snprintf(buf, sizeof buf, "%06X", static_cast<unsigned>(address & 0xFFFFFFu));
  return buf;
}

std::string FormatMode3ACode(std::uint16_t code) {
  char buf[8];
  std::snprintf(buf, sizeof buf, "%04o", static_cast<unsigned>(code & 07777u));
  return buf;
}

bool IsOctalDigits(std::string_view text, std::size_t digits) {
  if (text.size() != digits) return false;
  for (const char c : text) {
    if (c < '0' || c > '7') return false;
  }
  return true;
}

std::string_view Trim(std::string_view text) {
  std::size_t b = 0;
  std::size_t e = text.size();
  while (b < e && (text[b] == ' ' || text[b] == '\t' || text[b] == '\r')) ++b;
  while (e > b && (text[e - 1] == ' ' || text[e - 1] == '\t' || text[e - 1] == '\r')) --e;
  return text.substr(b, e - b);
}

void AppendDouble(std::string* out, double value) {
  if (std::isnan(value)) {
    out->append("nan");
    return;
  }
  if (std::isinf(value)) {
    out->append(value > 0 ? "inf" : "-inf");
    return;
  }
  char buf[32];
  const auto [ptr, ec] = std::to_chars(buf, buf + sizeof buf, value);
  (void)ec;  // 32 bytes always suffice for the shortest form of a double
  out->append(buf, static_cast<std::size_t>(ptr - buf));
}

void AppendInt(std::string* out, std::int64_t value) {
  char buf[24];
  const auto [ptr, ec] = std::to_chars(buf, buf + sizeof buf, value);
  (void)ec;
  out->append(buf, static_cast<std::size_t>(ptr - buf));
}

std::string FormatDouble(double value) {
  std::string s;
  AppendDouble(&s, value);
  return s;
}

namespace {

void AppendEscaped(std::string* out, std::string_view text, std::size_t max_chars, bool quote) {
  static constexpr char kHex[] = "0123456789abcdef";
  std::size_t n = 0;
  for (const char ch : text) {
    if (n == max_chars) {
      *out += "...";
      return;
    }
    ++n;
    const auto c = static_cast<unsigned char>(ch);
    switch (c) {
      case '\\': *out += "\\\\"; continue;
      case '\n': *out += "\\n"; continue;
      case '\r': *out += "\\r"; continue;
      case '\t': *out += "\\t"; continue;
      case '"':
        if (quote) {
          *out += "\\\"";
          continue;
        }
        break;
      default:
        break;
    }
    if (c < 0x20 || c >= 0x7f) {
      *out += "\\x";
      *out += kHex[c >> 4];
      *out += kHex[c & 0xf];
    } else {
      *out += ch;
    }
  }
}

}  // namespace

std::string EscapeForMessage(std::string_view text, std::size_t max_chars) {
  std::string out;
  AppendEscaped(&out, text, max_chars, false);
  return out;
}

std::string QuoteForMessage(std::string_view text, std::size_t max_chars) {
  std::string out = "\"";
  AppendEscaped(&out, text, max_chars, true);
  out += '"';
  return out;
}

}  // namespace ssrbias::io
