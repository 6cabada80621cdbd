#include "fdir/sim_plant/actuators.h"

namespace fdir::sim_plant {

void Actuators::SetLossOfEffectiveness(int k, double effectiveness) {
  channels_.at(static_cast<size_t>(k)) = {ActuatorCondition::Kind::kLoe, effectiveness, 0.0};
}

void Actuators::SetOutage(int k) { channels_.at(static_cast<size_t>(k)) = {ActuatorCondition::Kind::kOutage, 0.0, 0.0}; }

void Actuators::SetStuck(int k, std::optional<double> value, double last_applied) {
  channels_.at(static_cast<size_t>(k)) = {ActuatorCondition::Kind::kStuck, 0.0, value.value_or(last_applied)};
}

void Actuators::Clear(int k) { channels_.at(static_cast<size_t>(k)) = {}; }

Eigen::VectorXd Actuators::Apply(const Eigen::VectorXd& commanded) const {
  Eigen::VectorXd applied = commanded;
  for (size_t k = 0; k < channels_.size(); ++k) {
    const auto& c = channels_[k];
    const auto i = static_cast<Eigen::Index>(k);
    switch (c.kind) {
      case ActuatorCondition::Kind::kHealthy: break;
      case ActuatorCondition::Kind::kLoe: applied(i) = c.effectiveness * commanded(i); break;
      case ActuatorCondition::Kind::kOutage: applied(i) = 0.0; break;
      case ActuatorCondition::Kind::kStuck: applied(i) = c.stuck_value; break;
    }
  }
  return applied;
}

}  // namespace fdir::sim_plant
