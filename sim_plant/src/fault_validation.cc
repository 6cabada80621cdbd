#include "fdir/sim_plant/fault_validation.h"

#include <cmath>
#include <sstream>

namespace fdir::sim_plant {

std::string FaultProblem(const scenario::Fault& fault, const TeamPlant& plant, double mission_end) {
  std::ostringstream why;
  if (!plant.HasVehicle(fault.vehicle)) {
    why << "unknown vehicle " << fault.vehicle;
    return why.str();
  }
  const int m = static_cast<int>(plant.vehicle(fault.vehicle).u_commanded.size());
  if (fault.actuator < 1 || fault.actuator > m) {
    why << "actuator " << fault.actuator << " out of range 1.." << m << " of vehicle " << fault.vehicle;
    return why.str();
  }
  if (fault.type == scenario::FaultType::kLoe && !(std::isfinite(fault.effectiveness) && fault.effectiveness > 0.0 &&
                                                   fault.effectiveness <= 1.0)) {
    why << "effectiveness " << fault.effectiveness << " outside (0, 1]";
    return why.str();
  }
  if (fault.value && !std::isfinite(*fault.value)) {
    why << "non-finite stuck value " << *fault.value;
    return why.str();
  }
  if (!std::isfinite(fault.t)) return "non-finite time";
  // A fault must act from a step that has not been taken yet.
  if (fault.t < plant.time() - 1e-9 * plant.control_period()) {
    why << "time " << fault.t << " s is in the past (simulated time is " << plant.time() << " s)";
    return why.str();
  }
  if (fault.t > mission_end) {
    why << "time " << fault.t << " s is after the end of the mission (" << mission_end << " s)";
    return why.str();
  }
  return "";
}

std::string CommandProblem(int declared_m, const double* u, size_t capacity, int model_m) {
  if (declared_m != model_m)
    return "it has " + std::to_string(declared_m) + " inputs, the model has " + std::to_string(model_m);
  if (model_m < 0 || static_cast<size_t>(model_m) > capacity)
    return "the model's " + std::to_string(model_m) + " inputs do not fit a command of " + std::to_string(capacity);
  for (int k = 0; k < model_m; ++k)
    if (!std::isfinite(u[k])) return "a non-finite input (u" + std::to_string(k + 1) + ")";
  return "";
}

}  // namespace fdir::sim_plant
