// How every process but the plant notices a dead plant by itself (issue 12, item 2): the plant's
// RunStatus comes at least every 100 ms from start-up to its end marker (a heartbeat thread of
// sim_plant republishes it while a step blocks), so a plant unheard for kPlantSilence is gone.
// DDS liveliness would take the vendors' lease (seconds) to say so.
#pragma once

#include <algorithm>
#include <chrono>

namespace fdir::runtime {

/// 7 heartbeats missed; with the callers' polls (<= 100 ms) a dead plant is noticed within 1 s.
inline constexpr std::chrono::milliseconds kPlantSilence{700};

class PlantWatch {
 public:
  using Clock = std::chrono::steady_clock;
  /// A RunStatus of the run arrived.
  void Heard() {
    heard_ = true;
    last_ = Clock::now();
  }
  /// True once the plant has been heard and then not for kPlantSilence while this process looked:
  /// a gap between two calls longer than half of it (this process was stopped, or busy) restarts
  /// the window, since samples sent meanwhile may still be on their way in.
  bool Lost() {
    const auto now = Clock::now();
    if (now - checked_ > kPlantSilence / 2) last_ = std::max(last_, now);
    checked_ = now;
    return heard_ && now - last_ > kPlantSilence;
  }
  double silent_seconds() const { return std::chrono::duration<double>(Clock::now() - last_).count(); }

 private:
  bool heard_ = false;
  Clock::time_point last_{};
  Clock::time_point checked_{};
};

}  // namespace fdir::runtime
