#include "linalg.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "supervisor_free/design_error.h"

namespace fdir::supervisor_free::internal {

MatrixXd Kron(const MatrixXd& X, const MatrixXd& Y) {
  MatrixXd out(X.rows() * Y.rows(), X.cols() * Y.cols());
  for (Eigen::Index i = 0; i < X.rows(); ++i)
    for (Eigen::Index j = 0; j < X.cols(); ++j)
      out.block(i * Y.rows(), j * Y.cols(), Y.rows(), Y.cols()) = X(i, j) * Y;
  return out;
}

MatrixXd Symmetrize(const MatrixXd& X) { return 0.5 * (X + X.transpose()); }

double AsymmetryOf(const MatrixXd& X) {
  if (X.size() == 0) return 0.0;
  const double scale = std::max(1.0, X.cwiseAbs().maxCoeff());
  return (X - X.transpose()).cwiseAbs().maxCoeff() / scale;
}

double MinEigSym(const MatrixXd& X) {
  if (X.size() == 0) return std::numeric_limits<double>::infinity();
  Eigen::SelfAdjointEigenSolver<MatrixXd> es(Symmetrize(X), Eigen::EigenvaluesOnly);
  return es.eigenvalues().minCoeff();
}

double MaxRealEig(const MatrixXd& X) {
  if (X.size() == 0) return -std::numeric_limits<double>::infinity();
  Eigen::EigenSolver<MatrixXd> es(X, false);
  if (es.info() != Eigen::Success) throw DesignError("MaxRealEig: eigenvalue iteration failed");
  return es.eigenvalues().real().maxCoeff();
}

double MaxRealEig(const Eigen::MatrixXcd& X) {
  if (X.size() == 0) return -std::numeric_limits<double>::infinity();
  Eigen::ComplexEigenSolver<Eigen::MatrixXcd> es(X, false);
  if (es.info() != Eigen::Success) throw DesignError("MaxRealEig: eigenvalue iteration failed");
  return es.eigenvalues().real().maxCoeff();
}

MatrixXd BlockDiag(const std::vector<MatrixXd>& blocks) {
  Eigen::Index r = 0, c = 0;
  for (const auto& b : blocks) {
    r += b.rows();
    c += b.cols();
  }
  MatrixXd out = MatrixXd::Zero(r, c);
  r = c = 0;
  for (const auto& b : blocks) {
    out.block(r, c, b.rows(), b.cols()) = b;
    r += b.rows();
    c += b.cols();
  }
  return out;
}

MatrixXd RangeBasis(const MatrixXd& X, double rel_tol) {
  Eigen::JacobiSVD<MatrixXd> svd(X, Eigen::ComputeFullU);
  const auto& s = svd.singularValues();
  const double smax = s.size() ? s(0) : 0.0;
  Eigen::Index rank = 0;
  for (Eigen::Index k = 0; k < s.size(); ++k)
    if (s(k) > rel_tol * std::max(smax, 1e-300)) ++rank;
  return svd.matrixU().leftCols(rank);
}

void RequireSize(const MatrixXd& X, Eigen::Index rows, Eigen::Index cols, const std::string& where,
                 const std::string& name) {
  if (X.rows() != rows || X.cols() != cols) {
    std::ostringstream os;
    os << where << ": " << name << " is " << X.rows() << " x " << X.cols() << ", expected " << rows
       << " x " << cols;
    throw DesignError(os.str());
  }
}

void RequireSquare(const MatrixXd& X, const std::string& where, const std::string& name) {
  if (X.rows() != X.cols() || X.rows() == 0) {
    std::ostringstream os;
    os << where << ": " << name << " is " << X.rows() << " x " << X.cols()
       << ", expected a non-empty square matrix";
    throw DesignError(os.str());
  }
}

void RequireFinite(const MatrixXd& X, const std::string& where, const std::string& name) {
  if (!X.allFinite()) throw DesignError(where + ": " + name + " has non-finite entries");
}

void RequireSpd(const MatrixXd& X, const std::string& where, const std::string& name) {
  RequireSquare(X, where, name);
  RequireFinite(X, where, name);
  if (AsymmetryOf(X) > 1e-10) throw DesignError(where + ": " + name + " is not symmetric");
  Eigen::LLT<MatrixXd> llt(Symmetrize(X));
  if (llt.info() != Eigen::Success)
    throw DesignError(where + ": " + name + " is not positive definite");
}

}  // namespace fdir::supervisor_free::internal
