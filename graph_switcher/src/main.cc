// graph_switcher: publishes the scenario's switching schedule of communication
// graphs and serves operator switch commands (graph_switch) during the run.
#include "fdir/graph_switcher/graph_switcher_node.h"
#include "fdir/runtime/process_main.h"

#include <cstdio>

int main(int argc, char** argv) {
  using namespace fdir;
  return runtime::RunProcessMain(argc, argv, "graph_switcher", "graph_switcher --scenario FILE [flags]", {}, {"scenario"},
                                 [](const runtime::ProcessContext& c) {
                                   if (!c.scenario.topology.Switching()) {
                                     std::fprintf(stderr, "graph_switcher: the scenario has no topology.graphs: nothing to switch\n");
                                     return 2;
                                   }
                                   graph_switcher::GraphSwitcherNode node(c.scenario, &c.participant);
                                   return node.Run();
                                 });
}
