#include "supervisor_free/riccati.h"

#include <gtest/gtest.h>

#include "case_study.h"
#include "supervisor_free/design_error.h"

namespace fdir::supervisor_free {
namespace {

using Eigen::MatrixXd;

double MaxRe(const MatrixXd& X) { return Eigen::EigenSolver<MatrixXd>(X).eigenvalues().real().maxCoeff(); }

TEST(Riccati, CaseStudyResidualAndStability) {
  const MatrixXd A = testing::CaseA(), B = testing::CaseB();
  for (double q : {1.0, 10.0, 1000.0}) {
    const MatrixXd Q = q * MatrixXd::Identity(4, 4), R = MatrixXd::Identity(2, 2);
    const CareSolution s = SolveCare(A, B, Q, R);
    const MatrixXd res = A.transpose() * s.P + s.P * A - s.P * B * R.inverse() * B.transpose() * s.P + Q;
    EXPECT_LT(res.norm() / (s.P.norm() * s.P.norm() * B.squaredNorm() + Q.norm()), 1e-12) << "q=" << q;
    EXPECT_LT(s.relative_residual, 1e-9);
    EXPECT_EQ((s.P - s.P.transpose()).norm(), 0.0);
    EXPECT_GT(Eigen::SelfAdjointEigenSolver<MatrixXd>(s.P).eigenvalues().minCoeff(), 0.0);
    EXPECT_LT(MaxRe(A - B * R.inverse() * B.transpose() * s.P), 0.0);
    EXPECT_LT(s.closed_loop_max_real, 0.0);
  }
  // The brief's case Q = R = I: absolute residual below 1e-9.
  const CareSolution s = SolveCare(A, B, MatrixXd::Identity(4, 4), MatrixXd::Identity(2, 2));
  EXPECT_LT(s.residual, 1e-9);
}

TEST(Riccati, ScalarClosedForm) {
  // a p + p a - p^2 b^2/r + q = 0  ->  p = r (a + sqrt(a^2 + b^2 q / r)) / b^2.
  MatrixXd A(1, 1), B(1, 1), Q(1, 1), R(1, 1);
  A << 2.0;
  B << 0.5;
  Q << 3.0;
  R << 4.0;
  const double p = 4.0 * (2.0 + std::sqrt(4.0 + 0.25 * 3.0 / 4.0)) / 0.25;
  EXPECT_NEAR(SolveCare(A, B, Q, R).P(0, 0), p, 1e-10 * p);
}

TEST(Riccati, GeneralGVariantMatchesB) {
  const MatrixXd A = testing::CaseA(), B = testing::CaseB();
  MatrixXd R(2, 2);
  R << 2.0, 0.0, 0.0, 0.5;
  const MatrixXd Q = MatrixXd::Identity(4, 4);
  const MatrixXd G = B * R.inverse() * B.transpose();
  EXPECT_LT((SolveCare(A, B, Q, R).P - SolveCareWithG(A, G, Q).P).norm(), 1e-8);
  // Rank-one G (one usable channel): still stabilisable for the case study (docs/design/ch3.md §6.1).
  const MatrixXd b2 = B.col(1);
  const CareSolution s = SolveCareWithG(A, b2 * b2.transpose(), Q);
  EXPECT_LT(s.closed_loop_max_real, 0.0);
  EXPECT_LT(s.relative_residual, 1e-9);
}

TEST(Riccati, RejectsUnstabilisable) {
  // Unstable mode 1 not reachable from B.
  MatrixXd A(2, 2), B(2, 1);
  A << 1, 0, 0, -1;
  B << 0, 1;
  EXPECT_THROW(SolveCare(A, B, MatrixXd::Identity(2, 2), MatrixXd::Identity(1, 1)), DesignError);
  // Unobservable mode on the imaginary axis (integrator not weighted, not controlled).
  A << 0, 0, 0, -1;
  MatrixXd Q = MatrixXd::Zero(2, 2);
  Q(1, 1) = 1.0;
  EXPECT_THROW(SolveCare(A, B, Q, MatrixXd::Identity(1, 1)), DesignError);
  try {
    SolveCare(A, B, Q, MatrixXd::Identity(1, 1));
  } catch (const DesignError& e) {
    EXPECT_NE(std::string(e.what()).find("stabilising"), std::string::npos) << e.what();
  }
}

TEST(Riccati, RejectsBadInput) {
  const MatrixXd A = testing::CaseA(), B = testing::CaseB();
  EXPECT_THROW(SolveCare(A, B, MatrixXd::Identity(3, 3), MatrixXd::Identity(2, 2)), DesignError);
  EXPECT_THROW(SolveCare(A, B, MatrixXd::Identity(4, 4), -MatrixXd::Identity(2, 2)), DesignError);
  EXPECT_THROW(SolveCare(A, B, -MatrixXd::Identity(4, 4), MatrixXd::Identity(2, 2)), DesignError);
}

TEST(Lyapunov, Residual) {
  MatrixXd A = testing::CaseA();
  A.diagonal().array() -= 0.5;  // Hurwitz
  const MatrixXd Q = MatrixXd::Identity(4, 4);
  const MatrixXd X = SolveContinuousLyapunov(A, Q);
  EXPECT_LT((A.transpose() * X + X * A + Q).norm(), 1e-12);
}

}  // namespace
}  // namespace fdir::supervisor_free
