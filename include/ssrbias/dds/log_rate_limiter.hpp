// Rate limit of Fast DDS's own log messages (one run logged 545,650
// "Permission denied" lines in 18 s). No Fast DDS header: plain strings, so
// the rule is unit-tested without a participant.
//
// Messages are grouped by category and text with every run of digits taken as
// one number ("port 7413" and "port 7415" are the same message). A group
// prints at most one line per period; the line after a quiet period says how
// many of its messages were swallowed. On top of that at most
// `max_lines_per_period` lines of all groups together: many different
// messages cannot flood the journal either.
#pragma once

#include <array>
#include <chrono>
#include <cstdint>
#include <string_view>

namespace ssrbias::dds {

class LogRateLimiter {
 public:
  using Clock = std::chrono::steady_clock;

  explicit LogRateLimiter(double period_s = 10.0, int max_lines_per_period = 20)
      : period_(std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(period_s))),
        max_lines_(max_lines_per_period) {}

  /// Digits-insensitive FNV-1a hash of category and message.
  static std::uint64_t Key(std::string_view category, std::string_view message) {
    std::uint64_t h = 1469598103934665603ULL;
    const auto mix = [&h](unsigned char c) {
      h ^= c;
      h *= 1099511628211ULL;
    };
    for (const char c : category) mix(static_cast<unsigned char>(c));
    mix(0);
    bool in_number = false;
    for (const char c : message) {
      const bool digit = c >= '0' && c <= '9';
      if (digit) {
        if (!in_number) mix('#');
      } else {
        mix(static_cast<unsigned char>(c));
      }
      in_number = digit;
    }
    return h;
  }

  /// true: log this message now; *suppressed = messages of its group
  /// swallowed since its last line. false: swallowed (counted).
  bool Allow(std::string_view category, std::string_view message, Clock::time_point now, std::int64_t* suppressed) {
    const std::uint64_t key = Key(category, message);
    Entry& e = entries_[key % entries_.size()];  // a rare collision shares a slot: over-suppression only
    if (now - window_start_ >= period_) {
      window_start_ = now;
      window_lines_ = 0;
    }
    const bool group_quiet = !e.used || now - e.last >= period_;
    if (!group_quiet || window_lines_ >= max_lines_) {
      ++e.suppressed;
      ++total_suppressed_;
      return false;
    }
    *suppressed = e.suppressed;
    e.suppressed = 0;
    e.last = now;
    e.used = true;
    ++window_lines_;
    return true;
  }

  [[nodiscard]] std::int64_t total_suppressed() const { return total_suppressed_; }

 private:
  struct Entry {
    Clock::time_point last{};
    std::int64_t suppressed = 0;
    bool used = false;
  };
  Clock::duration period_;
  int max_lines_;
  std::array<Entry, 128> entries_{};
  Clock::time_point window_start_{};
  int window_lines_ = 0;
  std::int64_t total_suppressed_ = 0;
};

}  // namespace ssrbias::dds
