// auv_agent: the controller of one vehicle (leader or follower), or a chapter-6 team's exo-system.
#include <optional>
#include <string>

#include "fdir/agent/agent_node.h"
#include "fdir/agent/exo_node.h"
#include "fdir/runtime/process_main.h"
#include "fdir/runtime/startup_failure.h"

int main(int argc, char** argv) {
  using namespace fdir;
  int vehicle = -1;
  std::string persist_dir;
  bool rejoin = false;
  const runtime::ProcessSpec spec{
      "auv_agent", "auv_agent: the controller of one vehicle (leader or follower) of a running team",
      "Exit status: 0 the run finished, 1 it failed or was aborted (or the vehicle could not start),\n"
      "2 bad command line or scenario, 4 the plant declared this vehicle lost.",
      [&](CLI::App& app) {
        runtime::AddIntFlag(app, "--vehicle", &vehicle, 0, runtime::kMaxVehicleId, "this vehicle's id in the scenario (chapter 6: exo.id runs the exo-system)")
            ->required();
        runtime::AddTextFlag(app, "--persist", &persist_dir,
                             "output folder of the run: journal every step and checkpoint the agent's state in "
                             "DIR/agent_state/vehicle_<id>.{journal,state}, so that a killed agent can be restarted");
        app.add_flag("--rejoin", rejoin,
                     "start from the state --persist wrote (same --run-id): rebuild the agent and rejoin the running team "
                     "at the step the plant is at (docs/design/restart.md); the exo node (chapter 6) needs no --persist");
      },
      [&] { return std::to_string(vehicle); }};
  return runtime::RunProcessMain(argc, argv, spec, [&](const runtime::ProcessContext& c) {
    if (c.scenario.exo && vehicle == c.scenario.exo->id) {  // chapter 6: the exo-system's process
      // Its state is a function of time: --rejoin needs no files, and it persists nothing.
      if (!persist_dir.empty())
        throw runtime::UsageError("--persist: the exo node (vehicle " + std::to_string(vehicle) +
                                  ") persists nothing (its state is a function of time); restart it with --rejoin alone");
      std::optional<agent::ExoNode> exo;
      try {
        exo.emplace(c.scenario, &c.participant);
      } catch (const std::exception& e) {
        runtime::ReportStartupFailure(c.participant, vehicle, e.what());
        throw runtime::StartupFailure(std::string("exo node ") + std::to_string(vehicle) + " cannot start: " + e.what());
      }
      if (rejoin) exo->SetRejoin();
      return exo->Run();
    }
    if (rejoin && persist_dir.empty()) throw runtime::UsageError("--rejoin: needs --persist DIR (the run's output folder)");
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
    if (!persist_dir.empty()) {
      try {
        node->Persist(persist_dir, rejoin);
      } catch (const agent::RejoinError& e) {
        throw runtime::UsageError(std::string("vehicle ") + std::to_string(vehicle) + " cannot " +
                                  (rejoin ? "rejoin: " : "persist its state: ") + e.what());
      } catch (const std::invalid_argument& e) {
        throw runtime::UsageError(e.what());
      }
    }
    return node->Run();
  });
}
