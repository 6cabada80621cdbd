// Chapter 5 (docs/design/ch5.md): switching topology, H1, Q1, C1, R1 and the bounds on the §5 case study,
// against the validation numbers of docs/design/ch5.md §7.
#include <gtest/gtest.h>

#include <algorithm>
#include <complex>

#include "case_study_ch5.h"
#include "supervisor_free/convex_hull.h"
#include "supervisor_free/design_error.h"
#include "supervisor_free/local_redesign.h"
#include "supervisor_free/quadratic_switching.h"
#include "supervisor_free/switching.h"
#include "supervisor_free/switching_bounds.h"

namespace fdir::supervisor_free {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;
using testing::Ch5A;
using testing::Ch5B;
using testing::Ch5F;
using testing::Ch5Graphs;

class Ch5 : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    model_ = new AugmentedModel(BuildAugmentedModel(Ch5A(), Ch5B(), Ch5F()));
    topo_ = new SwitchingTopology(BuildSwitchingTopology(Ch5Graphs()));
    quad_ = new QuadraticSwitchingDesign(DesignQuadraticSwitching(*model_, *topo_, MatrixXd::Identity(4, 4)));
    x0_ = new VectorXd(InitialVirtualError(*topo_, 0, 1, testing::Ch5InitialStates(), VectorXd::Zero(4)));
  }
  static void TearDownTestSuite() {
    delete model_;
    delete topo_;
    delete quad_;
    delete x0_;
  }
  static AugmentedModel* model_;
  static SwitchingTopology* topo_;
  static QuadraticSwitchingDesign* quad_;
  static VectorXd* x0_;
};
AugmentedModel* Ch5::model_ = nullptr;
SwitchingTopology* Ch5::topo_ = nullptr;
QuadraticSwitchingDesign* Ch5::quad_ = nullptr;
VectorXd* Ch5::x0_ = nullptr;

TEST_F(Ch5, DirectedLaplacians) {
  ASSERT_EQ(topo_->num_graphs(), 3);
  EXPECT_EQ(topo_->follower_ids, (std::vector<int>{1, 2, 3, 4, 5, 6}));
  MatrixXd L1(6, 6), L2(6, 6), L3(6, 6);
  // G1: 0->1, 1->2, 2->3, 3->4, 4->5, 5->6, 6->1, 0->4
  L1 << 2, 0, 0, 0, 0, -1,
        -1, 1, 0, 0, 0, 0,
        0, -1, 1, 0, 0, 0,
        0, 0, -1, 2, 0, 0,
        0, 0, 0, -1, 1, 0,
        0, 0, 0, 0, -1, 1;
  // G2: 0->2, 2->1, 1->3, 2->3, 3->5, 5->4, 4->6, 6->5
  L2 << 1, -1, 0, 0, 0, 0,
        0, 1, 0, 0, 0, 0,
        -1, -1, 2, 0, 0, 0,
        0, 0, 0, 1, -1, 0,
        0, 0, -1, 0, 2, -1,
        0, 0, 0, -1, 0, 1;
  // G3: 0->1, 0->6, 1->2, 2->1, 6->5, 5->4, 4->3, 3->2
  L3 << 2, -1, 0, 0, 0, 0,
        -1, 2, -1, 0, 0, 0,
        0, 0, 1, -1, 0, 0,
        0, 0, 0, 1, -1, 0,
        0, 0, 0, 0, 1, -1,
        0, 0, 0, 0, 0, 1;
  EXPECT_EQ((topo_->L22[0] - L1).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ((topo_->L22[1] - L2).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ((topo_->L22[2] - L3).cwiseAbs().maxCoeff(), 0.0);
  VectorXd p1(6), p2(6), p3(6);
  p1 << -1, 0, 0, -1, 0, 0;
  p2 << 0, -1, 0, 0, 0, 0;
  p3 << -1, 0, 0, 0, 0, -1;
  EXPECT_EQ((topo_->L21[0] - p1).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ((topo_->L21[1] - p2).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ((topo_->L21[2] - p3).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_NEAR(topo_->lambda_M, 9.6069, 1e-4);
  EXPECT_NEAR(topo_->lambda_bar, 9.6069, 1e-4);
}

TEST(Ch5Topology, RejectsGraphWithoutSpanningTree) {
  std::vector<Graph> graphs = Ch5Graphs();
  // G2 without 3->5 and 6->5: 4, 5, 6 only receive from each other, never from the leader.
  graphs[1] = testing::DirectedGraph({{0, 2}, {2, 1}, {1, 3}, {2, 3}, {5, 4}, {4, 6}, {6, 5}});
  try {
    BuildSwitchingTopology(graphs);
    FAIL() << "expected DesignError";
  } catch (const DesignError& e) {
    const std::string w = e.what();
    EXPECT_NE(w.find("graph G2"), std::string::npos) << w;
    EXPECT_NE(w.find("vehicles 4, 5, 6"), std::string::npos) << w;
  }
  // A follower missing from one graph altogether is unreachable there too.
  graphs = Ch5Graphs();
  graphs[2] = testing::DirectedGraph({{0, 1}, {1, 2}, {2, 3}, {3, 4}, {4, 5}});
  EXPECT_THROW(BuildSwitchingTopology(graphs, {"a", "b", "c"}), DesignError);
}

TEST(Ch5Model, RejectsFullRankF) {
  try {
    BuildAugmentedModel(Ch5A(), Ch5B(), MatrixXd::Identity(4, 4));
    FAIL() << "expected DesignError";
  } catch (const DesignError& e) {
    EXPECT_NE(std::string(e.what()).find("rank [[A, B], [F, 0]] = 6 < n + p = 8"), std::string::npos) << e.what();
  }
  const AugmentedModel m = BuildAugmentedModel(Ch5A(), Ch5B(), Ch5F());
  EXPECT_EQ(m.na(), 5);
  EXPECT_EQ(IntegralRank(Ch5A(), Ch5B(), Ch5F()), 5);
}

TEST_F(Ch5, HealthyLocalGainH1) {
  const HealthyLocalGain h = DesignHealthyLocalGain(Ch5A(), Ch5B(), MatrixXd::Identity(4, 4), topo_->lambda_bar);
  std::vector<std::complex<double>> ev(h.closed_loop_eigenvalues.data(), h.closed_loop_eigenvalues.data() + 4);
  std::sort(ev.begin(), ev.end(), [](auto a, auto b) { return a.real() != b.real() ? a.real() < b.real() : a.imag() < b.imag(); });
  EXPECT_NEAR(ev[0].real(), -1.098, 2e-3);
  EXPECT_NEAR(ev[1].real(), -0.696, 2e-3);
  EXPECT_NEAR(ev[2].real(), -0.461, 2e-3);
  EXPECT_NEAR(std::abs(ev[2].imag()), 0.862, 2e-3);
  // Sym(P (A + B K)) = -lambda_bar Q.
  const MatrixXd S = h.P * (Ch5A() + Ch5B() * h.K);
  EXPECT_LT((S + S.transpose() + topo_->lambda_bar * MatrixXd::Identity(4, 4)).norm(), 1e-8);
}

TEST_F(Ch5, QuadraticDesignQ1MatchesValidation) {
  const double c_ref[6] = {4.723, 4.483, 7.952, 6.323, 6.228, 6.148};
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(quad_->c(i), c_ref[i], 2e-3) << "c_" << i + 1;
  Eigen::SelfAdjointEigenSolver<MatrixXd> es(quad_->Pa);
  const double p_ref[5] = {0.0993, 0.4267, 1.3771, 2.3625, 16.4018};
  for (int i = 0; i < 5; ++i) EXPECT_NEAR(es.eigenvalues()(i), p_ref[i], 2e-4);
  ASSERT_EQ(quad_->K2.size(), 6u);
  EXPECT_EQ(quad_->K2[0].rows(), 2);
  EXPECT_EQ(quad_->K2[0].cols(), 5);
  // Common quadratic Lyapunov function for every graph.
  ASSERT_TRUE(quad_->certificate.certified);
  for (double r : quad_->certificate.lyapunov_max_eig) EXPECT_LE(r, 1e-5);
  const double cl_ref[3] = {-0.0976, -0.0975, -0.0977};
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(quad_->certificate.closed_loop_max_real[k], cl_ref[k], 2e-4);
}

TEST_F(Ch5, QuadraticBoundMatchesValidation) {
  EXPECT_NEAR(QuadraticLyapunovValue(quad_->Pa, *x0_), 6237.4, 0.5);
  const QuadraticCostBound b = QuadraticSwitchingCostBound(*model_, *topo_, *quad_, *x0_, 0.028, 1000.0);
  EXPECT_NEAR(b.V, 6237.4, 0.5);
  EXPECT_GT(b.G, 0.0);
  EXPECT_GE(b.e_max, b.G);
  EXPECT_NEAR(b.J1, b.V + b.delta_bound, 1e-9 * b.J1);
  EXPECT_EQ(QuadraticSwitchingCostBound(*model_, *topo_, *quad_, *x0_, 0.0, 1000.0).delta_bound, 0.0);
}

TEST_F(Ch5, ConvexHullC1M1AndM2) {
  const double vq = QuadraticLyapunovValue(quad_->Pa, *x0_);
  for (int M : {1, 2}) {
    ConvexHullOptions opt;
    opt.M = M;
    opt.t_max = M == 1 ? 4 : 5;  // a few path-following steps suffice here; full runs: design_bench
    const ConvexHullDesign d = DesignConvexHull(*model_, *topo_, *quad_, *x0_, opt);
    EXPECT_LT(d.start_bmi_residual, 0.0);
    EXPECT_LE(d.bmi_residual, 0.0) << "M = " << M;
    EXPECT_TRUE(d.certificate.certified) << "M = " << M;
    for (double r : d.certificate.closed_loop_max_real) EXPECT_LT(r, 0.0);
    EXPECT_GT(d.accepted_steps, 0) << d.stop_reason;
    EXPECT_LT(d.bound, d.start_bound);
    EXPECT_LE(d.bound, 2.0 * vq) << "M = " << M << " (" << d.stop_reason << ")";
    EXPECT_LE(d.vc_x0, d.bound * (1 + 1e-9));
    EXPECT_EQ(static_cast<int>(d.P.size()), M);
    const HullCostBound hb = ConvexHullCostBound(*model_, *topo_, d, *x0_, 0.028, 1000.0);
    EXPECT_NEAR(hb.V, d.vc_x0, 1e-9 * hb.V);
    std::printf("C1 M=%d: bound %.1f (start %.1f, 2 V_q = %.1f), residual %.3g, %d SDPs, %.0f ms, %s\n", M, d.bound,
                d.start_bound, 2 * vq, d.bmi_residual, d.iterations, d.solve_ms, d.stop_reason.c_str());
  }
}

TEST(Ch5HullValue, MinimisesOverTheSimplex) {
  // P1 = diag(1, 4), P2 = diag(4, 1): x = (1, 1) -> theta = (1/2, 1/2), V = 2 / 2.5.
  MatrixXd P1 = Eigen::Vector2d(1, 4).asDiagonal(), P2 = Eigen::Vector2d(4, 1).asDiagonal();
  const HullValue v = ConvexHullValue({P1, P2}, Eigen::Vector2d(1, 1));
  EXPECT_NEAR(v.value, 0.8, 1e-8);
  EXPECT_NEAR(v.theta(0), 0.5, 1e-4);
  const HullValue v3 = ConvexHullValue({P1, P2, MatrixXd::Identity(2, 2)}, Eigen::Vector2d(1, 1));
  EXPECT_NEAR(v3.value, 0.8, 1e-8);
  EXPECT_THROW(ConvexHullValue({}, Eigen::Vector2d(1, 1)), DesignError);
}

TEST_F(Ch5, RedesignOutageOfActuator2) {
  const std::vector<ActuatorFault> outage = {{2, FaultType::kOutage, 1, 0, 0}};
  const LocalRedesign r = RedesignFaultyAgent(*model_, MatrixXd::Identity(4, 4), topo_->lambda_bar, outage);
  ASSERT_TRUE(r.certified()) << r.reason;
  EXPECT_EQ(r.working, std::vector<int>{0});
  ASSERT_EQ(r.G.rows(), 1);
  ASSERT_EQ(r.G.cols(), 2);
  EXPECT_NEAR(r.G(0, 0), 1.0, 1e-12);
  EXPECT_NEAR(r.G(0, 1), -0.0638, 1e-4);
  EXPECT_EQ(r.K.rows(), 1);
  EXPECT_EQ(r.K.cols(), 5);
  EXPECT_LT(r.nominal_max_real, 0.0);
  EXPECT_NEAR(r.nominal_max_real, -0.10, 0.01);
  EXPECT_LT(r.solve_us, 1000.0);
  // Without reconfiguration the healthy law is unstable on this fault.
  const HealthyLocalGain h = DesignHealthyLocalGain(Ch5A(), Ch5B(), MatrixXd::Identity(4, 4), topo_->lambda_bar);
  EXPECT_NEAR(HealthyLawUnderFaultMaxReal(Ch5A(), Ch5B(), h.K, outage), 0.239, 1e-3);
  // The applied command lives on the working column only.
  const VectorXd u = LocalRedesignCommand(r, VectorXd::Ones(5), Eigen::Vector2d(1, 2));
  EXPECT_EQ(u(1), 0.0);
  EXPECT_NEAR(u(0), r.K.sum() + r.G(0, 0) + 2 * r.G(0, 1), 1e-12);
}

TEST_F(Ch5, RedesignLoeWithUncertaintyCorners) {
  // Scenario B agent 2 / D agent 3: Gamma = (0.3, 0.5) / (0.4, 0.3), Gamma_hat = Gamma + 0.08, xi_M = 0.1.
  for (const auto& g : {std::pair{0.38, 0.58}, std::pair{0.48, 0.38}}) {
    const std::vector<ActuatorFault> loe = {{1, FaultType::kLoe, g.first, 0.1, 0}, {2, FaultType::kLoe, g.second, 0.1, 0}};
    const LocalRedesign r = RedesignFaultyAgent(*model_, MatrixXd::Identity(4, 4), topo_->lambda_bar, loe);
    ASSERT_TRUE(r.certified()) << r.reason;
    EXPECT_EQ(r.corners_checked, 4);
    EXPECT_LT(r.worst_max_real, 0.0);
    EXPECT_NEAR(r.Rf(0, 0), 0.5 / (g.first * (g.first - 0.1)), 1e-12);
    // Robustness: at the worst corner Gamma_hat - xi_M, Sym(P (A^a + B^ar Gamma K)) <= -lambda_bar Q^f.
    MatrixXd Bar = MatrixXd::Zero(5, 2);
    Bar.topRows(4) = Ch5B();
    const MatrixXd Acl = model_->Aa + Bar * Eigen::Vector2d(g.first - 0.1, g.second - 0.1).asDiagonal() * r.K;
    const MatrixXd S = r.P * Acl + Acl.transpose() * r.P;
    MatrixXd Qf = MatrixXd::Identity(5, 5);
    Qf(4, 4) = 0.01;
    EXPECT_LT((S + topo_->lambda_bar * Qf).selfadjointView<Eigen::Lower>().eigenvalues().maxCoeff(), 1e-8);
    // G = (B Gamma_hat)^+ B = Gamma_hat^-1 (B square here).
    EXPECT_NEAR(r.G(0, 0), 1.0 / g.first, 1e-9);
    EXPECT_NEAR(r.G(1, 0), 0.0, 1e-9);
  }
}

TEST_F(Ch5, RedesignStuckAndLostAll) {
  const std::vector<ActuatorFault> stuck = {{2, FaultType::kStuck, 1, 0, 0.95}};
  const LocalRedesign r = RedesignFaultyAgent(*model_, MatrixXd::Identity(4, 4), topo_->lambda_bar, stuck);
  ASSERT_TRUE(r.certified()) << r.reason;
  EXPECT_EQ(r.working, std::vector<int>{0});
  EXPECT_NEAR(r.G(0, 1), -0.0638, 1e-4);
  const std::vector<ActuatorFault> outage1 = {{1, FaultType::kOutage, 1, 0, 0}};
  const LocalRedesign r1 = RedesignFaultyAgent(*model_, MatrixXd::Identity(4, 4), topo_->lambda_bar, outage1);
  EXPECT_TRUE(r1.certified()) << r1.reason;
  const std::vector<ActuatorFault> all = {{1, FaultType::kOutage, 1, 0, 0}, {2, FaultType::kStuck, 1, 0, 1}};
  const LocalRedesign none = RedesignFaultyAgent(*model_, MatrixXd::Identity(4, 4), topo_->lambda_bar, all);
  EXPECT_FALSE(none.certified());
  EXPECT_NE(none.reason.find("every actuator is lost"), std::string::npos);
  // Invalid FDI data is an error, not an uncertified design.
  EXPECT_THROW(RedesignFaultyAgent(*model_, MatrixXd::Identity(4, 4), topo_->lambda_bar,
                                   {{1, FaultType::kLoe, 0.1, 0.1, 0}}),
               DesignError);
}

}  // namespace
}  // namespace fdir::supervisor_free
