// The sim_plant process: owns simulated time and drives TeamPlant over DDS.
//
// Per step k (both modes): apply the faults due at t_k, publish every
// vehicle's Measurement(k), collect Command(k), publish PlantTruth(k), advance.
//   lockstep: step k+1 starts only when every live vehicle's Command(k) has
//             arrived; a vehicle silent for timing.lost_timeout wall seconds (no
//             command, no ParticipantStatus kAlive: an agent that waits for a
//             stalled neighbour says it is alive) is declared lost (zero command
//             from then on), the lost mask goes out at once and the run goes on
//             with the others; a shorter silence (kStallAfterSeconds or more) is
//             a stall, flagged in RunStatus.stalled_mask while it lasts;
//             with timing.max_warp, step k+1 also waits for wall time (k+1) dt / max_warp.
//   realtime: step k+1 starts at wall time (k+1) dt / warp; a vehicle whose
//             Command(k) is late keeps its previous command (zero-order hold)
//             and the miss is counted.
#pragma once

#include <chrono>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <thread>
#include <set>
#include <string>
#include <vector>

#include "fdir/runtime/hop_times.h"
#include "fdir/runtime/operator_request.h"
#include "fdir/scenario/graph_in_force.h"
#include "fdir/scenario/scenario.h"
#include "fdir/sim_plant/team_plant.h"
#include "fdir/transport/participant.h"

namespace fdir::sim_plant {

class PlantNode {
 public:
  PlantNode(const scenario::Scenario& scenario, transport::Participant* participant);
  ~PlantNode();

  /// Runs the whole mission. Returns 0 when the mission ran to its end (lost
  /// vehicles included), 1 when it was aborted (start-up timeout, signal).
  int Run();

 private:
  bool WaitForTeam();
  void PublishRunStatus(int32_t state);
  /// The liveliness every other process watches (runtime/plant_watch.h): from start-up to the end a
  /// thread of its own republishes the last RunStatus whenever the stepping thread has published
  /// none for kStatusPeriod (a step blocked in a write to a dead monitor still says the plant lives).
  void StartHeartbeat();
  void StopHeartbeat();
  /// Takes the ParticipantStatus samples of the run: kAlive restarts the vehicle's silence clock;
  /// kRejoined (a restarted agent) too, and gets the vehicle's current measurement again.
  void DrainParticipants();
  /// The vehicles silent for kStallAfterSeconds or more at `now` (not lost, not answered), given the
  /// step's start; publishes RunStatus at once when the set changes and logs each stall's end.
  void UpdateStalls(std::chrono::steady_clock::time_point step_start, std::chrono::steady_clock::time_point now);
  void PublishMeasurements();
  void DrainCommands();
  bool CollectLockstep();   // false when interrupted
  bool CollectRealtime(std::chrono::steady_clock::time_point tick_end);
  void PublishTruth(const std::vector<VehicleTruth>& truth);
  /// Validates every FaultCommand received, schedules the accepted ones and answers each with a
  /// FaultAck; with `closed` non-empty, rejects each with that reason (the mission is over).
  void HandleFaultCommands(const std::string& closed = "");
  uint64_t lost_mask() const;
  /// Logs and publishes the faults applied at this step (the agents' oracle FDIs read them; the monitor
  /// rebuilds them from the scenario and the FaultAcks: AllFaults, fdir/monitor/team_verification.h).
  void PublishAppliedFaults(const std::vector<AppliedFault>& applied);
  /// Takes the GraphStates received so far; the graph seq in force at the current step.
  int32_t GraphSeqNow();
  /// Takes the GraphStates received so far (pending operator switches apart).
  void DrainGraphStates();
  /// Lockstep: while an operator switch is pending, holds before the current step (RunStatus
  /// kHeld) until the switcher gives it a step or withdraws it; kPendingSwitchHold at most.
  void HoldForPendingSwitch();
  // The switcher answers within its 2 s confirmation timeout (graph_schedule.h): a second more.
  static constexpr std::chrono::milliseconds kPendingSwitchHold{3000};

  const scenario::Scenario& scenario_;
  transport::Participant* participant_;
  TeamPlant plant_;
  long steps_total_;
  runtime::HopTimes hops_;  // FDIR_HOP_TIMES: measurement writes and command takes, for step_bench

  std::vector<std::unique_ptr<transport::Writer<transport::Measurement>>> measurement_writers_;  // per vehicle
  std::unique_ptr<transport::Writer<transport::PlantTruth>> truth_writer_;
  std::unique_ptr<transport::Writer<transport::RunStatus>> status_writer_;
  std::vector<std::unique_ptr<transport::Reader<transport::Command>>> command_readers_;  // per vehicle
  std::unique_ptr<transport::Reader<transport::ParticipantStatus>> participant_reader_;
  std::unique_ptr<transport::Reader<transport::FaultCommand>> fault_reader_;
  std::unique_ptr<transport::Writer<transport::FaultAck>> fault_ack_writer_;
  runtime::ReplyCache<transport::FaultAck> fault_replies_;  // an operator's resent command gets its first answer
  std::unique_ptr<transport::Writer<transport::FaultApplied>> fault_applied_writer_;
  std::unique_ptr<transport::Reader<transport::GraphState>> graph_reader_;  // only with topology.graphs
  // Chapter 6: the exo-system's clock, an empty Measurement per step on MeasurementTopic(exo.id).
  std::unique_ptr<transport::Writer<transport::Measurement>> exo_tick_writer_;

  // Per step: who has answered, when each vehicle last answered (wall).
  std::set<int> answered_;
  std::vector<std::chrono::steady_clock::time_point> last_answer_;  // per vehicle index
  std::vector<long> last_command_step_;                                // per vehicle index
  std::vector<long> held_step_;  // per vehicle index: the step of the command held (-1: none yet)
  std::vector<int32_t> faults_applied_;                                // per vehicle index: FaultApplied published
  // Graph switches received: step_from -> seq (the newest step_from <= k is in force; a
  // later seq wins a tie). Seq 0 (the first graph) is in force from step 0.
  std::set<int32_t> failed_;  // participants that reported a start-up failure
  std::vector<scenario::GraphChangeKey> graph_switches_;  // GraphStates received
  std::set<int32_t> pending_switches_;                    // seqs of pending operator switches
  std::set<int> ready_;
  long deadline_misses_ = 0;
  struct Hold {
    long steps = 0, vehicle = -1, step = -1;
  } longest_hold_;  // realtime: the oldest command held at a deadline (steps behind), whose, when
  long rejected_commands_ = 0;
  long truth_dropped_ = 0;  // truth samples no monitor took (TryWrite timed out)
  std::vector<transport::PlantTruth> truth_batch_;  // one step's truth, every vehicle (reused)
  std::chrono::steady_clock::time_point run_start_;
  uint64_t stalled_mask_ = 0;
  std::vector<std::chrono::steady_clock::time_point> stall_start_;  // per vehicle index: its silence's start
  std::vector<long> stall_step_;                                     // per vehicle index: the step it stalled at
  long stalls_ = 0;
  std::vector<transport::Measurement> last_measurement_;  // per vehicle index: the last one published
  std::set<std::pair<int, int32_t>> rejoin_logged_;       // (vehicle, resume step) of kRejoined logged
  // Heartbeat: the last RunStatus published (guarded with the writer by status_mutex_).
  static constexpr std::chrono::milliseconds kStatusPeriod{100};
  std::mutex status_mutex_;
  std::condition_variable heartbeat_wake_;
  bool heartbeat_stop_ = false;
  transport::RunStatus last_status_{};
  std::chrono::steady_clock::time_point last_status_at_{};
  std::thread heartbeat_;
};

}  // namespace fdir::sim_plant
