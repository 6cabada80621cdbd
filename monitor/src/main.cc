// team_monitor: records a run and writes summary.json, trajectory.csv and the plots.
#include "fdir/monitor/monitor_node.h"
#include "fdir/runtime/process_main.h"

int main(int argc, char** argv) {
  using namespace fdir;
  return runtime::RunProcessMain(
      argc, argv, "team_monitor", "team_monitor --scenario FILE --out DIR [--backends LIST] [flags]", {"out", "backends"},
      {"scenario", "out"}, [](const runtime::ProcessContext& c) {
        const auto backends = c.options.extra.count("backends")
                                  ? c.options.extra.at("backends")
                                  : "all=" + transport::BackendName(c.options.participant.backend);
        monitor::MonitorNode node(c.scenario, &c.participant, c.options.extra.at("out"), backends);
        return node.Run();
      });
}
