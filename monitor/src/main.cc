// team_monitor: records a run and writes summary.json, trajectory.csv and the plots.
#include "fdir/monitor/monitor_node.h"
#include "fdir/runtime/process_main.h"
#include "fdir/runtime/startup_failure.h"

#include <optional>

int main(int argc, char** argv) {
  using namespace fdir;
  return runtime::RunProcessMain(
      argc, argv, "team_monitor", "team_monitor --scenario FILE --out DIR [--backends LIST] [flags]", {"out", "backends"},
      {"scenario", "out"}, [](const runtime::ProcessContext& c) {
        const auto backends = c.options.extra.count("backends")
                                  ? c.options.extra.at("backends")
                                  : "all=" + transport::BackendName(c.options.participant.backend);
        std::optional<monitor::MonitorNode> node;
        try {
          node.emplace(c.scenario, &c.participant, c.options.extra.at("out"), backends);
        } catch (const std::exception& e) {
          runtime::ReportStartupFailure(c.participant, transport::kMonitorId, e.what());
          throw runtime::StartupFailure(std::string("the monitor cannot start: ") + e.what());
        }
        return node->Run();
      });
}
