#include "fdir/agent/laws/ch3_follower_law.h"

#include <fmt/format.h>

namespace fdir::agent {

Ch3FollowerLaw::Ch3FollowerLaw(const scenario::Scenario& scenario, int vehicle_id)
    : designer_(scenario, vehicle_id),
      controller_(designer_.gains()),
      preferred_(scenario.design.reconfiguration == scenario::ReconfigurationMode::kThesis
                     ? supervisor_free::ReconfigurationMode::kThesis
                     : supervisor_free::ReconfigurationMode::kLocal) {}

std::string Ch3FollowerLaw::Describe() const {
  return fmt::format("healthy gain by {} in {:.2f} ms, certificate max Re eig = {:.5f}", designer_.healthy_method(),
                     designer_.healthy().solve_ms, designer_.certificate());
}

SharedState Ch3FollowerLaw::Share(const Eigen::VectorXd& x, double) const { return {x, std::nullopt}; }

ControlOutput Ch3FollowerLaw::Step(const LawInput& in) {
  return controller_.Compute(in.x, in.x_leader, in.neighbours, in.u0);
}

supervisor_free::ReconfigurationResult Ch3FollowerLaw::Reconfigure(const fdi::FaultReport& report) {
  auto result = designer_.Reconfigure(report.faults, preferred_);
  if (result.status == supervisor_free::DesignStatus::kCertified) controller_.SetGains(designer_.gains());
  return result;
}

runtime::LoopInForce Ch3FollowerLaw::Loop() const {
  return {designer_.gains().K, designer_.lyapunov(), designer_.certificate()};
}

std::optional<supervisor_free::ReconfigurationResult> Ch3FollowerLaw::OnTopology(const supervisor_free::Graph& remaining) {
  auto result = designer_.OnTopology(remaining, preferred_);
  if (result && result->status == supervisor_free::DesignStatus::kCertified) controller_.SetGains(designer_.gains());
  return result;
}

void Ch3FollowerLaw::OnNeighbourLoop(int source, const runtime::NeighbourLoop& loop) {
  designer_.UpdateNeighbour(source, loop.B_eff, loop.K, Eigen::VectorXd());
}

}  // namespace fdir::agent
