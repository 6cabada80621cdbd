// Standard stabilising consensus gain (not from the thesis; the fallback of docs/design/ch3.md, FLAW-1).
//
//   P = Ric(A, B, Q, R):   A'P + PA - P B R^-1 B' P + Q = 0  (stabilising)
//   K = -c R^-1 B' P,      c = margin_factor / (2 min_k Re lambda_k),  margin_factor >= 1
//
// For every lambda_k with Re lambda_k > 0 and c Re lambda_k >= 1/2, A + lambda_k B K is Hurwitz:
// with F = B R^-1 B', (A - s F P)^H P + P (A - s F P) = -Q - (2 Re s - 1) P F P < 0, s = c lambda_k.
// lambda_k are the eigenvalues of L22 (LF) or the non-zero eigenvalues of L (LL), see
// ConsensusEigenvalues; the closed loop is e' = (I (x) A + L_alpha (x) B K) e.
#pragma once

#include <complex>
#include <vector>

#include <Eigen/Dense>

#include "supervisor_free/certification.h"
#include "supervisor_free/riccati.h"

namespace fdir::supervisor_free {

struct AreConsensusDesign {
  Eigen::MatrixXd P;  ///< n x n, stabilising solution of the CARE (SPD)
  Eigen::MatrixXd K;  ///< m x n, u_i = K e_i
  double c = 0.0;     ///< coupling gain
  double lambda_min = 0.0;                   ///< min_k Re lambda_k
  std::vector<std::complex<double>> lambdas; ///< the eigenvalues certified against
  Certificate certificate;                   ///< max_k max Re eig(A + lambda_k B K)
  CareSolution care;                         ///< residual / iteration report of Ric(A, B, Q, R)
};

/// @param A n x n, @param B n x m, @param Q n x n SPD, @param R m x m SPD,
/// @param lambdas relevant Laplacian eigenvalues (all Re > 0), @param margin_factor >= 1.
/// @throws DesignError if a lambda has Re <= 0, margin_factor < 1, or the CARE has no stabilising
/// solution (message from SolveCare).
AreConsensusDesign DesignAreConsensusGain(const Eigen::Ref<const Eigen::MatrixXd>& A,
                                          const Eigen::Ref<const Eigen::MatrixXd>& B,
                                          const Eigen::Ref<const Eigen::MatrixXd>& Q,
                                          const Eigen::Ref<const Eigen::MatrixXd>& R,
                                          const std::vector<std::complex<double>>& lambdas,
                                          double margin_factor = 1.0);

}  // namespace fdir::supervisor_free
