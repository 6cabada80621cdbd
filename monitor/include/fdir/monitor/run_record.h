// Everything the monitor heard during a run, indexed by vehicle and step, and
// the figures of the results contract computed from it (no I/O here).
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "fdir/scenario/scenario.h"
#include "fdir/transport/messages.h"

namespace fdir::monitor {

struct StepRecord {
  bool has_truth = false, has_telemetry = false;
  transport::PlantTruth truth;
  transport::Telemetry telemetry;
};

class RunRecord {
 public:
  explicit RunRecord(const scenario::Scenario& scenario);

  void Add(const transport::PlantTruth& truth);
  void Add(const transport::Telemetry& telemetry);
  /// Keeps a report whose modes and event are known codes; @throws runtime::WireError naming the
  /// unknown code otherwise (nothing is kept).
  void Add(const transport::FdirStatus& fdir);
  const std::vector<transport::FdirStatus>& fdir_reports() const { return fdir_reports_; }
  /// Fault commands and the plant's answers (faults injected over the topic).
  void Add(const transport::FaultCommand& command) { fault_commands_[command.request_id] = command; }
  void Add(const transport::FaultAck& ack) { fault_acks_.push_back(ack); }
  /// The plant's fault log (every fault it applied, with its step): the trajectory's per-actuator fault state.
  void Add(const transport::FaultApplied& applied) { applied_faults_.push_back(applied); }
  const std::vector<transport::FaultApplied>& applied_faults() const { return applied_faults_; }
  /// Graphs in force (graph_switcher): the schedule before the run, operator switches during it.
  /// A pending or withdrawn operator switch (step_from < 0) is no switch: only one given its step is kept.
  void Add(const transport::GraphState& graph) {
    if (graph.step_from < 0)
      graph_states_.erase(graph.seq);
    else
      graph_states_[graph.seq] = graph;
  }
  /// Every graph change heard, in the order they act: by step_from, ties by seq (graph_schedule.h).
  std::vector<transport::GraphState> GraphSwitches() const;
  /// The accepted fault commands with the time the plant applies them, in acknowledgement order.
  std::vector<std::pair<transport::FaultCommand, double>> AcceptedFaultCommands() const;
  /// True when every step 0..last of every vehicle has its truth, and its
  /// telemetry unless the vehicle is in `lost_mask` (an agent gone silent).
  bool Complete(long last_step, uint64_t lost_mask) const;

  const scenario::Scenario& scenario() const { return scenario_; }
  long steps_recorded() const;  // number of steps with truth for every vehicle
  const std::vector<StepRecord>& steps(int vehicle) const { return records_.at(vehicle); }
  long ignored_samples() const { return ignored_; }
  /// The latest step of which a truth (telemetry) sample of `vehicle` was recorded; -1 before any.
  /// Each topic has one writer per vehicle and is reliable and in order, so a step below this
  /// that has no sample never gets one (it was dropped while no monitor took it).
  long latest_truth_step(int vehicle) const { return latest_truth_.at(vehicle); }
  long latest_telemetry_step(int vehicle) const { return latest_telemetry_.at(vehicle); }

 private:
  StepRecord* Slot(int vehicle, long step);  // null (and counted) outside the mission

  const scenario::Scenario& scenario_;
  std::map<int, std::vector<StepRecord>> records_;
  std::vector<transport::FdirStatus> fdir_reports_;  // in arrival order
  std::map<int64_t, transport::FaultCommand> fault_commands_;  // by request id
  std::vector<transport::FaultAck> fault_acks_;
  std::map<int32_t, transport::GraphState> graph_states_;  // by seq
  std::vector<transport::FaultApplied> applied_faults_;  // in arrival order
  std::map<int, long> latest_truth_, latest_telemetry_;
  long ignored_ = 0;  // samples for unknown vehicles or steps outside the mission
};

/// Size of the error e_i vehicle `id` reports in its telemetry: its output dimension under
/// ch6_output_regulation (the regulation error), its own state dimension n_i otherwise.
int ErrorSizeOf(const scenario::Scenario& s, int id);
/// The input weight of vehicle `id`'s stage cost: its own R_i under ch6_output_regulation, design.R otherwise.
const Eigen::MatrixXd& InputWeightOf(const scenario::Scenario& s, int id);

/// Per-vehicle figures of the results contract.
struct TeamFigures {
  std::map<int, double> J_per_vehicle;  // followers: 1/2 int (e'Qe + u_fb'R_i u_fb) dt, trapezoid, e of ErrorSizeOf
  double J = 0.0;
  double final_consensus_error = 0.0;   // max over live followers of |e_i(T)|
  double final_output_error = 0.0;      // max over live followers of |y_i(T) - y_0(T)| (LF) / - mean y (LL)
};

TeamFigures ComputeFigures(const RunRecord& record, uint64_t lost_mask);

}  // namespace fdir::monitor
