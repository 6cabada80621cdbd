// auv_agent: the controller of one vehicle (leader or follower), or a chapter-6 team's exo-system.
#include <optional>

#include "fdir/agent/agent_node.h"
#include "fdir/agent/exo_node.h"
#include "fdir/runtime/process_main.h"
#include "fdir/runtime/startup_failure.h"

int main(int argc, char** argv) {
  using namespace fdir;
  int vehicle = -1;
  const runtime::ProcessSpec spec{
      "auv_agent", "auv_agent: the controller of one vehicle (leader or follower) of a running team",
      "Exit status: 0 the run finished, 1 it failed or was aborted (or the vehicle could not start),\n"
      "2 bad command line or scenario, 4 the plant declared this vehicle lost.",
      [&](CLI::App& app) {
        runtime::AddIntFlag(app, "--vehicle", &vehicle, 0, runtime::kMaxVehicleId, "this vehicle's id in the scenario (chapter 6: exo.id runs the exo-system)")
            ->required();
      },
      [&] { return std::to_string(vehicle); }};
  return runtime::RunProcessMain(argc, argv, spec, [&](const runtime::ProcessContext& c) {
    if (c.scenario.exo && vehicle == c.scenario.exo->id) {  // chapter 6: the exo-system's process
      std::optional<agent::ExoNode> exo;
      try {
        exo.emplace(c.scenario, &c.participant);
      } catch (const std::exception& e) {
        runtime::ReportStartupFailure(c.participant, vehicle, e.what());
        throw runtime::StartupFailure(std::string("exo node ") + std::to_string(vehicle) + " cannot start: " + e.what());
      }
      return exo->Run();
    }
    if (!c.scenario.HasVehicle(vehicle))
      throw runtime::UsageError("--vehicle: " + std::to_string(vehicle) + " is not a vehicle of scenario '" +
                                c.scenario.name + "'");
    std::optional<agent::AgentNode> node;
    try {
      node.emplace(c.scenario, vehicle, &c.participant);
    } catch (const std::exception& e) {
      runtime::ReportStartupFailure(c.participant, vehicle, e.what());
      throw runtime::StartupFailure(std::string("vehicle ") + std::to_string(vehicle) + " cannot start: " + e.what());
    }
    return node->Run();
  });
}
