// Chapter 5 follower (design.method ch5_switched): the virtual-system law of
// SwitchedController (docs/design/ch5.md). K_2i holds for every graph of the
// scenario, so it is designed off line and loaded from the stored design
// (refused when stale or uncertified); K_1^h is designed here (H1), and a
// fault report re-designs only the local layer (R1). It shares its virtual
// state xbar_i, never its real one.
#pragma once

#include <optional>

#include "fdir/agent/switched_controller.h"
#include "fdir/agent/vehicle_law.h"

namespace fdir::agent {

class Ch5FollowerLaw final : public VehicleLaw {
 public:
  /// @throws std::runtime_error for a stale, uncertified or incomplete stored design; design errors.
  Ch5FollowerLaw(const scenario::Scenario& scenario, int vehicle_id);

  std::string Describe() const override { return description_; }
  SharedState Share(const Eigen::VectorXd& x, double t) const override;
  /// Telemetry carries the virtual consensus error; the monitor evaluates the real one from the truth.
  ControlOutput Step(const LawInput& in) override;
  supervisor_free::ReconfigurationResult Reconfigure(const fdi::FaultReport& report) override;
  /// K_1 of the local layer on all m columns (n + p columns once reconfigured) and its P.
  runtime::LoopInForce Loop() const override;
  double certificate() const override { return certificate_; }

 private:
  const scenario::Scenario& scenario_;
  double lambda_bar_ = 1.0;
  Eigen::MatrixXd healthy_local_gain_;  // K_1^h
  std::optional<SwitchedController> controller_;
  double certificate_ = 0.0;
  std::string description_;
};

}  // namespace fdir::agent
