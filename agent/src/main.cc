// auv_agent: the controller of one vehicle (leader or follower).
#include "fdir/agent/agent_node.h"
#include "fdir/runtime/process_main.h"

int main(int argc, char** argv) {
  using namespace fdir;
  return runtime::RunProcessMain(
      argc, argv, "auv_agent", "auv_agent --scenario FILE --vehicle ID [flags]", {"vehicle"}, {"scenario", "vehicle"},
      [](const runtime::ProcessContext& c) {
        const int vehicle = runtime::ExtraInt(c.options, "vehicle");
        if (!c.scenario.HasVehicle(vehicle))
          throw runtime::UsageError("--vehicle: " + std::to_string(vehicle) + " is not a vehicle of scenario '" +
                                    c.scenario.name + "'");
        agent::AgentNode node(c.scenario, vehicle, &c.participant);
        return node.Run();
      });
}
