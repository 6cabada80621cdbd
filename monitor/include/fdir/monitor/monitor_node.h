// The team_monitor process: records the run from the topics and writes the results.
#pragma once

#include <chrono>
#include <map>
#include <set>
#include <tuple>
#include <memory>
#include <vector>
#include <string>

#include "fdir/monitor/results_writer.h"
#include "fdir/monitor/run_record.h"
#include "fdir/monitor/run_stream.h"
#include "fdir/runtime/plant_watch.h"
#include "fdir/transport/participant.h"

namespace fdir::monitor {

struct MonitorOptions {
  std::string out_dir;
  std::string backends;      // "plant=cyclone,monitor=fast,1=fast,..."
  bool resume = false;       // carry on the trajectory.csv and events.jsonl in out_dir (a restarted monitor)
  RunProvenance provenance;  // for summary.json (the scenario's path and hash are filled in here)
};

class MonitorNode {
 public:
  /// Opens the streamed results in options.out_dir (run_stream.h); with `resume`, reloads them.
  /// @throws std::runtime_error naming a file that cannot be read or written.
  MonitorNode(const scenario::Scenario& scenario, transport::Participant* participant, MonitorOptions options);

  /// Records until the plant reports the end, streaming trajectory rows and events to disk as it
  /// goes (and a partial summary.json every few seconds), waits for the last samples, writes the
  /// results. 0: finished and written; 1: aborted or stopped (partial results written, saying what is missing).
  int Run();

 private:
  void Drain();
  void Stream(bool final);
  /// True (and plant_lost_ says why, logged) once the plant has not been heard for timing.plant_timeout.
  bool PlantLost();
  /// Vehicles were lost: the graph in force without them; says (log, event) when it has no
  /// spanning tree (rooted at the leader, in a leader-follower team). Kept for summary.json.
  void CheckRemainingGraph(uint64_t lost_mask, long step, double t);
  RunOutcome Outcome(const std::string& status) const;

  const scenario::Scenario& scenario_;
  transport::Participant* participant_;
  MonitorOptions options_;
  const std::string& out_dir_;
  RunRecord record_;
  ResumedEvents resumed_;
  /// Resumed: the FDIR reports the killed monitor had logged (vehicle, step, event, t, team state).
  /// The report writers hand a new reader every report (transient-local); these are not logged again.
  std::multiset<std::tuple<int, int64_t, int32_t, double, int32_t>> logged_reports_;
  /// Resumed: the fault-log records it had logged (vehicle, step, actuator, request id, scenario index).
  std::multiset<std::tuple<int, int64_t, int32_t, int64_t, int32_t>> logged_faults_;
  std::unique_ptr<EventLog> events_;
  std::unique_ptr<TrajectoryStream> trajectory_;
  std::vector<StepGap> gaps_;
  uint64_t lost_mask_ = 0;      // latest the plant announced
  long heard_step_ = -1;        // latest RunStatus step
  double heard_t_ = 0.0;
  std::unique_ptr<transport::Reader<transport::FaultApplied>> fault_applied_reader_;
  std::map<int64_t, transport::FaultCommand> commands_;  // by request id, for the event log
  std::vector<transport::FaultAck> unlogged_acks_;       // answers whose command has not arrived yet
  std::set<int64_t> acked_;                              // request ids answered (a resend is answered again)
  std::unique_ptr<transport::Reader<transport::PlantTruth>> truth_reader_;
  std::unique_ptr<transport::Reader<transport::Telemetry>> telemetry_reader_;
  std::unique_ptr<transport::Reader<transport::RunStatus>> run_reader_;
  std::vector<std::unique_ptr<transport::Reader<transport::FdirStatus>>> fdir_readers_;  // one per follower
  std::unique_ptr<transport::Reader<transport::FaultCommand>> fault_command_reader_;
  std::unique_ptr<transport::Reader<transport::FaultAck>> fault_ack_reader_;
  std::unique_ptr<transport::Reader<transport::GraphState>> graph_reader_;  // switching topologies only
  std::unique_ptr<transport::Writer<transport::ParticipantStatus>> status_writer_;
  std::optional<transport::RunStatus> final_status_;
  bool running_ = false;
  uint64_t stalled_mask_ = 0;              // latest the plant announced
  std::vector<Stall> stalls_;              // every stall so far (the open ones "ongoing")
  std::map<int, size_t> open_stall_;       // vehicle -> its entry in stalls_ while it lasts
  std::map<int, double> start_wall_;       // vehicle -> plant wall seconds its open stall's silence began
  std::unique_ptr<transport::Reader<transport::ParticipantStatus>> participant_reader_;  // kRejoined
  /// vehicle -> step -> when its telemetry was first heard (the newest 4096 steps): a rejoin's
  /// outage is the largest gap among the steps around it, whenever its announcement is heard.
  std::map<int, std::map<long, std::chrono::steady_clock::time_point>> heard_telemetry_;
  std::vector<Rejoin> rejoins_;
  std::set<std::pair<int, int32_t>> rejoins_seen_;  // (vehicle, step): an agent repeats its announcement
  runtime::PlantWatch plant_watch_{scenario_.timing.plant_timeout};
  std::string plant_lost_;                 // set when the plant is no longer heard
  std::optional<TopologyAfterLoss> topology_;  // after the newest loss
};

}  // namespace fdir::monitor
