// The monitor's results, streamed to disk while the run goes, so that a killed or crashed monitor
// loses nothing it had heard and a restarted one (team_monitor --resume) carries on in the same files:
//
//   trajectory.csv  one row per vehicle per control step, written step by step, in step order, as
//                   soon as a step can no longer change, flushed after every batch. Columns:
//                     t, id, x1..xn, u1..um (commanded), e1..ene (the agent's error; nan without telemetry),
//                     u_applied1..um (what the actuators produced, the plant's own report),
//                     u_feedback1..um (the feedback part the team cost weighs),
//                     fault1..um (the plant's truth: healthy | loe | outage | stuck),
//                     fdi1..um (the vehicle's latest FDIR report: healthy | loe | outage | stuck | ambiguous).
//                   Every number has 17 significant digits, so a resumed monitor reloads it exactly.
//   events.jsonl    one JSON object per line, flushed as heard: "fault" (applied by the plant),
//                   "fault_command" (an operator's command and its answer), "detection", "isolation",
//                   "reconfiguration", "uncertified", "cleared" (FDIR reports, with the gain in force),
//                   "graph_switch", "loss" (a vehicle declared lost), "monitor_start", "monitor_resume",
//                   "steps_missing", "run_end"; each with its "step" and simulated time "t".
#pragma once

#include <cstdint>
#include <fstream>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "fdir/monitor/run_record.h"

namespace fdir::monitor {

/// Inclusive range of control steps the recording lacks.
struct StepGap {
  long first = 0, last = 0;
};

class EventLog {
 public:
  /// Opens `path` for appending (resume) or truncates it.  @throws std::runtime_error naming the file.
  EventLog(const std::string& path, bool append);
  void Fault(const transport::FaultApplied& applied);
  void FaultCommand(const transport::FaultCommand& command, const transport::FaultAck& ack);
  void Fdir(const transport::FdirStatus& report);
  void Graph(const transport::GraphState& graph);
  void Loss(int vehicle, long step, double t);
  void Gap(const StepGap& gap, double dt);
  /// Any other event: `fields` are added to {"event": name, "step": step, "t": t}.
  void Note(const std::string& name, long step, double t, const nlohmann::json& fields);
  void Flush();

 private:
  void Line(const nlohmann::json& j);
  std::ofstream out_;
};

/// What a resumed monitor takes back from events.jsonl into its record (FDIR reports, applied
/// faults, accepted fault commands, graphs) and the events that are not in the record.
struct ResumedEvents {
  uint64_t lost_mask = 0;  // vehicles a "loss" event names
  int monitor_restarts = 0;  // "monitor_resume" events so far
  std::vector<StepGap> gaps;  // "steps_missing" events so far
};
/// Reads `path` (a line cut short by a kill is ignored) into `record`. A missing file is an empty log.
/// @throws std::runtime_error naming the file and line of an event that cannot be read.
ResumedEvents LoadEvents(const std::string& path, RunRecord* record);

class TrajectoryStream {
 public:
  /// Creates `path` with its header, or with `resume` loads the steps it holds into `record` (every
  /// column back to the bit) and appends after them; a step the kill left partly written is cut off.
  /// @throws std::runtime_error naming the file (and line) that cannot be read or written.
  TrajectoryStream(RunRecord* record, const std::string& path, bool resume);

  /// Writes every step from next_step() on that can no longer change: each vehicle has its truth
  /// and its telemetry (or is in `lost_mask`, or has telemetry of a later step: this one was
  /// dropped). A step whose truth is missing while a later one arrived is skipped and returned as a
  /// gap. `final` (the run is over): every remaining step with truth is written, missing telemetry as nan.
  std::vector<StepGap> Advance(uint64_t lost_mask, bool final);
  long next_step() const { return next_; }
  /// Steps written so far (including those loaded on resume).
  long rows_written() const { return written_; }

 private:
  void WriteStep(long k);

  RunRecord* record_;
  std::string path_;
  std::ofstream out_;
  int n_ = 0, m_ = 0, ne_ = 0;  // columns: the largest model of the team
  long next_ = 0, written_ = 0;
  size_t faults_seen_ = 0, reports_seen_ = 0;
  // Per vehicle, in step order: the applied faults and FDIR reports not yet reached by next_.
  std::map<int, std::vector<transport::FaultApplied>> pending_faults_;
  std::map<int, std::vector<transport::FdirStatus>> pending_reports_;
  std::map<int, std::vector<std::string>> fault_state_, fdi_state_;  // per vehicle, per actuator
};

}  // namespace fdir::monitor
