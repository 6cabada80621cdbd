// sim_plant: integrates every vehicle of a scenario and owns simulated time.
#include <optional>

#include "fdir/runtime/process_main.h"
#include "fdir/runtime/startup_failure.h"
#include "fdir/sim_plant/plant_node.h"

int main(int argc, char** argv) {
  using namespace fdir;
  const runtime::ProcessSpec spec{"sim_plant", "sim_plant: integrates every vehicle of a scenario and owns simulated time",
                                  "Exit status: 0 the mission ran to its end, 1 the run failed or was aborted (or the\n"
                                  "plant could not start), 2 bad command line or scenario."};
  return runtime::RunProcessMain(argc, argv, spec, [](const runtime::ProcessContext& c) {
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
