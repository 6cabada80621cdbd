#include "supervisor_free/consensus_gain.h"

#include <gtest/gtest.h>

#include "case_study.h"
#include "supervisor_free/design_error.h"

namespace fdir::supervisor_free {
namespace {

using Eigen::MatrixXd;

double MaxRe(const MatrixXd& X) { return Eigen::EigenSolver<MatrixXd>(X).eigenvalues().real().maxCoeff(); }

TEST(AreConsensusGain, HurwitzForEveryEigenvalueOfL22) {
  const MatrixXd A = testing::CaseA(), B = testing::CaseB();
  const auto lam = ConsensusEigenvalues(testing::CaseGraphLF());
  const AreConsensusDesign d =
      DesignAreConsensusGain(A, B, MatrixXd::Identity(4, 4), MatrixXd::Identity(2, 2), lam);
  EXPECT_NEAR(d.lambda_min, 0.274, 5e-4);
  EXPECT_NEAR(d.c, 1.0 / (2.0 * d.lambda_min), 1e-12);
  EXPECT_LT((d.K + d.c * B.transpose() * d.P).norm(), 1e-12);
  double worst = -1e300;
  for (auto l : lam) {
    const double m = MaxRe(A + l.real() * B * d.K);
    EXPECT_LT(m, 0.0) << "lambda " << l.real();
    worst = std::max(worst, m);
  }
  EXPECT_NEAR(d.certificate.margin, worst, 1e-12);
  EXPECT_TRUE(d.certificate.certified);
  // Larger margin factor: still stable.
  const AreConsensusDesign d2 =
      DesignAreConsensusGain(A, B, MatrixXd::Identity(4, 4), MatrixXd::Identity(2, 2), lam, 3.0);
  EXPECT_TRUE(d2.certificate.certified);
}

TEST(AreConsensusGain, LeaderlessNonZeroEigenvalues) {
  const auto lam = ConsensusEigenvalues(testing::CaseGraphLL());
  const AreConsensusDesign d = DesignAreConsensusGain(testing::CaseA(), testing::CaseB(),
                                                      MatrixXd::Identity(4, 4),
                                                      MatrixXd::Identity(2, 2), lam);
  EXPECT_TRUE(d.certificate.certified);
  EXPECT_NEAR(d.lambda_min, 0.882, 5e-4);
}

TEST(AreConsensusGain, RejectsBadInput) {
  const MatrixXd A = testing::CaseA(), B = testing::CaseB();
  const MatrixXd Q = MatrixXd::Identity(4, 4), R = MatrixXd::Identity(2, 2);
  EXPECT_THROW(DesignAreConsensusGain(A, B, Q, R, {}), DesignError);
  EXPECT_THROW(DesignAreConsensusGain(A, B, Q, R, {{0.0, 0.0}}), DesignError);
  EXPECT_THROW(DesignAreConsensusGain(A, B, Q, R, {{1.0, 0.0}}, 0.5), DesignError);
}

}  // namespace
}  // namespace fdir::supervisor_free
