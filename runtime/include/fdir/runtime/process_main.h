// The common body of every process main of a run: parse the flags (the shared ones and the
// process's own), set up logging, load the scenario, create the DDS participant, install signal
// handling, run, and turn every error into a message on stderr and an exit status:
// exit_code::kBadInput for bad input (a UsageError, an invalid scenario), exit_code::kFailed for
// anything else (a failed design, a transport error, ...).
#pragma once

#include <functional>
#include <string>

#include "fdir/runtime/process_options.h"

namespace fdir::runtime {

struct ProcessContext {
  const ProcessOptions& options;
  const scenario::Scenario& scenario;
  transport::Participant& participant;
};

struct ProcessSpec {
  std::string name;         ///< binary name, for --help, logs and errors
  std::string description;  ///< first line of --help
  std::string footer;       ///< end of --help (exit statuses)
  /// Adds the process's own flags (besides kProcessFlags) to the app, bound to the caller's variables.
  std::function<void(CLI::App&)> add_flags = [](CLI::App&) {};
  /// After parsing: text added to `name` in every log line (e.g. the agent's vehicle id); may be empty.
  std::function<std::string()> log_tag = [] { return std::string(); };
};

/// @param body the process loop, called once everything is set up; its return value is the exit status.
int RunProcessMain(int argc, char** argv, const ProcessSpec& spec, const std::function<int(const ProcessContext&)>& body);

/// The exit status of an exception escaping a process main: kBadInput for a UsageError or a
/// scenario::ScenarioError, kFailed for every other std::exception (a StartupFailure included:
/// a process that cannot start is an internal failure, whatever the cause it reports).
int ExitStatusOf(const std::exception& e);

}  // namespace fdir::runtime
