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

#include "fdi/oracle_fdi.h"
#include "fdir/agent/consensus_controller.h"
#include "fdir/agent/gain_designer.h"
#include "fdir/scenario/scenario.h"
#include "fdir/transport/participant.h"

namespace fdir::agent {

/// What the agent knows of the graph: whom it listens to and who listens to it.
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
  void DrainFdir();
  bool FdirComplete(long step) const;  // every FDIR report announced by the step-k states has arrived
  void ApplyNeighbourFdir();
  void PublishFdir(const transport::Measurement& m, const fdi::FaultReport& report,
                   const supervisor_free::ReconfigurationResult& result, const std::string& fdi_mode);

  const scenario::Scenario& scenario_;
  const int id_;
  transport::Participant* participant_;
  NeighbourhoodView view_;
  int n_, m_;
  std::optional<LeaderController> leader_;
  std::optional<FollowerController> follower_;
  std::optional<GainDesigner> designer_;
  std::optional<fdi::OracleFdi> oracle_;
  size_t oracle_fed_ = 0;  // scenario faults of this vehicle handed to the oracle so far
  std::vector<scenario::Fault> own_faults_;
  Eigen::VectorXd last_command_;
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
