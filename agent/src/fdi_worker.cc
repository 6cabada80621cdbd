#include "fdir/agent/fdi_worker.h"

#include <algorithm>
#include <cerrno>
#include <stdexcept>
#include <string>

#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include "fdir/runtime/conversions.h"

namespace fdir::agent {

FdiWorker::FdiWorker(FaultMonitor& monitor, int n) : monitor_(monitor), n_(n) {
  if (monitor.NeedsFaultLog())
    throw std::invalid_argument(std::string("FdiWorker: the ") + monitor.mode() +
                                " monitor needs the plant's fault log with each step; it runs in the step");
  if (n < 1 || n > static_cast<int>(transport::StateArray{}.size()))
    throw std::invalid_argument("FdiWorker: n = " + std::to_string(n) + " (1 to " +
                                std::to_string(transport::StateArray{}.size()) + ")");
  thread_ = std::thread([this] { Loop(); });
}

FdiWorker::~FdiWorker() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  thread_.join();
}

void FdiWorker::Post(SkippedMeasurements skipped, const transport::Measurement& m) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    queue_.emplace_back(std::move(skipped), m);
  }
  wake_.notify_one();
}

FaultMonitorOutput FdiWorker::Take() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (error_) std::rethrow_exception(error_);
  return std::exchange(found_, FaultMonitorOutput{});
}

Eigen::VectorXd FdiWorker::Probe(double t, int inputs) {
  std::unique_lock<std::mutex> lock(monitor_mutex_, std::try_to_lock);
  if (lock.owns_lock()) last_probe_ = monitor_.Probe(t, inputs);
  if (last_probe_.size() != inputs) last_probe_ = Eigen::VectorXd::Zero(inputs);
  return last_probe_;
}

void FdiWorker::Flush() {
  std::unique_lock<std::mutex> lock(mutex_);
  idle_.wait(lock, [&] { return (queue_.empty() && !working_) || error_ || stop_; });
}

std::chrono::nanoseconds FdiWorker::busy() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return busy_;
}

std::chrono::nanoseconds FdiWorker::longest() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return longest_;
}

bool FdiWorker::lowered_priority() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return lowered_;
}

void FdiWorker::Loop() {
  // Linux: nice is per thread (PRIO_PROCESS with a thread id); only this thread is lowered.
  const auto tid = static_cast<id_t>(syscall(SYS_gettid));
  errno = 0;
  const int nice_now = getpriority(PRIO_PROCESS, tid);
  const bool lowered = errno == 0 && setpriority(PRIO_PROCESS, tid, nice_now + kNiceOffset) == 0;
  std::unique_lock<std::mutex> lock(mutex_);
  lowered_ = lowered;
  while (true) {
    wake_.wait(lock, [&] { return stop_ || !queue_.empty(); });
    if (stop_) break;
    auto [skipped, m] = std::move(queue_.front());
    queue_.pop_front();
    working_ = true;
    lock.unlock();
    const auto start = std::chrono::steady_clock::now();
    FaultMonitorOutput out;
    std::exception_ptr error;
    try {
      std::lock_guard<std::mutex> monitor_lock(monitor_mutex_);
      out = skipped.ObserveThrough(monitor_, m, runtime::ToVector(m.x, n_));
    } catch (...) {
      error = std::current_exception();
    }
    const auto took = std::chrono::steady_clock::now() - start;
    lock.lock();
    working_ = false;
    busy_ += took;
    longest_ = std::max<std::chrono::nanoseconds>(longest_, took);
    if (error) {
      error_ = error;
      idle_.notify_all();
      break;  // the monitor is in an unknown state: nothing more is observed
    }
    Append(&found_, std::move(out));
    if (queue_.empty()) idle_.notify_all();
  }
  idle_.notify_all();
}

}  // namespace fdir::agent
