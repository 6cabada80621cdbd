// The chapter-3 follower law's re-design in two halves (Design, then Adopt) and its actuator-limit
// rule (docs/design/team_certificate.md §5): a design whose stuck compensation needs more than u_max
// on a usable channel is refused with the reason; without u_max nothing changes.
#include "fdir/agent/laws/ch3_follower_law.h"

#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

namespace fdir::agent {
namespace {

std::string Text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Leaderless scenario D: vehicle 3's stern plane stuck at 1 rad; with u_max given to the model.
scenario::Scenario LeaderlessD(const std::string& u_max) {
  std::string text = Text(std::string(FDIR_SCENARIO_DIR) + "/ch3/ll_D_d10.yaml");
  const std::string anchor = "    C: [[0, 0, 1, 0]]\n";
  if (!u_max.empty()) text.replace(text.find(anchor), anchor.size(), anchor + "    u_max: " + u_max + "\n");
  return scenario::ParseScenario(text, "ll_D_d10");
}

fdi::FaultReport StuckStern() {
  fdi::FaultReport r;
  r.t_fault = 10;
  r.t_reported = 20;
  r.faults = {{2, supervisor_free::FaultType::kStuck, 1.0, 0.0, 1.0}};
  return r;
}

TEST(Ch3FollowerLaw, DesignChangesNothingUntilAdopted) {
  Ch3FollowerLaw law(LeaderlessD(""), 3);
  const Eigen::MatrixXd K0 = law.TeamLoop().K;
  const auto result = law.Design(StuckStern());
  ASSERT_EQ(result.status, supervisor_free::DesignStatus::kCertified) << result.message;
  EXPECT_EQ(law.TeamLoop().K, K0);
  EXPECT_EQ(law.HealthyGain(), K0);
  law.Adopt(result);
  EXPECT_EQ(law.TeamLoop().K, result.K);
  EXPECT_EQ(law.TeamLoop().B_eff, result.B_eff);
  EXPECT_EQ(law.TeamLoop().B_eff.col(1).norm(), 0.0);  // the stuck channel carries nothing
}

// Cooperative re-tuning (docs/design/team_certificate.md §5.1): a committed re-tuned gain replaces K
// only; B_eff and the loop's other parts stay; the team margin becomes the certificate in force.
TEST(Ch3FollowerLaw, AdoptTeamGainReplacesOnlyTheGain) {
  Ch3FollowerLaw law(LeaderlessD(""), 2);
  const supervisor_free::AgentLoop before = law.TeamLoop();
  law.AdoptTeamGain(1.5 * before.K, -0.1286);
  EXPECT_EQ(law.TeamLoop().K, 1.5 * before.K);
  EXPECT_EQ(law.TeamLoop().B_eff, before.B_eff);
  EXPECT_EQ(law.certificate(), -0.1286);
  EXPECT_EQ(law.Loop().K, 1.5 * before.K);  // what its FDIR report carries
  EXPECT_THROW(law.AdoptTeamGain(Eigen::MatrixXd::Zero(1, 4), -0.1), std::invalid_argument);
  EXPECT_EQ(law.TeamLoop().K, 1.5 * before.K);
}

TEST(Ch3FollowerLaw, StuckCompensationBeyondTheLimitsIsRefused) {
  Ch3FollowerLaw free_law(LeaderlessD(""), 3);
  const auto free_result = free_law.Design(StuckStern());
  ASSERT_EQ(free_result.status, supervisor_free::DesignStatus::kCertified) << free_result.message;
  const double need = free_result.ubar.cwiseAbs().maxCoeff();
  ASSERT_GT(need, 0.1) << "the compensation must be non-trivial for the test to discriminate";
  // Limits above the need: the very same design.
  Ch3FollowerLaw wide(LeaderlessD("[" + std::to_string(need + 0.5) + ", " + std::to_string(need + 0.5) + "]"), 3);
  const auto wide_result = wide.Design(StuckStern());
  ASSERT_EQ(wide_result.status, supervisor_free::DesignStatus::kCertified) << wide_result.message;
  EXPECT_EQ(wide_result.K, free_result.K);
  EXPECT_EQ(wide_result.ubar, free_result.ubar);
  // Limits below the need: refused, with the channel and both values in the reason; nothing adopted.
  const double limit = need / 2;
  Ch3FollowerLaw tight(LeaderlessD("[" + std::to_string(limit) + ", " + std::to_string(limit) + "]"), 3);
  const Eigen::MatrixXd K0 = tight.TeamLoop().K;
  const auto refused = tight.Design(StuckStern());
  EXPECT_EQ(refused.status, supervisor_free::DesignStatus::kUncertified);
  EXPECT_NE(refused.message.find("u_max"), std::string::npos) << refused.message;
  EXPECT_NE(refused.message.find("ubar_1"), std::string::npos) << refused.message;
  tight.Adopt(refused);
  EXPECT_EQ(tight.TeamLoop().K, K0);
  EXPECT_EQ(tight.Reconfigure(StuckStern()).status, supervisor_free::DesignStatus::kUncertified);
}

}  // namespace
}  // namespace fdir::agent
