// What an agent persists as it runs so that a restarted process can rejoin the run at the step the
// plant is at, with the same gains, FDIR state and law internal states (docs/design/restart.md).
//
// Two files in OUT/agent_state/ (the paths come from the output folder and the vehicle id only):
//   vehicle_<id>.journal  append-only, one record per computed step: every input of the step's
//                         law and fault monitor (own measurement, the neighbours' FDIR reports
//                         applied, the fault-log records, the law's input, team-certified gains
//                         adopted) and what it sent (command, telemetry). Replaying the records
//                         in order through a freshly built law and fault monitor rebuilds their
//                         internal states bit for bit (the FDI's windows included, which have no
//                         other serialisation). A record is one write(2) made before the step's
//                         command goes out: a process killed at any point leaves whole records
//                         (a torn last record is dropped, and its command was never sent).
//   vehicle_<id>.state    JSON, written atomically (temp file, fsync, rename, fsync of the
//                         folder) at most once per kCheckpointPeriod and at every re-design: the
//                         step, the gain in force and its certificate, the FDIR state (the last
//                         report: faults per actuator, re-design status, team-certificate
//                         state), the lost vehicles, and how many journal records it covers.
//                         A rejoining agent replays that many records and must then hold exactly
//                         this state, else it refuses to rejoin (the journal does not reproduce).
// Both carry a format version, the vehicle id, the run id and the model's n and m; a file of
// another vehicle, run, build or model, a torn or corrupt record, a non-finite number is refused
// with an error naming the file and the field.
#pragma once

#include <chrono>
#include <condition_variable>
#include <mutex>
#include <thread>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "fdir/agent/step_inbox.h"
#include "fdir/agent/vehicle_law.h"
#include "fdir/transport/messages.h"
#include "supervisor_free/reconfiguration.h"

namespace fdir::agent {

/// A state or journal file that cannot be used (names the file and what is wrong).
class RejoinError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Who the files belong to: checked field by field on load.
struct RejoinIdentity {
  int vehicle = 0;
  uint64_t run_id = 0;
  int n = 0;  ///< the vehicle model's states
  int m = 0;  ///< its inputs
};

/// OUT/agent_state/vehicle_<id>.journal and .state.
std::string JournalPath(const std::string& out_dir, int vehicle);
std::string StatePath(const std::string& out_dir, int vehicle);

/// A team-certified re-design as the agent adopted it (TeamCertifiable::Adopt): what Adopt reads.
struct TeamAdoption {
  bool certified = false;
  Eigen::MatrixXd K, FF, P, B_eff;
  Eigen::VectorXd ubar;
  double margin = 0.0;       ///< the local certificate's margin
  int32_t mode = 0;          ///< supervisor_free::ReconfigurationMode used
  int32_t team_code = 0;     ///< transport::TeamCertCode of the decision
  double team_margin = 0.0;  ///< the team certificate's margin (NaN: none)
  int64_t commit_step = 0;   ///< the step it acts from (the decision's step, or the next one when neighbours re-tune)
  static TeamAdoption Of(const supervisor_free::ReconfigurationResult& result);
  supervisor_free::ReconfigurationResult ToResult() const;
};

/// Switching topology (topology.graphs): what the agent follows of the graph after a step, the
/// graph_switcher's neighbour sets (each with the step it acts from, the one in force) and the
/// readers it keeps (whom it hears, from which step, how its neighbours' FDIR reports are counted).
/// A rejoining agent puts back the last one journaled and subscribes to the vehicles it names.
struct FollowedTopology {
  FollowedGraph inbox;                                 ///< StepInbox::Followed
  std::vector<std::pair<int, long>> reader_from_step;  ///< per state reader: the step it was created for
  bool operator==(const FollowedTopology&) const = default;
};

/// One computed step: every input of the law and the fault monitor, and what was sent.
struct JournalStep {
  transport::Measurement measurement;
  std::vector<transport::FdirStatus> neighbour_reports;  ///< taken from the inbox for this step
  std::vector<transport::FaultApplied> fault_records;    ///< handed to the fault monitor
  std::vector<TeamAdoption> adoptions;                   ///< team decisions adopted, in order
  std::optional<FollowedTopology> followed;              ///< switching: when it changed at this step
  LawInput input;                                        ///< what VehicleLaw::Step got
  transport::Command command;
  transport::Telemetry telemetry;
  int32_t fdir_reports = 0;     ///< FDIR reports published once the step was computed
  int64_t wall_unix_ns = 0;     ///< when it was committed (the outage's start; not replayed)
};

/// Appends JournalSteps to a fresh journal (the file is created, or truncated, with its header).
class StepJournal {
 public:
  /// @throws RejoinError naming the file when it cannot be created.
  StepJournal(std::string path, const RejoinIdentity& who);
  /// Continues an existing journal (a rejoined agent) after its last whole record (`bytes` long).
  StepJournal(std::string path, long bytes);
  ~StepJournal();
  StepJournal(const StepJournal&) = delete;
  StepJournal& operator=(const StepJournal&) = delete;
  /// One write(2) of the whole record. @throws RejoinError on a short write.
  void Append(const JournalStep& step);
  long records() const { return records_; }
  long bytes() const { return bytes_; }
  void set_records(long records) { records_ = records; }

 private:
  std::string path_;
  int fd_ = -1;
  long records_ = 0;
  long bytes_ = 0;
};

/// The journal read back. A torn last record (the process died inside the write) is dropped and
/// counted; anything else malformed is refused.
struct JournalContents {
  std::vector<JournalStep> steps;
  long bytes = 0;          ///< of the header and the whole records
  long torn_bytes = 0;     ///< of a dropped torn last record (0: none)
};
/// @throws RejoinError naming the file and the problem (missing, another vehicle/run/build/model,
/// a corrupt record, steps out of order, a non-finite time).
JournalContents ReadJournal(const std::string& path, const RejoinIdentity& who);

/// The checkpoint: the rejoin-relevant state at the end of step `step`.
struct AgentCheckpoint {
  RejoinIdentity who;
  long step = -1;           ///< the last step computed (its command sent or about to be)
  long records = 0;         ///< journal records it covers (steps 0..step of this vehicle)
  int32_t fdir_reports = 0; ///< FDIR reports published so far
  uint64_t lost_mask = 0;   ///< other vehicles the plant has declared lost
  Eigen::MatrixXd K;        ///< the gain in force (LoopInForce::K)
  double certificate = 0.0; ///< its certificate
  /// The last FDIR report written (none: the healthy loop): event, faults per actuator, re-design
  /// and team-certificate status.
  std::optional<transport::FdirStatus> last_report;
};
/// Atomic: written to path.tmp, fsync'ed, renamed over `path`, the folder fsync'ed.
/// @throws RejoinError naming the file.
void WriteCheckpoint(const std::string& path, const AgentCheckpoint& checkpoint);
/// @throws RejoinError naming the file and the field (format, version, identity, dimensions,
/// non-finite numbers, a report of another vehicle).
AgentCheckpoint ReadCheckpoint(const std::string& path, const RejoinIdentity& who);

/// Writes checkpoints on a thread of its own: an fsync can take seconds on a busy disk (2.3 s
/// measured on the loaded development machine), and the step thread must not wait for it (a
/// team-certificate session drops a vehicle silent for 2.5 s). The newest checkpoint handed in
/// replaces one not yet written; each describes journal records already written, so whichever is
/// on disk when the process dies is consistent with the journal.
class CheckpointWriter {
 public:
  explicit CheckpointWriter(std::string path);
  /// Writes the pending checkpoint, if any, and stops the thread.
  ~CheckpointWriter();
  CheckpointWriter(const CheckpointWriter&) = delete;
  CheckpointWriter& operator=(const CheckpointWriter&) = delete;
  void Submit(AgentCheckpoint checkpoint);
  /// The newest write error, once (empty: none since the last call).
  std::string TakeError();

 private:
  void Loop();
  const std::string path_;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::optional<AgentCheckpoint> pending_;
  bool stop_ = false;
  std::string error_;
  std::thread thread_;
};

/// The checkpoint is rewritten at most this often (and at every FDIR report): a re-design's
/// state is on disk at once, a quiet run costs one fsync a second.
inline constexpr std::chrono::milliseconds kCheckpointPeriod{1000};

}  // namespace fdir::agent
