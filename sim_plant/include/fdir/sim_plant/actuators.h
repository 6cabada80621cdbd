// The actuators of one vehicle and the faults of thesis §2.4 acting on them.
#pragma once

#include <optional>
#include <vector>

#include <Eigen/Dense>

#include "supervisor_free/faults.h"

namespace fdir::sim_plant {

/// What one actuator channel currently does to its command u^k.
struct ActuatorCondition {
  supervisor_free::FaultType kind = supervisor_free::FaultType::kNone;
  double effectiveness = 1.0;  // kLoe: applied = effectiveness * command, in (0, 1]
  double stuck_value = 0.0;    // kStuck: applied = stuck_value whatever the command
};

/// m actuator channels. Faults change channels independently, so several
/// faults per vehicle (concurrent faults) compose.
class Actuators {
 public:
  explicit Actuators(int m) : channels_(static_cast<size_t>(m)) {}

  int size() const { return static_cast<int>(channels_.size()); }
  const ActuatorCondition& channel(int k) const { return channels_.at(static_cast<size_t>(k)); }

  /// Channel k (0-based) loses effectiveness: applied = effectiveness * command.
  void SetLossOfEffectiveness(int k, double effectiveness);
  /// Channel k produces zero.
  void SetOutage(int k);
  /// Channel k freezes at `value`, or at what it applies now (`last_applied`) when none is given.
  void SetStuck(int k, std::optional<double> value, double last_applied);
  /// Channel k is healthy again.
  void Clear(int k);

  /// Limits |applied_k| <= u_max_k (m entries > 0; empty: none). They bound what the actuator
  /// produces whatever its condition (a plane cannot be stuck beyond its travel).
  void SetLimits(const Eigen::VectorXd& u_max);
  const Eigen::VectorXd& limits() const { return u_max_; }

  /// u_applied = f(u_commanded) channel by channel, then saturated. @param commanded m.
  Eigen::VectorXd Apply(const Eigen::VectorXd& commanded) const;

 private:
  std::vector<ActuatorCondition> channels_;
  Eigen::VectorXd u_max_;
};

}  // namespace fdir::sim_plant
