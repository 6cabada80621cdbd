// The realtime plant's step deadlines (PlantNode, timing.mode realtime).
//
// Step k's deadline is one wall period after step k - 1's, so a plant that keeps time ticks on the
// grid start + (k + 1) P. But the team always gets at least `min_answer` after step k's measurements
// went out: a plant that falls behind its own schedule (starved of CPU, a slow publish) would
// otherwise integrate the missed steps in a burst, each with a deadline already past, and hold
// every vehicle's command open loop for as long as the plant itself was late (charged to the team
// as deadline misses). With the floor the schedule slips by that much instead; the slip is counted.
#pragma once

#include <algorithm>
#include <chrono>
#include <stdexcept>
#include <string>

namespace fdir::sim_plant {

class RealtimeSchedule {
 public:
  using Clock = std::chrono::steady_clock;

  /// `start`: when step 0 began; `period`: h / warp (> 0); `min_answer`: the least time the team gets
  /// after a step's measurements are out (0 <= min_answer <= period).
  RealtimeSchedule(Clock::time_point start, std::chrono::nanoseconds period, std::chrono::nanoseconds min_answer)
      : deadline_(start), period_(period), min_answer_(min_answer) {
    if (period <= std::chrono::nanoseconds::zero())
      throw std::invalid_argument("RealtimeSchedule: period " + std::to_string(period.count()) + " ns (must be > 0)");
    if (min_answer < std::chrono::nanoseconds::zero() || min_answer > period)
      throw std::invalid_argument("RealtimeSchedule: min_answer " + std::to_string(min_answer.count()) + " ns (0 to the period)");
  }

  /// The deadline of the next step, whose measurements went out at `published`.
  Clock::time_point Next(Clock::time_point published) {
    const Clock::time_point scheduled = deadline_ + period_;
    deadline_ = std::max(scheduled, published + min_answer_);
    if (deadline_ > scheduled) {
      ++slipped_steps_;
      slipped_ += deadline_ - scheduled;
    }
    return deadline_;
  }

  /// Steps whose deadline the plant's own lateness moved, and by how much in all.
  long slipped_steps() const { return slipped_steps_; }
  std::chrono::nanoseconds slipped() const { return slipped_; }

 private:
  Clock::time_point deadline_;
  std::chrono::nanoseconds period_, min_answer_;
  long slipped_steps_ = 0;
  std::chrono::nanoseconds slipped_{0};
};

}  // namespace fdir::sim_plant
