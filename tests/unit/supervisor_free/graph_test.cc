#include "supervisor_free/graph.h"

#include <gtest/gtest.h>

#include "case_study.h"
#include "supervisor_free/design_error.h"

namespace fdir::supervisor_free {
namespace {

using testing::CaseGraphLF;
using testing::CaseGraphLL;

TEST(Graph, CaseStudyLaplacianBlocks) {
  const FollowerLaplacian fl = FollowerLaplacianOf(CaseGraphLF());
  ASSERT_EQ(fl.ids, (std::vector<int>{1, 2, 3, 4, 5, 6}));
  Eigen::MatrixXd L22(6, 6);
  L22 << 3, 0, -1, -1, 0, -1,
         0, 2, -1, 0, 0, -1,
         -1, -1, 5, -1, -1, 0,
         -1, 0, -1, 2, 0, 0,
         0, 0, -1, 0, 1, 0,
         -1, -1, 0, 0, 0, 3;
  EXPECT_EQ((fl.L22 - L22).cwiseAbs().maxCoeff(), 0.0);
  Eigen::VectorXd L21(6);
  L21 << 0, 0, -1, 0, 0, -1;
  EXPECT_EQ((fl.L21 - L21).cwiseAbs().maxCoeff(), 0.0);
  // Rows of [L21 L22] sum to zero, so k_i0 = 1 solves L22 K0 + L21 = 0.
  EXPECT_LT((fl.L22 * Eigen::VectorXd::Ones(6) + fl.L21).norm(), 1e-15);
  EXPECT_EQ((PinningVector(CaseGraphLF()) + L21).norm(), 0.0);
}

TEST(Graph, CaseStudyEigenvalues) {
  const auto lf = ConsensusEigenvalues(CaseGraphLF());
  const double ref_lf[] = {0.274, 1.0, 1.577, 2.929, 4.205, 6.014};
  ASSERT_EQ(lf.size(), 6u);
  for (int k = 0; k < 6; ++k) {
    EXPECT_NEAR(lf[k].real(), ref_lf[k], 5e-4);
    EXPECT_EQ(lf[k].imag(), 0.0);
  }
  const auto ll = ConsensusEigenvalues(CaseGraphLL());
  const double ref_ll[] = {0.882, 1.451, 2.534, 3.865, 5.269};
  ASSERT_EQ(ll.size(), 5u);
  for (int k = 0; k < 5; ++k) EXPECT_NEAR(ll[k].real(), ref_ll[k], 5e-4);
}

TEST(Graph, LeaderlessLaplacianRowsSumToZero) {
  const Eigen::MatrixXd L = LaplacianOf(CaseGraphLL());
  EXPECT_LT((L * Eigen::VectorXd::Ones(6)).norm(), 1e-15);
  EXPECT_EQ(L(2, 2), 4.0);  // d_3 = 4 without the leader
  EXPECT_THROW(LaplacianOf(CaseGraphLF()), DesignError);
  EXPECT_THROW(FollowerLaplacianOf(CaseGraphLL()), DesignError);
}

TEST(Graph, SpanningTreeAndConnectivity) {
  EXPECT_TRUE(HasSpanningTreeRootedAt(CaseGraphLF(), 0));
  EXPECT_TRUE(IsConnected(CaseGraphLL()));
  EXPECT_TRUE(HasSpanningTree(CaseGraphLL()));

  // Two components, only one pinned: rejected, and L22 is singular.
  Graph g;
  g.leader = 0;
  g.edges = {{0, 1}, {1, 2}, {3, 4}};
  EXPECT_FALSE(HasSpanningTreeRootedAt(g, 0));
  EXPECT_THROW(ConsensusEigenvalues(g), DesignError);
  EXPECT_FALSE(IsConnected(g));
  EXPECT_THROW(ConsensusEigenvalues(WithoutLeader(g)), DesignError);

  // Directed: 10 -> 20 -> 30 has a tree rooted at 10 only.
  Graph d;
  d.undirected = false;
  d.edges = {{10, 20}, {20, 30}};
  EXPECT_TRUE(HasSpanningTreeRootedAt(d, 10));
  EXPECT_FALSE(HasSpanningTreeRootedAt(d, 30));
  EXPECT_TRUE(HasSpanningTree(d));
  d.edges = {{10, 20}, {30, 20}};  // two roots: no spanning tree, still weakly connected
  EXPECT_FALSE(HasSpanningTree(d));
  EXPECT_TRUE(IsConnected(d));
  EXPECT_THROW(ConsensusEigenvalues(d), DesignError);
}

TEST(Graph, DirectedLaplacianOfInEdges) {
  Graph d;
  d.undirected = false;
  d.leader = 7;
  d.edges = {{7, 2}, {2, 5}, {5, 9}, {9, 2}};
  const FollowerLaplacian fl = FollowerLaplacianOf(d);
  ASSERT_EQ(fl.ids, (std::vector<int>{2, 5, 9}));
  Eigen::MatrixXd L22(3, 3);
  L22 << 2, 0, -1,
         -1, 1, 0,
         0, -1, 1;
  EXPECT_EQ((fl.L22 - L22).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ(InNeighbours(d, 2), (std::vector<int>{9}));  // leader is not a neighbour
  EXPECT_EQ(InNeighbours(d, 5), (std::vector<int>{2}));
  const auto lam = ConsensusEigenvalues(d);
  ASSERT_EQ(lam.size(), 3u);
  bool complex_pair = false;
  for (auto l : lam) {
    EXPECT_GT(l.real(), 0.0);
    complex_pair |= l.imag() != 0.0;
  }
  EXPECT_TRUE(complex_pair);
}

TEST(Graph, LocalRows) {
  const LocalRows r = LocalRowsOf(CaseGraphLF(), 3);
  EXPECT_EQ(r.neighbours, (std::vector<int>{1, 2, 4, 5}));
  EXPECT_EQ(r.columns, (std::vector<int>{0, 1, 2, 3, 4, 5, 6}));
  EXPECT_EQ(r.degree, 5.0);
  EXPECT_EQ(r.pinning, 1.0);
  ASSERT_EQ(r.rows.rows(), 5);
  ASSERT_EQ(r.rows.cols(), 7);
  Eigen::RowVectorXd l3(7), l5(7);
  l3 << -1, -1, -1, 5, -1, -1, 0;
  l5 << 0, 0, 0, -1, 0, 1, 0;
  EXPECT_EQ((r.rows.row(0) - l3).norm(), 0.0);
  EXPECT_EQ((r.rows.row(4) - l5).norm(), 0.0);
  const LocalRows ll = LocalRowsOf(CaseGraphLL(), 5);
  EXPECT_EQ(ll.neighbours, (std::vector<int>{3}));
  EXPECT_EQ(ll.degree, 1.0);
  EXPECT_EQ(ll.pinning, 0.0);
  EXPECT_EQ(ll.rows.cols(), 6);
  EXPECT_THROW(LocalRowsOf(CaseGraphLF(), 0), DesignError);  // the leader has no row
}

TEST(Graph, RejectsInvalidInput) {
  Graph g;
  g.edges = {{1, 1}};
  EXPECT_THROW(FollowerIds(g), DesignError);
  g.edges = {{-1, 2}};
  EXPECT_THROW(FollowerIds(g), DesignError);
  g.edges = {{1, 2}};
  g.leader = 1;
  g.vehicles = {1};
  EXPECT_THROW(FollowerIds(g), DesignError);
  g.vehicles = {5};  // isolated follower: listed, not pinned
  EXPECT_EQ(FollowerIds(g), (std::vector<int>{2, 5}));
  EXPECT_FALSE(HasSpanningTreeRootedAt(g, 1));
}

TEST(Graph, WithoutLostVehicles) {
  // Follower 5 hears only 3: losing 3 leaves 5 cut off; losing 5 leaves a spanning tree.
  const Graph without5 = WithoutVehicles(CaseGraphLF(), {5});
  EXPECT_EQ(FollowerIds(without5), (std::vector<int>{1, 2, 3, 4, 6}));
  EXPECT_TRUE(HasSpanningTreeRootedAt(without5, 0));
  EXPECT_EQ(LocalRowsOf(without5, 3).degree, 4.0);  // 0, 1, 2, 4 (was 5 with vehicle 5)
  const Graph without3 = WithoutVehicles(CaseGraphLF(), {3});
  EXPECT_EQ(without3.edges.size(), 4u);  // 1-4, 1-6, 2-6, 0-6
  EXPECT_EQ(FollowerIds(without3), (std::vector<int>{1, 2, 4, 5, 6}));
  EXPECT_FALSE(HasSpanningTreeRootedAt(without3, 0));
  // A lost leader roots nothing; leaderless, the rest may still agree among themselves.
  const Graph no_leader = WithoutVehicles(CaseGraphLF(), {0});
  EXPECT_FALSE(HasSpanningTreeRootedAt(no_leader, 0));
  EXPECT_TRUE(HasSpanningTree(WithoutLeader(no_leader)));
  EXPECT_EQ(WithoutVehicles(CaseGraphLF(), {42}).edges.size(), CaseGraphLF().edges.size());
}

}  // namespace
}  // namespace fdir::supervisor_free
