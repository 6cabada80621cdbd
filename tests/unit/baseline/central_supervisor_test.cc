// The centralized HLS baseline: the team LQR is optimal for the runtime's cost, the simulator
// reproduces the runtime's law and J, outages are reconfigured at t_fault + Δ and certified.
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "fdir/agent/consensus_controller.h"
#include "fdir/baseline/central_supervisor.h"
#include "fdir/scenario/graph_checks.h"
#include "supervisor_free/certification.h"
#include "supervisor_free/design_error.h"
#include "supervisor_free/graph.h"
#include "supervisor_free/healthy_design.h"

namespace fdir::baseline {
namespace {

const std::string kLeaderFollower = std::string(FDIR_SCENARIO_DIR) + "/ch3_leader_follower.yaml";
const std::string kLeaderless = std::string(FDIR_SCENARIO_DIR) + "/ch3_leaderless.yaml";

/// The runtime's J_A of the default scenario (distributed Theorem 3.1 gain, summary.json of
/// launch_scripts/run_scenario scenarios/ch3_leader_follower.yaml).
constexpr double kRuntimeHealthyJ = 1.2e7;

/// Scenario C of Table 3.1: vehicle 1 loses actuator 2 at 200 s, the oracle reports it Δ later.
scenario::Scenario OutageScenario(double delta) {
  scenario::Scenario s = scenario::LoadScenario(kLeaderFollower);
  s.fdi.mode = scenario::FdiMode::kOracle;
  s.fdi.delay = delta;
  scenario::Fault f;
  f.t = 200.0;
  f.vehicle = 1;
  f.actuator = 2;
  f.type = scenario::FaultType::kOutage;
  s.faults.push_back(f);
  return s;
}

/// The distributed runtime's healthy law (Theorem 3.1, u_i = K e_i + u_0) as a team gain.
TeamGains DistributedHealthyGains(const scenario::Scenario& s, const TeamErrorModel& model) {
  const auto design = supervisor_free::DesignHealthy(model.A, model.B.front(), model.Q, model.R, scenario::GraphOf(s));
  return BlockDiagonalGains(model, design.K);
}

TEST(TeamErrorModel, ErrorIsTheAgentsConsensusError) {
  const auto s = scenario::LoadScenario(kLeaderFollower);
  const auto model = TeamErrorModelOf(s);
  ASSERT_EQ(model.N(), 6);
  std::vector<Eigen::VectorXd> x;
  for (int id : model.ids) x.push_back(s.VehicleById(id).x0);
  const Eigen::VectorXd x0 = s.VehicleById(0).x0;
  const Eigen::VectorXd e = TeamError(model, x, x0);
  // Each e_i against the agent's own law (FollowerController, g_i0 (x_i - x_0) + sum (x_i - x_j)).
  const auto graph = scenario::GraphOf(s);
  const agent::FollowerController controller({Eigen::MatrixXd::Zero(2, 4), Eigen::MatrixXd::Zero(2, 2), Eigen::VectorXd::Zero(2)});
  for (int i = 0; i < model.N(); ++i) {
    const int id = model.ids[static_cast<size_t>(i)];
    const auto rows = supervisor_free::LocalRowsOf(graph, id);
    std::vector<Eigen::VectorXd> neighbours;
    for (int j : rows.neighbours) neighbours.push_back(s.VehicleById(j).x0);
    const auto out = controller.Compute(s.VehicleById(id).x0, rows.pinning > 0 ? std::optional(x0) : std::nullopt, neighbours, std::nullopt);
    EXPECT_LT((e.segment(i * 4, 4) - out.e).norm(), 1e-12) << "vehicle " << id;
  }
}

TEST(TeamCertificate, BlockDiagonalGainMatchesTheRuntimeCertificate) {
  for (const auto& path : {kLeaderFollower, kLeaderless}) {
    const auto s = scenario::LoadScenario(path);
    const auto model = TeamErrorModelOf(s);
    const auto design = supervisor_free::DesignHealthy(model.A, model.B.front(), model.Q, model.R, scenario::GraphOf(s));
    const auto mine = CertifyTeamGain(model, BlockDiagonalGains(model, design.K).K, model.B);
    const std::vector<supervisor_free::AgentLoop> loops(static_cast<size_t>(model.N()), {model.B.front(), design.K});
    const auto theirs = supervisor_free::CertifyTeam(model.A, model.L, loops, model.leader_follower());
    EXPECT_TRUE(mine.certified) << path;
    EXPECT_NEAR(mine.margin, theirs.margin, 1e-9) << path;
    EXPECT_NEAR(mine.margin, design.certificate.margin, 1e-9) << path;
  }
}

TEST(SimulateCentral, HealthyLeaderFollowerIsOptimalAndBeatsTheDistributedGain) {
  const auto s = scenario::LoadScenario(kLeaderFollower);
  const auto central = SimulateCentral(s);
  EXPECT_LT(central.healthy_margin, 0.0);
  EXPECT_TRUE(central.reconfigurations.empty());
  EXPECT_LT(central.final_consensus_error, 1.0);
  ASSERT_TRUE(std::isfinite(central.J));
  EXPECT_EQ(central.steps, s.timing.Steps() + 1);
  // The simulated J is the LQR value 1/2 e0'P e0 of the continuous problem, up to the sampling:
  // ZOH commands and the trapezoid at 0.05 s on the fast initial transient of the team LQR put it
  // 1.7 % below (0.5 % at 0.01 s: first order in the period).
  EXPECT_NEAR(central.J / central.healthy_lqr_value, 1.0, 0.03);
  // The same simulator with the runtime's block-diagonal Theorem 3.1 gain: a higher cost, and the
  // runtime's J_A.
  const auto model = TeamErrorModelOf(s);
  const auto distributed = SimulateWithGains(s, DistributedHealthyGains(s, model));
  EXPECT_LT(distributed.final_consensus_error, 1.0);
  EXPECT_LT(central.J, distributed.J);
  std::printf("J central %.6e  J distributed %.6e  (ratio %.4f)  LQR value %.6e  runtime J_A %.3e (rel. diff %+.2f %%)\n",
              central.J, distributed.J, central.J / distributed.J, central.healthy_lqr_value, kRuntimeHealthyJ,
              100.0 * (distributed.J / kRuntimeHealthyJ - 1.0));
  EXPECT_NEAR(distributed.J / kRuntimeHealthyJ, 1.0, 0.1);
}

TEST(SimulateCentral, HealthyLeaderlessReachesConsensusOnTheDisagreementSubspace) {
  const auto s = scenario::LoadScenario(kLeaderless);
  const auto model = TeamErrorModelOf(s);
  EXPECT_EQ(model.basis.cols(), model.N() - 1);
  EXPECT_LT((model.L * model.basis - model.basis * (model.basis.transpose() * model.L * model.basis)).norm(), 1e-9);
  const auto central = SimulateCentral(s);
  EXPECT_LT(central.healthy_margin, 0.0);
  EXPECT_LT(central.final_consensus_error, 1.0);
  EXPECT_NEAR(central.J / central.healthy_lqr_value, 1.0, 0.03);
  const auto distributed = SimulateWithGains(s, DistributedHealthyGains(s, model));
  EXPECT_LT(central.J, distributed.J);
}

TEST(SimulateCentral, OutageIsReconfiguredAtTheReportAndCertified) {
  const auto healthy = SimulateCentral(scenario::LoadScenario(kLeaderFollower));
  const auto r = SimulateCentral(OutageScenario(20.0));
  ASSERT_EQ(r.reconfigurations.size(), 1u);
  const auto& c = r.reconfigurations.front();
  EXPECT_EQ(c.vehicle, 1);
  EXPECT_NEAR(c.t_fault, 200.0, 1e-9);
  EXPECT_NEAR(c.t_reported, 220.0, 1e-9);
  EXPECT_TRUE(c.certified) << c.note;
  EXPECT_LT(c.margin, 0.0);
  EXPECT_LT(r.final_consensus_error, 1.0);
  EXPECT_GT(r.J, healthy.J);
  // Never reported within the mission: the healthy gain stays, with a dead stern plane.
  const auto unreconfigured = SimulateCentral(OutageScenario(2000.0));
  EXPECT_TRUE(unreconfigured.reconfigurations.empty());
  std::printf("J/J_A healthy-LQR: outage reconfigured at 220 s %.4f, never reconfigured %.4g\n", r.J / healthy.J,
              unreconfigured.J / healthy.J);
  EXPECT_GT(unreconfigured.J, 10.0 * r.J);
}

TEST(SimulateCentral, CostGrowsWithTheFdiDelay) {
  double previous = 0.0;
  for (double delta : {20.0, 40.0, 60.0}) {
    const auto r = SimulateCentral(OutageScenario(delta));
    ASSERT_EQ(r.reconfigurations.size(), 1u);
    EXPECT_TRUE(r.reconfigurations.front().certified);
    EXPECT_GT(r.J, previous) << "delta " << delta;
    previous = r.J;
  }
}

TEST(SimulateCentral, UncertifiedInitialGainIsRefused) {
  const auto s = scenario::LoadScenario(kLeaderFollower);
  const auto model = TeamErrorModelOf(s);
  // Zero feedback leaves the open-loop A (an eigenvalue at 0): not Hurwitz, never applied.
  EXPECT_FALSE(CertifyTeamGain(model, BlockDiagonalGains(model, Eigen::MatrixXd::Zero(2, 4)).K, model.B).certified);
  EXPECT_THROW(SimulateWithGains(s, BlockDiagonalGains(model, Eigen::MatrixXd::Zero(2, 4))), supervisor_free::DesignError);
}

TEST(SimulateCentral, BadScenarioNamesTheField) {
  try {
    scenario::LoadScenario(std::string(FDIR_SCENARIO_DIR) + "/no_such_scenario.yaml");
    FAIL() << "no error for a missing file";
  } catch (const scenario::ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("no_such_scenario.yaml"), std::string::npos) << e.what();
  }
  auto s = scenario::LoadScenario(kLeaderFollower);
  s.models["other"] = s.models.at("sentry_diving");
  s.models["other"].name = "other";
  s.models["other"].A(0, 0) = -1.0;
  s.vehicles[2].model = "other";
  try {
    TeamErrorModelOf(s);
    FAIL() << "no error for vehicles with different A";
  } catch (const scenario::ScenarioError& e) {
    EXPECT_EQ(e.field(), "models");
  }
}

}  // namespace
}  // namespace fdir::baseline
