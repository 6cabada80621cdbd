// A latched wake-up counter shared by all readers of one participant.
//
// Readers' data-available callbacks (on DDS receive threads) call Notify() once per sample;
// WaitForData() calls Wait(). Every sample that arrives after a Wait() returned counts for the
// next one, so data that arrives while nobody waits is never missed: the next Wait() returns at
// once. A waiter that knows how many samples it needs asks for that many: the receive thread
// wakes it only when they are in (one wake-up instead of one per sample), and only then pays the
// condition variable's futex call. A condition variable (not a poll loop) keeps wake-ups in the
// microsecond range. Both vendors call the data-available listener once per sample (Cyclone with
// reset_on_invoke; Fast DDS per new change: WakeupTest.WaitForSamplesWakesWhenTheLastIsIn checks
// it on both); a vendor that called it once for several would make a waiter for n wake at its
// timeout instead, late but with nothing lost.
#pragma once

#include <chrono>
#include <condition_variable>
#include <mutex>

namespace fdir::transport::internal {

class WakeSignal {
 public:
  // One sample arrived.
  void Notify() {
    bool wake;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      ++arrived_;
      wake = arrived_ == needed_;  // exactly once per wait: later samples find the waiter awake
    }
    if (wake) cv_.notify_all();
  }

  // Ends a pending or the next Wait() at once (a signal handler's thread, shutdown).
  void Wake() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      woken_ = true;
    }
    cv_.notify_all();
  }

  // True when `samples` (>= 1) samples arrived since the previous Wait() returned, or Wake() was
  // called, within `timeout`; false on timeout (fewer arrived). Either way the count starts again
  // from 0: the caller takes what is there and asks again.
  bool Wait(std::chrono::nanoseconds timeout, long samples = 1) {
    std::unique_lock<std::mutex> lock(mutex_);
    needed_ = samples < 1 ? 1 : samples;
    auto done = [this] { return woken_ || arrived_ >= needed_; };
    bool got = true;
    // now() + a huge timeout would overflow: treat "very long" as forever.
    if (timeout >= std::chrono::hours(24 * 365)) {
      cv_.wait(lock, done);
    } else {
      got = cv_.wait_for(lock, timeout, done);
    }
    needed_ = kNobodyWaits;
    arrived_ = 0;
    woken_ = false;
    return got;
  }

 private:
  static constexpr long kNobodyWaits = -1;  // Notify never wakes anyone (arrived_ >= 1)
  std::mutex mutex_;
  std::condition_variable cv_;
  long arrived_ = 0;            // samples since the last Wait() returned
  long needed_ = kNobodyWaits;  // what the pending Wait() needs
  bool woken_ = false;
};

}  // namespace fdir::transport::internal
