#include "supervisor_free/consensus_gain.h"

#include <algorithm>
#include <string>

#include "linalg.h"
#include "supervisor_free/design_error.h"

namespace fdir::supervisor_free {

AreConsensusDesign DesignAreConsensusGain(const Eigen::Ref<const Eigen::MatrixXd>& A,
                                          const Eigen::Ref<const Eigen::MatrixXd>& B,
                                          const Eigen::Ref<const Eigen::MatrixXd>& Q,
                                          const Eigen::Ref<const Eigen::MatrixXd>& R,
                                          const std::vector<std::complex<double>>& lambdas,
                                          double margin_factor) {
  if (lambdas.empty()) throw DesignError("DesignAreConsensusGain: no Laplacian eigenvalues given");
  if (!(margin_factor >= 1.0))
    throw DesignError("DesignAreConsensusGain: margin_factor " + std::to_string(margin_factor) +
                      " < 1 (c >= 1/(2 lambda_min) is required for stability)");
  double lmin = lambdas.front().real();
  for (const auto& l : lambdas) lmin = std::min(lmin, l.real());
  if (!(lmin > 0.0))
    throw DesignError("DesignAreConsensusGain: a Laplacian eigenvalue has real part " +
                      std::to_string(lmin) + " <= 0 (no spanning tree / leader not reachable)");
  AreConsensusDesign out;
  out.care = SolveCare(A, B, Q, R);
  out.P = out.care.P;
  out.lambda_min = lmin;
  out.c = margin_factor / (2.0 * lmin);
  out.K = -out.c * Eigen::LLT<Eigen::MatrixXd>(internal::Symmetrize(R)).solve(B.transpose()) * out.P;
  out.lambdas = lambdas;
  out.certificate = CertifyIdenticalGain(A, B, out.K, lambdas);
  return out;
}

}  // namespace fdir::supervisor_free
