#include "fdir/agent/laws/ch3_follower_law.h"

#include <fmt/format.h>

namespace fdir::agent {

Ch3FollowerLaw::Ch3FollowerLaw(const scenario::Scenario& scenario, int vehicle_id)
    : designer_(scenario, vehicle_id),
      controller_(designer_.gains()),
      preferred_(scenario.design.reconfiguration == scenario::ReconfigurationMode::kThesis
                     ? supervisor_free::ReconfigurationMode::kThesis
                     : supervisor_free::ReconfigurationMode::kLocal),
      u_max_(scenario.ModelOf(vehicle_id).u_max) {}

std::string Ch3FollowerLaw::Describe() const {
  return fmt::format("healthy gain by {} in {:.2f} ms, certificate max Re eig = {:.5f}", designer_.healthy_method(),
                     designer_.healthy().solve_ms, designer_.certificate());
}

SharedState Ch3FollowerLaw::Share(const Eigen::VectorXd& x, double) const { return {x, std::nullopt}; }

ControlOutput Ch3FollowerLaw::Step(const LawInput& in) {
  return controller_.Compute(in.x, in.x_leader, in.neighbours, in.u0);
}

supervisor_free::ReconfigurationResult Ch3FollowerLaw::Reconfigure(const fdi::FaultReport& report) {
  auto result = Design(report);
  Adopt(result);
  return result;
}

supervisor_free::ReconfigurationResult Ch3FollowerLaw::Design(const fdi::FaultReport& report) const {
  supervisor_free::ReconfigurationResult result = designer_.Design(report.faults, preferred_);
  // Actuator limits: the stuck compensation ubar is the constant command that cancels the stuck
  // channels' offset at steady state; beyond u_max the plant clips it, the offset is not cancelled and
  // the certified steady state does not exist. Refuse such a design (the gain in force is kept).
  if (u_max_.size() == result.ubar.size() && result.status == supervisor_free::DesignStatus::kCertified)
    for (Eigen::Index k = 0; k < u_max_.size(); ++k)
      if (std::abs(result.ubar(k)) > u_max_(k)) {
        result.status = supervisor_free::DesignStatus::kUncertified;
        result.message = fmt::format("refused: stuck compensation |ubar_{}| = {:.4f} > u_max {:.4f} (infeasible within the limits)",
                                     k + 1, std::abs(result.ubar(k)), u_max_(k));
        break;
      }
  return result;
}

void Ch3FollowerLaw::Adopt(const supervisor_free::ReconfigurationResult& result) {
  designer_.Adopt(result);
  if (result.status == supervisor_free::DesignStatus::kCertified) controller_.SetGains(designer_.gains());
}

void Ch3FollowerLaw::AdoptTeamGain(const Eigen::MatrixXd& K, double team_margin) {
  designer_.AdoptGain(K, team_margin);
  controller_.SetGains(designer_.gains());
}

Eigen::VectorXd Ch3FollowerLaw::ConsensusError(const LawInput& in) const {
  return controller_.Compute(in.x, in.x_leader, in.neighbours, in.u0).e;
}

supervisor_free::AgentLoop Ch3FollowerLaw::TeamLoop() const { return {designer_.effective_input(), designer_.gains().K}; }

runtime::LoopInForce Ch3FollowerLaw::Loop() const {
  return {designer_.gains().K, designer_.lyapunov(), designer_.certificate()};
}

std::optional<supervisor_free::ReconfigurationResult> Ch3FollowerLaw::OnTopology(const supervisor_free::Graph& remaining,
                                                                          const std::vector<supervisor_free::ActuatorFault>& faults) {
  auto result = designer_.OnTopology(remaining, faults, preferred_);
  if (result && result->status == supervisor_free::DesignStatus::kCertified) controller_.SetGains(designer_.gains());
  return result;
}

void Ch3FollowerLaw::OnNeighbourLoop(int source, const runtime::NeighbourLoop& loop) {
  designer_.UpdateNeighbour(source, loop.B_eff, loop.K, Eigen::VectorXd());
}

}  // namespace fdir::agent
