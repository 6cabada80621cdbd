// auv_agent: the controller of one vehicle (leader or follower).
#include <iostream>

#include <spdlog/spdlog.h>

#include "fdir/agent/agent_node.h"
#include "fdir/runtime/process_options.h"
#include "fdir/runtime/shutdown.h"

int main(int argc, char** argv) {
  using namespace fdir;
  try {
    const auto options = runtime::ParseProcessOptions(argc, argv, {"vehicle"}, {"scenario", "vehicle"});
    const int vehicle = runtime::ExtraInt(options, "vehicle");
    spdlog::set_level(spdlog::level::from_str(options.log_level));
    spdlog::set_pattern("[%H:%M:%S.%e] [auv_agent " + std::to_string(vehicle) + "] [%l] %v");
    const auto scenario = runtime::LoadScenarioWithOverrides(options);
    if (!scenario.HasVehicle(vehicle))
      throw runtime::UsageError("--vehicle: " + std::to_string(vehicle) + " is not a vehicle of scenario '" + scenario.name + "'");
    auto participant = transport::CreateParticipant(options.participant);
    runtime::InstallShutdownHandlers(participant.get());
    agent::AgentNode node(scenario, vehicle, participant.get());
    return node.Run();
  } catch (const runtime::UsageError& e) {
    std::cerr << "auv_agent: " << e.what() << "\nusage: auv_agent --scenario FILE --vehicle ID [flags]\n" << runtime::CommonUsage();
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "auv_agent: " << e.what() << "\n";
    return 2;
  }
}
