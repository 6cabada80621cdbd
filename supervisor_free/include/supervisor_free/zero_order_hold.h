// Exact zero-order-hold discretisation of x' = A x + B u: the one the plant integrates with, the
// one the FDI predicts with and the one an agent's virtual system runs (one implementation).
#pragma once

#include <Eigen/Dense>

namespace fdir::supervisor_free {

struct ZeroOrderHold {
  Eigen::MatrixXd Ad;  // n x n, e^{A dt}
  Eigen::MatrixXd Bd;  // n x m, int_0^dt e^{A s} ds B
};

/// x_{k+1} = Ad x_k + Bd u_k for u held over [t_k, t_k + dt): one matrix exponential of
/// [[A B], [0 0]] dt, exact also for singular A (the Sentry depth integrator).
/// @param A n x n, @param B n x m (m may be 0), @param dt > 0.
/// @throws std::invalid_argument on bad dimensions or dt.
ZeroOrderHold DiscretizeZeroOrderHold(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, double dt);

}  // namespace fdir::supervisor_free
