// Small dense helpers shared by the .cc files of supervisor_free (not installed, not public).
#pragma once

#include <complex>
#include <string>
#include <vector>

#include <Eigen/Dense>

namespace fdir::supervisor_free::internal {

using Eigen::MatrixXd;
using Eigen::VectorXd;

/// Kronecker product X (x) Y.
MatrixXd Kron(const MatrixXd& X, const MatrixXd& Y);

/// (X + X') / 2.
MatrixXd Symmetrize(const MatrixXd& X);

/// Largest |X - X'| entry relative to max(1, |X|_max).
double AsymmetryOf(const MatrixXd& X);

/// Smallest eigenvalue of the symmetric part of X.
double MinEigSym(const MatrixXd& X);

/// Largest real part over the eigenvalues of a real or complex square matrix (-inf if empty).
double MaxRealEig(const MatrixXd& X);
double MaxRealEig(const Eigen::MatrixXcd& X);

/// Block-diagonal matrix of the blocks (any sizes, rectangular allowed).
MatrixXd BlockDiag(const std::vector<MatrixXd>& blocks);

/// Orthonormal basis (columns) of range(X), by SVD with rank tolerance rel_tol * sigma_max.
MatrixXd RangeBasis(const MatrixXd& X, double rel_tol = 1e-10);

/// Throws DesignError("<where>: <name> is r x c, expected rows x cols") on a mismatch.
void RequireSize(const MatrixXd& X, Eigen::Index rows, Eigen::Index cols, const std::string& where,
                 const std::string& name);
void RequireSquare(const MatrixXd& X, const std::string& where, const std::string& name);
void RequireFinite(const MatrixXd& X, const std::string& where, const std::string& name);
/// Symmetric (to 1e-10 relative) and positive definite (Cholesky succeeds).
void RequireSpd(const MatrixXd& X, const std::string& where, const std::string& name);

}  // namespace fdir::supervisor_free::internal
