// Exact zero-order-hold discretisation of x' = A x + B u.
#pragma once

#include <Eigen/Dense>

namespace fdir::sim_plant {

/// x[k+1] = Ad x[k] + Bd u[k] for u held constant over one period dt.
struct DiscreteModel {
  Eigen::MatrixXd Ad;  // n x n, exp(A dt)
  Eigen::MatrixXd Bd;  // n x m, (integral_0^dt exp(A s) ds) B
};

/// Both blocks come from one matrix exponential of the augmented system
///   exp([A B; 0 0] dt) = [Ad Bd; 0 I],
/// which stays exact when A is singular (the Sentry depth integrator).
/// @param A n x n, @param B n x m, @param dt > 0.
DiscreteModel DiscretizeZeroOrderHold(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, double dt);

}  // namespace fdir::sim_plant
