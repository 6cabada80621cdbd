// The plant's zero-order-hold discretisation against independent references.
#include <gtest/gtest.h>

#include "fdir/sim_plant/discretization.h"

namespace fdir::sim_plant {
namespace {

Eigen::MatrixXd SentryA() {
  Eigen::MatrixXd A(4, 4);
  A << -0.51, 0.56, 0, 0.001, 0.22, -0.35, 0, -0.01, 1, 0, 0, 1, 0, 1, 0, 0;
  return A;
}
Eigen::MatrixXd SentryB() {
  Eigen::MatrixXd B(4, 2);
  B << 0.143, 0.118, -0.126, 0.156, 0, 0, 0, 0;
  return B;
}

// exp(M) by its Taylor series with scaling and squaring, written here so the
// test does not share code with the implementation under test.
Eigen::MatrixXd TaylorExp(const Eigen::MatrixXd& M) {
  int squarings = 0;
  double norm = M.lpNorm<Eigen::Infinity>();
  while (norm > 0.1) {
    norm /= 2;
    ++squarings;
  }
  const Eigen::MatrixXd S = M / std::pow(2.0, squarings);
  Eigen::MatrixXd term = Eigen::MatrixXd::Identity(M.rows(), M.cols()), sum = term;
  for (int k = 1; k < 30; ++k) {
    term = term * S / k;
    sum += term;
  }
  for (int i = 0; i < squarings; ++i) sum = sum * sum;
  return sum;
}

TEST(Discretization, MatchesMatrixExponential) {
  for (double dt : {0.01, 0.05, 1.0, 10.0}) {
    const DiscreteModel d = DiscretizeZeroOrderHold(SentryA(), SentryB(), dt);
    EXPECT_LT((d.Ad - TaylorExp(SentryA() * dt)).norm(), 1e-10 * (1 + d.Ad.norm())) << "dt = " << dt;
    // Bd = int_0^dt exp(A s) ds B by composite Simpson on a fine grid.
    const int intervals = 2000;
    Eigen::MatrixXd integral = Eigen::MatrixXd::Zero(4, 4);
    for (int i = 0; i <= intervals; ++i) {
      const double w = (i == 0 || i == intervals) ? 1 : (i % 2 ? 4 : 2);
      integral += w * TaylorExp(SentryA() * (dt * i / intervals));
    }
    integral *= dt / (3.0 * intervals);
    EXPECT_LT((d.Bd - integral * SentryB()).norm(), 1e-9 * (1 + d.Bd.norm())) << "dt = " << dt;
  }
}

TEST(Discretization, ExactForConstantInputAgainstFineRk4) {
  // One ZOH step equals integrating x' = A x + B u with u held, to RK4 accuracy.
  const double dt = 0.05;
  const DiscreteModel d = DiscretizeZeroOrderHold(SentryA(), SentryB(), dt);
  Eigen::VectorXd x(4), u(2);
  x << 3, 0.1, 500, 2;
  u << 0.3, -0.2;
  Eigen::VectorXd y = x;
  const int sub = 1000;
  const double h = dt / sub;
  auto f = [&](const Eigen::VectorXd& s) -> Eigen::VectorXd { return SentryA() * s + SentryB() * u; };
  for (int i = 0; i < sub; ++i) {
    const Eigen::VectorXd k1 = f(y), k2 = f(y + h / 2 * k1), k3 = f(y + h / 2 * k2), k4 = f(y + h * k3);
    y += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  EXPECT_LT((d.Ad * x + d.Bd * u - y).norm(), 1e-11 * y.norm());
}

TEST(Discretization, RejectsBadArguments) {
  EXPECT_THROW(DiscretizeZeroOrderHold(SentryA(), SentryB(), 0.0), std::invalid_argument);
  EXPECT_THROW(DiscretizeZeroOrderHold(SentryA(), SentryB().topRows(3), 0.1), std::invalid_argument);
}

}  // namespace
}  // namespace fdir::sim_plant
