// The leader's law: it tracks the scenario's output reference and shares its
// state and input with every follower (the feed-forward k_i0 u_0 of the
// followers' law, docs/design/ch3.md §2).
#pragma once

#include "fdir/agent/vehicle_law.h"

namespace fdir::agent {

class LeaderLaw final : public VehicleLaw {
 public:
  /// @throws supervisor_free::DesignError when the tracking gain cannot be designed.
  LeaderLaw(const scenario::Scenario& scenario, int vehicle_id);

  std::string Describe() const override;
  SharedState Share(const Eigen::VectorXd& x, double t) const override;
  ControlOutput Step(const LawInput& in) override;
  bool Reconfigurable() const override { return false; }
  /// @throws std::logic_error: the leader has no FDI and never re-designs.
  supervisor_free::ReconfigurationResult Reconfigure(const fdi::FaultReport& report) override;
  runtime::LoopInForce Loop() const override;
  double certificate() const override { return certificate_; }

 private:
  Eigen::MatrixXd K_L_;
  LeaderController controller_;
  double certificate_ = 0.0;
};

}  // namespace fdir::agent
