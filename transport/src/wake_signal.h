// A latched wake-up flag shared by all readers of one participant.
//
// Readers' data-available callbacks (on DDS receive threads) call Notify();
// WaitForData() calls Wait(). The flag stays set until a Wait() consumes it, so
// data that arrives while nobody waits is never missed: the next Wait() returns
// at once. A condition variable (not a poll loop) keeps wake-ups in the
// microsecond range.
#pragma once

#include <chrono>
#include <condition_variable>
#include <mutex>

namespace fdir::transport::internal {

class WakeSignal {
 public:
  void Notify() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      pending_ = true;
    }
    cv_.notify_all();
  }

  // True when the flag was (or became) set within `timeout`; clears it.
  bool Wait(std::chrono::nanoseconds timeout) {
    std::unique_lock<std::mutex> lock(mutex_);
    auto is_pending = [this] { return pending_; };
    // now() + a huge timeout would overflow: treat "very long" as forever.
    if (timeout >= std::chrono::hours(24 * 365)) {
      cv_.wait(lock, is_pending);
    } else if (!cv_.wait_for(lock, timeout, is_pending)) {
      return false;
    }
    pending_ = false;
    return true;
  }

 private:
  std::mutex mutex_;
  std::condition_variable cv_;
  bool pending_ = false;
};

}  // namespace fdir::transport::internal
