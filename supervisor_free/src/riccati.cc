#include "supervisor_free/riccati.h"

#include <cmath>
#include <complex>
#include <sstream>

#include "linalg.h"
#include "supervisor_free/design_error.h"

namespace fdir::supervisor_free {
namespace {

using Eigen::MatrixXd;
using internal::Symmetrize;

constexpr int kMaxSignIterations = 100;
constexpr int kMaxNewtonIterations = 8;
constexpr double kAcceptRelativeResidual = 1e-9;

MatrixXd Residual(const MatrixXd& A, const MatrixXd& G, const MatrixXd& Q, const MatrixXd& P) {
  return A.transpose() * P + P * A - P * G * P + Q;
}

double RelativeResidual(const MatrixXd& A, const MatrixXd& G, const MatrixXd& Q, const MatrixXd& P,
                        double abs_res) {
  const double scale = 2.0 * (A.transpose() * P).norm() + (P * G * P).norm() + Q.norm();
  return abs_res / std::max(scale, 1e-300);
}

// Matrix sign function of H (no eigenvalue on the imaginary axis), scaled Newton iteration.
MatrixXd SignFunction(const MatrixXd& H, int* iterations) {
  const Eigen::Index N = H.rows();
  MatrixXd Z = H;
  bool scale = true;
  for (int it = 1; it <= kMaxSignIterations; ++it) {
    Eigen::PartialPivLU<MatrixXd> lu(Z);
    // rcond ~ 0 means an eigenvalue of H on (or numerically at) the imaginary axis.
    if (!(lu.rcond() > 1e-14))
      throw DesignError(
          "SolveCare: no stabilising solution: the Hamiltonian [A, -G; -Q, -A'] has eigenvalues on "
          "the imaginary axis ((A, G) not stabilisable, or (Q, A) has an unobservable mode on the "
          "axis)");
    const MatrixXd Zinv = lu.inverse();
    double c = 1.0;
    if (scale) {
      // |det Z|^(-1/N) from the LU diagonal, in logs to avoid overflow.
      double logdet = 0.0;
      for (Eigen::Index k = 0; k < N; ++k) logdet += std::log(std::abs(lu.matrixLU()(k, k)));
      c = std::exp(-logdet / static_cast<double>(N));
    }
    const MatrixXd Znew = 0.5 * (c * Z + Zinv / c);
    const double change = (Znew - Z).lpNorm<1>() / std::max(Znew.lpNorm<1>(), 1e-300);
    Z = Znew;
    *iterations = it;
    if (change < 1e-2) scale = false;  // scaling only helps far from convergence
    if (change < 1e-13) return Z;
  }
  // Not converged: return the iterate; the residual / Newton checks decide.
  return Z;
}

CareSolution Solve(const MatrixXd& A, const MatrixXd& G, const MatrixXd& Q, const char* where) {
  const Eigen::Index n = A.rows();
  MatrixXd H(2 * n, 2 * n);
  H << A, -G, -Q, -A.transpose();
  CareSolution out;
  const MatrixXd S = SignFunction(H, &out.sign_iterations);

  // (S + I)[I; P] = 0 on the stable subspace: [S12; S22 + I] P = -[S11 + I; S21].
  MatrixXd lhs(2 * n, n), rhs(2 * n, n);
  lhs << S.topRightCorner(n, n), S.bottomRightCorner(n, n) + MatrixXd::Identity(n, n);
  rhs << S.topLeftCorner(n, n) + MatrixXd::Identity(n, n), S.bottomLeftCorner(n, n);
  Eigen::ColPivHouseholderQR<MatrixXd> qr(lhs);
  qr.setThreshold(1e-10);
  if (qr.rank() < n)
    throw DesignError(std::string(where) +
                      ": no stabilising solution: the stable invariant subspace of the Hamiltonian "
                      "is not a graph [I; P] ((A, G) not stabilisable)");
  MatrixXd P = Symmetrize(qr.solve(-rhs));

  // Newton-Kleinman refinement on the residual; keep the best iterate.
  double best = Residual(A, G, Q, P).norm();
  for (int it = 0; it < kMaxNewtonIterations; ++it) {
    const double rel = RelativeResidual(A, G, Q, P, best);
    if (rel < 1e-15) break;
    const MatrixXd Ac = A - G * P;
    if (!(internal::MaxRealEig(Ac) < 0.0)) break;
    MatrixXd Pn;
    try {
      Pn = Symmetrize(P + SolveContinuousLyapunov(Ac, Residual(A, G, Q, P)));
    } catch (const DesignError&) {
      break;
    }
    const double r = Residual(A, G, Q, Pn).norm();
    if (!(r < best)) break;
    ++out.newton_iterations;
    const bool small_gain = r > 0.5 * best;
    P = Pn;
    best = r;
    if (small_gain) break;  // quadratic convergence has stalled at rounding level
  }

  out.P = P;
  out.residual = best;
  out.relative_residual = RelativeResidual(A, G, Q, P, best);
  out.closed_loop_max_real = internal::MaxRealEig(MatrixXd(A - G * P));
  std::ostringstream os;
  if (!P.allFinite()) {
    os << where << ": no stabilising solution: the computed P is not finite";
    throw DesignError(os.str());
  }
  if (!(out.closed_loop_max_real < 0.0)) {
    os << where << ": no stabilising solution: max Re eig(A - G P) = " << out.closed_loop_max_real
       << " >= 0 ((A, G) not stabilisable or a Hamiltonian eigenvalue is on the imaginary axis)";
    throw DesignError(os.str());
  }
  if (!(out.relative_residual < kAcceptRelativeResidual)) {
    os << where << ": Riccati residual check failed: relative residual " << out.relative_residual
       << " >= " << kAcceptRelativeResidual << " (ill-conditioned problem)";
    throw DesignError(os.str());
  }
  return out;
}

void CheckCommon(const MatrixXd& A, const MatrixXd& G, const MatrixXd& Q, const char* where, bool g_psd = true) {
  internal::RequireSquare(A, where, "A");
  const Eigen::Index n = A.rows();
  internal::RequireSize(G, n, n, where, "G");
  internal::RequireSize(Q, n, n, where, "Q");
  internal::RequireFinite(A, where, "A");
  internal::RequireFinite(G, where, "G");
  internal::RequireFinite(Q, where, "Q");
  if (internal::AsymmetryOf(Q) > 1e-10) throw DesignError(std::string(where) + ": Q is not symmetric");
  if (internal::AsymmetryOf(G) > 1e-10) throw DesignError(std::string(where) + ": G is not symmetric");
  const double tolQ = -1e-12 * std::max(1.0, Q.norm());
  if (internal::MinEigSym(Q) < tolQ)
    throw DesignError(std::string(where) + ": Q is not positive semidefinite");
  const double tolG = -1e-12 * std::max(1.0, G.norm());
  if (g_psd && internal::MinEigSym(G) < tolG)
    throw DesignError(std::string(where) + ": G is not positive semidefinite");
}

}  // namespace

CareSolution SolveCare(const Eigen::Ref<const Eigen::MatrixXd>& A,
                       const Eigen::Ref<const Eigen::MatrixXd>& B,
                       const Eigen::Ref<const Eigen::MatrixXd>& Q,
                       const Eigen::Ref<const Eigen::MatrixXd>& R) {
  internal::RequireSquare(A, "SolveCare", "A");
  if (B.rows() != A.rows() || B.cols() == 0)
    throw DesignError("SolveCare: B is " + std::to_string(B.rows()) + " x " +
                      std::to_string(B.cols()) + ", expected n x m with n = " +
                      std::to_string(A.rows()) + ", m >= 1");
  internal::RequireSize(R, B.cols(), B.cols(), "SolveCare", "R");
  internal::RequireSpd(R, "SolveCare", "R");
  const MatrixXd G = Symmetrize(B * Eigen::LLT<MatrixXd>(Symmetrize(R)).solve(B.transpose()));
  CheckCommon(A, G, Q, "SolveCare");
  return Solve(A, G, Symmetrize(Q), "SolveCare");
}

CareSolution SolveCareWithG(const Eigen::Ref<const Eigen::MatrixXd>& A,
                            const Eigen::Ref<const Eigen::MatrixXd>& G,
                            const Eigen::Ref<const Eigen::MatrixXd>& Q) {
  CheckCommon(A, G, Q, "SolveCareWithG");
  return Solve(A, Symmetrize(G), Symmetrize(Q), "SolveCareWithG");
}

CareSolution SolveCareIndefinite(const Eigen::Ref<const Eigen::MatrixXd>& A,
                                 const Eigen::Ref<const Eigen::MatrixXd>& G,
                                 const Eigen::Ref<const Eigen::MatrixXd>& Q) {
  CheckCommon(A, G, Q, "SolveCareIndefinite", /*g_psd=*/false);
  return Solve(A, Symmetrize(G), Symmetrize(Q), "SolveCareIndefinite");
}

Eigen::MatrixXd SolveContinuousLyapunov(const Eigen::Ref<const Eigen::MatrixXd>& A,
                                        const Eigen::Ref<const Eigen::MatrixXd>& Q) {
  internal::RequireSquare(A, "SolveContinuousLyapunov", "A");
  const Eigen::Index n = A.rows();
  internal::RequireSize(Q, n, n, "SolveContinuousLyapunov", "Q");
  // A = U T U^H  =>  T^H Y + Y T = -U^H Q U, X = U Y U^H; column j of Y by forward substitution:
  // (T^H + t_jj I) y_j = c_j - sum_{k<j} t_kj y_k.
  Eigen::ComplexSchur<Eigen::MatrixXd> schur(A);
  if (schur.info() != Eigen::Success)
    throw DesignError("SolveContinuousLyapunov: Schur decomposition failed");
  const Eigen::MatrixXcd& U = schur.matrixU();
  const Eigen::MatrixXcd& T = schur.matrixT();
  const Eigen::MatrixXcd C = -(U.adjoint() * Q.cast<std::complex<double>>() * U);
  Eigen::MatrixXcd Y(n, n);
  const Eigen::MatrixXcd TH = T.adjoint();
  const double scale = std::max(1.0, T.cwiseAbs().maxCoeff());
  for (Eigen::Index j = 0; j < n; ++j) {
    Eigen::VectorXcd rhs = C.col(j);
    for (Eigen::Index k = 0; k < j; ++k) rhs -= T(k, j) * Y.col(k);
    Eigen::MatrixXcd M = TH;
    M.diagonal().array() += T(j, j);
    for (Eigen::Index k = 0; k < n; ++k)
      if (std::abs(M(k, k)) < 1e-14 * scale)
        throw DesignError("SolveContinuousLyapunov: singular equation (A has eigenvalues with "
                          "lambda_i + conj(lambda_j) = 0)");
    Y.col(j) = M.triangularView<Eigen::Lower>().solve(rhs);
  }
  return (U * Y * U.adjoint()).real();
}

}  // namespace fdir::supervisor_free
