#include "supervisor_free/subspace.h"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "linalg.h"

namespace fdir::supervisor_free {

using Eigen::MatrixXd;

namespace {

void RequireRows(const Eigen::Ref<const MatrixXd>& X, Eigen::Index n, const char* where, const char* name) {
  if (X.rows() != n)
    throw std::invalid_argument(std::string(where) + ": " + name + " has " + std::to_string(X.rows()) +
                                " rows, expected " + std::to_string(n));
}

}  // namespace

MatrixXd ImageBasis(const Eigen::Ref<const MatrixXd>& M, double rel_tol) {
  if (M.cols() == 0 || M.rows() == 0) return MatrixXd::Zero(M.rows(), 0);
  return internal::RangeBasis(MatrixXd(M), rel_tol);
}

MatrixXd KernelBasis(const Eigen::Ref<const MatrixXd>& M, double rel_tol, double scale) {
  const Eigen::Index n = M.cols();
  if (M.rows() == 0 || n == 0) return MatrixXd::Identity(n, n);
  Eigen::JacobiSVD<MatrixXd> svd(M, Eigen::ComputeFullV);
  const auto& s = svd.singularValues();
  const double ref = scale > 0.0 ? scale : (s.size() ? s(0) : 0.0);
  Eigen::Index rank = 0;
  for (Eigen::Index k = 0; k < s.size(); ++k)
    if (s(k) > rel_tol * std::max(ref, 1e-300)) ++rank;
  return svd.matrixV().rightCols(n - rank);
}

MatrixXd SubspaceSum(const Eigen::Ref<const MatrixXd>& U, const Eigen::Ref<const MatrixXd>& W, double rel_tol) {
  RequireRows(W, U.rows(), "SubspaceSum", "W");
  MatrixXd UW(U.rows(), U.cols() + W.cols());
  UW << U, W;
  return ImageBasis(UW, rel_tol);
}

MatrixXd SubspaceIntersection(const Eigen::Ref<const MatrixXd>& U, const Eigen::Ref<const MatrixXd>& W,
                              double rel_tol) {
  RequireRows(W, U.rows(), "SubspaceIntersection", "W");
  if (U.cols() == 0 || W.cols() == 0) return MatrixXd::Zero(U.rows(), 0);
  MatrixXd UW(U.rows(), U.cols() + W.cols());
  UW << U, -W;
  // Both bases are orthonormal, so the scale of [U, -W] is 1 (sigma_max in [1, sqrt 2]).
  const MatrixXd N = KernelBasis(UW, rel_tol, 1.0);
  if (N.cols() == 0) return MatrixXd::Zero(U.rows(), 0);
  return ImageBasis(U * N.topRows(U.cols()), rel_tol);
}

MatrixXd Preimage(const Eigen::Ref<const MatrixXd>& A, const Eigen::Ref<const MatrixXd>& W, double rel_tol) {
  if (A.rows() != A.cols()) throw std::invalid_argument("Preimage: A must be square");
  RequireRows(W, A.rows(), "Preimage", "W");
  const Eigen::Index n = A.rows();
  const MatrixXd proj = MatrixXd::Identity(n, n) - W * W.transpose();
  const double scale = std::max(1.0, Eigen::JacobiSVD<MatrixXd>(A).singularValues()(0));
  return KernelBasis(proj * A, rel_tol, scale);
}

MatrixXd OrthogonalComplement(const Eigen::Ref<const MatrixXd>& U, double rel_tol) {
  if (U.cols() == 0) return MatrixXd::Identity(U.rows(), U.rows());
  return KernelBasis(U.transpose(), rel_tol, 1.0);
}

bool SubspaceContains(const Eigen::Ref<const MatrixXd>& U, const Eigen::Ref<const MatrixXd>& W, double tol) {
  RequireRows(W, U.rows(), "SubspaceContains", "W");
  if (W.cols() == 0) return true;
  const MatrixXd residual = W - U * (U.transpose() * W);
  return residual.norm() <= tol * std::max(1.0, W.norm());
}

ControlledInvariantSubspace MaximalControlledInvariant(const Eigen::Ref<const MatrixXd>& A,
                                                       const Eigen::Ref<const MatrixXd>& B,
                                                       const Eigen::Ref<const MatrixXd>& C, double rel_tol) {
  if (A.rows() != A.cols()) throw std::invalid_argument("MaximalControlledInvariant: A must be square");
  RequireRows(B, A.rows(), "MaximalControlledInvariant", "B");
  if (C.cols() != A.rows())
    throw std::invalid_argument("MaximalControlledInvariant: C has " + std::to_string(C.cols()) +
                                " columns, expected " + std::to_string(A.rows()));
  const MatrixXd kerC = KernelBasis(C, rel_tol);
  const MatrixXd imB = ImageBasis(B, rel_tol);
  ControlledInvariantSubspace out;
  MatrixXd V = kerC;
  out.dimensions.push_back(static_cast<int>(V.cols()));
  // dim V_k is non-increasing and bounded below by 0: at most n + 1 iterations change it.
  for (Eigen::Index k = 0; k <= A.rows(); ++k) {
    const MatrixXd next = SubspaceIntersection(kerC, Preimage(A, SubspaceSum(V, imB, rel_tol), rel_tol), rel_tol);
    const bool same = next.cols() == V.cols();
    V = next;
    if (same) break;
    out.dimensions.push_back(static_cast<int>(V.cols()));
  }
  out.basis = V;
  return out;
}

bool IsControlledInvariant(const Eigen::Ref<const MatrixXd>& A, const Eigen::Ref<const MatrixXd>& B,
                           const Eigen::Ref<const MatrixXd>& V, double tol) {
  if (V.cols() == 0) return true;
  return SubspaceContains(SubspaceSum(V, ImageBasis(B)), A * V, tol);
}

}  // namespace fdir::supervisor_free
