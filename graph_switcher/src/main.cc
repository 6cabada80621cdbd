// graph_switcher: publishes the scenario's switching schedule of communication
// graphs and serves operator switch commands (graph_switch) during the run.
#include "fdir/graph_switcher/graph_switcher_node.h"
#include "fdir/runtime/process_main.h"
#include "fdir/runtime/startup_failure.h"

#include <cstdio>
#include <optional>

int main(int argc, char** argv) {
  using namespace fdir;
  return runtime::RunProcessMain(argc, argv, "graph_switcher", "graph_switcher --scenario FILE [flags]", {}, {"scenario"},
                                 [](const runtime::ProcessContext& c) {
                                   if (!c.scenario.topology.Switching()) {
                                     std::fprintf(stderr, "graph_switcher: the scenario has no topology.graphs: nothing to switch\n");
                                     return 2;
                                   }
                                   std::optional<graph_switcher::GraphSwitcherNode> node;
                                   try {
                                     node.emplace(c.scenario, &c.participant);
                                   } catch (const std::exception& e) {
                                     runtime::ReportStartupFailure(c.participant, graph_switcher::kGraphSwitcherId, e.what());
                                     throw runtime::StartupFailure(std::string("the graph switcher cannot start: ") + e.what());
                                   }
                                   return node->Run();
                                 });
}
