// Fuzz target: the graph_switcher's check of an operator's GraphSwitchCommand (NameOf,
// SwitchProblem, OperatorStepFrom) on the shipped switching scenario, at a fuzzed run time.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

#include "fdir/graph_switcher/graph_schedule.h"
#include "fdir/scenario/scenario.h"
#include "fdir/transport/messages.h"
#include "fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const fdir::scenario::Scenario scenario =
      fdir::scenario::LoadScenario(std::string(FDIR_SCENARIO_DIR) + "/ch5_switching.yaml");
  fdir::fuzz::FuzzInput in(data, size);
  fdir::transport::GraphSwitchCommand c;
  c.request_id = in.Take<int64_t>();
  in.TakeBytes(c.graph.data(), c.graph.size());
  c.apply_now = in.Take<int32_t>();
  c.t_apply = in.Take<double>();
  const double now = std::fabs(std::fmod(in.Take<double>(), scenario.timing.duration + 1.0));
  const auto name = fdir::graph_switcher::NameOf(c.graph);
  if (!name || name->empty()) return 0;
  const double t_apply = c.apply_now ? now : c.t_apply;
  const std::string problem = fdir::graph_switcher::SwitchProblem(scenario, *name, t_apply, std::isfinite(now) ? now : 0.0);
  if (problem.empty()) {
    if (!scenario.topology.GraphIndex(*name) || !std::isfinite(t_apply)) __builtin_trap();  // accepted only what exists
    const long current = scenario.timing.StepAt(now) - 1;
    (void)fdir::graph_switcher::OperatorStepFrom(scenario.timing, current, t_apply);
  }
  return 0;
}
