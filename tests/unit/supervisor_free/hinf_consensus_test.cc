// Chapter 4 healthy design H1-H8 (supervisor_free/hinf_consensus.h) on the section-4.3 case study.
#include "supervisor_free/hinf_consensus.h"

#include <gtest/gtest.h>

#include "case_study_ch4.h"
#include "supervisor_free/local_redesign.h"

namespace fdir::supervisor_free {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;
using testing::Ch4Graph;
using testing::SentrySpeedHeading;

constexpr double kU0Bound = 93.0;  // u0M (H6) of the reference mission, see docs/design/ch4.md §7

HinfHealthyOptions Options() {
  HinfHealthyOptions o;
  o.u0_bound = kU0Bound;
  return o;
}

const HinfHealthyDesign& Design() {
  static const HinfHealthyDesign d = DesignHinfHealthy(SentrySpeedHeading(), Ch4Graph(), Options());
  return d;
}

TEST(HinfHealthy, H1LaplacianOfTheChosenTopology) {
  const auto& d = Design();
  ASSERT_TRUE(d.ok()) << d.reason;
  MatrixXd L22(5, 5);
  L22 << 1, 0, 0, 0, 0, -1, 2, 0, 0, 0, -1, 0, 2, -1, 0, 0, -1, -1, 2, 0, 0, 0, 0, -1, 1;
  EXPECT_NEAR((d.L22 - L22).norm(), 0.0, 0.0);
  EXPECT_NEAR((d.L21 - Eigen::VectorXd((VectorXd(5) << -1, -1, 0, 0, 0).finished())).norm(), 0.0, 0.0);
  EXPECT_EQ(d.d0_star, 2.0);
  EXPECT_NEAR(d.lambda_m, 0.225411, 1e-5);
}

TEST(HinfHealthy, H2H3CouplingGainsAndScaling) {
  const auto& d = Design();
  ASSERT_TRUE(d.ok()) << d.reason;
  EXPECT_EQ(d.c3, 1e6);
  EXPECT_EQ(d.c1, 5e5);
  EXPECT_EQ(d.c4_inv, 1.0);  // 1/(N lambda_m) = 0.887 < 1
  const MatrixXd C2 = d.c2.asDiagonal();
  const MatrixXd lhs = C2 * d.L22.transpose() + d.L22 * C2 - d.c3 * MatrixXd::Identity(5, 5);
  EXPECT_GT(Eigen::SelfAdjointEigenSolver<MatrixXd>(lhs).eigenvalues().minCoeff(), 0.0);
  EXPECT_GT(d.certificate.coupling_margin, 0.0);
  // c2i = y_i / x_i with y = L22^-1 1, x = L22^-T 1, up to the common scale.
  const VectorXd y = d.L22.lu().solve(VectorXd::Ones(5)), x = d.L22.transpose().lu().solve(VectorXd::Ones(5));
  const VectorXd ratio = d.c2.cwiseQuotient(y.cwiseQuotient(x));
  EXPECT_NEAR(ratio.maxCoeff() / ratio.minCoeff(), 1.0, 1e-12);
}

TEST(HinfHealthy, H2BySdpAlsoSatisfiesTheCouplingInequality) {
  HinfHealthyOptions o = Options();
  o.coupling = CouplingMethod::kSdp;
  const auto d = DesignHinfHealthy(SentrySpeedHeading(), Ch4Graph(), o);
  ASSERT_TRUE(d.ok()) << d.reason;
  EXPECT_GT(d.certificate.coupling_margin, 0.0);
  EXPECT_GT(d.c2.minCoeff(), 0.0);
}

TEST(HinfHealthy, H4GammaMinimumIsTheFeasibilityBoundary) {
  const auto& d = Design();
  const HinfModel m = SentrySpeedHeading();
  ASSERT_TRUE(d.ok()) << d.reason;
  const double gmin = d.gamma_search.gamma_min;
  EXPECT_GT(gmin, 0.0);
  EXPECT_NEAR(d.gamma, 1.5 * gmin, 1e-12);
  EXPECT_EQ(SolveHinfRiccati(m, d.c3, d.c4_inv, d.d0_star, 0.05, gmin).status, HinfStatus::kOk);
  EXPECT_NE(SolveHinfRiccati(m, d.c3, d.c4_inv, d.d0_star, 0.05, 0.98 * gmin).status, HinfStatus::kOk);
  // P from the ARE: (4.24) holds with residual exactly -eps_Q I.
  EXPECT_NEAR(d.certificate.riccati_inequality_max_eig, -0.05, 1e-6);
  const double w = 2.0 * d.c4_inv / (d.gamma * d.gamma);
  const MatrixXd lhs = m.A.transpose() * d.P + d.P * m.A - d.c3 * d.P * m.B * m.B.transpose() * d.P +
                       w * d.P * m.Bw * m.Bw.transpose() * d.P + d.d0_star * MatrixXd::Identity(4, 4);
  EXPECT_NEAR((lhs + 0.05 * MatrixXd::Identity(4, 4)).norm(), 0.0, 1e-8);
  EXPECT_GT(d.certificate.P_min_eig, 0.0);
}

TEST(HinfHealthy, H5H7GainsAndSignTermAmplitudes) {
  const auto& d = Design();
  const HinfModel m = SentrySpeedHeading();
  ASSERT_TRUE(d.ok()) << d.reason;
  EXPECT_NEAR((d.K + m.B.transpose() * d.P).norm(), 0.0, 1e-15);
  EXPECT_NEAR((d.K1 - d.c1 * d.K).norm(), 0.0, 1e-9);
  // c0 = L22^-1 (d0* u0M + delta0) 1 = (2 u0M + 0.05) [1 1 2 2 3]; the note's "c_i0 ~ 190-560".
  VectorXd expected(5);
  expected << 1, 1, 2, 2, 3;
  expected *= 2 * kU0Bound + 0.05;
  EXPECT_NEAR((d.c0 - expected).norm(), 0.0, 1e-9);
  EXPECT_NEAR(d.certificate.l22_margin, 0.05, 1e-9);
}

TEST(HinfHealthy, H8CertificateAndTheUnreconfiguredLoops) {
  const auto& d = Design();
  const HinfModel m = SentrySpeedHeading();
  ASSERT_TRUE(d.ok()) << d.reason;
  EXPECT_TRUE(d.certificate.certified);
  EXPECT_LT(d.certificate.xi_loop_max_real, -0.1);
  EXPECT_TRUE(d.certificate.auxiliary_loop.certified);
  EXPECT_EQ(d.certificate.auxiliary_loop.dimension, 20);
  // The healthy law through the faulty actuators (scenario 1): unstable at c3* = 1e6, the reason
  // scenario 1 diverges (design note: +0.045 agent 1, +0.111 agent 2).
  EXPECT_NEAR(HealthyLawUnderFaultMaxReal(m.A, m.B, d.K1, testing::Agent1Faults()), 0.045, 2e-3);
  EXPECT_NEAR(HealthyLawUnderFaultMaxReal(m.A, m.B, d.K1, testing::Agent2Faults()), 0.111, 2e-3);
  // With c3* = 1e7 both are stable.
  HinfHealthyOptions o = Options();
  o.c3_target = 1e7;
  const auto d7 = DesignHinfHealthy(m, Ch4Graph(), o);
  ASSERT_TRUE(d7.ok()) << d7.reason;
  EXPECT_LT(HealthyLawUnderFaultMaxReal(m.A, m.B, d7.K1, testing::Agent1Faults()), 0.0);
  EXPECT_LT(HealthyLawUnderFaultMaxReal(m.A, m.B, d7.K1, testing::Agent2Faults()), 0.0);
}

TEST(HinfHealthy, BoundaryLayerReplacesTheSign) {
  const auto& d = Design();
  ASSERT_TRUE(d.ok()) << d.reason;
  const HinfAgentGains g = d.AgentGains(2);
  EXPECT_EQ(g.c0, d.c0(2));
  EXPECT_GT(g.layer_width, 0.0);
  const VectorXd s = (VectorXd(3) << 3.0, -0.25, 0.0).finished();
  EXPECT_EQ(BoundaryLayerSign(s, 1.0), (VectorXd(3) << 1.0, -0.25, 0.0).finished());
  EXPECT_EQ(BoundaryLayerSign(s, 0.0), (VectorXd(3) << 1.0, -1.0, 0.0).finished());
  // Far outside the layer u^a = c2 K e + c0 sgn(K e); at e = 0 it is 0.
  const VectorXd e = (VectorXd(4) << 0.5, 0.1, -0.2, 0.3).finished();
  const VectorXd sK = g.K * e;
  ASSERT_GT(sK.cwiseAbs().minCoeff(), g.layer_width);
  EXPECT_NEAR((AuxiliaryInput(g, e) - (g.c2 * sK + g.c0 * BoundaryLayerSign(sK, 0.0))).norm(), 0.0, 1e-6);
  EXPECT_EQ(AuxiliaryInput(g, VectorXd::Zero(4)).norm(), 0.0);
  const VectorXd x0 = VectorXd::Ones(4), xa = 2 * VectorXd::Ones(4);
  EXPECT_EQ(AuxiliaryConsensusError(xa, {x0, 3 * VectorXd::Ones(4)}, &x0), VectorXd::Ones(4));
}

TEST(HinfHealthy, SampledDataLimitOfTheLayer) {
  const auto& d = Design();
  const HinfModel m = SentrySpeedHeading();
  ASSERT_TRUE(d.ok()) << d.reason;
  EXPECT_TRUE(CheckSampledData(m, d, 0.01).ok());
  const auto at50 = CheckSampledData(m, d, 0.05);
  EXPECT_FALSE(at50.ok());
  EXPECT_GT(at50.layer_radius, 1.0);
  const double hmax = MaxControlPeriod(m, d);
  EXPECT_GT(hmax, 0.01);
  EXPECT_LT(hmax, 0.02);  // the design note measured "works only for h below about 0.017 s"
  EXPECT_TRUE(CheckSampledData(m, d, 0.99 * hmax).ok());
  EXPECT_FALSE(CheckSampledData(m, d, 1.01 * hmax).ok());
}

TEST(HinfHealthy, LeaderLawMakesTheReferenceAnEquilibrium) {
  const auto& d = Design();
  const HinfModel m = SentrySpeedHeading();
  const LeaderLaw law = MakeLeaderLaw(m, d.K1);
  EXPECT_LT(law.regulator_residual, 1e-12);
  // F0 = c_ff 1 - K0 e1 with c_ff = 0.0401 / (4 * 0.44e-3) (design note §7).
  const VectorXd F0 = VectorXd::Constant(4, 0.0401 / (4 * 0.44e-3)) - d.K1.col(0);
  EXPECT_NEAR((law.F0 - F0).norm() / F0.norm(), 0.0, 1e-9);
  const std::vector<double> t = {0, 10, 40, 50, 70, 80, 100};
  std::vector<VectorXd> y;
  for (double v : {0.0, 1.0, 1.0, 1.5, 1.5, 1.0, 1.0}) y.push_back(VectorXd::Constant(1, v));
  const double bound = LeaderInputBound(m, law, VectorXd::Zero(4), t, y, 0.01, 100.0, 1.0);
  EXPECT_GT(bound, 1.5 * 0.0401 / (4 * 0.44e-3));  // at least the cruise thrust at 1.5 m/s
}

TEST(HinfHealthy, BadInputGivesAStatusWithTheReason) {
  const HinfModel m = SentrySpeedHeading();
  Graph no_tree = Ch4Graph();
  no_tree.vehicles = {1, 2, 3, 4, 5};
  no_tree.edges.erase(no_tree.edges.begin() + 7);  // 4 -> 5: follower 5 hears no one
  auto d = DesignHinfHealthy(m, no_tree, Options());
  EXPECT_EQ(d.status, HinfStatus::kNoSpanningTree);
  EXPECT_NE(d.reason.find("spanning tree"), std::string::npos) << d.reason;

  HinfModel matched = m;
  matched.Bw = m.B.col(0) + 2.0 * m.B.col(1);
  d = DesignHinfHealthy(matched, Ch4Graph(), Options());
  EXPECT_EQ(d.status, HinfStatus::kMatchedDisturbance);
  EXPECT_NE(d.reason.find("Im B"), std::string::npos) << d.reason;

  HinfHealthyOptions o = Options();
  o.gamma = 0.5 * Design().gamma_search.gamma_min;
  d = DesignHinfHealthy(m, Ch4Graph(), o);
  EXPECT_EQ(d.status, HinfStatus::kGammaBelowMinimum);
  EXPECT_NE(d.reason.find("gamma_min"), std::string::npos) << d.reason;
  o.gamma = 2.0 * Design().gamma_search.gamma_min;
  d = DesignHinfHealthy(m, Ch4Graph(), o);
  EXPECT_TRUE(d.ok()) << d.reason;
  EXPECT_EQ(d.gamma, o.gamma);

  o = Options();
  o.u0_bound = 0.0;
  d = DesignHinfHealthy(m, Ch4Graph(), o);
  EXPECT_EQ(d.status, HinfStatus::kInvalidInput);
  EXPECT_NE(d.reason.find("u0_bound"), std::string::npos) << d.reason;

  HinfModel no_w = m;
  no_w.Bw.resize(4, 0);
  EXPECT_EQ(DesignHinfHealthy(no_w, Ch4Graph(), Options()).status, HinfStatus::kInvalidInput);
  Graph leaderless = Ch4Graph();
  leaderless.leader.reset();
  EXPECT_EQ(DesignHinfHealthy(m, leaderless, Options()).status, HinfStatus::kInvalidInput);
}

}  // namespace
}  // namespace fdir::supervisor_free
