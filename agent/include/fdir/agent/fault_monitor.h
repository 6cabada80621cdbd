// How an agent learns of its own actuator faults, behind one interface:
//   estimator  its own FDI (fdi::EstimatorFdi) on its measured state and the
//              command the plant held (Measurement.u_held: the one sent, or an older
//              one when it came late); it may add a small probing dither;
//   oracle     the plant's ground-truth fault log, reported after fdi.delay
//              (the thesis' assumption for its tables; runs are labelled so).
// No DDS: the agent hands each step's measurement (and, for the oracle, the
// fault-log records up to that step) in and sends what comes out.
#pragma once

#include <memory>
#include <optional>
#include <vector>

#include <Eigen/Dense>

#include "fdi/estimator_fdi.h"
#include "fdi/fault_report.h"
#include "fdir/scenario/scenario.h"
#include "fdir/transport/messages.h"

namespace fdir::agent {

/// What a fault monitor found at one step.
struct FaultMonitorOutput {
  /// Detections, isolations and clears to broadcast as FDIR status (estimator only), with the
  /// channel states at this step (empty when there is no news).
  std::vector<fdi::FdiEvent> news;
  std::vector<fdi::ChannelStatus> channels;
  /// The faults in force, when that set changed: the law re-designs for them.
  std::optional<fdi::FaultReport> report;
  /// Stretches of the sensor stream the FDI could not use (NaN, samples missing) that ended at this
  /// step (estimator only): nothing was concluded from them, the agent reports them.
  std::vector<fdi::DataGap> gaps;
};

/// Appends the output of a later step to `into` (several steps observed at once, acted on once):
/// news and gaps in order; the later channel states and report, where it has them (a report is
/// the whole set of faults in force, so the later one supersedes the earlier).
void Append(FaultMonitorOutput* into, FaultMonitorOutput&& later);

class FaultMonitor {
 public:
  virtual ~FaultMonitor() = default;
  /// "estimator" | "oracle" (FdirStatus.fdi_mode, summary.json labels).
  virtual const char* mode() const = 0;
  /// True when the monitor needs the plant's fault log (InboxSources::fault_log).
  virtual bool NeedsFaultLog() const = 0;
  /// Step k: the measurement (with the command the plant held over step k - 1 to k), its state `x`
  /// (n), and the fault-log records of this vehicle that the plant published up to step k and the
  /// monitor has not seen yet.
  virtual FaultMonitorOutput Observe(const transport::Measurement& m, const Eigen::VectorXd& x,
                                     const std::vector<transport::FaultApplied>& records) = 0;
  /// The dither to add to step k's command (m entries; zero unless a channel is being probed).
  virtual Eigen::VectorXd Probe(double /*t*/, int inputs) const { return Eigen::VectorXd::Zero(inputs); }
};

/// Realtime: the measurements the control skipped go to the FDI all the same. An agent that falls
/// behind acts on the newest measurement only (a backlog is stale for control), but to the FDI a
/// skipped sample is a data gap, and every gap restarts its windows (detection resumes 5 s after
/// it): under load, gaps every few steps kept an outage undetected for 20-35 s and then
/// misclassified it. Each skipped measurement carries its own state and the command the plant held
/// over its step, so the FDI sees the same stream as in lockstep, only later.
class SkippedMeasurements {
 public:
  /// The control skipped `m` (a newer measurement is waiting).
  void Skip(transport::Measurement m) { skipped_.push_back(std::move(m)); }
  /// The FDI through step `m` (the step just computed; `x` its state, n entries): every skipped
  /// step before it in step order, then `m`, as one output (Append). Skipped steps at or after
  /// `m.step` are dropped (never seen twice, never out of order). Estimator monitors only (no fault
  /// log: NeedsFaultLog() false), else std::invalid_argument.
  FaultMonitorOutput ObserveThrough(FaultMonitor& monitor, const transport::Measurement& m, const Eigen::VectorXd& x);
  size_t size() const { return skipped_.size(); }

 private:
  std::vector<transport::Measurement> skipped_;
};

/// The scenario's fault monitor (fdi.mode) for follower `vehicle_id`.
std::unique_ptr<FaultMonitor> MakeFaultMonitor(const scenario::Scenario& scenario, int vehicle_id);

}  // namespace fdir::agent
