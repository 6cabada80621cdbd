// The gains an agent designs for itself at start-up, from what it knows: its
// model, the design weights Q, R and the graph information the scenario gives
// (the spectrum of L22 or L, thesis Remark 3.1). Every gain is certified.
#pragma once

#include <string>

#include "fdir/agent/consensus_controller.h"
#include "fdir/scenario/scenario.h"

namespace fdir::agent {

struct StartupDesign {
  FollowerGains gains;
  double certificate = 0.0;  // max Re eig of the certified healthy team loop
  std::string method;        // which design produced the gain
};

/// Healthy follower gain: K = -c R^-1 B' P, P = Ric(A, B, Q, R), c = 1 / (2 min Re lambda_k),
/// FF = I (k_i0 = 1), no bias. @throws supervisor_free::DesignError when not certified.
StartupDesign DesignFollowerAtStartup(const scenario::Scenario& scenario, int vehicle_id);

/// Leader tracking gain K_L = -R^-1 B' Ric(A, B, Q, R) (m x n).
Eigen::MatrixXd DesignLeaderGain(const scenario::Scenario& scenario);

}  // namespace fdir::agent
