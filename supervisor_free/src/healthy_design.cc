#include "supervisor_free/healthy_design.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>

#include "linalg.h"
#include "supervisor_free/consensus_gain.h"
#include "supervisor_free/design_error.h"

namespace fdir::supervisor_free {
namespace {

using Eigen::MatrixXd;

void CheckModel(const MatrixXd& A, const MatrixXd& B, const MatrixXd& Q, const MatrixXd& R,
                const char* where) {
  internal::RequireSquare(A, where, "A");
  const Eigen::Index n = A.rows();
  if (B.rows() != n || B.cols() < 1) internal::RequireSize(B, n, std::max<Eigen::Index>(B.cols(), 1), where, "B");
  internal::RequireSize(Q, n, n, where, "Q");
  internal::RequireSize(R, B.cols(), B.cols(), where, "R");
  internal::RequireFinite(A, where, "A");
  internal::RequireFinite(B, where, "B");
  internal::RequireSpd(Q, where, "Q");
  internal::RequireSpd(R, where, "R");
}

// Distinct values (relative tolerance 1e-9): repeated eigenvalues need one block only.
std::vector<double> Distinct(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  std::vector<double> out;
  for (double x : v)
    if (out.empty() || std::abs(x - out.back()) > 1e-9 * std::max(1.0, std::abs(x))) out.push_back(x);
  return out;
}

}  // namespace

SdpSolution SolveTheorem31Reduced(const Eigen::Ref<const Eigen::MatrixXd>& A_,
                                  const Eigen::Ref<const Eigen::MatrixXd>& B_,
                                  const Eigen::Ref<const Eigen::MatrixXd>& Q_,
                                  const Eigen::Ref<const Eigen::MatrixXd>& R_,
                                  const std::vector<double>& lambdas, double epsilon,
                                  const SdpOptions& sdp) {
  const MatrixXd A = A_, B = B_, Q = internal::Symmetrize(Q_), R = internal::Symmetrize(R_);
  CheckModel(A, B, Q, R, "SolveTheorem31Reduced");
  if (lambdas.empty()) throw DesignError("SolveTheorem31Reduced: no eigenvalues given");
  for (double l : lambdas)
    if (!(l > 0.0))
      throw DesignError("SolveTheorem31Reduced: eigenvalue " + std::to_string(l) + " is not > 0");
  const int n = static_cast<int>(A.rows()), m = static_cast<int>(B.cols());
  const SymmetricBasis basis(n);
  SdpProblem problem(basis.size());
  for (double lam : Distinct(lambdas)) {
    AddAffineMatrixBlock(problem, basis, 0, [&](const MatrixXd& P) {
      MatrixXd M(n + m, n + m);
      M << (P * A + A.transpose() * P) / lam + Q, P * B, B.transpose() * P, R;
      return M;
    });
  }
  AddAffineMatrixBlock(problem, basis, 0, [&](const MatrixXd& P) {
    return MatrixXd(P - epsilon * MatrixXd::Identity(n, n));
  });
  problem.SetObjective(basis.TraceObjective());
  return problem.Solve(sdp);
}

SdpSolution SolveTheorem31Kronecker(const Eigen::Ref<const Eigen::MatrixXd>& A_,
                                    const Eigen::Ref<const Eigen::MatrixXd>& B_,
                                    const Eigen::Ref<const Eigen::MatrixXd>& Q_,
                                    const Eigen::Ref<const Eigen::MatrixXd>& R_,
                                    const Eigen::Ref<const Eigen::MatrixXd>& L_alpha,
                                    bool leader_follower, double epsilon, const SdpOptions& sdp) {
  const MatrixXd A = A_, B = B_, Q = internal::Symmetrize(Q_), R = internal::Symmetrize(R_);
  CheckModel(A, B, Q, R, "SolveTheorem31Kronecker");
  internal::RequireSquare(L_alpha, "SolveTheorem31Kronecker", "L_alpha");
  if (internal::AsymmetryOf(L_alpha) > 1e-12)
    throw DesignError("SolveTheorem31Kronecker: L_alpha is not symmetric (Theorem 3.1 assumes an "
                      "undirected graph)");
  MatrixXd Lw;  // the matrix whose inverse weights P: L22 (LF) or Lambda_1 (LL)
  if (leader_follower) {
    Lw = L_alpha;
  } else {
    std::vector<double> nz;
    for (auto l : ConsensusEigenvalues(MatrixXd(L_alpha), false)) nz.push_back(l.real());
    Lw = Eigen::VectorXd::Map(nz.data(), static_cast<Eigen::Index>(nz.size())).asDiagonal();
  }
  const Eigen::LLT<MatrixXd> llt(Lw);
  if (llt.info() != Eigen::Success)
    throw DesignError("SolveTheorem31Kronecker: L22 is not positive definite (no spanning tree "
                      "rooted at the leader)");
  const Eigen::Index N = Lw.rows();
  const MatrixXd Linv = llt.solve(MatrixXd::Identity(N, N));
  const int n = static_cast<int>(A.rows()), m = static_cast<int>(B.cols());
  const MatrixXd IN = MatrixXd::Identity(N, N);
  const MatrixXd Acal = internal::Kron(IN, A), Bcal = internal::Kron(Lw, B);
  const MatrixXd Qcal = internal::Kron(IN, Q), Rcal = internal::Kron(IN, R);
  const SymmetricBasis basis(n);
  SdpProblem problem(basis.size());
  AddAffineMatrixBlock(problem, basis, 0, [&](const MatrixXd& P) {
    const MatrixXd Pcal = internal::Kron(Linv, P);
    MatrixXd M(N * (n + m), N * (n + m));
    M << internal::Symmetrize(Pcal * Acal + Acal.transpose() * Pcal) + Qcal, Pcal * Bcal,
        (Pcal * Bcal).transpose(), Rcal;
    return M;
  });
  AddAffineMatrixBlock(problem, basis, 0, [&](const MatrixXd& P) {
    return MatrixXd(P - epsilon * MatrixXd::Identity(n, n));
  });
  problem.SetObjective(basis.TraceObjective());
  return problem.Solve(sdp);
}

HealthyDesign DesignHealthy(const Eigen::Ref<const Eigen::MatrixXd>& A,
                            const Eigen::Ref<const Eigen::MatrixXd>& B,
                            const Eigen::Ref<const Eigen::MatrixXd>& Q,
                            const Eigen::Ref<const Eigen::MatrixXd>& R, const Graph& graph,
                            const HealthyOptions& options) {
  return DesignHealthy(A, B, Q, R, ConsensusEigenvalues(graph), graph.leader.has_value(), options);
}

HealthyDesign DesignHealthy(const Eigen::Ref<const Eigen::MatrixXd>& A,
                            const Eigen::Ref<const Eigen::MatrixXd>& B,
                            const Eigen::Ref<const Eigen::MatrixXd>& Q,
                            const Eigen::Ref<const Eigen::MatrixXd>& R,
                            const std::vector<std::complex<double>>& lambdas, bool leader_follower,
                            const HealthyOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  CheckModel(A, B, Q, R, "DesignHealthy");
  if (lambdas.empty()) throw DesignError("DesignHealthy: no Laplacian eigenvalues given");
  HealthyDesign out;
  out.leader_follower = leader_follower;
  out.lambdas = lambdas;
  out.theorem31_certificate.margin = std::numeric_limits<double>::quiet_NaN();
  const MatrixXd Rs = internal::Symmetrize(R);

  std::ostringstream why;
  bool real = true;
  std::vector<double> lam;
  for (auto l : lambdas) {
    real &= std::abs(l.imag()) <= 1e-12 * std::max(1.0, std::abs(l));
    lam.push_back(l.real());
  }
  if (!real) {
    why << "Theorem 3.1 needs real Laplacian eigenvalues (undirected graph); the graph is directed";
  } else {
    out.sdp = SolveTheorem31Reduced(A, B, Q, R, lam, options.epsilon, options.sdp);
    if (out.sdp.ok()) {
      out.P_theorem31 = SymmetricBasis(static_cast<int>(A.rows())).Assemble(out.sdp.y);
      const MatrixXd K = -Eigen::LLT<MatrixXd>(Rs).solve(B.transpose()) * out.P_theorem31;
      out.theorem31_certificate = CertifyIdenticalGain(A, B, K, lambdas, options.min_decay);
      if (out.theorem31_certificate.certified) {
        out.P = out.P_theorem31;
        out.K = K;
        out.method = HealthyMethod::kTheorem31;
        out.certificate = out.theorem31_certificate;
      } else {
        why << "Theorem 3.1 gain not certified: max Re eig(A + lambda_k B K) = "
            << out.theorem31_certificate.margin << " >= -" << options.min_decay << " (FLAW-1)";
      }
    } else {
      why << "Theorem 3.1 SDP failed: " << out.sdp.message;
    }
  }

  if (out.K.size() == 0) {
    if (!options.allow_fallback) throw DesignError("DesignHealthy: " + why.str());
    const AreConsensusDesign fb =
        DesignAreConsensusGain(A, B, Q, R, lambdas, options.fallback_margin_factor);
    out.P = fb.P;
    out.K = fb.K;
    out.method = HealthyMethod::kAreConsensusFallback;
    out.certificate = CertifyIdenticalGain(A, B, fb.K, lambdas, options.min_decay);
    why << "; using the ARE consensus gain K = -c R^-1 B' Ric(A,B,Q,R), c = " << fb.c;
    out.note = why.str();
    if (!out.certificate.certified)
      throw DesignError("DesignHealthy: " + out.note + ", which is not certified either (margin " +
                        std::to_string(out.certificate.margin) + ")");
  }
  out.solve_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace fdir::supervisor_free
