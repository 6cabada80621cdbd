#include "supervisor_free/healthy_design.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <thread>

#include "case_study.h"
#include "supervisor_free/design_error.h"

namespace fdir::supervisor_free {
namespace {

using Eigen::MatrixXd;

std::vector<double> Real(const std::vector<std::complex<double>>& v) {
  std::vector<double> r;
  for (auto x : v) r.push_back(x.real());
  return r;
}

double MinEig(const MatrixXd& X) { return Eigen::SelfAdjointEigenSolver<MatrixXd>(X).eigenvalues().minCoeff(); }

const MatrixXd kI4 = MatrixXd::Identity(4, 4);
const MatrixXd kI2 = MatrixXd::Identity(2, 2);

TEST(HealthyDesign, CaseStudyReferenceCertificates) {
  // docs/design/ch3.md §10 (corrected A of §0): Q = R = I gives LF -0.0044, LL -0.0696; Q = 10 I gives LF -0.064.
  const MatrixXd A = testing::CaseA(), B = testing::CaseB();
  const HealthyDesign lf = DesignHealthy(A, B, kI4, kI2, testing::CaseGraphLF());
  EXPECT_EQ(lf.method, HealthyMethod::kTheorem31) << lf.note;
  EXPECT_NEAR(lf.certificate.margin, -0.0044, 5e-5);
  EXPECT_TRUE(lf.certificate.certified);
  const HealthyDesign ll = DesignHealthy(A, B, kI4, kI2, testing::CaseGraphLL());
  EXPECT_EQ(ll.method, HealthyMethod::kTheorem31) << ll.note;
  EXPECT_NEAR(ll.certificate.margin, -0.0696, 5e-4);
  const HealthyDesign lf10 = DesignHealthy(A, B, 10 * kI4, kI2, testing::CaseGraphLF());
  EXPECT_NEAR(lf10.certificate.margin, -0.064, 5e-4);
}

TEST(HealthyDesign, PropertiesOfTheSdpSolution) {
  const MatrixXd A = testing::CaseA(), B = testing::CaseB();
  for (const Graph& g : {testing::CaseGraphLF(), testing::CaseGraphLL()}) {
    const HealthyDesign d = DesignHealthy(A, B, kI4, kI2, g);
    ASSERT_EQ(d.sdp.status, SdpStatus::kOptimal) << d.sdp.message;
    EXPECT_EQ((d.P - d.P.transpose()).norm(), 0.0);
    EXPECT_GT(MinEig(d.P), 0.0);
    for (double e : d.sdp.block_min_eig) EXPECT_GT(e, -1e-7);  // LMI residuals non-negative
    // The LMI blocks evaluated independently from the returned P.
    for (auto l : d.lambdas) {
      MatrixXd M(6, 6);
      M << (d.P * A + A.transpose() * d.P) / l.real() + kI4, d.P * B, B.transpose() * d.P, kI2;
      EXPECT_GT(MinEig(M), -1e-7);
    }
    EXPECT_LT((d.K + B.transpose() * d.P).norm(), 1e-12);
  }
}

TEST(HealthyDesign, ReducedEqualsKronecker) {
  const MatrixXd A = testing::CaseA(), B = testing::CaseB();
  const SymmetricBasis basis(4);
  for (const Graph& g : {testing::CaseGraphLF(), testing::CaseGraphLL()}) {
    const bool lf = g.leader.has_value();
    const MatrixXd L = lf ? FollowerLaplacianOf(g).L22 : LaplacianOf(g);
    const SdpSolution red = SolveTheorem31Reduced(A, B, kI4, kI2, Real(ConsensusEigenvalues(g)));
    const SdpSolution kro = SolveTheorem31Kronecker(A, B, kI4, kI2, L, lf);
    ASSERT_TRUE(red.ok() && kro.ok()) << red.message << " / " << kro.message;
    const MatrixXd Pr = basis.Assemble(red.y), Pk = basis.Assemble(kro.y);
    EXPECT_LT((Pr - Pk).norm() / Pr.norm(), 1e-6) << (lf ? "LF" : "LL");
  }
}

TEST(HealthyDesign, FallbackWhenTheorem31IsUnstable) {
  // The printed (uncorrected) A with a22 = +0.35 and Q = R = I: docs/design/ch3.md, FLAW-1 reports an unstable
  // Theorem 3.1 loop (+0.16 LF). The design must fall back and say so.
  MatrixXd A = testing::CaseA();
  A(1, 1) = 0.35;
  const HealthyDesign d = DesignHealthy(A, testing::CaseB(), kI4, kI2, testing::CaseGraphLF());
  EXPECT_FALSE(d.theorem31_certificate.certified);
  EXPECT_GT(d.theorem31_certificate.margin, 0.0);
  EXPECT_EQ(d.method, HealthyMethod::kAreConsensusFallback);
  EXPECT_TRUE(d.certificate.certified);
  EXPECT_NE(d.note.find("FLAW-1"), std::string::npos) << d.note;
  HealthyOptions strict;
  strict.allow_fallback = false;
  EXPECT_THROW(DesignHealthy(A, testing::CaseB(), kI4, kI2, testing::CaseGraphLF(), strict), DesignError);
}

TEST(HealthyDesign, DirectedGraphUsesFallback) {
  Graph d;
  d.undirected = false;
  d.leader = 0;
  d.edges = {{0, 1}, {1, 2}, {2, 3}, {3, 1}};
  const HealthyDesign h = DesignHealthy(testing::CaseA(), testing::CaseB(), kI4, kI2, d);
  EXPECT_EQ(h.method, HealthyMethod::kAreConsensusFallback);
  EXPECT_TRUE(h.certificate.certified);
  EXPECT_NE(h.note.find("directed"), std::string::npos);
}

TEST(HealthyDesign, RejectsBadInput) {
  const MatrixXd A = testing::CaseA(), B = testing::CaseB();
  EXPECT_THROW(DesignHealthy(A, B, kI4, -kI2, testing::CaseGraphLF()), DesignError);
  EXPECT_THROW(DesignHealthy(A, B, MatrixXd::Identity(3, 3), kI2, testing::CaseGraphLF()), DesignError);
  Graph g;
  g.leader = 0;
  g.edges = {{0, 1}, {2, 3}};
  EXPECT_THROW(DesignHealthy(A, B, kI4, kI2, g), DesignError);  // no spanning tree
}

}  // namespace
}  // namespace fdir::supervisor_free

namespace fdir::supervisor_free {
namespace {

TEST(HealthyDesign, ConcurrentSolvesAgreeWithSerial) {
  // CSDP 6.2 is not reentrant (static work pointer in op_o); SdpProblem::Solve serialises it, so
  // concurrent designs are safe and give identical results.
  const Eigen::MatrixXd A = testing::CaseA(), B = testing::CaseB();
  const Eigen::MatrixXd I4 = Eigen::MatrixXd::Identity(4, 4), I2 = Eigen::MatrixXd::Identity(2, 2);
  const Eigen::MatrixXd ref = DesignHealthy(A, B, I4, I2, testing::CaseGraphLF()).P;
  std::vector<double> diff(2, 0.0);
  auto work = [&](int k) {
    for (int r = 0; r < 20; ++r)
      diff[static_cast<size_t>(k)] = std::max(
          diff[static_cast<size_t>(k)], (DesignHealthy(A, B, I4, I2, testing::CaseGraphLF()).P - ref).norm());
  };
  std::thread t0(work, 0), t1(work, 1);
  t0.join();
  t1.join();
  EXPECT_EQ(diff[0], 0.0);
  EXPECT_EQ(diff[1], 0.0);
}

}  // namespace
}  // namespace fdir::supervisor_free
