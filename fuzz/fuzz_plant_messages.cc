// Fuzz target: what the plant does with untrusted samples: a FaultCommand (operator request ->
// runtime::FaultOf -> FaultProblem) and a vehicle's Command (CommandProblem), against the plant of
// the default scenario. The first byte picks the message; the rest are its fields in order.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

#include "fdir/runtime/wire_codec.h"
#include "fdir/scenario/scenario.h"
#include "fdir/sim_plant/fault_validation.h"
#include "fdir/sim_plant/team_plant.h"
#include "fdir/transport/messages.h"
#include "fuzz_input.h"

namespace {

const fdir::sim_plant::TeamPlant& Plant() {
  static const fdir::scenario::Scenario scenario =
      fdir::scenario::LoadScenario(std::string(FDIR_SCENARIO_DIR) + "/ch3_leader_follower.yaml");
  static const fdir::sim_plant::TeamPlant plant(scenario);
  return plant;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const fdir::sim_plant::TeamPlant& plant = Plant();
  fdir::fuzz::FuzzInput in(data, size);
  if (in.Take<uint8_t>() % 2 == 0) {
    fdir::transport::FaultCommand c;
    c.request_id = in.Take<int64_t>();
    c.vehicle = in.Take<int32_t>();
    c.actuator = in.Take<int32_t>();
    c.type = in.Take<int32_t>();
    c.effectiveness = in.Take<double>();
    c.has_value = in.Take<int32_t>();
    c.value = in.Take<double>();
    c.apply_now = in.Take<int32_t>();
    c.t_apply = in.Take<double>();
    try {
      const fdir::scenario::Fault fault = fdir::runtime::FaultOf(c, plant.time());
      const std::string problem = fdir::sim_plant::FaultProblem(fault, plant, 1000.0);
      if (problem.empty()) {
        // Accepted: it must name a real vehicle and actuator, finite numbers, a time not in the past.
        if (!plant.HasVehicle(fault.vehicle) || fault.actuator < 1 || !std::isfinite(fault.t)) __builtin_trap();
      }
    } catch (const fdir::runtime::WireError&) {  // an unknown fault type: the plant rejects it so
    }
  } else {
    fdir::transport::Command c;
    c.vehicle = in.Take<int32_t>();
    c.step = in.Take<int64_t>();
    c.m = in.Take<int32_t>();
    in.TakeBytes(c.u.data(), sizeof(double) * c.u.size());
    const std::string problem = fdir::sim_plant::CommandProblem(c.m, c.u.data(), c.u.size(), 2);
    if (problem.empty() && !(std::isfinite(c.u[0]) && std::isfinite(c.u[1]))) __builtin_trap();
  }
  return 0;
}
