// Writes the results contract of docs/scenario-format.md into an output folder:
// summary.json, trajectory.csv and the PNG plots (drawn with gnuplot).
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "fdir/monitor/run_record.h"
#include "fdir/monitor/team_verification.h"
#include "fdir/transport/messages.h"

namespace fdir::monitor {

/// Where the results come from, for summary.json.
struct RunProvenance {
  std::string version;          // the project's VERSION
  std::string git_commit;       // of the build ("unknown" outside a git checkout; "-dirty" with local changes)
  std::string command_line;     // what the user ran (run_scenario's, else the monitor's own)
  std::string scenario_path;    // absolute
  std::string scenario_sha256;  // of the scenario file's bytes
};

/// What the recording holds and lacks (a killed and restarted monitor, a stopped run).
struct RecordingState {
  bool complete = true;          // every step of the mission recorded for every vehicle
  long steps_expected = 0;       // steps of the mission (0..duration/dt)
  std::vector<std::pair<long, long>> missing_steps;  // inclusive ranges never recorded
  int monitor_restarts = 0;
  std::string note;              // what is missing and why, in words (empty when complete)
};

/// A vehicle silent for kStallAfterSeconds or more (RunStatus.stalled_mask): tolerated up to
/// timing.lost_timeout, after which the plant declares it lost.
struct Stall {
  int vehicle = 0;
  long step = 0;         // the step the plant waited at when the silence became a stall
  double t = 0.0;        // its simulated time
  double seconds = 0.0;  // wall seconds silent, from the silence's start (the plant's clock)
  std::string end;       // "back" (it answered again), "rejoined" (a restarted agent took over), "lost", "ongoing"
  long rejoined_step = -1;  // "rejoined": the step the restarted agent took up
};

/// A restarted agent that took its vehicle back (ParticipantStatus kRejoined, docs/design/restart.md).
struct Rejoin {
  int vehicle = 0;
  long step = 0;                // the first step the restarted agent computes
  double t = 0.0;               // its simulated time
  long outage_step = 0;         // the first step without the vehicle's telemetry (the outage's start)
  double outage_seconds = 0.0;  // wall seconds from the vehicle's last telemetry to the rejoin (the monitor's clock)
};

/// The graph that remains after vehicles were lost (the newest loss).
struct TopologyAfterLoss {
  std::vector<int> lost;      // every vehicle lost so far
  bool spanning_tree = true;  // rooted at the leader (leader-follower), any root (leaderless)
  long step = 0;              // of the newest loss
  double t = 0.0;
};

struct RunOutcome {
  std::string status;              // "finished" | "aborted" | "running" (a partial summary written during the run)
  transport::RunStatus last_status;  // the plant's final RunStatus
  std::string backends;            // "plant=cyclone,monitor=cyclone,0=fast,..."
  std::vector<TeamCheck> team_checks;  // VerifyTeam(record): empty where it does not apply
  RunProvenance provenance;
  RecordingState recording;
  std::vector<Stall> stalls;       // in the order they began
  std::vector<Rejoin> rejoins;     // in the order they came
  std::string plant_lost;          // the plant was not heard any more: why the run stopped (empty: it was)
  std::optional<TopologyAfterLoss> topology;  // set once a vehicle was lost
};

/// Lowercase hex SHA-256 of the file's bytes. @throws std::runtime_error naming the file.
std::string FileSha256(const std::string& path);

/// `text` as a single-quoted gnuplot string literal: ' doubled, control characters, ` and @ (gnuplot's
/// command and macro substitutions) replaced by '?', so no text can end the string or the command.
std::string GnuplotQuoted(std::string_view text);

/// Runs gnuplot (found on PATH, started directly: no shell in between) with working directory `dir`,
/// writing `script` to its standard input. Returns its exit status, -1 if it could not be started
/// (or `dir` entered) or did not read the whole script.
int RunGnuplot(const std::string& script, const std::string& dir);

/// Written to path + ".tmp" and renamed over `path`, so a reader (or a kill) never sees half a summary.
/// @throws std::runtime_error naming the file that could not be written.
void WriteSummary(const RunRecord& record, const RunOutcome& outcome, const std::string& path);
/// outputs.png (every vehicle's outputs against the leader's reference), consensus_error.png
/// (|e_i| of every follower, log scale) and commands.png (each actuator's commanded and applied
/// input of every vehicle), from the record; graph switches, faults and reconfigurations are marked.
/// gnuplot runs (no shell) inside out_dir and reads its script on stdin; titles are GnuplotQuoted.
/// @throws std::runtime_error when gnuplot is missing or fails.
void WritePlots(const RunRecord& record, const std::string& out_dir);

}  // namespace fdir::monitor
