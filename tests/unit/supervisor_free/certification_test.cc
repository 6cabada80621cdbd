#include "supervisor_free/certification.h"

#include <gtest/gtest.h>

#include "case_study.h"
#include "supervisor_free/consensus_gain.h"
#include "supervisor_free/design_error.h"

namespace fdir::supervisor_free {
namespace {

using Eigen::MatrixXd;

AreConsensusDesign CaseDesign(const Graph& g) {
  return DesignAreConsensusGain(testing::CaseA(), testing::CaseB(), MatrixXd::Identity(4, 4),
                                MatrixXd::Identity(2, 2), ConsensusEigenvalues(g));
}

TEST(Certification, IdenticalGainEqualsKroneckerForm) {
  for (const Graph& g : {testing::CaseGraphLF(), testing::CaseGraphLL()}) {
    const bool lf = g.leader.has_value();
    const AreConsensusDesign d = CaseDesign(g);
    const MatrixXd L = lf ? FollowerLaplacianOf(g).L22 : LaplacianOf(g);
    std::vector<AgentLoop> loops(6, AgentLoop{testing::CaseB(), d.K});
    const Certificate team = CertifyTeam(testing::CaseA(), L, loops, lf);
    const Certificate modes = CertifyIdenticalGain(testing::CaseA(), testing::CaseB(), d.K, d.lambdas);
    EXPECT_NEAR(team.margin, modes.margin, 1e-9);
    EXPECT_TRUE(team.certified);
    EXPECT_EQ(team.dimension, lf ? 24 : 20);
  }
}

TEST(Certification, LeaderlessExcludesConsensusMode) {
  // A has an eigenvalue at 0; without the restriction to range(L (x) I) it would show up.
  const Graph g = testing::CaseGraphLL();
  const AreConsensusDesign d = CaseDesign(g);
  std::vector<AgentLoop> loops(6, AgentLoop{testing::CaseB(), d.K});
  const MatrixXd M = TeamClosedLoopMatrix(testing::CaseA(), LaplacianOf(g), loops);
  EXPECT_GT(Eigen::EigenSolver<MatrixXd>(M).eigenvalues().real().maxCoeff(), -1e-9);
  EXPECT_TRUE(CertifyTeam(testing::CaseA(), LaplacianOf(g), loops, false).certified);
}

TEST(Certification, ZeroGainIsNotCertified) {
  const MatrixXd K = MatrixXd::Zero(2, 4);
  const Certificate c = CertifyIdenticalGain(testing::CaseA(), testing::CaseB(), K, {{1.0, 0.0}});
  EXPECT_FALSE(c.certified);
  EXPECT_NEAR(c.margin, 0.0, 1e-12);  // eig(A) contains 0
}

TEST(Certification, DirectedComplexEigenvalues) {
  Graph d;
  d.undirected = false;
  d.leader = 0;
  d.edges = {{0, 1}, {1, 2}, {2, 3}, {3, 1}};
  const auto lam = ConsensusEigenvalues(d);
  const AreConsensusDesign des = DesignAreConsensusGain(
      testing::CaseA(), testing::CaseB(), MatrixXd::Identity(4, 4), MatrixXd::Identity(2, 2), lam);
  std::vector<AgentLoop> loops(3, AgentLoop{testing::CaseB(), des.K});
  const Certificate team = CertifyTeam(testing::CaseA(), FollowerLaplacianOf(d).L22, loops, true);
  EXPECT_NEAR(team.margin, des.certificate.margin, 1e-8);
  EXPECT_TRUE(team.certified);
}

TEST(Certification, LocalModelOfEachAgent) {
  for (const Graph& g : {testing::CaseGraphLF(), testing::CaseGraphLL()}) {
    const AreConsensusDesign d = CaseDesign(g);
    for (int id : FollowerIds(g)) {
      const LocalRows r = LocalRowsOf(g, id);
      const AgentLoop loop{testing::CaseB(), d.K};
      const std::vector<AgentLoop> nb(r.neighbours.size(), loop);
      const Certificate c = CertifyLocal(testing::CaseA(), r, loop, nb);
      EXPECT_TRUE(c.certified) << "agent " << id << " margin " << c.margin;
      EXPECT_EQ(c.dimension, 4 * static_cast<Eigen::Index>(r.neighbours.size() + 1));
    }
  }
}

TEST(Certification, LocalLaplacianIsPrincipalSubmatrix) {
  const Graph g = testing::CaseGraphLF();
  const LocalRows r = LocalRowsOf(g, 1);  // S = {1, 3, 4, 6}
  const MatrixXd L22 = FollowerLaplacianOf(g).L22;
  const MatrixXd Ls = LocalLaplacian(r);
  const int idx[] = {0, 2, 3, 5};
  for (int a = 0; a < 4; ++a)
    for (int b = 0; b < 4; ++b) EXPECT_EQ(Ls(a, b), L22(idx[a], idx[b]));
}

TEST(Certification, RejectsMismatch) {
  const LocalRows r = LocalRowsOf(testing::CaseGraphLF(), 1);
  const AgentLoop loop{testing::CaseB(), MatrixXd::Zero(2, 4)};
  EXPECT_THROW(CertifyLocal(testing::CaseA(), r, loop, {loop}), DesignError);
  EXPECT_THROW(CertifyTeam(testing::CaseA(), MatrixXd::Identity(2, 2), {loop}, true), DesignError);
  const AgentLoop bad{testing::CaseB(), MatrixXd::Zero(3, 4)};
  EXPECT_THROW(CertifyTeam(testing::CaseA(), MatrixXd::Identity(1, 1), {bad}, true), DesignError);
}

}  // namespace
}  // namespace fdir::supervisor_free
