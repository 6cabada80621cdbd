#include "fdir/sim_plant/actuators.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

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
    if (u_max_.size()) applied(i) = std::clamp(applied(i), -u_max_(i), u_max_(i));
  }
  return applied;
}

void Actuators::SetLimits(const Eigen::VectorXd& u_max) {
  if (u_max.size() != 0 && u_max.size() != size())
    throw std::invalid_argument("Actuators::SetLimits: u_max has " + std::to_string(u_max.size()) + " entries, expected " +
                                std::to_string(size()));
  for (Eigen::Index k = 0; k < u_max.size(); ++k)
    if (!(u_max(k) > 0) || !std::isfinite(u_max(k)))
      throw std::invalid_argument("Actuators::SetLimits: u_max[" + std::to_string(k) + "] is " + std::to_string(u_max(k)));
  u_max_ = u_max;
}

}  // namespace fdir::sim_plant
