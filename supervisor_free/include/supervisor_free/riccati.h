// Continuous-time algebraic Riccati and Lyapunov equations on Eigen.
//
//   CARE:      A'P + P A - P G P + Q = 0,   G = B R^-1 B'  (or any symmetric PSD G, docs/design/ch3.md §5.2)
//   stabilising solution: P = P' and A - G P Hurwitz (unique when it exists).
//   Lyapunov:  A'X + X A + Q = 0  (A Hurwitz, or more generally no lambda_i + conj(lambda_j) = 0).
//
// Method. The stable invariant subspace of the Hamiltonian H = [A, -G; -Q, -A'] (2n x 2n) is
// range([I; P]). It is computed with the matrix sign function (Newton iteration with determinant
// scaling), which needs no eigenvalue reordering, then P is refined by Newton-Kleinman steps
// (A_c' dP + dP A_c = -Res(P), A_c = A - G P; each a Lyapunov equation solved by complex Schur /
// Bartels-Stewart). The result is accepted only if P is symmetric, A - G P is Hurwitz and the
// relative residual is below 1e-9; otherwise DesignError says which check failed.
// Cost O(n^3) per iteration; no I/O, no global state.
#pragma once

#include <Eigen/Dense>

namespace fdir::supervisor_free {

struct CareSolution {
  Eigen::MatrixXd P;                  ///< n x n, symmetric, stabilising (PSD when Q is PSD)
  double residual = 0.0;              ///< ||A'P + PA - PGP + Q||_F
  double relative_residual = 0.0;     ///< residual / (2||A'P||_F + ||PGP||_F + ||Q||_F)
  double closed_loop_max_real = 0.0;  ///< max Re eig(A - G P) (< 0)
  int sign_iterations = 0;
  int newton_iterations = 0;
};

/// Stabilising solution of A'P + PA - P B R^-1 B' P + Q = 0.
/// @param A n x n, @param B n x m, @param Q n x n symmetric PSD, @param R m x m SPD.
/// @throws DesignError on wrong dimensions, R not SPD, Q not symmetric PSD, or when no stabilising
/// solution exists ((A, B) not stabilisable, or (Q, A) has an unobservable mode on the imaginary
/// axis: the Hamiltonian then has imaginary-axis eigenvalues).
CareSolution SolveCare(const Eigen::Ref<const Eigen::MatrixXd>& A,
                       const Eigen::Ref<const Eigen::MatrixXd>& B,
                       const Eigen::Ref<const Eigen::MatrixXd>& Q,
                       const Eigen::Ref<const Eigen::MatrixXd>& R);

/// Stabilising solution of A'P + PA - P G P + Q = 0 for a general symmetric PSD G (n x n).
/// @throws DesignError as SolveCare ((A, G) not stabilisable instead of (A, B)).
CareSolution SolveCareWithG(const Eigen::Ref<const Eigen::MatrixXd>& A,
                            const Eigen::Ref<const Eigen::MatrixXd>& G,
                            const Eigen::Ref<const Eigen::MatrixXd>& Q);

/// Stabilising solution of A'P + PA - P G P + Q = 0 for a symmetric, possibly indefinite G: the
/// H-infinity-type ARE (G = B B'/c - B_w B_w'/gamma^2, chapter 4). Same method and checks as
/// SolveCareWithG; P need not be positive (semi)definite, so callers that need P > 0 check it.
/// @throws DesignError as SolveCareWithG (no stabilising solution: e.g. gamma below gamma_min).
CareSolution SolveCareIndefinite(const Eigen::Ref<const Eigen::MatrixXd>& A,
                                 const Eigen::Ref<const Eigen::MatrixXd>& G,
                                 const Eigen::Ref<const Eigen::MatrixXd>& Q);

/// X (n x n) solving A'X + X A + Q = 0. Q need not be symmetric (then X is not either).
/// @throws DesignError if the equation is singular (eigenvalues lambda_i + conj(lambda_j) ~ 0).
Eigen::MatrixXd SolveContinuousLyapunov(const Eigen::Ref<const Eigen::MatrixXd>& A,
                                        const Eigen::Ref<const Eigen::MatrixXd>& Q);

}  // namespace fdir::supervisor_free
