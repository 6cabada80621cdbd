// auv_agent: the controller of one vehicle (leader or follower).
#include "fdir/agent/agent_node.h"
#include "fdir/runtime/process_main.h"
#include "fdir/runtime/startup_failure.h"

#include <optional>

int main(int argc, char** argv) {
  using namespace fdir;
  return runtime::RunProcessMain(
      argc, argv, "auv_agent", "auv_agent --scenario FILE --vehicle ID [flags]", {"vehicle"}, {"scenario", "vehicle"},
      [](const runtime::ProcessContext& c) {
        const int vehicle = runtime::ExtraInt(c.options, "vehicle");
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
