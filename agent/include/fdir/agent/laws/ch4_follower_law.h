// Chapter 4 follower (design.method ch4_hinf): H-infinity consensus through a virtual auxiliary
// system (docs/design/ch4.md). The follower runs a fault-free, disturbance-free copy of its model,
// advanced by the exact zero-order hold at the control period, and shares only that auxiliary
// state x_i^a:
//   e_i^a = sum_{j in N_i} (x_i^a - x_j^a) + g_i0 (x_i^a - x_0),
//   u_i^a = c2i K e_i^a + c_i0 sat(K e_i^a / phi),   x_i^a <- Ad x_i^a + Bd u_i^a,
//   u_i   = K1 (x_i - x_i^a) + u_i^a                                  (healthy, Theorem 4.1)
//   u_R   = K1r (x_i - x_i^a) + K2r u_i^a + u^C, 0 on O and S         (after a certified re-design)
// The healthy design H1-H8 is made at start-up (the same in every agent); a fault report runs
// R1-R10 and only a certified law replaces the one in force. The auxiliary system never changes.
#pragma once

#include <string>

#include "fdir/agent/vehicle_law.h"
#include "supervisor_free/hinf_reconfiguration.h"
#include "supervisor_free/zero_order_hold.h"

namespace fdir::agent {

class Ch4FollowerLaw final : public VehicleLaw {
 public:
  /// @throws std::runtime_error naming the reason when the healthy design is not certified or the
  /// control period exceeds the sampled-data limit of the design (docs/design/ch4.md §5). With
  /// fdi.mode estimator the own FDI reports thrusters it cannot separate as sets; Reconfigure then
  /// runs the set re-design (hinf_set_reconfiguration.h, §11).
  Ch4FollowerLaw(const scenario::Scenario& scenario, int vehicle_id);

  std::string Describe() const override { return description_; }
  /// x_i^a of step k (the real state never leaves the vehicle).
  SharedState Share(const Eigen::VectorXd& x, double t) const override;
  /// Telemetry carries the tracking error xi_i = x_i - x_i^a (the auxiliary consensus error e_i^a
  /// never sees a fault); u_feedback is the tracking part K1 xi.
  ControlOutput Step(const LawInput& in) override;
  supervisor_free::ReconfigurationResult Reconfigure(const fdi::FaultReport& report) override;
  /// K1 (healthy) or K1r on the working rows (zero rows on O and S); P of the healthy design.
  runtime::LoopInForce Loop() const override;
  double certificate() const override { return certificate_; }

  const supervisor_free::HinfAgentLaw& law() const { return law_; }
  const Eigen::VectorXd& auxiliary_state() const { return x_a_; }

 private:
  const scenario::Scenario& scenario_;
  int id_ = 0;
  supervisor_free::HinfModel model_;
  supervisor_free::ZeroOrderHold zoh_;
  supervisor_free::HinfAgentLaw law_;
  Eigen::MatrixXd P_;
  Eigen::VectorXd x_a_;
  double certificate_ = 0.0;
  std::string description_;
};

}  // namespace fdir::agent
