#include "fdir/agent/laws/leader_law.h"

#include <stdexcept>

#include "fdir/agent/gain_designer.h"

namespace fdir::agent {

LeaderLaw::LeaderLaw(const scenario::Scenario& scenario, int vehicle_id)
    : K_L_(DesignLeaderGain(scenario)), controller_(K_L_, scenario.ModelOf(vehicle_id).C, *scenario.reference) {}

std::string LeaderLaw::Describe() const { return "leader: tracking gain designed"; }

SharedState LeaderLaw::Share(const Eigen::VectorXd& x, double t) const { return {x, controller_.Compute(x, t).u}; }

ControlOutput LeaderLaw::Step(const LawInput& in) { return controller_.Compute(in.x, in.t); }

supervisor_free::ReconfigurationResult LeaderLaw::Reconfigure(const fdi::FaultReport&) {
  throw std::logic_error("the leader does not reconfigure");
}

runtime::LoopInForce LeaderLaw::Loop() const {
  return {K_L_, Eigen::MatrixXd::Zero(K_L_.cols(), K_L_.cols()), certificate_};
}

}  // namespace fdir::agent
