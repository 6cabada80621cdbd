// sim_plant: integrates every vehicle of a scenario and owns simulated time.
#include "fdir/runtime/process_main.h"
#include "fdir/runtime/startup_failure.h"

#include <optional>
#include "fdir/sim_plant/plant_node.h"

int main(int argc, char** argv) {
  using namespace fdir;
  return runtime::RunProcessMain(argc, argv, "sim_plant", "sim_plant --scenario FILE [flags]", {}, {"scenario"},
                                 [](const runtime::ProcessContext& c) {
                                   std::optional<sim_plant::PlantNode> node;
                                   try {
                                     node.emplace(c.scenario, &c.participant);
                                   } catch (const std::exception& e) {
                                     runtime::ReportPlantFailure(c.participant);
                                     throw runtime::StartupFailure(std::string("the plant cannot start: ") + e.what());
                                   }
                                   return node->Run();
                                 });
}
