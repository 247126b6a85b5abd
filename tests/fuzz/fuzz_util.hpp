// Shared by the libFuzzer harnesses of tests/fuzz: the property check that
// makes libFuzzer report a violated invariant, and a reader that turns the
// fuzzer's bytes into values (run out of bytes: zeros).
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <string_view>

namespace ssrbias::fuzz {

/// A violated property is a finding: say which, then abort() (libFuzzer and
/// the corpus replay both report the input).
inline void Require(bool ok, const char* what) {
  if (ok) return;
  std::fprintf(stderr, "fuzz property violated: %s\n", what);
  std::abort();
}

class Bytes {
 public:
  Bytes(const std::uint8_t* data, std::size_t size) : p_(data), end_(data + size) {}
  [[nodiscard]] bool empty() const { return p_ == end_; }
  [[nodiscard]] std::size_t left() const { return static_cast<std::size_t>(end_ - p_); }

  std::uint8_t U8() { return p_ < end_ ? *p_++ : 0; }
  std::uint16_t U16() { return static_cast<std::uint16_t>(U8() | (U8() << 8)); }
  std::int16_t I16() { return static_cast<std::int16_t>(U16()); }
  std::int8_t I8() { return static_cast<std::int8_t>(U8()); }
  /// Eight raw bytes as a double: any bit pattern (NaN payloads, subnormals).
  double Raw() {
    std::uint64_t bits = 0;
    for (int i = 0; i < 8; ++i) bits |= static_cast<std::uint64_t>(U8()) << (8 * i);
    double v;
    std::memcpy(&v, &bits, sizeof v);
    return v;
  }
  /// One of the values that break arithmetic.
  double Special() {
    constexpr double kSpecial[] = {
        std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
        -std::numeric_limits<double>::infinity(), std::numeric_limits<double>::max(),
        -std::numeric_limits<double>::max(),      std::numeric_limits<double>::denorm_min(),
        -0.0,                                     0.0,
        1e18,                                     -1e18,
        9.3e18,                                   86400.0,
        86399.999999,                             1e-300,
        4.5e15,                                   -1.0};
    return kSpecial[U8() % (sizeof kSpecial / sizeof kSpecial[0])];
  }
  /// The rest as a string.
  std::string_view Rest() {
    const std::string_view s(reinterpret_cast<const char*>(p_), left());
    p_ = end_;
    return s;
  }

 private:
  const std::uint8_t* p_;
  const std::uint8_t* end_;
};

}  // namespace ssrbias::fuzz
