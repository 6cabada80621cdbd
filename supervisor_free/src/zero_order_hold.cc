#include "supervisor_free/zero_order_hold.h"

#include <cmath>
#include <stdexcept>

#include <unsupported/Eigen/MatrixFunctions>

namespace fdir::supervisor_free {

ZeroOrderHold DiscretizeZeroOrderHold(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, double dt) {
  if (A.rows() != A.cols() || B.rows() != A.rows())
    throw std::invalid_argument("DiscretizeZeroOrderHold: A must be n x n and B n x m");
  if (!(dt > 0) || !std::isfinite(dt)) throw std::invalid_argument("DiscretizeZeroOrderHold: dt must be finite and > 0");
  const Eigen::Index n = A.rows(), m = B.cols();
  Eigen::MatrixXd augmented = Eigen::MatrixXd::Zero(n + m, n + m);
  augmented.topLeftCorner(n, n) = A * dt;
  augmented.topRightCorner(n, m) = B * dt;
  const Eigen::MatrixXd phi = augmented.exp();
  return {phi.topLeftCorner(n, n), phi.topRightCorner(n, m)};
}

}  // namespace fdir::supervisor_free
