#include "supervisor_free/stuck_compensation.h"

#include <cmath>
#include <string>

#include "linalg.h"
#include "supervisor_free/design_error.h"

namespace fdir::supervisor_free {

using Eigen::MatrixXd;
using Eigen::VectorXd;

const char* ToString(StuckMethod method) {
  switch (method) {
    case StuckMethod::kNone: return "none";
    case StuckMethod::kExact: return "exact (B-1)";
    case StuckMethod::kL1: return "l1 (B-2)";
  }
  return "unknown";
}

StuckCompensation DesignStuckCompensation(const Eigen::Ref<const Eigen::MatrixXd>& B,
                                          const ChannelSets& ch) {
  if (B.cols() != ch.m)
    throw DesignError("DesignStuckCompensation: B has " + std::to_string(B.cols()) +
                      " columns, the channel sets " + std::to_string(ch.m));
  const Eigen::Index n = B.rows();
  StuckCompensation out;
  out.ubar = VectorXd::Zero(ch.m);
  out.Pi = VectorXd::Zero(n);
  if (ch.stuck.empty()) return out;

  VectorXd c = VectorXd::Zero(n);
  for (int k : ch.stuck) c += B.col(k) * ch.stuck_value(k);
  const Eigen::Index s = static_cast<Eigen::Index>(ch.usable.size());
  MatrixXd BS(n, s);
  for (Eigen::Index j = 0; j < s; ++j)
    BS.col(j) = B.col(ch.usable[static_cast<size_t>(j)]) * ch.gamma_hat(ch.usable[static_cast<size_t>(j)]);

  // B-1 first: if c is in range(B_S Gamma_hat_S) the least-squares solution cancels it exactly.
  const VectorXd v_ls = BS.completeOrthogonalDecomposition().solve(-c);
  const VectorXd r_ls = BS * v_ls + c;
  VectorXd v = v_ls;
  if (r_ls.norm() <= 1e-10 * std::max(1.0, c.norm())) {
    out.method = StuckMethod::kExact;
  } else {
    // B-2: y = (v, t); rows: t - (BS v + c) >= 0 and t + (BS v + c) >= 0, over the rows `rows` of
    // BS v + c.
    out.method = StuckMethod::kL1;
    const int nv = static_cast<int>(s);
    auto solve_l1 = [&](const std::vector<Eigen::Index>& rows) {
      const int nt = static_cast<int>(rows.size());
      SdpProblem lp(nv + nt);
      const int blk = lp.AddLinearBlock(2 * nt);
      MatrixXd g0(2 * nt, 1);
      for (int r = 0; r < nt; ++r) g0(r, 0) = -c(rows[r]), g0(nt + r, 0) = c(rows[r]);
      lp.SetConstant(blk, g0);
      for (int j = 0; j < nv; ++j) {
        MatrixXd gj(2 * nt, 1);
        for (int r = 0; r < nt; ++r) gj(r, 0) = -BS(rows[r], j), gj(nt + r, 0) = BS(rows[r], j);
        lp.SetCoefficient(blk, j, gj);
      }
      for (int r = 0; r < nt; ++r) {
        MatrixXd gt = MatrixXd::Zero(2 * nt, 1);
        gt(r, 0) = 1.0;
        gt(nt + r, 0) = 1.0;
        lp.SetCoefficient(blk, nv + r, gt);
      }
      VectorXd obj = VectorXd::Zero(nv + nt);
      obj.tail(nt).setOnes();
      lp.SetObjective(obj);
      return lp.Solve();
    };
    std::vector<Eigen::Index> all(static_cast<size_t>(n)), nonzero;
    for (Eigen::Index r = 0; r < n; ++r) {
      all[static_cast<size_t>(r)] = r;
      if (c(r) != 0.0 || BS.row(r).cwiseAbs().maxCoeff() != 0.0) nonzero.push_back(r);
    }
    out.lp = solve_l1(all);
    // A row where BS and c are both zero (an unactuated state, e.g. depth and pitch of the Sentry
    // models) has t_r = 0 at the optimum and only makes the LP degenerate: CSDP then fails for some
    // stuck values (about 3 % of them on the ch3 model, "stuck at the edge of primal feasibility").
    // Solved again without those rows; a solve that succeeds first is kept as it is.
    if (!out.lp.ok() && !nonzero.empty() && nonzero.size() < all.size()) out.lp = solve_l1(nonzero);
    if (!out.lp.ok())
      throw DesignError("DesignStuckCompensation: the l1 LP of Theorem 3.3 B-2 failed: " + out.lp.message);
    v = out.lp.y.head(nv);
  }
  for (Eigen::Index j = 0; j < s; ++j) out.ubar(ch.usable[static_cast<size_t>(j)]) = v(j);
  out.Pi = BS * v + c;
  if (out.method == StuckMethod::kExact) out.Pi.setZero();  // exact by construction (round-off only)
  out.residual_l1 = out.Pi.lpNorm<1>();
  return out;
}

VectorXd SteadyStateError(const Eigen::Ref<const Eigen::MatrixXd>& A,
                          const Eigen::Ref<const Eigen::MatrixXd>& L_alpha,
                          const std::vector<AgentLoop>& loops, int agent_index,
                          const Eigen::Ref<const Eigen::VectorXd>& Pi, bool leader_follower) {
  const MatrixXd M = TeamClosedLoopMatrix(A, L_alpha, loops);
  const Eigen::Index n = A.rows(), N = L_alpha.rows();
  if (agent_index < 0 || agent_index >= N)
    throw DesignError("SteadyStateError: agent index " + std::to_string(agent_index) + " out of range");
  if (Pi.size() != n) throw DesignError("SteadyStateError: Pi must have n entries");
  const VectorXd w = internal::Kron(L_alpha.col(agent_index), Pi);
  if (leader_follower) {
    Eigen::FullPivLU<MatrixXd> lu(M);
    if (!lu.isInvertible()) throw DesignError("SteadyStateError: the closed loop M is singular");
    return -lu.solve(w);
  }
  const MatrixXd V = internal::Kron(internal::RangeBasis(L_alpha), MatrixXd::Identity(n, n));
  Eigen::FullPivLU<MatrixXd> lu(V.transpose() * M * V);
  if (!lu.isInvertible())
    throw DesignError("SteadyStateError: the closed loop on the disagreement space is singular");
  return -V * lu.solve(V.transpose() * w);
}

}  // namespace fdir::supervisor_free
