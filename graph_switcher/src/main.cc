// graph_switcher: publishes the scenario's switching schedule of communication
// graphs and serves operator switch commands (graph_switch) during the run.
#include "fdir/graph_switcher/graph_switcher_node.h"
#include "fdir/runtime/process_main.h"

int main(int argc, char** argv) {
  using namespace fdir;
  const runtime::ProcessSpec spec{
      "graph_switcher",
      "graph_switcher: publishes the scenario's switching schedule of communication graphs and serves operator "
      "switch commands (graph_switch)",
      "Exit status: 0 the run finished, 1 it failed or was aborted, 2 bad command line or a scenario without\n"
      "topology.graphs."};
  return runtime::RunProcessMain(argc, argv, spec, [](const runtime::ProcessContext& c) {
    if (!c.scenario.topology.Switching())
      throw runtime::UsageError("the scenario has no topology.graphs: nothing to switch");
    graph_switcher::GraphSwitcherNode node(c.scenario, &c.participant);
    return node.Run();
  });
}
