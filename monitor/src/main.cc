// team_monitor: records a run and writes summary.json, trajectory.csv and the plots.
#include <optional>

#include "fdir/monitor/monitor_node.h"
#include "fdir/runtime/process_main.h"
#include "fdir/runtime/startup_failure.h"

int main(int argc, char** argv) {
  using namespace fdir;
  std::string out_dir, backends;
  const runtime::ProcessSpec spec{
      "team_monitor", "team_monitor: records a run and writes summary.json, trajectory.csv and the plots",
      "Exit status: 0 the run finished and the results are written, 1 the run or the writing failed (or the\n"
      "monitor could not start), 2 bad command line or scenario.",
      [&](CLI::App& app) {
        runtime::AddTextFlag(app, "--out", &out_dir, "output folder for the results")->type_name("DIR")->required();
        runtime::AddTextFlag(app, "--backends", &backends,
                             "who runs which DDS backend, for the summary: plant=cyclone,monitor=fast,1=fast,... "
                             "(default all=<--dds>)")
            ->type_name("LIST");
      }};
  return runtime::RunProcessMain(argc, argv, spec, [&](const runtime::ProcessContext& c) {
    if (backends.empty()) backends = "all=" + transport::BackendName(c.options.participant.backend);
    std::optional<monitor::MonitorNode> node;
    try {
      node.emplace(c.scenario, &c.participant, out_dir, backends);
    } catch (const std::exception& e) {
      runtime::ReportStartupFailure(c.participant, transport::kMonitorId, e.what());
      throw runtime::StartupFailure(std::string("the monitor cannot start: ") + e.what());
    }
    return node->Run();
  });
}
