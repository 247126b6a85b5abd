#include "ssrbias/io/text.hpp"

#include <fmt/format.h>  // fmt::detail::dragonbox (spdlog's {fmt})

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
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
  const char* end = ToCharsShortest(buf, value);
  out->append(buf, static_cast<std::size_t>(end - buf));
}

namespace {
constexpr char kDigitPairs[] =
    "00010203040506070809101112131415161718192021222324252627282930313233343536373839"
    "40414243444546474849505152535455565758596061626364656667686970717273747576777879"
    "8081828384858687888990919293949596979899";

// Decimal digits of v > 0.
int DecimalLength(std::uint64_t v) {
  static constexpr std::uint64_t kPow10[20] = {1ull, 10ull, 100ull, 1000ull, 10000ull, 100000ull, 1000000ull,
                                               10000000ull, 100000000ull, 1000000000ull, 10000000000ull,
                                               100000000000ull, 1000000000000ull, 10000000000000ull,
                                               100000000000000ull, 1000000000000000ull, 10000000000000000ull,
                                               100000000000000000ull, 1000000000000000000ull,
                                               10000000000000000000ull};
  const int t = ((64 - __builtin_clzll(v)) * 1233) >> 12;  // ⌊log10 2^bits⌋, at most one short
  return t + (v >= kPow10[t] ? 1 : 0);
}

// The eight decimal digits of u < 10^8 (leading zeros kept) at d, all at
// once in one 64-bit word: two 4-digit halves, four 2-digit quarters, eight
// digits (each division by 100 or 10 a multiply and shift, exact in range).
void PutEightDigits(char* d, std::uint32_t u) {
  std::uint64_t x = (u / 10000) | (static_cast<std::uint64_t>(u % 10000) << 32);
  const std::uint64_t h = ((x * 5243) >> 19) & 0x0000007F0000007Full;  // /100 in each 32-bit half
  x = h | ((x - h * 100) << 16);
  const std::uint64_t t = ((x * 103) >> 10) & 0x000F000F000F000Full;  // /10 in each 16-bit quarter
  x = (t | ((x - t * 10) << 8)) | 0x3030303030303030ull;
  std::memcpy(d, &x, 8);  // little-endian: the leading digit in the first byte
}

// The 24 decimal digits of v < 10^17 (leading zeros kept) at d; returns the
// first of its `n` significant digits.
const char* PutDigits(char* d, std::uint64_t v, int n) {
  const auto lo = static_cast<std::uint32_t>(v % 100000000);
  v /= 100000000;
  PutEightDigits(d + 16, lo);
  PutEightDigits(d + 8, static_cast<std::uint32_t>(v % 100000000));
  PutEightDigits(d, static_cast<std::uint32_t>(v / 100000000));
  return d + 24 - n;
}

// The text of −/+ m·10^e by to_chars's plain rule (libstdc++
// floating_to_chars.cc) at b, 64 bytes of room, built with fixed-size copies;
// returns its length (at most 24).
int LayOut(char* b, bool negative, std::uint64_t m, int e) {
  const int len = DecimalLength(m);
  const bool one = len == 1;
  // Fixed when e is in [−(len + 3), 5] ([−(len + 2), 4] for a single digit).
  const bool fixed = e >= -(len + 3) + (one ? 1 : 0) && e <= 5 - (one ? 1 : 0);
  char buf[48];
  std::memset(buf + 24, '0', 24);  // read by the fixed-size copies, never written out as digits
  const char* d = PutDigits(buf, m, len);
  char* q = b;
  if (negative) *q++ = '-';
  if (!fixed) {  // d.ddde±xx
    q[0] = d[0];
    q[1] = '.';
    std::memcpy(q + 2, d + 1, 16);
    q += one ? 1 : len + 1;
    int x = e + len - 1;
    *q++ = 'e';
    *q++ = x < 0 ? '-' : '+';
    if (x < 0) x = -x;
    if (x >= 100) {
      *q++ = static_cast<char>('0' + x / 100);
      x %= 100;
    }
    std::memcpy(q, kDigitPairs + 2 * x, 2);
    return static_cast<int>(q + 2 - b);
  }
  if (e >= 0) {  // ddd000 (e ≤ 5)
    std::memcpy(q, d, 24);
    std::memset(q + len, '0', 8);
    return static_cast<int>(q + len + e - b);
  }
  if (len <= -e) {  // 0.000ddd (at most 3 zeros)
    q[0] = '0';
    q[1] = '.';
    std::memset(q + 2, '0', 4);
    const int zeros = -e - len;
    std::memcpy(q + 2 + zeros, d, 24);
    return static_cast<int>(q + 2 + zeros + len - b);
  }
  const int whole = len + e;  // ddd.ddd
  std::memcpy(q, d, 24);
  q[whole] = '.';
  std::memcpy(q + whole + 1, d + whole, 24);
  return static_cast<int>(q + len + 1 - b);
}
}  // namespace

char* ToCharsShortest(char* p, double value) {
  if (value == 0.0) return std::to_chars(p, p + 32, value).ptr;
  const auto fd = fmt::detail::dragonbox::to_decimal(value);  // |value| = m·10^e, m without trailing zeros
  const std::uint64_t m = fd.significand;
  const int e = fd.exponent;
  if (e >= 0 && e <= 5) {
    // A whole number, written in fixed notation: m and e zeros when m·10^e is
    // exactly representable (libstdc++'s bound); otherwise to_chars prints its
    // exact digits, as printf.
    const int log2_m = 63 - __builtin_clzll(m);
    if (!(log2_m + (e * 10 + 2) / 3 < 52 - 2)) return std::to_chars(p, p + 32, value).ptr;
  }
  char b[64];
  const int n = LayOut(b, std::signbit(value), m, e);
  std::memcpy(p, b, 32);
  return p + n;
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
