// VerifyTeam: the monitor's a-posteriori check of the true team closed loop
// (docs/design/ch3.md §8 step V) after every fault and every reported gain.
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "fdir/monitor/team_verification.h"
#include "fdir/scenario/graph_checks.h"
#include "supervisor_free/healthy_design.h"
#include "supervisor_free/reconfiguration.h"

namespace fdir::monitor {
namespace {

namespace sf = supervisor_free;

std::string ScenarioText() {
  std::ifstream in(std::string(FDIR_SCENARIO_DIR) + "/ch3_leader_follower.yaml");
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The default LF team with `faults_yaml` as its faults: list.
scenario::Scenario WithFaults(const std::string& faults_yaml) {
  std::string text = ScenarioText();
  const size_t at = text.find("fdi:");
  EXPECT_NE(at, std::string::npos);
  text.insert(at, "faults:\n" + faults_yaml);
  return scenario::ParseScenario(text, "test.yaml");
}

// The report vehicle `id` publishes once it applies `K` from step `step`.
transport::FdirStatus Reconfigured(int id, long step, double dt, const Eigen::MatrixXd& K) {
  transport::FdirStatus r;
  r.vehicle = id;
  r.step = step;
  r.t = static_cast<double>(step) * dt;
  r.event = transport::kFdirReconfigured;
  r.m = static_cast<int32_t>(K.rows());
  r.n = static_cast<int32_t>(K.cols());
  for (Eigen::Index i = 0; i < K.rows(); ++i)
    for (Eigen::Index j = 0; j < K.cols(); ++j) r.K[static_cast<size_t>(i * K.cols() + j)] = K(i, j);
  return r;
}

// The gain vehicle `id` designs for `faults`, as its agent does (local mode first).
Eigen::MatrixXd Redesigned(const scenario::Scenario& s, int id, const std::vector<sf::ActuatorFault>& faults) {
  const auto& model = s.ModelOf(id);
  const sf::Graph graph = scenario::GraphOf(s);
  const auto healthy = sf::DesignHealthy(model.A, model.B, s.design.Q, s.design.R, graph);
  const auto ctx = sf::MakeHealthyContext(model.A, model.B, s.design.Q, s.design.R, graph, id, healthy);
  const auto r = sf::ReconfigureAgent(ctx, faults, sf::ReconfigurationMode::kLocal);
  EXPECT_EQ(r.status, sf::DesignStatus::kCertified) << r.message;
  return r.K;
}

TEST(TeamVerification, HealthyTeamIsStable) {
  const scenario::Scenario s = WithFaults("  []\n");
  const RunRecord record(s);
  const auto checks = VerifyTeam(record);
  ASSERT_EQ(checks.size(), 1u);
  EXPECT_EQ(checks[0].event, "healthy");
  EXPECT_TRUE(checks[0].stable);
  EXPECT_LT(checks[0].margin, -0.1);  // Theorem 3.1 gain: -0.18 for this team
}

TEST(TeamVerification, OutageDestabilisesUntilTheRedesignedGainIsReported) {
  const scenario::Scenario s = WithFaults("  - {t: 200, vehicle: 1, actuator: 2, type: outage}\n");
  RunRecord record(s);
  const Eigen::MatrixXd K = Redesigned(s, 1, {{2, sf::FaultType::kOutage}});
  record.Add(Reconfigured(1, 4200, s.timing.control_period, K));
  const auto checks = VerifyTeam(record);
  ASSERT_EQ(checks.size(), 3u);
  EXPECT_TRUE(checks[0].stable);
  EXPECT_EQ(checks[1].event, "fault");
  EXPECT_EQ(checks[1].vehicle, 1);
  EXPECT_DOUBLE_EQ(checks[1].t, 200.0);
  EXPECT_GT(checks[1].margin, 0.1);  // the healthy gain on a lost stern plane: +0.34 1/s
  EXPECT_EQ(checks[2].event, "gain");
  EXPECT_DOUBLE_EQ(checks[2].t, 210.0);
  EXPECT_TRUE(checks[2].stable) << checks[2].margin;
}

// The case the note of issue 3 found: vehicle 3 (degree 5) with its stern plane stuck. Its
// redesigned gain passes the local certificate, yet the true team is (slightly) unstable.
TEST(TeamVerification, ALocallyCertifiedGainCanLeaveTheTeamUnstable) {
  const scenario::Scenario s = WithFaults("  - {t: 200, vehicle: 3, actuator: 2, type: stuck, value: 1.0}\n");
  RunRecord record(s);
  const Eigen::MatrixXd K = Redesigned(s, 3, {{2, sf::FaultType::kStuck, 1.0, 0.0, 1.0}});
  record.Add(Reconfigured(3, 4200, s.timing.control_period, K));
  const auto checks = VerifyTeam(record);
  ASSERT_EQ(checks.size(), 3u);
  EXPECT_FALSE(checks[1].stable);
  EXPECT_FALSE(checks[2].stable);
  EXPECT_NEAR(checks[2].margin, 0.0064, 5e-4);
}

TEST(TeamVerification, ClearRestoresTheActuatorAndOtherMethodsAreNotChecked) {
  const scenario::Scenario s = WithFaults(
      "  - {t: 100, vehicle: 1, actuator: 2, type: outage}\n  - {t: 100.05, vehicle: 1, actuator: 2, type: clear}\n");
  const auto checks = VerifyTeam(RunRecord(s));
  ASSERT_EQ(checks.size(), 3u);
  EXPECT_FALSE(checks[1].stable);
  EXPECT_TRUE(checks[2].stable);
  EXPECT_DOUBLE_EQ(checks[2].margin, checks[0].margin);

  // Chapter 5 (switching graphs, virtual systems): not this check.
  const scenario::Scenario ch5 = scenario::LoadScenario(std::string(FDIR_SCENARIO_DIR) + "/ch5_switching.yaml");
  EXPECT_FALSE(TeamVerificationApplies(ch5));
  EXPECT_TRUE(VerifyTeam(RunRecord(ch5)).empty());
}

}  // namespace
}  // namespace fdir::monitor
