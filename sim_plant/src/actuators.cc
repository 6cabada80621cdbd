#include "fdir/sim_plant/actuators.h"

namespace fdir::sim_plant {

using supervisor_free::FaultType;

void Actuators::SetLossOfEffectiveness(int k, double effectiveness) {
  channels_.at(static_cast<size_t>(k)) = {FaultType::kLoe, effectiveness, 0.0};
}

void Actuators::SetOutage(int k) { channels_.at(static_cast<size_t>(k)) = {FaultType::kOutage, 0.0, 0.0}; }

void Actuators::SetStuck(int k, std::optional<double> value, double last_applied) {
  channels_.at(static_cast<size_t>(k)) = {FaultType::kStuck, 0.0, value.value_or(last_applied)};
}

void Actuators::Clear(int k) { channels_.at(static_cast<size_t>(k)) = {}; }

Eigen::VectorXd Actuators::Apply(const Eigen::VectorXd& commanded) const {
  Eigen::VectorXd applied = commanded;
  for (size_t k = 0; k < channels_.size(); ++k) {
    const auto& c = channels_[k];
    const auto i = static_cast<Eigen::Index>(k);
    switch (c.kind) {
      case FaultType::kNone: break;
      case FaultType::kLoe: applied(i) = c.effectiveness * commanded(i); break;
      case FaultType::kOutage: applied(i) = 0.0; break;
      case FaultType::kStuck: applied(i) = c.stuck_value; break;
    }
  }
  return applied;
}

}  // namespace fdir::sim_plant
