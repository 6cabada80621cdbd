#include "graph_switch_request.h"

#include <cstring>

#include "fdir/runtime/cli.h"

namespace fdir::tools {

transport::GraphSwitchCommand MakeGraphSwitchCommand(const std::string& name, std::optional<double> at) {
  transport::GraphSwitchCommand c;
  if (name.empty() || name.size() >= c.graph.size())
    throw runtime::UsageError("--graph: '" + name + "' is not a graph name (1.." + std::to_string(c.graph.size() - 1) + " characters)");
  std::memcpy(c.graph.data(), name.data(), name.size());
  if (at) {
    c.apply_now = 0;
    c.t_apply = *at;
  }
  return c;
}

std::string DescribeGraphSwitch(const transport::GraphSwitchCommand& c) {
  const std::string name(c.graph.data(), strnlen(c.graph.data(), c.graph.size()));
  return "graph " + name + (c.apply_now ? " now" : " at t = " + std::to_string(c.t_apply) + " s");
}

}  // namespace fdir::tools
