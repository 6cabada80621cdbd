// fault_inject's command line -> one FaultCommand (syntax only: the plant
// decides whether the fault can be applied and answers with a FaultAck).
#pragma once

#include <map>
#include <string>

#include "fdir/transport/messages.h"

namespace fdir::tools {

/// @param flags the process-specific flags of fault_inject (vehicle, actuator,
/// type, effectiveness, value, at). @throws runtime::UsageError naming the flag.
transport::FaultCommand ParseFaultRequest(const std::map<std::string, std::string>& flags);

/// "vehicle 3 actuator 2 outage" for messages.
std::string DescribeFault(const transport::FaultCommand& command);

}  // namespace fdir::tools
