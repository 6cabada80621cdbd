// Chapter 4 leader (design.method ch4_hinf, docs/design/ch4.md §7): u_0 = K_0 x_0 + F_0 r(t) with
// K_0 = K_1 of the healthy design H1-H8 (made here as in every follower) and F_0 = Gamma - K_0 Pi
// from the minimum-norm regulator solution A Pi + B Gamma = 0, C Pi = I, so x_0 = Pi r is an
// equilibrium for a constant reference. The project's leader-tracking law (LeaderLaw) is designed
// for the other chapters; with this model's B = O(1e-3) it barely moves the leader.
// The leader shares its real state x_0 (only pinned followers listen to it) and u_0.
#pragma once

#include <string>

#include "fdir/agent/vehicle_law.h"
#include "supervisor_free/hinf_consensus.h"

namespace fdir::agent {

class Ch4LeaderLaw final : public VehicleLaw {
 public:
  /// @throws std::runtime_error naming the reason when the healthy design is not certified or the
  /// scenario has no leader reference.
  Ch4LeaderLaw(const scenario::Scenario& scenario, int vehicle_id);

  std::string Describe() const override { return description_; }
  SharedState Share(const Eigen::VectorXd& x, double t) const override;
  ControlOutput Step(const LawInput& in) override;
  bool Reconfigurable() const override { return false; }
  /// @throws std::logic_error: the leader has no FDI and never re-designs.
  supervisor_free::ReconfigurationResult Reconfigure(const fdi::FaultReport& report) override;
  /// K_0 and max Re eig(A + B K_0).
  runtime::LoopInForce Loop() const override;
  double certificate() const override { return certificate_; }

  const supervisor_free::LeaderLaw& law() const { return law_; }

 private:
  Eigen::VectorXd Command(const Eigen::VectorXd& x, double t) const;

  const scenario::Scenario& scenario_;
  supervisor_free::LeaderLaw law_;
  double certificate_ = 0.0;
  std::string description_;
};

}  // namespace fdir::agent
