// sim_plant: integrates every vehicle of a scenario and owns simulated time.
#include "fdir/runtime/process_main.h"
#include "fdir/sim_plant/plant_node.h"

int main(int argc, char** argv) {
  using namespace fdir;
  const runtime::ProcessSpec spec{"sim_plant", "sim_plant: integrates every vehicle of a scenario and owns simulated time",
                                  "Exit status: 0 the mission ran to its end, 1 the run failed or was aborted,\n"
                                  "2 bad command line or scenario."};
  return runtime::RunProcessMain(argc, argv, spec, [](const runtime::ProcessContext& c) {
    sim_plant::PlantNode node(c.scenario, &c.participant);
    return node.Run();
  });
}
