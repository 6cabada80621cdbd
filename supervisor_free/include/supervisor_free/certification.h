// Closed-loop certificates: is the consensus error dynamics Hurwitz for the gains about to be applied?
//
// The thesis gives no stability guarantee for its designs (docs/design/ch3.md, FLAW-1..4), so every gain is
// certified before use. With per-agent effective input matrices B_j^eff (n x m_j, what the
// actuators really produce for the estimated fault: B Gamma_hat_j with zero columns on
// outage/stuck channels) and gains K_j (m_j x n), u_j = K_j e_j, the team error obeys (docs/design/ch3.md §8 V)
//
//   e' = M e,   M = I_N (x) A + (L_alpha (x) I_n) blkdiag(B_1^eff K_1, ..., B_N^eff K_N)   (Nn x Nn)
//
// with L_alpha = L22 (LF) or L (LL). In LL, e = (L (x) I) x lives in range(L (x) I_n), which M leaves
// invariant; the certificate is the spectrum of M restricted to it (the consensus mode e = 0 is
// excluded). For identical gains (B_j^eff K_j = B K) the spectrum of M is the union of
// eig(A + lambda_k B K) over the relevant Laplacian eigenvalues lambda_k (complex for directed
// graphs), which CertifyIdenticalGain evaluates block by block.
//
// margin = max Re of the checked eigenvalues; certified iff margin < -min_decay.
#pragma once

#include <complex>
#include <vector>

#include <Eigen/Dense>

#include "supervisor_free/graph.h"

namespace fdir::supervisor_free {

/// Default required decay rate of a certified loop (1/s): margin must be below -kDefaultMinDecay.
inline constexpr double kDefaultMinDecay = 1e-6;

struct Certificate {
  double margin = 0.0;        ///< max Re eig of the checked closed loop (< -min_decay certified)
  bool certified = false;
  double min_decay = kDefaultMinDecay;
  Eigen::Index dimension = 0; ///< size of the matrix whose spectrum was checked
};

/// What one agent's actuators produce for its error: u_j = K e_j acts through B_eff.
struct AgentLoop {
  Eigen::MatrixXd B_eff;  ///< n x m_j (e.g. B Gamma_hat_j, zero columns on outage/stuck channels)
  Eigen::MatrixXd K;      ///< m_j x n
};

/// max_k max Re eig(A + lambda_k B K) for identical gains.
/// @param A n x n, @param B n x m, @param K m x n, @param lambdas relevant Laplacian eigenvalues.
/// @throws DesignError on dimension mismatch or empty lambdas.
Certificate CertifyIdenticalGain(const Eigen::Ref<const Eigen::MatrixXd>& A,
                                 const Eigen::Ref<const Eigen::MatrixXd>& B,
                                 const Eigen::Ref<const Eigen::MatrixXd>& K,
                                 const std::vector<std::complex<double>>& lambdas,
                                 double min_decay = kDefaultMinDecay);

/// M = I_N (x) A + (L_alpha (x) I_n) blkdiag(B_j^eff K_j), Nn x Nn.
/// @param L_alpha N x N, @param loops N entries. @throws DesignError on dimension mismatch.
Eigen::MatrixXd TeamClosedLoopMatrix(const Eigen::Ref<const Eigen::MatrixXd>& A,
                                     const Eigen::Ref<const Eigen::MatrixXd>& L_alpha,
                                     const std::vector<AgentLoop>& loops);

/// Certificate of M (LF: full spectrum; LL: spectrum restricted to range(L_alpha (x) I_n)).
Certificate CertifyTeam(const Eigen::Ref<const Eigen::MatrixXd>& A,
                        const Eigen::Ref<const Eigen::MatrixXd>& L_alpha,
                        const std::vector<AgentLoop>& loops, bool leader_follower,
                        double min_decay = kDefaultMinDecay);

/// The certificate agent i can compute alone: the same M over the local set S = {i} u N_i, with
/// L_alpha replaced by its principal sub-matrix on S (read from Rows_i: l_ab, a, b in S). Agents
/// outside S are treated as exogenous (like a leader: their errors enter as inputs and are dropped).
/// In LL, if S is the whole team the spectrum is restricted to the disagreement subspace as in
/// CertifyTeam. By interlacing, for symmetric L and identical gains the local spectrum lies in the
/// hull of the team's, so a team-certified healthy design also passes locally.
/// @param rows Rows_i, @param self loop of agent i, @param neighbours one loop per rows.neighbours
/// (same order). @throws DesignError on a count or dimension mismatch.
Certificate CertifyLocal(const Eigen::Ref<const Eigen::MatrixXd>& A, const LocalRows& rows,
                         const AgentLoop& self, const std::vector<AgentLoop>& neighbours,
                         double min_decay = kDefaultMinDecay);

/// Principal sub-matrix of L_alpha on S = {i} u N_i, (p+1) x (p+1), order [i, N_i...].
Eigen::MatrixXd LocalLaplacian(const LocalRows& rows);

}  // namespace fdir::supervisor_free
