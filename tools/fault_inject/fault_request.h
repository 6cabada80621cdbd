// fault_inject's command line -> one FaultCommand (syntax only: the plant
// decides whether the fault can be applied and answers with a FaultAck).
#pragma once

#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include "fdir/transport/messages.h"

namespace fdir::tools {

/// The fault flags of fault_inject as given.
struct FaultRequestFlags {
  int vehicle = -1;                     // --vehicle ID (required)
  int actuator = -1;                    // --actuator K, 1-based (required)
  std::string type;                     // --type loe|outage|stuck|clear (required)
  std::optional<double> effectiveness;  // --effectiveness G: loe only (required for loe)
  std::optional<double> value;          // --value V: stuck only
  std::optional<double> at;             // --at T: mission time; default now
};

/// Adds the fault flags to `app`, stored in *flags. Numbers are read strictly (runtime/cli.h);
/// non-finite --effectiveness, --value and --at pass: the plant rejects them with its reason.
void AddFaultRequestFlags(CLI::App& app, FaultRequestFlags* flags);

/// The command of the flags. @throws runtime::UsageError naming the flag (an --effectiveness or
/// --value that does not apply to the type, a loe without --effectiveness).
transport::FaultCommand MakeFaultCommand(const FaultRequestFlags& flags);

/// "vehicle 3 actuator 2 outage" for messages.
std::string DescribeFault(const transport::FaultCommand& command);

}  // namespace fdir::tools
