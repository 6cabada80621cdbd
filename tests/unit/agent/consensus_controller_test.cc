// The agents' control laws and start-up design, closed over the plant without DDS.
#include <gtest/gtest.h>

#include "fdir/agent/consensus_controller.h"
#include "fdir/agent/startup_design.h"
#include "fdir/scenario/graph_checks.h"
#include "fdir/sim_plant/team_plant.h"
#include "supervisor_free/graph.h"

namespace fdir::agent {
namespace {

const std::string kLeaderFollower = std::string(FDIR_SCENARIO_DIR) + "/ch3_leader_follower.yaml";
const std::string kLeaderless = std::string(FDIR_SCENARIO_DIR) + "/ch3_leaderless.yaml";

TEST(StartupDesign, HealthyGainIsHurwitzForEveryEigenvalueOfL22) {
  for (const auto& path : {kLeaderFollower, kLeaderless}) {
    const auto s = scenario::LoadScenario(path);
    const auto lambdas = supervisor_free::ConsensusEigenvalues(scenario::GraphOf(s));
    for (int id : s.FollowerIds()) {
      const StartupDesign d = DesignFollowerAtStartup(s, id);
      const auto& model = s.ModelOf(id);
      for (const auto& lambda : lambdas) {
        const Eigen::MatrixXd closed = model.A + lambda.real() * model.B * d.gains.K;
        EXPECT_LT(closed.eigenvalues().real().maxCoeff(), 0.0) << path << " lambda " << lambda.real();
      }
      EXPECT_LT(d.certificate, 0.0);
      EXPECT_TRUE(d.gains.feedforward.isIdentity());  // k_i0 = 1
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
// distributed agents run): every follower ends at the leader's depth.
TEST(ConsensusController, LeaderFollowerTeamReachesConsensus) {
  const auto s = scenario::LoadScenario(kLeaderFollower);
  sim_plant::TeamPlant plant(s);
  const auto graph = scenario::GraphOf(s);
  LeaderController leader(DesignLeaderGain(s), s.ModelOf(0).C, *s.reference);
  std::map<int, FollowerController> followers;
  for (int id : s.FollowerIds()) followers.emplace(id, DesignFollowerAtStartup(s, id).gains);
  double worst_after_transient = 0.0;
  for (long k = 0; k <= s.timing.Steps(); ++k) {
    const double t = plant.time();
    const Eigen::VectorXd x0 = plant.vehicle(0).x;
    const Eigen::VectorXd u0 = leader.Compute(x0, t).u;
    plant.SetCommand(0, u0);
    for (auto& [id, c] : followers) {
      const auto rows = supervisor_free::LocalRowsOf(graph, id);
      std::vector<Eigen::VectorXd> neighbours;
      for (int j : rows.neighbours) neighbours.push_back(plant.vehicle(j).x);
      const auto pinned = rows.pinning > 0 ? std::optional<Eigen::VectorXd>(x0) : std::nullopt;
      plant.SetCommand(id, c.Compute(plant.vehicle(id).x, pinned, neighbours, u0).u);
      if (t >= 400) worst_after_transient = std::max(worst_after_transient, std::abs(plant.vehicle(id).x(2) - x0(2)));
    }
    plant.Advance();
  }
  EXPECT_LT(worst_after_transient, 1.0);
  EXPECT_NEAR(plant.vehicle(0).x(2), 500.0, 1.0);  // the leader followed its reference back to 500 m
}

}  // namespace
}  // namespace fdir::agent
