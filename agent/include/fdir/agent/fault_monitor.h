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

/// The scenario's fault monitor (fdi.mode) for follower `vehicle_id`.
std::unique_ptr<FaultMonitor> MakeFaultMonitor(const scenario::Scenario& scenario, int vehicle_id);

}  // namespace fdir::agent
