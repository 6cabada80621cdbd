// Subspaces of R^n for the geometric approach of chapter 4 (docs/design/ch4.md §3).
//
// A subspace is held as an orthonormal basis: an n x k matrix with orthonormal columns, k = its
// dimension (0..n; k = 0 is the zero subspace, an n x 0 matrix). Every function returns such a basis
// and accepts any spanning matrix where it says "spanned by". Ranks are decided by the SVD with a
// relative tolerance rel_tol (singular values <= rel_tol * scale count as zero; the scale is named
// per function), so a matrix with entries O(1e-3) (the Sentry B) is treated like one with O(1).
//
//   image      Im M               = orth(M)                          (M n x k)
//   kernel     Ker M              = right singular vectors of the zero singular values (M r x n)
//   sum        U + W              = orth([U W])
//   intersect  U ∩ W              = orth(U N_top), N = Ker [U, -W], N_top = first dim U rows
//   preimage   A^-1(W)            = {x : A x ∈ W} = Ker((I - W W') A)   (not an inverse: A may be singular)
//   V*         largest (A, Im B)-controlled-invariant subspace in Ker C (Wonham's recursion):
//              V_0 = Ker C,  V_{k+1} = Ker C ∩ A^-1(V_k + Im B),  stops when dim V_{k+1} = dim V_k
//              (at most n + 1 steps, the dimensions never increase). V* is characterised by
//              A V* ⊆ V* + Im B and C V* = 0, and by being the largest such subspace.
// Pure functions, no I/O; throw std::invalid_argument only on inconsistent dimensions (a caller bug).
#pragma once

#include <vector>

#include <Eigen/Dense>

namespace fdir::supervisor_free {

inline constexpr double kSubspaceTolerance = 1e-10;

/// Orthonormal basis of Im M (n x rank). Scale: sigma_max(M).
Eigen::MatrixXd ImageBasis(const Eigen::Ref<const Eigen::MatrixXd>& M, double rel_tol = kSubspaceTolerance);

/// Orthonormal basis of Ker M (n x (n - rank)) for M r x n (r may be 0: Ker = R^n).
/// Scale: sigma_max(M), or `scale` when given (> 0): use it when M is a product whose smallness is
/// itself the information (the preimage).
Eigen::MatrixXd KernelBasis(const Eigen::Ref<const Eigen::MatrixXd>& M, double rel_tol = kSubspaceTolerance,
                            double scale = 0.0);

/// U + W for U n x k, W n x l spanning matrices.
Eigen::MatrixXd SubspaceSum(const Eigen::Ref<const Eigen::MatrixXd>& U, const Eigen::Ref<const Eigen::MatrixXd>& W,
                            double rel_tol = kSubspaceTolerance);

/// U ∩ W for U, W orthonormal bases (n x k, n x l).
Eigen::MatrixXd SubspaceIntersection(const Eigen::Ref<const Eigen::MatrixXd>& U,
                                     const Eigen::Ref<const Eigen::MatrixXd>& W, double rel_tol = kSubspaceTolerance);

/// A^-1(W) = {x : A x ∈ W} for A n x n, W an orthonormal basis (n x k). Scale: max(1, ||A||_2).
Eigen::MatrixXd Preimage(const Eigen::Ref<const Eigen::MatrixXd>& A, const Eigen::Ref<const Eigen::MatrixXd>& W,
                         double rel_tol = kSubspaceTolerance);

/// Orthonormal basis of U^⊥ for U an orthonormal basis (n x k) -> n x (n - k).
Eigen::MatrixXd OrthogonalComplement(const Eigen::Ref<const Eigen::MatrixXd>& U, double rel_tol = kSubspaceTolerance);

/// True iff span(W) ⊆ span(U) (U orthonormal): ||(I - U U') W|| <= tol * max(1, ||W||).
bool SubspaceContains(const Eigen::Ref<const Eigen::MatrixXd>& U, const Eigen::Ref<const Eigen::MatrixXd>& W,
                      double tol = 1e-8);

struct ControlledInvariantSubspace {
  Eigen::MatrixXd basis;        ///< n x nu, orthonormal basis of V*
  std::vector<int> dimensions;  ///< dim V_0, dim V_1, ..., dim V* (the recursion, for tests)
  int dimension() const { return static_cast<int>(basis.cols()); }
};

/// V* of (A, Im B) in Ker C. @param A n x n, @param B n x m (m may be 0), @param C q x n.
ControlledInvariantSubspace MaximalControlledInvariant(const Eigen::Ref<const Eigen::MatrixXd>& A,
                                                       const Eigen::Ref<const Eigen::MatrixXd>& B,
                                                       const Eigen::Ref<const Eigen::MatrixXd>& C,
                                                       double rel_tol = kSubspaceTolerance);

/// True iff A V ⊆ V + Im B (V orthonormal n x k): V is (A, Im B)-controlled invariant.
bool IsControlledInvariant(const Eigen::Ref<const Eigen::MatrixXd>& A, const Eigen::Ref<const Eigen::MatrixXd>& B,
                           const Eigen::Ref<const Eigen::MatrixXd>& V, double tol = 1e-8);

}  // namespace fdir::supervisor_free
