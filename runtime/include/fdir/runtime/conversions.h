// Small conversions the process nodes share: Eigen vectors to and from the
// fixed message arrays, seconds to a std::chrono duration, a fault command to
// the scenario's fault.
#pragma once

#include <chrono>
#include <optional>

#include <Eigen/Dense>

#include "fdir/scenario/scenario.h"
#include "fdir/transport/messages.h"

namespace fdir::runtime {

/// Copies v into the first v.size() entries of a message array.
template <typename Array>
void CopyTo(const Eigen::VectorXd& v, Array* out) {
  for (Eigen::Index i = 0; i < v.size(); ++i) (*out)[static_cast<size_t>(i)] = v(i);
}

/// The first n entries of a message array.
template <typename Array>
Eigen::VectorXd ToVector(const Array& a, int n) {
  return Eigen::Map<const Eigen::VectorXd>(a.data(), n);
}

inline std::chrono::nanoseconds Seconds(double s) { return std::chrono::nanoseconds(static_cast<long long>(s * 1e9)); }

/// The fault a FaultCommand asks for, acting from t_apply (or from `now` when apply_now);
/// nullopt for an unknown command type. Validation is the plant's (sim_plant/fault_validation.h).
inline std::optional<scenario::Fault> FaultOf(const transport::FaultCommand& command, double now) {
  scenario::Fault fault;
  switch (command.type) {
    case transport::kFaultLoe: fault.type = scenario::FaultType::kLoe; break;
    case transport::kFaultOutage: fault.type = scenario::FaultType::kOutage; break;
    case transport::kFaultStuck: fault.type = scenario::FaultType::kStuck; break;
    case transport::kFaultClear: fault.type = scenario::FaultType::kClear; break;
    default: return std::nullopt;
  }
  fault.vehicle = command.vehicle;
  fault.actuator = command.actuator;
  fault.t = command.apply_now ? now : command.t_apply;
  fault.effectiveness = command.effectiveness;
  if (command.has_value) fault.value = command.value;
  return fault;
}

}  // namespace fdir::runtime
