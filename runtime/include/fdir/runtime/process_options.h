// Command-line flags shared by the processes of a run (plant, agents, monitor, switcher) and the
// operator CLIs, so that `--dds`, `--domain`, `--mode` mean the same thing everywhere. Every
// shared flag is defined once, in AddSharedFlags (process_options.cc): a new shared flag goes
// there, in the group of the binaries that take it.
#pragma once

#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include "fdir/runtime/cli.h"
#include "fdir/scenario/scenario.h"
#include "fdir/transport/participant.h"

namespace fdir::runtime {

struct ProcessOptions {
  std::string scenario_path;                    // --scenario
  transport::ParticipantOptions participant;    // --dds, --domain, --run-id, --dds-interface, --dds-peer, --security + --identity
  std::optional<scenario::TimeMode> mode;       // --mode overrides timing.mode
  std::optional<double> warp;                   // --warp overrides timing.warp
  std::optional<double> max_warp;               // --max-warp overrides timing.max_warp
  std::string log_level = "info";               // --log-level trace|debug|info|warn|error|off
};

/// Groups of shared flags; a binary takes the groups it uses (combine with |) and refuses the rest.
enum SharedFlagGroup : unsigned {
  kScenarioFlag = 1u << 0,      ///< --scenario FILE
  kParticipantFlags = 1u << 1,  ///< --dds, --domain, --run-id, --dds-interface, --dds-peer: how to join the DDS team
  kTimingFlags = 1u << 2,       ///< --mode, --warp, --max-warp: overrides of the scenario's timing
  kLogFlag = 1u << 3,           ///< --log-level
  kProcessFlags = kScenarioFlag | kParticipantFlags | kTimingFlags | kLogFlag,  ///< a process of the run
};

/// Adds the shared flags of `groups` to `app`, stored in *options (defaults: ProcessOptions and
/// transport::ParticipantOptions). Values are checked while parsing (UsageError naming the flag):
/// --dds fast|cyclone, --domain 0..232 (the RTPS port formula), --warp/--max-warp finite and > 0,
/// --dds-interface/--dds-peer a host name or IPv4 address.
void AddSharedFlags(CLI::App& app, ProcessOptions* options, unsigned groups);

/// The scenario with the command-line overrides applied (--mode, --warp, --max-warp).
scenario::Scenario LoadScenarioWithOverrides(const ProcessOptions& options);

}  // namespace fdir::runtime
