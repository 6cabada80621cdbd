// Realtime: the vehicle's estimator FDI on a thread of its own, off the path from measurement to
// command. Under load one FDI call (a change-time search at a detection, or catching up on skipped
// steps) took up to 190 ms of wall time, i.e. 38 steps at warp 10 during which that vehicle's
// command was held; now the control thread only hands the FDI its steps (Post) and takes what it
// found (Take), and never waits for it. What the FDI finds acts on the first command computed
// after it is found (in lockstep the FDI stays in the step, as the thesis' loop has it).
//
// The worker runs at a lower priority than the control thread (nice + kNiceOffset, Linux per-thread
// nice), so on a loaded machine the commands get the CPU first. The dither (Probe) reads the FDI's
// state: it is taken when the FDI is idle, else the last value is kept (the FDI compares the motion
// with the command the plant applied, u_held, so whichever value went out is the one it sees).
#pragma once

#include <chrono>
#include <condition_variable>
#include <deque>
#include <exception>
#include <mutex>
#include <thread>
#include <utility>

#include <Eigen/Dense>

#include "fdir/agent/fault_monitor.h"
#include "fdir/transport/messages.h"

namespace fdir::agent {

class FdiWorker {
 public:
  static constexpr int kNiceOffset = 5;

  /// `monitor` (an estimator: NeedsFaultLog() false, else std::invalid_argument) must outlive the
  /// worker; `n` is the vehicle's state size (the entries of Measurement.x it reads).
  FdiWorker(FaultMonitor& monitor, int n);
  ~FdiWorker();  // stops the thread; steps not yet observed are dropped
  FdiWorker(const FdiWorker&) = delete;
  FdiWorker& operator=(const FdiWorker&) = delete;

  /// Hands the FDI step `m` and the steps the control skipped before it (SkippedMeasurements), in
  /// that order; returns at once.
  void Post(SkippedMeasurements skipped, const transport::Measurement& m);
  /// Everything found since the last call (the outputs of every step observed meanwhile, Append);
  /// rethrows an exception the monitor raised (bad input: the agent stops with it).
  FaultMonitorOutput Take();
  /// The dither for a command at time t (m entries), see above.
  Eigen::VectorXd Probe(double t, int inputs);
  /// Blocks until every posted step is observed or the monitor failed (end of run, tests).
  void Flush();

  /// FDI wall time (every call) and the longest call, for the agent's timing line.
  std::chrono::nanoseconds busy() const;
  std::chrono::nanoseconds longest() const;
  /// Whether the thread's priority was lowered (false: setpriority refused; it then competes as equal).
  bool lowered_priority() const;

 private:
  void Loop();

  FaultMonitor& monitor_;
  const int n_;
  mutable std::mutex mutex_;  // the queue, the results and the figures
  std::condition_variable wake_, idle_;
  std::deque<std::pair<SkippedMeasurements, transport::Measurement>> queue_;
  bool stop_ = false, working_ = false, lowered_ = false;
  FaultMonitorOutput found_;
  std::exception_ptr error_;
  std::chrono::nanoseconds busy_{0}, longest_{0};
  std::mutex monitor_mutex_;  // held while the monitor runs (Observe in the worker, Probe in the caller)
  Eigen::VectorXd last_probe_;
  std::thread thread_;  // last: started once everything above exists
};

}  // namespace fdir::agent
