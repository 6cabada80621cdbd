// sim_plant: integrates every vehicle of a scenario and owns simulated time.
#include <iostream>

#include <spdlog/spdlog.h>

#include "fdir/runtime/process_options.h"
#include "fdir/runtime/shutdown.h"
#include "fdir/sim_plant/plant_node.h"

int main(int argc, char** argv) {
  using namespace fdir;
  try {
    const auto options = runtime::ParseProcessOptions(argc, argv, {}, {"scenario"});
    spdlog::set_level(spdlog::level::from_str(options.log_level));
    spdlog::set_pattern("[%H:%M:%S.%e] [sim_plant] [%l] %v");
    const auto scenario = runtime::LoadScenarioWithOverrides(options);
    auto participant = transport::CreateParticipant(options.participant);
    runtime::InstallShutdownHandlers(participant.get());
    sim_plant::PlantNode node(scenario, participant.get());
    return node.Run();
  } catch (const runtime::UsageError& e) {
    std::cerr << "sim_plant: " << e.what() << "\nusage: sim_plant --scenario FILE [flags]\n" << runtime::CommonUsage();
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "sim_plant: " << e.what() << "\n";
    return 2;
  }
}
