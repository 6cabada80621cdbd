// team_monitor: records a run and writes summary.json, trajectory.csv and the plots.
#include <iostream>

#include <spdlog/spdlog.h>

#include "fdir/monitor/monitor_node.h"
#include "fdir/runtime/process_options.h"
#include "fdir/runtime/shutdown.h"

int main(int argc, char** argv) {
  using namespace fdir;
  try {
    const auto options = runtime::ParseProcessOptions(argc, argv, {"out", "backends"}, {"scenario", "out"});
    spdlog::set_level(spdlog::level::from_str(options.log_level));
    spdlog::set_pattern("[%H:%M:%S.%e] [team_monitor] [%l] %v");
    const auto scenario = runtime::LoadScenarioWithOverrides(options);
    auto participant = transport::CreateParticipant(options.participant);
    runtime::InstallShutdownHandlers(participant.get());
    const auto backends = options.extra.count("backends") ? options.extra.at("backends")
                                                          : "all=" + transport::BackendName(options.participant.backend);
    monitor::MonitorNode node(scenario, participant.get(), options.extra.at("out"), backends);
    return node.Run();
  } catch (const runtime::UsageError& e) {
    std::cerr << "team_monitor: " << e.what() << "\nusage: team_monitor --scenario FILE --out DIR [--backends LIST] [flags]\n"
              << runtime::CommonUsage();
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "team_monitor: " << e.what() << "\n";
    return 2;
  }
}
