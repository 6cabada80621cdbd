// graph_switch's command line -> one GraphSwitchCommand (syntax only: the
// graph_switcher decides whether the switch can be made and answers with a GraphSwitchAck).
#pragma once

#include <optional>
#include <string>

#include "fdir/transport/messages.h"

namespace fdir::tools {

/// @param graph the --graph name, @param at the --at time (nullopt: now; non-finite passes: the
/// switcher rejects it with its reason). @throws runtime::UsageError naming --graph for a name of
/// 0 or more than 31 characters.
transport::GraphSwitchCommand MakeGraphSwitchCommand(const std::string& graph, std::optional<double> at);

/// "graph G2 now" / "graph G2 at t = 350 s" for messages.
std::string DescribeGraphSwitch(const transport::GraphSwitchCommand& command);

}  // namespace fdir::tools
