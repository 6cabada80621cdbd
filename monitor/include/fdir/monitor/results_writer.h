// Writes the results contract of docs/scenario-format.md into an output folder:
// summary.json, trajectory.csv and the PNG plots (drawn with gnuplot).
#pragma once

#include <string>
#include <string_view>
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

/// `text` as a single-quoted gnuplot string literal: ' doubled, control characters, ` and @ (gnuplot's
/// command and macro substitutions) replaced by '?', so no text can end the string or the command.
std::string GnuplotQuoted(std::string_view text);

/// Runs gnuplot (found on PATH, started directly: no shell in between) with working directory `dir`,
/// writing `script` to its standard input. Returns its exit status, -1 if it could not be started
/// (or `dir` entered) or did not read the whole script.
int RunGnuplot(const std::string& script, const std::string& dir);

/// @throws std::runtime_error naming the file that could not be written.
void WriteSummary(const RunRecord& record, const RunOutcome& outcome, const std::string& path);
void WriteTrajectory(const RunRecord& record, const std::string& path);
/// outputs.png (every vehicle's outputs against the leader's reference) and
/// consensus_error.png (|e_i| of every follower, log scale), from trajectory.csv.
/// gnuplot runs (no shell) inside out_dir and reads its script on stdin; titles are GnuplotQuoted.
/// @throws std::runtime_error when gnuplot is missing or fails.
void WritePlots(const RunRecord& record, const std::string& out_dir);

}  // namespace fdir::monitor
