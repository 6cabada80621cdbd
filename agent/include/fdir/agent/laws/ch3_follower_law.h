// Chapter 3 follower (design.method ch3_cost): the consensus law
//   u_i = K_i e_i + FF_i u_0 + ubar_i,  e_i = g_i0 (x_i - x_0) + sum_{j in N_i} (x_i - x_j),
// the healthy gain of Theorem 3.1 designed at start-up and, after a fault
// report, the on-line re-design of GainDesigner (docs/design/ch3.md §5-§7),
// which uses the reconfigured loops its neighbours reported; after a lost
// vehicle, the same re-design for its rows of the graph that remains. It
// shares its real state x_i. With actuator limits (models' u_max) a re-design whose stuck
// compensation needs more than u_max on a usable channel is refused with the
// reason (docs/design/team_certificate.md §7); without limits nothing changes.
#pragma once

#include "fdir/agent/gain_designer.h"
#include "fdir/agent/vehicle_law.h"

namespace fdir::agent {

class Ch3FollowerLaw final : public VehicleLaw, public TeamCertifiable {
 public:
  /// @throws supervisor_free::DesignError when no certified healthy gain exists.
  Ch3FollowerLaw(const scenario::Scenario& scenario, int vehicle_id);

  std::string Describe() const override;
  SharedState Share(const Eigen::VectorXd& x, double t) const override;
  ControlOutput Step(const LawInput& in) override;
  supervisor_free::ReconfigurationResult Reconfigure(const fdi::FaultReport& report) override;
  runtime::LoopInForce Loop() const override;
  double certificate() const override { return designer_.certificate(); }
  void OnNeighbourLoop(int source, const runtime::NeighbourLoop& loop) override;
  TeamCertifiable* team_certifiable() override { return this; }

  supervisor_free::AgentLoop TeamLoop() const override;
  supervisor_free::ReconfigurationResult Design(const fdi::FaultReport& report) const override;
  void Adopt(const supervisor_free::ReconfigurationResult& result) override;
  Eigen::MatrixXd HealthyGain() const override { return designer_.healthy().K; }
  void AdoptTeamGain(const Eigen::MatrixXd& K, double team_margin) override;
  Eigen::VectorXd ConsensusError(const LawInput& in) const override;
  std::optional<supervisor_free::ReconfigurationResult> OnTopology(const supervisor_free::Graph& remaining,
                                                                  const std::vector<supervisor_free::ActuatorFault>& faults) override;

 private:
  GainDesigner designer_;
  FollowerController controller_;
  supervisor_free::ReconfigurationMode preferred_;  // design.reconfiguration: the mode tried first
  Eigen::VectorXd u_max_;  // the model's actuator limits (empty: none; docs/design/team_certificate.md §7)
};

}  // namespace fdir::agent
