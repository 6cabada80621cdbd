// graph_switch's command line -> one GraphSwitchCommand (syntax only: the
// graph_switcher decides whether the switch can be made and answers with a GraphSwitchAck).
#pragma once

#include <map>
#include <string>

#include "fdir/transport/messages.h"

namespace fdir::tools {

/// @param flags the process-specific flags of graph_switch (graph, at).
/// @throws runtime::UsageError naming the flag (missing --graph, a name longer than 31 characters,
/// --at not a number).
transport::GraphSwitchCommand ParseGraphSwitchRequest(const std::map<std::string, std::string>& flags);

/// "graph G2 now" / "graph G2 at t = 350 s" for messages.
std::string DescribeGraphSwitch(const transport::GraphSwitchCommand& command);

}  // namespace fdir::tools
