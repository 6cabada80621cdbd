// The one check every fault goes through before the plant applies it, whether
// it comes from the scenario file or from a FaultCommand on the topic.
#pragma once

#include <limits>
#include <string>

#include "fdir/scenario/scenario.h"
#include "fdir/sim_plant/team_plant.h"

namespace fdir::sim_plant {

/// "" when `fault` can be applied to `plant` at simulated time fault.t, else
/// the reason (unknown vehicle, actuator out of range, effectiveness outside
/// (0, 1], non-finite value, time in the past, time after `mission_end`).
std::string FaultProblem(const scenario::Fault& fault, const TeamPlant& plant,
                         double mission_end = std::numeric_limits<double>::infinity());

/// "" when a vehicle's Command can be applied to a model with `model_m` inputs: it declares
/// `declared_m` == model_m inputs, model_m <= `capacity` (the entries of `u`), and u[0..model_m) are
/// finite; else the reason (for the plant's log; the previous command is then held).
std::string CommandProblem(int declared_m, const double* u, size_t capacity, int model_m);

}  // namespace fdir::sim_plant
