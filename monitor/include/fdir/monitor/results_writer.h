// Writes the results contract of docs/scenario-format.md into an output folder:
// summary.json, trajectory.csv and the PNG plots (drawn with gnuplot).
#pragma once

#include <string>
#include <vector>

#include "fdir/monitor/run_record.h"
#include "fdir/monitor/team_verification.h"
#include "fdir/transport/messages.h"

namespace fdir::monitor {

struct RunOutcome {
  std::string status;              // "finished" | "aborted"
  transport::RunStatus last_status;  // the plant's final RunStatus
  std::string backends;            // "plant=cyclone,monitor=cyclone,0=fast,..."
  std::vector<TeamCheck> team_checks;  // VerifyTeam(record): empty where it does not apply
};

/// @throws std::runtime_error naming the file that could not be written.
void WriteSummary(const RunRecord& record, const RunOutcome& outcome, const std::string& path);
void WriteTrajectory(const RunRecord& record, const std::string& path);
/// outputs.png (every vehicle's outputs against the leader's reference) and
/// consensus_error.png (|e_i| of every follower, log scale), from trajectory.csv.
/// @throws std::runtime_error when gnuplot is missing or fails.
void WritePlots(const RunRecord& record, const std::string& out_dir);

}  // namespace fdir::monitor
