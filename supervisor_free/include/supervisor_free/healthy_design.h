// Healthy consensus design of Theorem 3.1 (docs/design/ch3.md §3), by the exact per-eigenvalue reduction.
//
//   max tr P   s.t.   [ (P A + A'P)/lambda_k + Q   P B ]
//                     [  B'P                        R  ]  >= 0   for every distinct lambda_k,
//                     P - eps I >= 0,                    eps = 1e-7,
//   K = -R^-1 B' P,   u_i = K e_i (+ k_i0 u_0 with k_i0 = 1 in LF).
//
// lambda_k: eigenvalues of L22 (LF) or the non-zero eigenvalues of L (LL). This is exactly
// equivalent to the Kronecker LMI of the thesis (3.13/3.14, 3.11/3.12) with P_cal = L22^-1 (x) P:
// the congruence diag(U (x) I_n, U (x) I_m), L22 = U Lambda U', block-diagonalises it.
// Sizes: one (n+m) x (n+m) block per distinct lambda_k and one n x n block; n(n+1)/2 variables.
//
// [FLAW-1, docs/design/ch3.md §3.4] The max-trace P makes only some blocks active and does not guarantee stability, so the
// design is certified (max_k max Re eig(A + lambda_k B K) < -min_decay). If the certificate fails,
// the SDP fails, or the graph is directed (complex lambda_k, where the reduction does not hold),
// DesignHealthy falls back to the ARE consensus gain K = -c R^-1 B' Ric(A, B, Q, R) (consensus_gain.h)
// and says so in `method` / `note`.
#pragma once

#include <complex>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "supervisor_free/certification.h"
#include "supervisor_free/graph.h"
#include "supervisor_free/sdp.h"

namespace fdir::supervisor_free {

enum class HealthyMethod {
  kTheorem31,           ///< max-trace SDP of Theorem 3.1, certified
  kAreConsensusFallback ///< K = -c R^-1 B' Ric(A,B,Q,R) (Theorem 3.1 failed, see note)
};

struct HealthyOptions {
  double epsilon = 1e-7;               ///< P - eps I >= 0
  double min_decay = kDefaultMinDecay; ///< certificate threshold
  bool allow_fallback = true;          ///< false: throw instead of falling back
  double fallback_margin_factor = 1.0; ///< c = factor / (2 lambda_min) in the fallback
  SdpOptions sdp;
};

struct HealthyDesign {
  Eigen::MatrixXd P;   ///< n x n SPD: P^h (Thm 3.1) or Ric(A,B,Q,R) (fallback)
  Eigen::MatrixXd K;   ///< m x n, u_i = K e_i
  HealthyMethod method = HealthyMethod::kTheorem31;
  std::string note;    ///< why the fallback was used (empty otherwise)
  bool leader_follower = true;
  std::vector<std::complex<double>> lambdas;  ///< eigenvalues certified against
  Certificate certificate;                    ///< of the returned K
  Certificate theorem31_certificate;          ///< of -R^-1 B' P^h (margin NaN if SDP failed)
  SdpSolution sdp;                            ///< status, LMI residuals (block_min_eig), time
  Eigen::MatrixXd P_theorem31;                ///< n x n, P^h of the SDP (empty if it failed)
  double solve_ms = 0.0;                      ///< whole design, incl. certification/fallback
};

/// @param A n x n, @param B n x m, @param Q n x n SPD, @param R m x m SPD,
/// @param graph LF (leader set) or LL team. @throws DesignError on invalid dimensions/weights, a
/// graph without the required spanning tree, or (allow_fallback = false) a failed Theorem 3.1.
HealthyDesign DesignHealthy(const Eigen::Ref<const Eigen::MatrixXd>& A,
                            const Eigen::Ref<const Eigen::MatrixXd>& B,
                            const Eigen::Ref<const Eigen::MatrixXd>& Q,
                            const Eigen::Ref<const Eigen::MatrixXd>& R, const Graph& graph,
                            const HealthyOptions& options = {});

/// Same from the eigenvalues (see ConsensusEigenvalues) directly.
HealthyDesign DesignHealthy(const Eigen::Ref<const Eigen::MatrixXd>& A,
                            const Eigen::Ref<const Eigen::MatrixXd>& B,
                            const Eigen::Ref<const Eigen::MatrixXd>& Q,
                            const Eigen::Ref<const Eigen::MatrixXd>& R,
                            const std::vector<std::complex<double>>& lambdas, bool leader_follower,
                            const HealthyOptions& options = {});

/// The SDP of Theorem 3.1 alone (no certification, no fallback) in the reduced form above.
/// Returns the solver report; P = SymmetricBasis(n).Assemble(solution.y).
/// @param lambdas real, > 0.
SdpSolution SolveTheorem31Reduced(const Eigen::Ref<const Eigen::MatrixXd>& A,
                                  const Eigen::Ref<const Eigen::MatrixXd>& B,
                                  const Eigen::Ref<const Eigen::MatrixXd>& Q,
                                  const Eigen::Ref<const Eigen::MatrixXd>& R,
                                  const std::vector<double>& lambdas, double epsilon = 1e-7,
                                  const SdpOptions& sdp = {});

/// The thesis' Kronecker form (3.13/3.14 LF: P_cal = L22^-1 (x) P, A_cal = I (x) A, B_cal = L22 (x) B,
/// one N(n+m) block; LL: L replaced by Lambda_1 = diag of its non-zero eigenvalues, (N-1)(n+m)).
/// For verification of the reduction; @param L_alpha symmetric (L22 SPD, or L of a connected graph).
SdpSolution SolveTheorem31Kronecker(const Eigen::Ref<const Eigen::MatrixXd>& A,
                                    const Eigen::Ref<const Eigen::MatrixXd>& B,
                                    const Eigen::Ref<const Eigen::MatrixXd>& Q,
                                    const Eigen::Ref<const Eigen::MatrixXd>& R,
                                    const Eigen::Ref<const Eigen::MatrixXd>& L_alpha,
                                    bool leader_follower, double epsilon = 1e-7,
                                    const SdpOptions& sdp = {});

}  // namespace fdir::supervisor_free
