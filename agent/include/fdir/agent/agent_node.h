// The auv_agent process of one vehicle (the leader too), over DDS: the
// endpoints, the start-up handshake and the step loop. What the vehicle
// computes is its VehicleLaw's (vehicle_law.h), how it learns of its faults
// its FaultMonitor's (fault_monitor.h), what it waits for its StepInbox's
// (step_inbox.h), and message packing the wire codec's (runtime/wire_codec.h).
//
// Per step k: on its own Measurement(k) the agent publishes the state its law
// shares for step k to the vehicles that listen to it, waits until the inbox
// holds everything step k needs, applies its neighbours' FDIR reports, runs its
// fault monitor (a classified fault re-designs the law), computes its command
// and publishes Command(k) to the plant and Telemetry(k) to the monitor.
//   lockstep: it waits for every neighbour's step-k state until the plant
//             declares that neighbour lost (silent for timing.lost_timeout), and
//             then drops it for the rest of the run; meanwhile it tells the plant
//             it is alive (ParticipantStatus kAlive), so a stall of one vehicle
//             shorter than lost_timeout changes no number. A state that never
//             comes while its sender lives is skipped at that step only.
//   realtime: it waits at most half a (warped) control period, then uses the
//             newest state it has of each neighbour.
#pragma once

#include <chrono>
#include <deque>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "fdi/probe_account.h"
#include "fdir/agent/fault_monitor.h"
#include "fdir/agent/fdi_worker.h"
#include "fdir/agent/rejoin_state.h"
#include "fdir/agent/step_inbox.h"
#include "fdir/agent/team_cert_session.h"
#include "fdir/agent/vehicle_law.h"
#include "fdir/runtime/hop_times.h"
#include "fdir/runtime/plant_watch.h"
#include "fdir/scenario/scenario.h"
#include "fdir/transport/participant.h"

namespace fdir::agent {

/// What the agent knows of the graph at start: whom it listens to and who listens to it.
/// Under a switching topology (topology.graphs) these are for step 0: the in-neighbours of the
/// first graph and of any graph scheduled within the subscription lead
/// (scenario::kSubscriptionLead); afterwards the agent follows the graph_switcher's NeighbourSets
/// (see AgentNode::UpdateSubscriptions).
struct NeighbourhoodView {
  int self = 0;
  std::optional<int> leader;        // LF only; chapter 6: the exo node
  bool pinned = false;              // receives x_0 from the leader (chapter 6: w from the exo node)
  std::vector<int> in_neighbours;   // followers it receives states from (N_i)
  std::vector<int> sources;         // every vehicle it subscribes to: N_i, plus the leader in LF (for u_0)
  int listeners = 0;                // vehicles subscribed to its state (at step 0)
};
NeighbourhoodView NeighbourhoodOf(const scenario::Scenario& scenario, int vehicle_id);

class AgentNode {
 public:
  /// Creates the endpoints; the law and the fault monitor come from the scenario.
  /// @throws what MakeVehicleLaw throws (design failures), before any endpoint exists.
  AgentNode(const scenario::Scenario& scenario, int vehicle_id, transport::Participant* participant);

  /// exit_code::kOk when the run finished, kFailed when it was aborted or the agent failed,
  /// kDeclaredLost when the plant declared this vehicle lost.
  int Run();

  /// Before Run(): journal every computed step and checkpoint the agent's state into
  /// `out_dir`/agent_state (rejoin_state.h, docs/design/restart.md). With `rejoin`, first rebuild
  /// this agent from those files (the law and the FDI by replaying the journal, checked against
  /// the checkpoint): Run() then rejoins the running team at the step the plant is at instead of
  /// the start-up handshake.
  /// Under a switching topology the journal also holds the neighbour sets followed and the
  /// readers kept (FollowedTopology), and the rebuilt agent subscribes to its current neighbours.
  /// @throws RejoinError naming the file (missing, corrupt, another vehicle or run, a journal that
  /// does not reproduce the checkpoint).
  void Persist(const std::string& out_dir, bool rejoin);

 private:
  bool Handshake();
  bool Ready() const;
  void Drain();
  /// Step `m`: applies the neighbours' reports, runs the fault monitor, computes and publishes.
  void ComputeAndPublish(const transport::Measurement& m);
  void PublishState(const transport::Measurement& m);
  /// The fault monitor on step `m` (timed: fdi_time_).
  FaultMonitorOutput Observe(const transport::Measurement& m, const Eigen::VectorXd& x);
  /// Lockstep, estimator: Observe(m) as soon as the state of step m is published, into early_.
  void ObserveEarly(const transport::Measurement& m);
  /// Realtime with the estimator: the FDI of step k is handed to the FDI thread (FdiWorker) after
  /// Command(k) is written and acts on the first command after it is found (a command waits for no
  /// FDI). Lockstep, and the oracle (which needs the plant's
  /// fault log of the step): it acts from step k, as the thesis' loop does.
  bool FdiAfterCommand() const { return !lockstep_ && fault_monitor_ && !fault_monitor_->NeedsFaultLog(); }
  /// Broadcasts the monitor's news and re-designs for its report.
  void Act(const transport::Measurement& m, const FaultMonitorOutput& found);
  /// A fault report: re-design, then an FDIR report of the outcome.
  void Reconfigure(const transport::Measurement& m, const fdi::FaultReport& report);
  void WriteFdir(transport::FdirStatus status);  // stamps the dither's account (excitation_)
  /// The plant's lost mask changed (topology_lost_): the graph without the lost vehicles is this
  /// vehicle's graph from step m on. Says when it has no spanning tree; a follower whose rows
  /// change re-designs (VehicleLaw::OnTopology, certified only) and reports the loop in force.
  void OnVehiclesLost(const transport::Measurement& m);
  /// Lockstep, while it waits: ParticipantStatus kAlive to the plant, every kAliveAfter at most.
  void SayAlive();
  /// Running: takes the plant's RunStatus samples (the end of the run, the lost mask at once).
  void TakeRunStatus();
  /// Running: true (logged once) when the plant has not been heard for timing.plant_timeout.
  bool PlantLost();
  static constexpr std::chrono::milliseconds kAliveAfter{200};
  /// Lockstep: how much longer than lost_timeout a neighbour is waited for (the plant's loss news).
  static constexpr double kLossNoticeMargin = 1.0;
  LawInput InputFor(const transport::Measurement& m, const Eigen::VectorXd& x) const;
  /// Switching topology: makes the readers (states and FDIR reports) those of the vehicles needed
  /// from step `step` on: the leader, the in-neighbours of the graph in force at `step` and of the
  /// graphs announced to act within the next lead - 1 steps. Readers of the others are drained
  /// (their samples audited) and destroyed. Called before Command(step - 1) is published, so no
  /// dropped vehicle's state of `step` can reach a reader of this process.
  void UpdateSubscriptions(long step);
  /// Lockstep, switching: waits (bounded) until every reader of a vehicle the inbox will wait
  /// for at `step` is matched with its writer; the plant cannot start `step` before this
  /// vehicle's Command(step - 1), so a new in-neighbour's state of `step` finds a matched reader.
  void AwaitMatched(long step);
  /// Switching: for each pending operator switch whose in-neighbours' readers (created by
  /// UpdateSubscriptions) are all matched, tells the graph_switcher once (ParticipantStatus
  /// kMatched); it gives the switch its step only when every affected follower has done so.
  void ConfirmPendingMatches();
  /// Audit of one state sample from `source`; false: not to be used. Lockstep: a state of a step
  /// before the one its reader was created for, less one, was written before the reader existed
  /// (a writer's history retransmitted to a new volatile reader: Cyclone writers do so for Fast
  /// DDS readers); it is counted apart and discarded. Any other is counted as foreign when
  /// `source` is neither the leader nor an in-neighbour of the graph in force at the sample's step
  /// or of one announced to act within the lead after it.
  bool Audit(int source, const transport::VehicleState& s);
  std::vector<int> NeededAround(long step, long lead) const;
  /// The vector a sender shared, sized by its own n (checked against the message array).
  Eigen::VectorXd SharedOf(const transport::VehicleState& s) const;

  const scenario::Scenario& scenario_;
  const int id_;
  transport::Participant* participant_;
  const NeighbourhoodView view_;
  const bool lockstep_;
  const int n_, m_;
  std::unique_ptr<VehicleLaw> law_;
  std::unique_ptr<FaultMonitor> fault_monitor_;  // followers only
  std::unique_ptr<FdiWorker> fdi_worker_;        // realtime, estimator (FdiAfterCommand): the FDI's thread
  StepInbox inbox_;
  int32_t fdir_reports_published_ = 0;

  std::unique_ptr<transport::Reader<transport::Measurement>> measurement_reader_;
  std::unique_ptr<transport::Reader<transport::RunStatus>> run_reader_;
  std::map<int, std::unique_ptr<transport::Reader<transport::VehicleState>>> state_readers_;
  std::unique_ptr<transport::Reader<transport::NeighbourSet>> neighbour_set_reader_;  // switching only
  std::unique_ptr<transport::Reader<transport::FaultApplied>> fault_log_reader_;      // oracle only
  std::map<int, std::unique_ptr<transport::Reader<transport::FdirStatus>>> fdir_readers_;  // followers it hears
  std::unique_ptr<transport::Writer<transport::VehicleState>> state_writer_;
  std::unique_ptr<transport::Writer<transport::Command>> command_writer_;
  std::unique_ptr<transport::Writer<transport::Telemetry>> telemetry_writer_;
  std::unique_ptr<transport::Writer<transport::ParticipantStatus>> status_writer_;
  std::unique_ptr<transport::Writer<transport::FdirStatus>> fdir_writer_;  // followers

  std::deque<transport::Measurement> pending_;
  SkippedMeasurements fdi_skipped_;  // realtime, estimator: skipped by the control, not yet seen by the FDI
  std::optional<std::chrono::steady_clock::time_point> waiting_since_;
  long state_published_step_ = -1;
  int exit_code_ = -1;
  std::chrono::nanoseconds neighbour_wait_{0}, compute_time_{0}, fdi_time_{0};  // benchmark figures
  std::chrono::nanoseconds fdi_max_{0};  // the longest FDI call (wall)
  runtime::HopTimes hops_;              // FDIR_HOP_TIMES: this agent's hop records, for step_bench
  double fdi_cpu_seconds_ = 0.0;         // the FDI calls' own CPU time (main thread; taken only when hops_.on())
  // The FDI's dither added to the commands sent (through the last step computed): in every
  // Telemetry and FdirStatus (docs/design/fdi.md §5.2). Rebuilt by a journal's replay like the law.
  fdi::ProbeAccount excitation_;
  std::optional<std::pair<long, FaultMonitorOutput>> early_;  // ObserveEarly: step, output
  long steps_computed_ = 0;
  long late_commands_ = 0;  // steps whose measurement says the plant held an older command than ours
  long telemetry_dropped_ = 0;  // telemetry samples no monitor took (TryWrite timed out)
  const long lead_steps_;                   // scenario::SubscriptionLeadSteps
  long states_received_ = 0, foreign_states_ = 0, historical_states_ = 0;  // audit (switching)
  std::map<int, long> reader_from_step_;  // switching: the step each state reader was created for
  long readers_created_ = 0, readers_removed_ = 0;
  std::set<int> confirmed_pending_;  // seqs of pending switches confirmed to the switcher
  long subscribed_for_ = 0;          // the step of the last UpdateSubscriptions
  std::map<int, long> samples_from_;  // state samples taken per source (logged at the end)
  // Team certificate (chapter 3, lockstep; team_cert_session.h): null when it does not apply.
  std::unique_ptr<TeamCertSession> team_cert_;
  long newest_measurement_step_ = 0;  // the plant has integrated up to this step - 1
  /// Reconfigure with the team certificate: design, let the team certify (search if rejected),
  /// adopt only what the team committed, report what is in force and why.
  void ReconfigureWithTeam(const transport::Measurement& m, const fdi::FaultReport& report, TeamCertifiable& law);
  /// Before step m.step's state goes out: puts in force what the team committed for this step (this
  /// vehicle's cooperative decision, or a neighbour's proposal that re-tuned it) and reports it.
  void ApplyTeamCommits(const transport::Measurement& m);
  /// The FDIR report of a team decision: the loop in force with the team fields (and the stuck
  /// compensation's choice and predicted rates, when evaluated).
  void WriteTeamReport(const transport::Measurement& m, const fdi::FaultReport& report,
                       const supervisor_free::ReconfigurationResult& result, double margin, int32_t code, int evaluations,
                       const std::string& reason, const StuckFigures& stuck = {});
  struct PendingTeamAdoption {
    TeamDecision decision;
    fdi::FaultReport report;
  };
  std::optional<PendingTeamAdoption> pending_team_;  // a cooperative decision acts from its commit step
  bool repropose_ = false;      // a dropped team decision is proposed again at this step (after the state goes out)
  int32_t last_team_code_ = 0;  // transport::TeamCertCode of this vehicle's last team decision (kTeamDropped: proposed again after a loss)
  /// The FDIR report of a re-design (after a fault or a lost neighbour): the loop in force, the
  /// faults it is for, certified or not.
  transport::FdirStatus RedesignStatus(const transport::Measurement& m, const fdi::FaultReport& report,
                                       const supervisor_free::ReconfigurationResult& result) const;
  runtime::PlantWatch plant_watch_{scenario_.timing.plant_timeout};
  bool plant_lost_logged_ = false;
  uint64_t topology_lost_ = 0;                  // other vehicles lost (Measurement.lost_mask) so far
  std::optional<fdi::FaultReport> last_report_;  // the faults the last re-design was for
  std::chrono::steady_clock::time_point alive_sent_{};

  // Restart (Persist): the journal of computed steps, the step being recorded, the checkpoint.
  /// Lockstep or realtime: the journal record of the step (before its command goes out), and the
  /// checkpoint when due (every kCheckpointPeriod, or after an FDIR report).
  void Commit(const transport::Command& c, const transport::Telemetry& t);
  void WriteCheckpointNow(long step);
  /// Rebuilds the law, the fault monitor, the FDIR counts and the inbox's counts from the journal.
  void Replay(const JournalContents& journal, const AgentCheckpoint& checkpoint);
  /// Instead of Handshake, after Replay: waits (bounded by lost_timeout, alive meanwhile) for the
  /// running plant and every endpoint, announces kRejoined, sends the last step's command and
  /// telemetry again (the plant and the monitor ignore a duplicate).
  bool Rejoin();
  /// kRejoined to the plant (it sends this vehicle's current measurement again) and the monitor.
  void AnnounceRejoin();
  std::string state_dir_;  // the output folder given to Persist
  RejoinIdentity who_{};
  std::unique_ptr<StepJournal> journal_;
  std::unique_ptr<CheckpointWriter> checkpointer_;
  JournalStep record_;                       // the step being computed
  const JournalStep* replay_ = nullptr;      // replaying: the record of the step
  size_t replay_adoption_ = 0;               // replaying: the next team adoption of the step
  std::optional<transport::FdirStatus> last_fdir_;  // the last FDIR report written (checkpoint)
  bool checkpoint_due_ = false;
  std::chrono::steady_clock::time_point checkpoint_at_{};
  std::optional<JournalStep> resend_;        // rejoining: the last step replayed (command sent again)
  long rejoin_step_ = -1;                    // rejoined: the first step this process computes
  long taken_step_ = -1;                     // the newest measurement step taken (a repeat is dropped)
  bool rejoin_confirmed_ = true;             // rejoined: a measurement of rejoin_step_ or later came
  std::optional<FollowedTopology> followed_;  // switching: the last one journaled (or replayed)
  /// Switching, rejoining: the inbox and the readers as the previous process left them after
  /// step `last` (its last journaled FollowedTopology): the readers of the vehicles it no longer
  /// heard are destroyed, those of the vehicles it heard created.
  void RestoreFollowed(const FollowedTopology& followed, long last);
  std::chrono::steady_clock::time_point rejoin_sent_{};
};

}  // namespace fdir::agent
