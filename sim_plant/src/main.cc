// sim_plant: integrates every vehicle of a scenario and owns simulated time.
#include "fdir/runtime/process_main.h"
#include "fdir/sim_plant/plant_node.h"

int main(int argc, char** argv) {
  using namespace fdir;
  return runtime::RunProcessMain(argc, argv, "sim_plant", "sim_plant --scenario FILE [flags]", {}, {"scenario"},
                                 [](const runtime::ProcessContext& c) {
                                   sim_plant::PlantNode node(c.scenario, &c.participant);
                                   return node.Run();
                                 });
}
