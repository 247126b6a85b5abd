// The block clock: blocks close every T seconds of data time (plot time
// stamps, never wall-clock), at multiples of T, so a replay at any speed
// gives the same estimates (docs/design.md "Data flow").
#pragma once

#include "ssrbias/core/state_stream.hpp"
#include "ssrbias/core/types.hpp"

#include <cmath>
#include <cstdint>

namespace ssrbias {

class BlockClock {
 public:
  explicit BlockClock(double period_s) : T_(period_s) {}

  /// Blocks that a plot at time t closes: the first block's index and how
  /// many (0 when t is inside the current block). A larger jump than
  /// kMaxEmptyBlocks fires only that many and restarts counting at t.
  struct Closing {
    std::int64_t first = 0;  ///< index of the first block to close (it closes at (first + 1)·T)
    std::int64_t count = 0;
  };
  Closing AdvanceTo(TimeS t) {
    const double kd = std::floor(t / T_);
    if (!(std::abs(kd) < kMaxIndex)) return {};  // never an out-of-range float → integer conversion
    const auto k = static_cast<std::int64_t>(kd);
    if (!started_) {
      started_ = true;
      current_ = k;
      return {};
    }
    if (k <= current_) return {};
    const Closing c{current_, std::min(k - current_, kMaxEmptyBlocks)};
    current_ = k;
    return c;
  }
  /// Close time of block `index`.
  [[nodiscard]] TimeS CloseTime(std::int64_t index) const { return static_cast<double>(index + 1) * T_; }
  /// Start of the current block.
  [[nodiscard]] TimeS current_start() const { return static_cast<double>(current_) * T_; }
  [[nodiscard]] double period() const { return T_; }
  [[nodiscard]] bool started() const { return started_; }
  /// The current block closed early (end of data): the next one starts.
  void Step() { ++current_; }
  /// A new epoch (NetworkClock::kJump): the next plot starts counting again.
  void Restart() { started_ = false; }
  /// Checkpoint (state_stream.hpp): the period (a checkpoint of another T
  /// does not fit) and the current block.
  void Save(StateOut* out) const {
    out->Put(T_);
    out->PutInt(started_ ? 1 : 0);
    out->PutInt(current_);
  }
  bool Load(StateIn* in) {
    const double T = in->Get();
    const bool started = in->GetBool();
    const auto current = in->GetInt(-static_cast<std::int64_t>(kMaxIndex), static_cast<std::int64_t>(kMaxIndex));
    if (!in->ok() || T != T_) return false;
    started_ = started;
    current_ = current;
    return true;
  }

 private:
  static constexpr std::int64_t kMaxEmptyBlocks = 10000;  // a larger time jump restarts block counting
  static constexpr double kMaxIndex = 4e15;                // |block index| < 2^52: exact in a double
  double T_;
  bool started_ = false;
  std::int64_t current_ = 0;
};

}  // namespace ssrbias
