// How every process but the plant notices a dead plant by itself (issue 12, item 2): the plant's
// RunStatus comes at least every 100 ms from start-up to its end marker (a heartbeat thread of
// sim_plant republishes it while a step blocks), so a plant unheard for timing.plant_timeout
// (default 0.7 s: 7 heartbeats) is gone.
// DDS liveliness would take the vendors' lease (seconds) to say so.
#pragma once

#include <algorithm>
#include <chrono>

namespace fdir::runtime {

class PlantWatch {
 public:
  using Clock = std::chrono::steady_clock;
  /// silence_seconds: timing.plant_timeout. With the callers' polls (<= 100 ms) a dead plant is
  /// noticed within silence + 0.1 s (the default 0.7 s: within 1 s).
  explicit PlantWatch(double silence_seconds)
      : silence_(std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(silence_seconds))) {}
  /// A RunStatus of the run arrived.
  void Heard() {
    heard_ = true;
    last_ = Clock::now();
  }
  /// True once the plant has been heard and then not for the silence while this process looked:
  /// a gap between two calls longer than half of it (this process was stopped, or busy) restarts
  /// the window, since samples sent meanwhile may still be on their way in.
  bool Lost() {
    const auto now = Clock::now();
    if (now - checked_ > silence_ / 2) last_ = std::max(last_, now);
    checked_ = now;
    return heard_ && now - last_ > silence_;
  }
  double silent_seconds() const { return std::chrono::duration<double>(Clock::now() - last_).count(); }

 private:
  Clock::duration silence_;
  bool heard_ = false;
  Clock::time_point last_{};
  Clock::time_point checked_{};
};

}  // namespace fdir::runtime
