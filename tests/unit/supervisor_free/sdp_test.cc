#include "supervisor_free/sdp.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "supervisor_free/design_error.h"
#include "supervisor_free/riccati.h"

namespace fdir::supervisor_free {
namespace {

using Eigen::MatrixXd;

TEST(Sdp, SmallOptimum) {
  // min y  s.t. [[y, 1], [1, y]] >= 0  ->  y = 1.
  SdpProblem p(1);
  const int b = p.AddMatrixBlock(2);
  MatrixXd F0(2, 2), F1(2, 2);
  F0 << 0, 1, 1, 0;
  F1 << 1, 0, 0, 1;
  p.SetConstant(b, F0);
  p.SetCoefficient(b, 0, F1);
  p.SetObjective(Eigen::VectorXd::Ones(1));
  const SdpSolution s = p.Solve();
  ASSERT_EQ(s.status, SdpStatus::kOptimal) << s.message;
  EXPECT_NEAR(s.y(0), 1.0, 1e-6);
  EXPECT_GT(s.block_min_eig[0], -1e-7);
}

TEST(Sdp, LinearBlocksAndMixedProblem) {
  // min y0 + y1  s.t. y0 >= 2, y1 >= -1 (LP block), [[y0, y1], [y1, 1]] >= 0.
  SdpProblem p(2);
  const int lp = p.AddLinearBlock(2);
  MatrixXd g0(2, 1), g_0(2, 1), g_1(2, 1);
  g0 << -2, 1;
  g_0 << 1, 0;
  g_1 << 0, 1;
  p.SetConstant(lp, g0);
  p.SetCoefficient(lp, 0, g_0);
  p.SetCoefficient(lp, 1, g_1);
  const int m = p.AddMatrixBlock(2);
  MatrixXd M0(2, 2), M1(2, 2), M2(2, 2);
  M0 << 0, 0, 0, 1;
  M1 << 1, 0, 0, 0;
  M2 << 0, 1, 1, 0;
  p.SetConstant(m, M0);
  p.SetCoefficient(m, 0, M1);
  p.SetCoefficient(m, 1, M2);
  p.SetObjective(Eigen::VectorXd::Ones(2));
  const SdpSolution s = p.Solve();
  ASSERT_EQ(s.status, SdpStatus::kOptimal) << s.message;
  // y1 >= -1 and y1^2 <= y0 with y0 >= 2: optimum y0 = 2, y1 = -1 (since 1 <= 2).
  EXPECT_NEAR(s.y(0), 2.0, 1e-6);
  EXPECT_NEAR(s.y(1), -1.0, 1e-6);
  EXPECT_NEAR(s.objective, 1.0, 1e-6);
  for (double e : s.block_min_eig) EXPECT_GT(e, -1e-7);
}

TEST(Sdp, InfeasibleIsReported) {
  // y >= 0 and -1 - y >= 0.
  SdpProblem p(1);
  const int b = p.AddMatrixBlock(2);
  MatrixXd F0(2, 2), F1(2, 2);
  F0 << 0, 0, 0, -1;
  F1 << 1, 0, 0, -1;
  p.SetConstant(b, F0);
  p.SetCoefficient(b, 0, F1);
  p.SetObjective(Eigen::VectorXd::Ones(1));
  const SdpSolution s = p.Solve();
  EXPECT_EQ(s.status, SdpStatus::kInfeasible) << s.message;
  EXPECT_FALSE(s.ok());
}

TEST(Sdp, UnboundedIsReported) {
  // min y s.t. -y >= 0 (LP).
  SdpProblem p(1);
  const int b = p.AddLinearBlock(1);
  p.SetCoefficient(b, 0, -MatrixXd::Ones(1, 1));
  p.SetObjective(Eigen::VectorXd::Ones(1));
  const SdpSolution s = p.Solve();
  EXPECT_EQ(s.status, SdpStatus::kUnbounded) << s.message;
}

TEST(Sdp, RejectsIllPosed) {
  SdpProblem p(2);
  const int b = p.AddMatrixBlock(1);
  p.SetCoefficient(b, 0, MatrixXd::Ones(1, 1));
  EXPECT_THROW(p.Solve(), DesignError);  // variable 1 appears nowhere
  MatrixXd asym(2, 2);
  asym << 0, 1, 0, 0;
  const int b2 = p.AddMatrixBlock(2);
  EXPECT_THROW(p.SetConstant(b2, asym), DesignError);
  EXPECT_THROW(p.SetCoefficient(b, 5, MatrixXd::Ones(1, 1)), DesignError);
  EXPECT_THROW(p.SetConstant(b, MatrixXd::Ones(2, 2)), DesignError);
}

TEST(Sdp, SilentAndIndependentOfParamFileInCwd) {
  // A param.csdp asking for a loud, 1-iteration solve must have no effect.
  const auto dir = std::filesystem::temp_directory_path() / "sf_sdp_cwd_test";
  std::filesystem::create_directories(dir);
  const auto old = std::filesystem::current_path();
  std::filesystem::current_path(dir);
  { std::ofstream(dir / "param.csdp") << "printlevel=3\nmaxiter=1\n"; }
  SdpProblem p(1);
  const int b = p.AddMatrixBlock(2);
  MatrixXd F0(2, 2), F1(2, 2);
  F0 << 0, 1, 1, 0;
  F1 << 1, 0, 0, 1;
  p.SetConstant(b, F0);
  p.SetCoefficient(b, 0, F1);
  p.SetObjective(Eigen::VectorXd::Ones(1));
  ::testing::internal::CaptureStdout();
  const SdpSolution s = p.Solve();
  const std::string out = ::testing::internal::GetCapturedStdout();
  std::filesystem::current_path(old);
  std::filesystem::remove_all(dir);
  EXPECT_EQ(out, "");
  EXPECT_EQ(s.status, SdpStatus::kOptimal);
  EXPECT_NEAR(s.y(0), 1.0, 1e-6);
}

TEST(Sdp, MaxTraceRiccatiLmiEqualsAre) {
  // max tr P s.t. [[A'P + PA + Q, PB], [B'P, R]] >= 0 gives the stabilising CARE solution (Lemma 2.1).
  MatrixXd A(2, 2), B(2, 1);
  A << 0, 1, -1, 0.3;
  B << 0, 1;
  const MatrixXd Q = MatrixXd::Identity(2, 2), R = MatrixXd::Identity(1, 1);
  SymmetricBasis basis(2);
  SdpProblem p(basis.size());
  AddAffineMatrixBlock(p, basis, 0, [&](const MatrixXd& P) {
    MatrixXd M(3, 3);
    M << A.transpose() * P + P * A + Q, P * B, B.transpose() * P, R;
    return M;
  });
  p.SetObjective(basis.TraceObjective());
  const SdpSolution s = p.Solve();
  ASSERT_TRUE(s.ok()) << s.message;
  const MatrixXd P = basis.Assemble(s.y);
  // The feasible set of the Riccati inequality has the stabilising solution as its maximum.
  const MatrixXd Pare = SolveCare(A, B, Q, R).P;
  EXPECT_LT((P - Pare).norm() / Pare.norm(), 1e-6);
  EXPECT_GT(s.block_min_eig[0], -1e-7);
}

}  // namespace
}  // namespace fdir::supervisor_free
