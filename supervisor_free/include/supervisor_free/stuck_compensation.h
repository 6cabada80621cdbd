// Stuck-actuator compensation of Theorem 3.3 B and the stuck steady-state error (docs/design/ch3.md §6.2, §7).
//
// With the stuck channels k (values u_hat^k) and the usable channels S (estimated effectiveness
// Gamma_hat_S), the agent adds a constant u_bar on S to cancel c = sum_k b^k u_hat^k:
//   B-1 (c in range(B_S Gamma_hat_S)):  B_S Gamma_hat_S u_bar_S = -c  exactly (least squares, zero
//        residual); the consensus error still converges to 0.
//   B-2 (otherwise):  u_bar_S = argmin_v || B_S Gamma_hat_S v + c ||_1, solved as the LP
//        min 1't  s.t.  -t <= B_S Gamma_hat_S v + c <= t   (v in R^|S|, t in R^n; CSDP LP blocks).
// Residual Pi = B_S Gamma_hat_S u_bar_S + c (n) is a constant disturbance; the team error then
// settles at (docs/design/ch3.md §6.2, [INTERP])
//   e_s = -M^-1 (L_alpha(:, i) (x) Pi),  M = I (x) A + (L_alpha (x) I_n) blkdiag(B_j^eff K_j)
// (LL: M restricted to range(L (x) I_n), where e lives).
#pragma once

#include <vector>

#include <Eigen/Dense>

#include "supervisor_free/certification.h"
#include "supervisor_free/faults.h"
#include "supervisor_free/sdp.h"

namespace fdir::supervisor_free {

enum class StuckMethod {
  kNone,   ///< no stuck channel
  kExact,  ///< B-1: exact cancellation, Pi = 0
  kL1,     ///< B-2: l1-optimal residual Pi != 0
};

/// "none", "exact (B-1)", "l1 (B-2)".
const char* ToString(StuckMethod method);

struct StuckCompensation {
  StuckMethod method = StuckMethod::kNone;
  Eigen::VectorXd ubar;      ///< m, non-zero only on S
  Eigen::VectorXd Pi;        ///< n, residual B_S Gamma_hat_S u_bar_S + c
  double residual_l1 = 0.0;  ///< ||Pi||_1
  SdpSolution lp;            ///< the B-2 LP (empty otherwise)
};

/// @param B n x m, @param ch channel sets (AnalyseFaults). @throws DesignError if the LP fails
/// (status and CSDP code in the message).
StuckCompensation DesignStuckCompensation(const Eigen::Ref<const Eigen::MatrixXd>& B,
                                          const ChannelSets& ch);

/// e_s (N n) for a constant residual Pi (n) injected by agent `agent_index` (0-based Laplacian index).
/// @param L_alpha N x N, @param loops N agent loops. @throws DesignError if the loop is singular
/// (not stable) or on a dimension mismatch.
Eigen::VectorXd SteadyStateError(const Eigen::Ref<const Eigen::MatrixXd>& A,
                                 const Eigen::Ref<const Eigen::MatrixXd>& L_alpha,
                                 const std::vector<AgentLoop>& loops, int agent_index,
                                 const Eigen::Ref<const Eigen::VectorXd>& Pi, bool leader_follower);

}  // namespace fdir::supervisor_free
