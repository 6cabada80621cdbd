#include "fdir/agent/startup_design.h"

#include "fdir/scenario/graph_checks.h"
#include "supervisor_free/consensus_gain.h"
#include "supervisor_free/design_error.h"
#include "supervisor_free/riccati.h"

namespace fdir::agent {

StartupDesign DesignFollowerAtStartup(const scenario::Scenario& scenario, int vehicle_id) {
  const scenario::Model& model = scenario.ModelOf(vehicle_id);
  const auto lambdas = supervisor_free::ConsensusEigenvalues(scenario::GraphOf(scenario));
  const auto design = supervisor_free::DesignAreConsensusGain(model.A, model.B, scenario.design.Q, scenario.design.R, lambdas);
  if (!design.certificate.certified)
    throw supervisor_free::DesignError("healthy consensus gain of vehicle " + std::to_string(vehicle_id) +
                                       " not certified: max Re eig = " + std::to_string(design.certificate.margin));
  StartupDesign out;
  out.gains.K = design.K;
  out.gains.feedforward = Eigen::MatrixXd::Identity(model.m(), model.m());
  out.gains.bias = Eigen::VectorXd::Zero(model.m());
  out.certificate = design.certificate.margin;
  out.method = "riccati_consensus";
  return out;
}

Eigen::MatrixXd DesignLeaderGain(const scenario::Scenario& scenario) {
  const scenario::Model& model = scenario.ModelOf(*scenario.LeaderId());
  const auto care = supervisor_free::SolveCare(model.A, model.B, scenario.design.Q, scenario.design.R);
  return -scenario.design.R.llt().solve(model.B.transpose() * care.P);
}

}  // namespace fdir::agent
