// The auv_agent process of one vehicle (the leader too), over DDS.
//
// Per step k: on its own Measurement(k) the agent publishes its VehicleState(k)
// to the vehicles that listen to it (the leader first computes u_0(k), which
// travels with its state), waits for the states of step k of the vehicles it
// listens to, computes its command and publishes Command(k) to the plant and
// Telemetry(k) to the monitor.
//   lockstep: it waits for every neighbour's step-k state; a neighbour silent
//             for half of timing.lost_timeout, or declared lost by the plant,
//             is dropped from its neighbour set for the rest of the run.
//   realtime: it waits at most half a (warped) control period, then uses the
//             newest state it has of each neighbour.
#pragma once

#include <chrono>
#include <deque>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <vector>

#include "fdi/estimator_fdi.h"
#include "fdi/oracle_fdi.h"
#include "fdir/agent/consensus_controller.h"
#include "fdir/agent/gain_designer.h"
#include "fdir/agent/neighbour_set_tracker.h"
#include "fdir/agent/switched_controller.h"
#include "fdir/scenario/scenario.h"
#include "fdir/transport/participant.h"

namespace fdir::agent {

/// What the agent knows of the graph: whom it listens to and who listens to it.
/// Under a switching topology (topology.graphs) it subscribes to every other
/// vehicle, since any may become an in-neighbour, and takes its current
/// in-neighbours and pinning from the graph_switcher's NeighbourSet each step.
struct NeighbourhoodView {
  int self = 0;
  std::optional<int> leader;        // LF only
  bool pinned = false;              // receives x_0 from the leader
  std::vector<int> in_neighbours;   // followers it receives states from (N_i)
  std::vector<int> sources;         // every vehicle it subscribes to: N_i, plus the leader in LF (for u_0)
  int listeners = 0;                // vehicles subscribed to its state
};
NeighbourhoodView NeighbourhoodOf(const scenario::Scenario& scenario, int vehicle_id);

class AgentNode {
 public:
  AgentNode(const scenario::Scenario& scenario, int vehicle_id, transport::Participant* participant);

  /// Returns 0 when the run finished, 1 when it was aborted or the agent failed,
  /// 4 when the plant declared this vehicle lost.
  int Run();

  /// On-line re-design for the faults an FDI reports (all of this agent's
  /// faults in force): the certified gain is applied from the next command on;
  /// an uncertified design changes nothing. Returns the design result.
  supervisor_free::ReconfigurationResult Reconfigure(const transport::Measurement& m, const fdi::FaultReport& report,
                                                     const std::string& fdi_mode);

  /// One reconfiguration, as summary.json reports it.
  struct ReconfigurationEvent {
    double t_fault = 0, t_detected = 0, t_reconfigured = 0, solve_ms = 0, certificate = 0;
    std::string fdi_mode, design_mode, status;
  };
  const std::vector<ReconfigurationEvent>& reconfigurations() const { return reconfigurations_; }

 private:
  bool Handshake();
  bool Ready() const;
  void DrainStates();
  bool NeighboursComplete(long step) const;
  void ComputeAndPublish(const transport::Measurement& m);
  void PublishState(const transport::Measurement& m, const std::optional<Eigen::VectorXd>& u0);
  void RunOracle(const transport::Measurement& m);
  /// The vehicle's own FDI on this step's measurement and the command it sent last step:
  /// detection and isolation are published as FDIR status, a classification reconfigures.
  void RunEstimator(const transport::Measurement& m);
  void PublishFdiEvent(const transport::Measurement& m, const fdi::FdiEvent& event);
  void DrainFaultLog();
  bool FaultLogComplete(const transport::Measurement& m) const;  // the oracle has every record up to step k
  void DrainNeighbourSets();
  /// Switching topology: makes the set of graph `seq` the one in force (false: not arrived yet).
  bool UseNeighbourSet(int32_t seq);
  void DrainFdir();
  bool FdirComplete(long step) const;  // every FDIR report announced by the step-k states has arrived
  void ApplyNeighbourFdir();
  void PublishFdir(const transport::Measurement& m, const fdi::FaultReport& report,
                   const supervisor_free::ReconfigurationResult& result, const std::string& fdi_mode);
  /// The fields every FdirStatus of this agent carries: who, when, and the gain in force.
  transport::FdirStatus FdirStatusBase(const transport::Measurement& m, int32_t event, int32_t fdi_mode) const;
  /// Chapter 5: loads this follower's K_2i from the stored off-line design (refusing a stale
  /// file), designs K_1^h (H1) and starts the virtual system at the vehicle's initial state.
  void SetUpSwitchedControl();
  supervisor_free::ReconfigurationResult ReconfigureSwitched(const fdi::FaultReport& report);
  void WriteFdir(const transport::FdirStatus& status);

  const scenario::Scenario& scenario_;
  const int id_;
  transport::Participant* participant_;
  NeighbourhoodView view_;
  const bool switching_;  // topology.graphs: in-neighbours come from NeighbourSet messages
  std::optional<NeighbourSetTracker> neighbour_sets_;
  std::unique_ptr<transport::Reader<transport::NeighbourSet>> neighbour_set_reader_;
  int32_t graph_seq_ = 0;  // the set in force
  int n_, m_;
  std::optional<LeaderController> leader_;
  std::optional<FollowerController> follower_;
  std::optional<GainDesigner> designer_;        // chapter 3 (design.method ch3_cost)
  // Chapter 5 (ch5_switched): the virtual-system law with the off-line K_2i of the stored design.
  std::optional<SwitchedController> switched_;
  double lambda_bar_ = 1.0;
  Eigen::MatrixXd healthy_local_gain_;  // K_1^h
  const bool is_leader_;
  // Oracle mode only: the plant's ground-truth fault log (FaultApplied) for this vehicle.
  std::optional<fdi::OracleFdi> oracle_;
  std::unique_ptr<transport::Reader<transport::FaultApplied>> fault_log_reader_;
  std::deque<transport::FaultApplied> fault_log_;  // received for this vehicle, not yet handed to the oracle
  int32_t fault_log_taken_ = 0;                   // records handed to the oracle so far
  // Estimator mode only: the vehicle's own FDI, fed with what the agent actually sent.
  std::optional<fdi::EstimatorFdi> estimator_;
  Eigen::VectorXd sent_command_;  // m, last command sent (probing dither included); empty before the first
  std::vector<ReconfigurationEvent> reconfigurations_;
  std::map<int, std::vector<transport::FdirStatus>> fdir_inbox_;  // per in-neighbour, not yet applied
  std::map<int, size_t> fdir_applied_;
  int32_t fdir_reports_published_ = 0;
  double certificate_ = 0.0;

  std::unique_ptr<transport::Reader<transport::Measurement>> measurement_reader_;
  std::unique_ptr<transport::Reader<transport::RunStatus>> run_reader_;
  std::map<int, std::unique_ptr<transport::Reader<transport::VehicleState>>> state_readers_;
  std::unique_ptr<transport::Writer<transport::VehicleState>> state_writer_;
  std::unique_ptr<transport::Writer<transport::Command>> command_writer_;
  std::unique_ptr<transport::Writer<transport::Telemetry>> telemetry_writer_;
  std::unique_ptr<transport::Writer<transport::ParticipantStatus>> status_writer_;
  std::unique_ptr<transport::Writer<transport::FdirStatus>> fdir_writer_;                   // followers
  std::map<int, std::unique_ptr<transport::Reader<transport::FdirStatus>>> fdir_readers_;  // in-neighbours

  std::map<int, std::map<long, transport::VehicleState>> inbox_;  // per source, by step
  std::map<int, transport::VehicleState> newest_;                 // per source (realtime)
  std::set<int> dropped_;                                         // sources no longer waited for
  std::deque<transport::Measurement> pending_;
  std::optional<std::chrono::steady_clock::time_point> waiting_since_;
  long state_published_step_ = -1;
  int exit_code_ = -1;
  std::chrono::nanoseconds neighbour_wait_{0}, compute_time_{0};  // benchmark figures
  long steps_computed_ = 0;
};

}  // namespace fdir::agent
