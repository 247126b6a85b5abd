// A set of radars of the network as a fixed-width bit set: the pair
// builder's "already paired with" marks (StoredPlot::used) and a delay
// slot's coupled radars (network_filter_bank.hpp). kMaxRadars bounds a
// service's network (NetworkOptions::Validate); raising it costs 8 bytes per
// 64 radars in every kept plot and nothing else on the per-plot path (a
// test or a set touches one word).
#pragma once

#include <array>
#include <bit>
#include <cstdint>

namespace ssrbias {

/// Most radars one service takes (a national network of 100).
inline constexpr int kMaxRadars = 128;

class RadarSet {
 public:
  static constexpr int kWords = (kMaxRadars + 63) / 64;

  [[nodiscard]] bool Has(int r) const { return (w_[r >> 6] >> (r & 63)) & 1u; }
  void Add(int r) { w_[r >> 6] |= std::uint64_t{1} << (r & 63); }
  void Clear() { w_.fill(0); }
  [[nodiscard]] int Count() const {
    int n = 0;
    for (std::uint64_t x : w_) n += std::popcount(x);
    return n;
  }
  /// Count() of this set with r added.
  [[nodiscard]] int CountWith(int r) const { return Count() + (Has(r) ? 0 : 1); }
  /// 64-bit word k (bits 64k … 64k+63): the checkpoint's form (state_stream.hpp).
  [[nodiscard]] std::uint64_t word(int k) const { return w_[k]; }
  void set_word(int k, std::uint64_t v) { w_[k] = v; }
  bool operator==(const RadarSet&) const = default;

 private:
  std::array<std::uint64_t, kWords> w_{};
};

}  // namespace ssrbias
