#include "fdi/output_error_regression.h"

namespace fdi {

OutputErrorRegression::OutputErrorRegression(const Eigen::MatrixXd& Ad, const Eigen::MatrixXd& Bd,
                                             const Eigen::VectorXd& noise_std, int p)
    : Ad_(Ad), Bd_(Bd), w_(noise_std.array().square().inverse().matrix()), p_(p) {}

void OutputErrorRegression::Start(const Eigen::VectorXd& y0) {
  const Eigen::Index n = Ad_.rows();
  xk_ = y0;
  S_ = Eigen::MatrixXd::Zero(n, n + p_);
  S_.leftCols(n).setIdentity();
  normal_ = Eigen::MatrixXd::Zero(n + p_, n + p_);
  rhs_ = Eigen::VectorXd::Zero(n + p_);
  yy_ = 0.0;
  samples_ = 0;
  Accumulate(y0);
}

void OutputErrorRegression::Add(const Eigen::VectorXd& known, const Eigen::MatrixXd& P, const Eigen::VectorXd& y) {
  xk_ = Ad_ * xk_ + Bd_ * known;
  S_ = Ad_ * S_;
  S_.rightCols(p_).noalias() += Bd_ * P;
  Accumulate(y);
}

void OutputErrorRegression::Accumulate(const Eigen::VectorXd& y) {
  const Eigen::VectorXd e = y - xk_;
  const Eigen::MatrixXd WS = w_.asDiagonal() * S_;
  normal_.noalias() += S_.transpose() * WS;
  rhs_.noalias() += WS.transpose() * e;
  yy_ += e.dot(w_.asDiagonal() * e);
  ++samples_;
}

void OutputErrorRegression::AddPrior(int i, int j, double variance, double mean) {
  const double w = 1.0 / variance;
  normal_(i, i) += w;
  if (j >= 0) {
    normal_(j, j) += w;
    normal_(i, j) -= w;
    normal_(j, i) -= w;
  }
  if (mean != 0.0) {  // (a zero mean adds nothing: the sums stay bit for bit those without it)
    rhs_(i) += w * mean;
    if (j >= 0) rhs_(j) -= w * mean;
    yy_ += w * mean * mean;
  }
}

OutputErrorRegression::Solution OutputErrorRegression::Solve() const {
  Solution s;
  // Jacobi scaling keeps the solve well conditioned whatever the parameters' units.
  const Eigen::VectorXd d = normal_.diagonal().cwiseMax(1e-300).cwiseSqrt().cwiseInverse();
  const Eigen::MatrixXd scaled = d.asDiagonal() * normal_ * d.asDiagonal();
  Eigen::LDLT<Eigen::MatrixXd> ldlt(scaled);
  if (ldlt.info() != Eigen::Success || ldlt.rcond() < 1e-13) return s;
  const Eigen::MatrixXd inv = ldlt.solve(Eigen::MatrixXd::Identity(scaled.rows(), scaled.cols()));
  s.covariance = d.asDiagonal() * inv * d.asDiagonal();
  s.theta = s.covariance * rhs_;
  s.rss = yy_ - s.theta.dot(rhs_);
  s.ok = s.theta.allFinite();
  return s;
}

}  // namespace fdi
