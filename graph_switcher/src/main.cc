// graph_switcher: publishes the scenario's switching schedule of communication
// graphs and serves operator switch commands (graph_switch) during the run.
#include <optional>

#include "fdir/graph_switcher/graph_switcher_node.h"
#include "fdir/runtime/process_main.h"
#include "fdir/runtime/startup_failure.h"

int main(int argc, char** argv) {
  using namespace fdir;
  const runtime::ProcessSpec spec{
      "graph_switcher",
      "graph_switcher: publishes the scenario's switching schedule of communication graphs and serves operator "
      "switch commands (graph_switch)",
      "Exit status: 0 the run finished, 1 it failed or was aborted (or the switcher could not start), 2 bad\n"
      "command line or a scenario without topology.graphs."};
  return runtime::RunProcessMain(argc, argv, spec, [](const runtime::ProcessContext& c) {
    if (!c.scenario.topology.Switching())
      throw runtime::UsageError("the scenario has no topology.graphs: nothing to switch");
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
