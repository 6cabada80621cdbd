// Command-line flags shared by every process of a run (plant, agents, monitor,
// CLIs), so that `--dds`, `--domain`, `--mode` mean the same thing everywhere.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "fdir/scenario/scenario.h"
#include "fdir/transport/participant.h"

namespace fdir::runtime {

/// Thrown for a bad flag; what() names the flag and the value.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct ProcessOptions {
  std::string scenario_path;
  transport::ParticipantOptions participant;     // --dds, --domain, --dds-interface, --dds-peer, --security + --identity
  std::optional<scenario::TimeMode> mode;         // --mode overrides timing.mode
  std::optional<double> warp;                     // --warp overrides timing.warp
  std::optional<double> max_warp;                 // --max-warp overrides timing.max_warp
  std::string log_level = "info";                 // --log-level trace|debug|info|warn|error
  std::map<std::string, std::string> extra;       // process-specific flags (--vehicle, --out, ...)
};

/// Parses argv. Flags take one value ("--flag value" or "--flag=value").
/// `extra_flags` lists the process-specific flags it accepts besides the common
/// ones; `required` those that must be given. @throws UsageError.
ProcessOptions ParseProcessOptions(int argc, char** argv, const std::vector<std::string>& extra_flags,
                                   const std::vector<std::string>& required);

/// The scenario with the command-line overrides applied (--mode, --warp).
scenario::Scenario LoadScenarioWithOverrides(const ProcessOptions& options);

/// A flag's number ("nan" and "inf" included: callers that need finite values
/// check, or pass them on to be rejected with a reason). @throws UsageError.
double ParseFlagNumber(const std::string& flag, const std::string& value);
/// A flag's integer. @throws UsageError naming the flag.
int ParseFlagInt(const std::string& flag, const std::string& value);

/// Integer value of an extra flag. @throws UsageError naming the flag.
int ExtraInt(const ProcessOptions& options, const std::string& flag);

/// The usage text of the common flags, for --help.
std::string CommonUsage();

}  // namespace fdir::runtime
