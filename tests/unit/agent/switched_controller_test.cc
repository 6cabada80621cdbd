// The chapter-5 on-board law (SwitchedController), closed in process over exact-ZOH plants:
// the docs/design/ch5.md §5 case study (six followers, G1 -> G3 -> G2 -> G3 switching every 100 s), healthy
// and Scenario B (faults at 400 s, reconfiguration at 410 s), with the off-line gains from
// supervisor_free (Q1: K_2i, H1: K_1^h) and the on-board R1 redesign.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>
#include <stdexcept>
#include <vector>

#include "fdir/agent/switched_controller.h"
#include "fdir/sim_plant/discretization.h"
#include "supervisor_free/graph.h"
#include "supervisor_free/quadratic_switching.h"
#include "supervisor_free/riccati.h"

namespace fdir::agent {
namespace {

namespace sf = fdir::supervisor_free;
using Eigen::MatrixXd;
using Eigen::VectorXd;

constexpr double kDt = 0.05;
constexpr int kStepsPerGraph = 2000;  // 100 s dwell
constexpr int kFollowers = 6;

// docs/design/ch5.md §5.1 / §5.3.
struct CaseStudy {
  MatrixXd A, B, F, Q, K0;
  std::vector<sf::Graph> graphs;  // G1, G2, G3
  sf::SwitchingTopology topology;
  sf::AugmentedModel model;
  sf::QuadraticSwitchingDesign q1;
  sf::HealthyLocalGain h1;
  fdir::sim_plant::DiscreteModel plant;  // exact ZOH of (A, B)
};

sf::Graph Directed(std::vector<sf::Edge> edges) {
  sf::Graph g;
  g.edges = std::move(edges);
  g.undirected = false;
  g.leader = 0;
  return g;
}

CaseStudy MakeCaseStudy() {
  CaseStudy s;
  s.A.resize(4, 4);
  s.A << -0.61, 0.68, 0, 0.001, 0.27, -0.43, 0, -0.01, 1.00, 0, 0, 1.00, 0, 1.00, 0, 0;
  s.B.resize(4, 2);
  s.B << 0.205, 0.17, -0.18, 0.22, 0, 0, 0, 0;
  s.F = MatrixXd::Zero(1, 4);
  s.F(0, 2) = 1.0;
  s.Q = MatrixXd::Identity(4, 4);
  s.graphs = {Directed({{0, 1}, {1, 2}, {2, 3}, {3, 4}, {4, 5}, {5, 6}, {6, 1}, {0, 4}}),
              Directed({{0, 2}, {2, 1}, {1, 3}, {2, 3}, {3, 5}, {5, 4}, {4, 6}, {6, 5}}),
              Directed({{0, 1}, {0, 6}, {1, 2}, {2, 1}, {6, 5}, {5, 4}, {4, 3}, {3, 2}})};
  s.topology = sf::BuildSwitchingTopology(s.graphs, {"G1", "G2", "G3"});
  s.model = sf::BuildAugmentedModel(s.A, s.B, s.F);
  s.q1 = sf::DesignQuadraticSwitching(s.model, s.topology, s.Q);
  s.h1 = sf::DesignHealthyLocalGain(s.A, s.B, s.Q, s.topology.lambda_bar);
  // Leader: K_0 = LQR(A, B, diag(1, 1, 0.05, 1), 20 I).
  const VectorXd q0 = (VectorXd(4) << 1, 1, 0.05, 1).finished();
  const MatrixXd R0 = 20.0 * MatrixXd::Identity(2, 2);
  s.K0 = -R0.inverse() * s.B.transpose() * sf::SolveCare(s.A, s.B, MatrixXd(q0.asDiagonal()), R0).P;
  s.plant = fdir::sim_plant::DiscretizeZeroOrderHold(s.A, s.B, kDt);
  return s;
}

const CaseStudy& Study() {
  static const CaseStudy s = MakeCaseStudy();
  return s;
}

// sigma(t): G1 [0,100), G3 [100,200), G2 [200,300), G3 [300,400), period 400 s.
int GraphAt(int step) {
  static const int kSchedule[4] = {0, 2, 1, 2};
  return kSchedule[(step / kStepsPerGraph) % 4];
}

// z_ref: 0 -> 20 m at 0 s, 20 -> 50 m at 250 s, 50 -> 35 m at 600 s, 60-s cosine ramps.
double DepthReference(double t) {
  auto ramp = [t](double t0, double from, double to) {
    const double s = std::clamp((t - t0) / 60.0, 0.0, 1.0);
    return (to - from) * 0.5 * (1.0 - std::cos(M_PI * s));
  };
  return ramp(0.0, 0.0, 20.0) + ramp(250.0, 20.0, 50.0) + ramp(600.0, 50.0, 35.0);
}

struct FaultSpec {
  int vehicle;
  VectorXd gamma_true;                     // plant effectiveness per column (0 = outage)
  std::vector<sf::ActuatorFault> report;   // what the FDI tells the agent
};

// Scenario B: agent 2 LOE Gamma = diag(0.3, 0.5), Gamma_hat = Gamma + 0.08, xi_M = 0.1;
// agent 4 outage of actuator 2.
std::vector<FaultSpec> ScenarioB() {
  FaultSpec loe{2, (VectorXd(2) << 0.3, 0.5).finished(), {}};
  for (int k = 0; k < 2; ++k) {
    sf::ActuatorFault f;
    f.actuator = k + 1;
    f.type = sf::FaultType::kLoe;
    f.effectiveness = loe.gamma_true(k) + 0.08;
    f.bound = 0.1;
    loe.report.push_back(f);
  }
  sf::ActuatorFault outage;
  outage.actuator = 2;
  outage.type = sf::FaultType::kOutage;
  return {loe, FaultSpec{4, (VectorXd(2) << 1.0, 0.0).finished(), {outage}}};
}

struct RunOptions {
  std::vector<FaultSpec> faults;
  int fault_step = 8000;            // 400 s
  std::optional<int> reconfigure_step = 8200;  // 410 s
  int steps = 20000;                // 1000 s
};

struct RunResult {
  std::vector<VectorXd> x;                 // final real states, followers 1..6
  VectorXd x0;                             // final leader state
  std::vector<double> depth_error;         // |z_i - z_0| at the end
  double max_eta_before_fault = 0.0;       // max_i,k |x_i - xbar_i| before the fault step
  double initial_spread = 0.0;             // max - min depth over the team (leader included) at 0 s
  std::vector<double> peak_after_fault;    // max_k |z_i - z_0| from the fault step on
  std::vector<std::optional<sf::LocalRedesign>> designs;  // per follower
  std::vector<bool> reconfigured;
};

RunResult Simulate(const RunOptions& opt) {
  const CaseStudy& s = Study();
  const double z0[kFollowers] = {8, -6, 12, -10, 4, -3};
  const double theta0[kFollowers] = {0.05, -0.05, 0, 0.02, -0.02, 0};
  std::vector<VectorXd> x(kFollowers, VectorXd::Zero(4));
  std::vector<SwitchedController> ctl;
  for (int i = 0; i < kFollowers; ++i) {
    x[i](2) = z0[i];
    x[i](3) = theta0[i];
    ctl.emplace_back(s.A, s.B, s.F, s.q1.K2[static_cast<size_t>(i)], s.h1.K, kDt, x[i]);
  }
  std::vector<VectorXd> gamma(kFollowers, VectorXd::Ones(2));
  VectorXd x0 = VectorXd::Zero(4);
  RunResult r;
  r.designs.resize(kFollowers);
  r.peak_after_fault.assign(kFollowers, 0.0);
  double z_min = x0(2), z_max = x0(2);
  for (const VectorXd& xi : x) z_min = std::min(z_min, xi(2)), z_max = std::max(z_max, xi(2));
  r.initial_spread = z_max - z_min;

  // In-neighbours and pinning of follower id per graph.
  std::vector<std::vector<std::vector<int>>> in(3, std::vector<std::vector<int>>(kFollowers));
  std::vector<std::vector<bool>> pinned(3, std::vector<bool>(kFollowers, false));
  for (int k = 0; k < 3; ++k)
    for (const sf::Edge& e : s.graphs[static_cast<size_t>(k)].edges) {
      if (e.from == 0) pinned[k][e.to - 1] = true;
      else in[k][e.to - 1].push_back(e.from - 1);
    }

  for (int step = 0; step < opt.steps; ++step) {
    const double t = step * kDt;
    if (step == opt.fault_step)
      for (const FaultSpec& f : opt.faults) gamma[f.vehicle - 1] = f.gamma_true;
    if (opt.reconfigure_step && step == *opt.reconfigure_step)
      for (const FaultSpec& f : opt.faults)
        r.designs[f.vehicle - 1] = ctl[f.vehicle - 1].ReconfigureFromReport(f.report, s.Q, s.topology.lambda_bar);
    const int g = GraphAt(step);
    // Every agent reads its neighbours' virtual states of this sample before anyone advances.
    std::vector<VectorXd> shared;
    for (const auto& c : ctl) shared.push_back(c.virtual_state());
    const VectorXd x_ref = (VectorXd(4) << 0, 0, DepthReference(t), 0).finished();
    const VectorXd u0 = s.K0 * (x0 - x_ref);
    for (int i = 0; i < kFollowers; ++i) {
      std::vector<VectorXd> nb;
      for (int j : in[g][i]) nb.push_back(shared[static_cast<size_t>(j)]);
      const SwitchedStep out =
          ctl[i].Step(x[i], nb, pinned[g][i] ? std::optional<VectorXd>(x0) : std::nullopt);
      if (step < opt.fault_step) r.max_eta_before_fault = std::max(r.max_eta_before_fault, out.eta.norm());
      if (step >= opt.fault_step) r.peak_after_fault[i] = std::max(r.peak_after_fault[i], std::abs(x[i](2) - x0(2)));
      x[i] = s.plant.Ad * x[i] + s.plant.Bd * gamma[i].cwiseProduct(out.u);
    }
    x0 = s.plant.Ad * x0 + s.plant.Bd * u0;
  }
  r.x = x;
  r.x0 = x0;
  for (int i = 0; i < kFollowers; ++i) {
    r.depth_error.push_back(std::abs(x[i](2) - x0(2)));
    r.reconfigured.push_back(ctl[i].reconfigured());
  }
  return r;
}

double MaxOf(const std::vector<double>& v) { return *std::max_element(v.begin(), v.end()); }

TEST(SwitchedControllerCaseStudy, OfflineGainsMatchTheDesignNote) {
  const CaseStudy& s = Study();
  EXPECT_NEAR(s.topology.lambda_bar, 9.607, 1e-3);
  EXPECT_TRUE(s.q1.certificate.certified);
  for (double re : sf::VirtualClosedLoopMaxReal(s.model, s.topology, s.q1.K2)) EXPECT_NEAR(re, -0.0976, 2e-3);
  EXPECT_LT(s.h1.closed_loop_eigenvalues.real().maxCoeff(), 0.0);
}

TEST(SwitchedControllerCaseStudy, HealthyTeamReachesDepthConsensusUnderSwitching) {
  RunOptions opt;
  opt.reconfigure_step.reset();
  const RunResult r = Simulate(opt);
  EXPECT_GT(r.initial_spread, 20.0);
  const double err = MaxOf(r.depth_error);
  EXPECT_LT(err, 0.5) << "max |z_i - z_0| at 1000 s";
  // x_i - xbar_i stays at 0: xbar(0) = x(0), no disturbance, the same ZOH in plant and agent.
  EXPECT_LE(r.max_eta_before_fault, 1e-12);
  RecordProperty("depth_error_1000s", std::to_string(err));
  RecordProperty("max_eta", std::to_string(r.max_eta_before_fault));
  std::printf("healthy: spread(0) = %.2f m, max|z_i - z_0|(1000 s) = %.3e m, max|eta| = %.3e\n", r.initial_spread,
              err, r.max_eta_before_fault);
}

TEST(SwitchedControllerCaseStudy, ScenarioBRecoversWithReconfigurationAndDivergesWithout) {
  RunOptions with;
  with.faults = ScenarioB();
  const RunResult rec = Simulate(with);
  for (int v : {2, 4}) {
    ASSERT_TRUE(rec.designs[v - 1].has_value());
    EXPECT_TRUE(rec.designs[v - 1]->certified()) << rec.designs[v - 1]->reason;
    EXPECT_TRUE(rec.reconfigured[v - 1]);
  }
  const double err_rec = MaxOf(rec.depth_error);
  EXPECT_LT(err_rec, 0.5) << "reconfigured team, max |z_i - z_0| at 1000 s";

  RunOptions without = with;
  without.reconfigure_step.reset();
  const RunResult none = Simulate(without);
  EXPECT_GT(none.depth_error[3], 1e6) << "agent 4 (outage of actuator 2, healthy law) must diverge";
  // The others share virtual states, not real ones: agent 4's divergence does not reach them.
  double others = 0.0;
  for (int i : {0, 1, 2, 4, 5}) others = std::max(others, none.depth_error[static_cast<size_t>(i)]);
  EXPECT_LT(others, 0.5);
  std::printf("scenario B: reconfigured max|z_i - z_0|(1000 s) = %.3e m, peak after the fault agent 2 %.3f m, agent 4"
              " %.3f m; without reconfiguration |z_4 - z_0|(1000 s) = %.3e m, others max %.3e m\n",
              err_rec, rec.peak_after_fault[1], rec.peak_after_fault[3], none.depth_error[3], others);
  // The healthy law with actuator 2 lost (docs/design/ch5.md §7: +0.239).
  EXPECT_NEAR(sf::HealthyLawUnderFaultMaxReal(Study().A, Study().B, Study().h1.K, ScenarioB()[1].report), 0.239, 1e-3);
}

TEST(SwitchedControllerCaseStudy, OutageOfActuator2IsCertifiedWithTheDesignNoteFeedthrough) {
  const CaseStudy& s = Study();
  SwitchedController c(s.A, s.B, s.F, s.q1.K2[3], s.h1.K, kDt, VectorXd::Zero(4));
  const sf::LocalRedesign d = c.ReconfigureFromReport(ScenarioB()[1].report, s.Q, s.topology.lambda_bar);
  ASSERT_TRUE(d.certified()) << d.reason;
  EXPECT_TRUE(c.reconfigured());
  ASSERT_EQ(d.working, std::vector<int>{0});
  ASSERT_EQ(d.G.rows(), 1);
  ASSERT_EQ(d.G.cols(), 2);
  EXPECT_NEAR(d.G(0, 0), 1.0, 1e-12);
  EXPECT_NEAR(d.G(0, 1), -0.0638, 1e-4);
  // The reconfigured local loop A^a + Bbar^ar K_1^f (one working fin) is Hurwitz.
  MatrixXd Bar = MatrixXd::Zero(5, 1);
  Bar.topRows(4) = s.B.col(0);
  const double slowest = (s.model.Aa + Bar * d.K).eigenvalues().real().maxCoeff();
  EXPECT_LT(slowest, 0.0);
  EXPECT_NEAR(slowest, d.nominal_max_real, 1e-9);
  std::printf("agent 4 reconfigured: G = [%.4f, %.4f], slowest mode %.4f\n", d.G(0, 0), d.G(0, 1), slowest);
}

// One sample by hand: the law, the ZOH of the virtual system and the Euler integrators.
TEST(SwitchedController, OneStepMatchesTheLaw) {
  const CaseStudy& s = Study();
  const MatrixXd& K2 = s.q1.K2[0];
  const VectorXd x_init = (VectorXd(4) << 0.1, -0.2, 3.0, 0.05).finished();
  SwitchedController c(s.A, s.B, s.F, K2, s.h1.K, kDt, x_init);
  const VectorXd x = x_init + (VectorXd(4) << 0.01, 0, -0.2, 0).finished();
  const VectorXd xj1 = (VectorXd(4) << 0, 0, 1.0, 0).finished();
  const VectorXd xj2 = (VectorXd(4) << 0.2, 0.1, -1.0, 0).finished();
  const VectorXd x0 = (VectorXd(4) << 0, 0, 2.0, 0.01).finished();
  const SwitchedStep out = c.Compute(x, {xj1, xj2}, x0);
  const VectorXd e = (x_init - xj1) + (x_init - xj2) + (x_init - x0);
  EXPECT_TRUE(out.e_virtual.isApprox(e));
  EXPECT_TRUE(out.u_g.isApprox(K2.leftCols(4) * e));  // ebar_iI(0) = 0
  EXPECT_TRUE(out.u.isApprox(s.h1.K * (x - x_init) + out.u_g));
  EXPECT_TRUE(out.eta.isApprox(x - x_init));
  EXPECT_FALSE(out.reconfigured);
  c.Advance();
  EXPECT_TRUE(c.virtual_state().isApprox(s.plant.Ad * x_init + s.plant.Bd * out.u_g, 1e-13));
  EXPECT_NEAR(c.integral_state()(0), kDt * e(2), 1e-15);
  // The next sample uses the integral; a different neighbour count is fine.
  const SwitchedStep next = c.Compute(x, {xj1}, std::nullopt);
  const VectorXd e1 = c.virtual_state() - xj1;
  EXPECT_TRUE(next.u_g.isApprox(K2 * (VectorXd(5) << e1, c.integral_state()).finished()));

  // Reconfigured: u^r = K_1^f [eta_1; eta_2] + G u^g on the working column, eta_2 from 0.
  const sf::LocalRedesign d = c.ReconfigureFromReport(ScenarioB()[1].report, s.Q, s.topology.lambda_bar);
  ASSERT_TRUE(d.certified());
  c.Advance();  // the sample computed before Reconfigure stays healthy: eta_2 not integrated
  EXPECT_EQ(c.reconfiguration_integral()(0), 0.0);
  const SwitchedStep r = c.Compute(x, {}, x0);
  ASSERT_TRUE(r.reconfigured);
  ASSERT_EQ(r.eta.size(), 5);
  EXPECT_EQ(r.eta(4), 0.0);
  const VectorXd eta1 = x - c.virtual_state();
  EXPECT_NEAR(r.u(0), (d.K * r.eta)(0) + (d.G * r.u_g)(0), 1e-12);
  EXPECT_EQ(r.u(1), 0.0);  // outage column
  c.Advance();
  EXPECT_NEAR(c.reconfiguration_integral()(0), kDt * eta1(2), 1e-15);
}

TEST(SwitchedController, RejectsInvalidInput) {
  const CaseStudy& s = Study();
  const MatrixXd& K2 = s.q1.K2[0];
  const VectorXd x = VectorXd::Zero(4);
  auto make = [&](const MatrixXd& A, const MatrixXd& B, const MatrixXd& F, const MatrixXd& K2_, const MatrixXd& K1,
                  double dt, const VectorXd& x0) { (void)SwitchedController(A, B, F, K2_, K1, dt, x0); };
  auto expect_named = [](auto&& fn, const std::string& name) {
    try {
      fn();
      ADD_FAILURE() << "no exception for " << name;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(": " + name), std::string::npos) << e.what();
    }
  };
  expect_named([&] { make(s.A.leftCols(3), s.B, s.F, K2, s.h1.K, kDt, x); }, "A");
  expect_named([&] { make(s.A, s.B.topRows(3), s.F, K2, s.h1.K, kDt, x); }, "B");
  expect_named([&] { make(s.A, s.B, MatrixXd::Ones(1, 3), K2, s.h1.K, kDt, x); }, "F");
  expect_named([&] { make(s.A, s.B, MatrixXd::Identity(4, 4), MatrixXd::Zero(2, 8), s.h1.K, kDt, x); }, "F");
  expect_named([&] { make(s.A, s.B, s.F, K2.leftCols(4), s.h1.K, kDt, x); }, "K2");
  expect_named([&] { make(s.A, s.B, s.F, K2, s.h1.K.transpose(), kDt, x); }, "K1h");
  expect_named([&] { make(s.A, s.B, s.F, K2, s.h1.K, 0.0, x); }, "dt");
  expect_named([&] { make(s.A, s.B, s.F, K2, s.h1.K, std::nan(""), x); }, "dt");
  VectorXd bad = x;
  bad(1) = std::numeric_limits<double>::quiet_NaN();
  expect_named([&] { make(s.A, s.B, s.F, K2, s.h1.K, kDt, bad); }, "x0");
  MatrixXd A_nan = s.A;
  A_nan(0, 0) = std::numeric_limits<double>::infinity();
  expect_named([&] { make(A_nan, s.B, s.F, K2, s.h1.K, kDt, x); }, "A");

  SwitchedController c(s.A, s.B, s.F, K2, s.h1.K, kDt, x);
  expect_named([&] { c.Compute(VectorXd::Zero(3), {}, x); }, "x_i");
  expect_named([&] { c.Compute(bad, {}, x); }, "x_i");
  expect_named([&] { c.Compute(x, {x, VectorXd::Zero(5)}, x); }, "neighbours_virtual[1]");
  expect_named([&] { c.Compute(x, {bad}, x); }, "neighbours_virtual[0]");
  expect_named([&] { c.Compute(x, {}, VectorXd::Zero(2)); }, "x_leader");
  expect_named([&] { c.Compute(x, {}, bad); }, "x_leader");
  EXPECT_THROW(c.Advance(), std::logic_error);  // no Compute yet

  // Only certified designs are applied.
  sf::LocalRedesign uncertified;
  uncertified.reason = "test";
  expect_named([&] { c.Reconfigure(uncertified); }, "the design is not certified");
  EXPECT_FALSE(c.reconfigured());
  sf::LocalRedesign wrong = c.ReconfigureFromReport(ScenarioB()[1].report, s.Q, s.topology.lambda_bar);
  wrong.K = MatrixXd::Zero(1, 4);
  expect_named([&] { c.Reconfigure(wrong); }, "design.K");
  wrong = *c.design();
  wrong.working = {5};
  expect_named([&] { c.Reconfigure(wrong); }, "design.working");
  // Losing both fins cannot be reconfigured: returned uncertified, not applied, no throw.
  sf::ActuatorFault o1, o2;
  o1.type = o2.type = sf::FaultType::kOutage;
  o1.actuator = 1;
  o2.actuator = 2;
  SwitchedController c2(s.A, s.B, s.F, K2, s.h1.K, kDt, x);
  const sf::LocalRedesign none = c2.ReconfigureFromReport({o1, o2}, s.Q, s.topology.lambda_bar);
  EXPECT_FALSE(none.certified());
  EXPECT_FALSE(c2.reconfigured());
  // An invalid report (channel 3 of 2) and a wrong Q.
  sf::ActuatorFault o3 = o1;
  o3.actuator = 3;
  expect_named([&] { c2.ReconfigureFromReport({o3}, s.Q, s.topology.lambda_bar); }, "faults");
  expect_named([&] { c2.ReconfigureFromReport({o1}, MatrixXd::Identity(3, 3), s.topology.lambda_bar); }, "Q");
}

}  // namespace
}  // namespace fdir::agent
