#include "graph_switch_request.h"

#include <cstring>

#include "fdir/runtime/process_options.h"

namespace fdir::tools {

transport::GraphSwitchCommand ParseGraphSwitchRequest(const std::map<std::string, std::string>& flags) {
  if (!flags.count("graph")) throw runtime::UsageError("missing required flag --graph");
  const std::string& name = flags.at("graph");
  transport::GraphSwitchCommand c;
  if (name.empty() || name.size() >= c.graph.size())
    throw runtime::UsageError("--graph: '" + name + "' is not a graph name (1.." + std::to_string(c.graph.size() - 1) + " characters)");
  std::memcpy(c.graph.data(), name.data(), name.size());
  if (flags.count("at")) {
    c.apply_now = 0;
    c.t_apply = runtime::ParseFlagNumber("at", flags.at("at"));  // non-finite: the switcher rejects it with its reason
  }
  return c;
}

std::string DescribeGraphSwitch(const transport::GraphSwitchCommand& c) {
  const std::string name(c.graph.data(), strnlen(c.graph.data(), c.graph.size()));
  return "graph " + name + (c.apply_now ? " now" : " at t = " + std::to_string(c.t_apply) + " s");
}

}  // namespace fdir::tools
