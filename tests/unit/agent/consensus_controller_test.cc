// The agents' control laws and start-up design, closed over the plant without DDS.
#include <gtest/gtest.h>

#include "fdir/agent/consensus_controller.h"
#include "fdir/agent/gain_designer.h"
#include "fdir/scenario/graph_checks.h"
#include "fdir/sim_plant/team_plant.h"
#include "supervisor_free/graph.h"

namespace fdir::agent {
namespace {

const std::string kLeaderFollower = std::string(FDIR_SCENARIO_DIR) + "/ch3_leader_follower.yaml";
const std::string kLeaderless = std::string(FDIR_SCENARIO_DIR) + "/ch3_leaderless.yaml";

TEST(GainDesigner, HealthyGainIsHurwitzForEveryEigenvalueOfL22) {
  for (const auto& path : {kLeaderFollower, kLeaderless}) {
    const auto s = scenario::LoadScenario(path);
    const auto lambdas = supervisor_free::ConsensusEigenvalues(scenario::GraphOf(s));
    for (int id : s.FollowerIds()) {
      const GainDesigner d(s, id);
      const auto& model = s.ModelOf(id);
      for (const auto& lambda : lambdas) {
        const Eigen::MatrixXd closed = model.A + lambda.real() * model.B * d.gains().K;
        EXPECT_LT(closed.eigenvalues().real().maxCoeff(), 0.0) << path << " lambda " << lambda.real();
      }
      EXPECT_LT(d.certificate(), 0.0);
      EXPECT_EQ(d.healthy_method(), "theorem_3_1");  // the thesis design certifies with Q = R = I
      if (s.LeaderId()) {
        EXPECT_TRUE(d.gains().feedforward.isIdentity());  // k_i0 = 1
      }
    }
  }
}

TEST(ConsensusController, ErrorIsTheLaplacianRow) {
  FollowerGains g{Eigen::MatrixXd::Identity(2, 2), Eigen::MatrixXd::Identity(2, 2), Eigen::VectorXd::Zero(2)};
  FollowerController c(g);
  Eigen::VectorXd xi(2), x0(2), x1(2), x2(2), u0(2);
  xi << 1, 2;
  x0 << 0, 0;
  x1 << 1, 1;
  x2 << 3, 2;
  u0 << 0.5, -0.5;
  const auto out = c.Compute(xi, x0, {x1, x2}, u0);
  // e = (xi - x0) + (xi - x1) + (xi - x2) = 3 xi - x0 - x1 - x2
  EXPECT_DOUBLE_EQ(out.e(0), -1.0);
  EXPECT_DOUBLE_EQ(out.e(1), 3.0);
  EXPECT_DOUBLE_EQ(out.u(0), -0.5);
  EXPECT_DOUBLE_EQ(out.u_feedback(1), 3.0);
}

// The whole leader-follower team closed in process (the same laws the
// distributed agents run), optionally with one fault on vehicle `faulty` at
// t = 100 s that the agent's GainDesigner re-designs for at t_redesign.
// Returns the worst follower depth error after 400 s.
double WorstDepthErrorAfter400(const scenario::Scenario& s, int faulty, const supervisor_free::ActuatorFault* fault,
                               double t_redesign, std::string* status) {
  sim_plant::TeamPlant plant(s);
  const auto graph = scenario::GraphOf(s);
  LeaderController leader(DesignLeaderGain(s), s.ModelOf(0).C, *s.reference);
  std::map<int, GainDesigner> designers;
  std::map<int, FollowerController> followers;
  for (int id : s.FollowerIds()) {
    designers.emplace(id, GainDesigner(s, id));
    followers.emplace(id, designers.at(id).gains());
  }
  if (fault) {
    scenario::Fault f;
    f.t = 100.0;
    f.vehicle = faulty;
    f.actuator = fault->actuator;
    f.type = fault->type == supervisor_free::FaultType::kOutage ? scenario::FaultType::kOutage : scenario::FaultType::kLoe;
    f.effectiveness = 0.5;
    plant.ScheduleFault(f);
  }
  double worst = 0.0;
  bool redesigned = false;
  for (long k = 0; k <= s.timing.Steps(); ++k) {
    const double t = plant.time();
    plant.ApplyDueFaults();
    if (fault && !redesigned && t >= t_redesign) {
      const auto result = designers.at(faulty).Reconfigure({*fault}, supervisor_free::ReconfigurationMode::kLocal);
      *status = supervisor_free::ToString(result.status);
      followers.at(faulty).SetGains(designers.at(faulty).gains());
      redesigned = true;
    }
    const Eigen::VectorXd x0 = plant.vehicle(0).x;
    const Eigen::VectorXd u0 = leader.Compute(x0, t).u;
    plant.SetCommand(0, u0);
    for (auto& [id, c] : followers) {
      const auto rows = supervisor_free::LocalRowsOf(graph, id);
      std::vector<Eigen::VectorXd> neighbours;
      for (int j : rows.neighbours) neighbours.push_back(plant.vehicle(j).x);
      const auto pinned = rows.pinning > 0 ? std::optional<Eigen::VectorXd>(x0) : std::nullopt;
      plant.SetCommand(id, c.Compute(plant.vehicle(id).x, pinned, neighbours, u0).u);
      if (t >= 400) worst = std::max(worst, std::abs(plant.vehicle(id).x(2) - x0(2)));
    }
    plant.Advance();
  }
  return worst;
}

TEST(ConsensusController, LeaderFollowerTeamReachesConsensus) {
  const auto s = scenario::LoadScenario(kLeaderFollower);
  std::string status;
  EXPECT_LT(WorstDepthErrorAfter400(s, 0, nullptr, 0.0, &status), 1.0);
}

// Scenario C of Table 3.1 closed in process: outage of vehicle 1's stern plane at
// 100 s, re-designed on line 20 s later by the agent's own designer.
TEST(GainDesigner, OnlineRedesignAfterOutageRestoresConsensus) {
  const auto s = scenario::LoadScenario(kLeaderFollower);
  supervisor_free::ActuatorFault outage;
  outage.actuator = 2;
  outage.type = supervisor_free::FaultType::kOutage;
  std::string status;
  EXPECT_LT(WorstDepthErrorAfter400(s, 1, &outage, 120.0, &status), 1.0);
  EXPECT_EQ(status, "certified");
}

TEST(GainDesigner, RedesignedGainDropsTheLostChannel) {
  const auto s = scenario::LoadScenario(kLeaderFollower);
  GainDesigner d(s, 1);
  supervisor_free::ActuatorFault outage;
  outage.actuator = 2;
  outage.type = supervisor_free::FaultType::kOutage;
  const auto result = d.Reconfigure({outage}, supervisor_free::ReconfigurationMode::kLocal);
  ASSERT_EQ(result.status, supervisor_free::DesignStatus::kCertified);
  EXPECT_EQ(d.gains().K.row(1).norm(), 0.0);  // nothing is commanded to the dead stern plane
  EXPECT_GT(d.gains().K.row(0).norm(), 0.0);
  EXPECT_LT(d.certificate(), 0.0);
}

}  // namespace
}  // namespace fdir::agent
