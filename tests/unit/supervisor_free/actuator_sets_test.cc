// Indistinguishable actuator sets (supervisor_free/actuator_sets.h) and the re-design that accepts
// a set report (hinf_set_reconfiguration.h), on the section-4.3 Sentry (thrusters 1 = 3, 2 = 4).
#include <gtest/gtest.h>

#include "case_study_ch4.h"
#include "supervisor_free/actuator_sets.h"
#include "supervisor_free/design_error.h"
#include "supervisor_free/hinf_set_reconfiguration.h"

namespace fdir::supervisor_free {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;
using testing::SentrySpeedHeading;

ActuatorSetFault SetFault(std::vector<int> actuators, FaultType type, double a, double c = 0.0) {
  ActuatorSetFault f;
  f.actuators = std::move(actuators);
  f.type = type;
  f.effectiveness = a;
  f.stuck_value = c;
  return f;
}

TEST(ActuatorSets, SentryThrustersFormTwoPairs) {
  EXPECT_EQ(IndistinguishableSets(SentrySpeedHeading().B), (std::vector<std::vector<int>>{{1, 3}, {2, 4}}));
  EXPECT_TRUE(HasIndistinguishableActuators(IndistinguishableSets(SentrySpeedHeading().B)));
  const MatrixXd distinct = (MatrixXd(2, 2) << 1, 0, 0, 1).finished();
  EXPECT_EQ(IndistinguishableSets(distinct), (std::vector<std::vector<int>>{{1}, {2}}));
  EXPECT_FALSE(HasIndistinguishableActuators(IndistinguishableSets(distinct)));
  // Parallel but not identical: refused with the columns named.
  const MatrixXd parallel = (MatrixXd(2, 3) << 1, 0, 2, 1, 1, 2).finished();
  try {
    IndistinguishableSets(parallel);
    ADD_FAILURE() << "accepted parallel columns";
  } catch (const DesignError& e) {
    EXPECT_NE(std::string(e.what()).find("columns 1 and 3"), std::string::npos) << e.what();
  }
  EXPECT_THROW(IndistinguishableSets(MatrixXd()), DesignError);
  EXPECT_EQ(SetName({2, 4}), "2 or 4");
  EXPECT_EQ(SetName({1, 2, 5}), "1, 2 or 5");
}

TEST(ActuatorSets, HypothesesNameEveryMemberNeverOne) {
  const int m = 4;
  // {2, 4} at half effectiveness: 2 out, 4 out, or both at 50 %.
  auto h = SetHypotheses(m, SetFault({2, 4}, FaultType::kLoe, 0.5));
  ASSERT_EQ(h.size(), 3u);
  EXPECT_EQ(h[0].size(), 1u);
  EXPECT_EQ(h[0][0].actuator, 2);
  EXPECT_EQ(h[0][0].type, FaultType::kOutage);
  EXPECT_EQ(h[1][0].actuator, 4);
  EXPECT_EQ(h[1][0].type, FaultType::kOutage);
  ASSERT_EQ(h[2].size(), 2u);
  EXPECT_DOUBLE_EQ(h[2][0].effectiveness, 0.5);
  // {1, 3} at 0.85: 1 at 70 % or 3 at 70 % (or both at 85 %).
  h = SetHypotheses(m, SetFault({1, 3}, FaultType::kLoe, 0.85));
  ASSERT_EQ(h.size(), 3u);
  EXPECT_EQ(h[0][0].type, FaultType::kLoe);
  EXPECT_NEAR(h[0][0].effectiveness, 0.7, 1e-12);
  EXPECT_EQ(h[1][0].actuator, 3);
  // Below 1/2 no single member explains it: only the shared loss.
  EXPECT_EQ(SetHypotheses(m, SetFault({1, 3}, FaultType::kLoe, 0.3)).size(), 1u);
  // One member stuck: either of them.
  h = SetHypotheses(m, SetFault({2, 4}, FaultType::kStuck, 0.5, 1.0));
  ASSERT_EQ(h.size(), 2u);
  EXPECT_EQ(h[0][0].type, FaultType::kStuck);
  EXPECT_EQ(h[1][0].actuator, 4);
  EXPECT_DOUBLE_EQ(h[1][0].stuck_value, 1.0);
  // Bad set faults name the field.
  EXPECT_NE(SetFaultProblem(m, SetFault({2}, FaultType::kLoe, 0.5)).find("at least 2"), std::string::npos);
  EXPECT_NE(SetFaultProblem(m, SetFault({2, 5}, FaultType::kLoe, 0.5)).find("outside 1..4"), std::string::npos);
  EXPECT_NE(SetFaultProblem(m, SetFault({2, 4}, FaultType::kLoe, 1.0)).find("effectiveness"), std::string::npos);
  EXPECT_NE(SetFaultProblem(m, SetFault({2, 4}, FaultType::kStuck, 0.3, 1.0)).find("(g - 1) / g"), std::string::npos);
  EXPECT_THROW(SetHypotheses(m, SetFault({4, 2}, FaultType::kLoe, 0.5)), DesignError);
}

// A member told by the FDI's member test (fdi/set_estimator_fdi.h) leaves only its hypotheses open.
TEST(ActuatorSets, AToldMemberLeavesOnlyItsHypotheses) {
  const int m = 4;
  ActuatorSetFault f = SetFault({2, 4}, FaultType::kLoe, 0.5);
  f.member = 4;
  auto h = SetHypotheses(m, f);
  ASSERT_EQ(h.size(), 1u);
  EXPECT_EQ(h[0][0].actuator, 4);
  EXPECT_EQ(h[0][0].type, FaultType::kOutage);
  f = SetFault({1, 3}, FaultType::kLoe, 0.85);
  f.member = 1;
  h = SetHypotheses(m, f);
  ASSERT_EQ(h.size(), 1u);
  EXPECT_NEAR(h[0][0].effectiveness, 0.7, 1e-12);
  f = SetFault({2, 4}, FaultType::kStuck, 0.5, 1.0);
  f.member = 2;
  h = SetHypotheses(m, f);
  ASSERT_EQ(h.size(), 1u);
  EXPECT_EQ(h[0][0].actuator, 2);
  EXPECT_DOUBLE_EQ(h[0][0].stuck_value, 1.0);
  // Refused: a member outside the set, a member of an all-out set, a member that alone cannot give a.
  f = SetFault({2, 4}, FaultType::kLoe, 0.5);
  f.member = 3;
  EXPECT_NE(SetFaultProblem(m, f).find("member = 3 is not one of its actuators"), std::string::npos) << SetFaultProblem(m, f);
  f = SetFault({2, 4}, FaultType::kOutage, 0.0);
  f.member = 2;
  EXPECT_NE(SetFaultProblem(m, f).find("every member out"), std::string::npos) << SetFaultProblem(m, f);
  f = SetFault({1, 3}, FaultType::kLoe, 0.3);
  f.member = 1;
  EXPECT_THROW(SetHypotheses(m, f), DesignError);
}

// The applied loop under hypothesis `truth` of a law: A + B_eff K1, B_eff K2, B_eff u^C + B u_bar.
struct Applied {
  MatrixXd loop, matching;
  VectorXd offset;
};
Applied Apply(const HinfModel& model, const HinfAgentLaw& law, const std::vector<ActuatorFault>& truth) {
  const ChannelSets ch = AnalyseFaults(4, truth, 1.0);
  const MatrixXd Beff = EffectiveInputMatrix(model.B, ch);
  MatrixXd K1 = MatrixXd::Zero(4, 4), K2 = MatrixXd::Zero(4, 4);
  VectorXd uC = VectorXd::Zero(4);
  for (size_t j = 0; j < law.working.size(); ++j) {
    K1.row(law.working[j]) = law.K1r.row(static_cast<Eigen::Index>(j));
    K2.row(law.working[j]) = law.K2r.row(static_cast<Eigen::Index>(j));
    uC(law.working[j]) = law.uC(static_cast<Eigen::Index>(j));
  }
  return {model.A + Beff * K1, Beff * K2, Beff * uC + model.B * ch.stuck_value};
}

TEST(HinfSetReconfiguration, Follower2SetReportGivesOneLawValidForEveryMember) {
  const HinfModel model = SentrySpeedHeading();
  // What the own FDI reports for follower 2 (thruster 1 at 70 %, thruster 2 stuck at 1).
  const std::vector<ActuatorSetFault> sets = {SetFault({1, 3}, FaultType::kLoe, 0.85), SetFault({2, 4}, FaultType::kStuck, 0.5, 1.0)};
  const auto r = ReconfigureHinfAgentForSets(model, HinfAgentLaw{}, {}, sets);
  ASSERT_TRUE(r.applied) << r.reason;
  EXPECT_EQ(r.status, HinfStatus::kOk);
  ASSERT_EQ(r.checks.size(), 6u);  // 3 explanations of {1, 3} x 2 of {2, 4}
  for (const auto& c : r.checks) EXPECT_TRUE(c.ok) << c.name;
  // Every thruster is commanded, each pair alike.
  EXPECT_EQ(r.law.working, (std::vector<int>{0, 1, 2, 3}));
  EXPECT_LT((r.law.K1r.row(0) - r.law.K1r.row(2)).norm(), 1e-12 * r.law.K1r.norm());
  EXPECT_LT((r.law.K1r.row(1) - r.law.K1r.row(3)).norm(), 1e-12 * r.law.K1r.norm());
  // The applied loop is the same whichever member is the faulty one, and equals the certified design.
  const Applied a = Apply(model, r.law, {{1, FaultType::kLoe, 0.7, 0.0, 0.0}, {2, FaultType::kStuck, 1.0, 0.0, 1.0}});
  const Applied b = Apply(model, r.law, {{3, FaultType::kLoe, 0.7, 0.0, 0.0}, {4, FaultType::kStuck, 1.0, 0.0, 1.0}});
  EXPECT_LT((a.loop - b.loop).norm(), 1e-9 * a.loop.norm());
  EXPECT_LT((a.matching - b.matching).norm(), 1e-9 * std::max(1.0, a.matching.norm()));
  EXPECT_LT((a.offset - b.offset).norm(), 1e-9);
  EXPECT_LT((a.matching - model.B).norm(), 1e-9 * model.B.norm());  // (4.44) exact: Im B = Im Bhat_r
  EXPECT_LT(a.offset.norm(), 1e-12);                                // (4.36): the stuck thrust cancelled
  EXPECT_NEAR(r.checks[0].closed_loop_max_real, r.design.closed_loop_max_real, 1e-9);
  // The law of one guessed hypothesis ("2 stuck") is wrong when 4 is the stuck one: the stuck thrust
  // is no longer cancelled and the matching breaks.
  const auto guess = ReconfigureHinfAgent(model, HinfAgentLaw{}, testing::Agent2Faults());
  ASSERT_TRUE(guess.applied);
  const Applied wrong = Apply(model, guess.law, {{1, FaultType::kLoe, 0.7, 0.0, 0.0}, {4, FaultType::kStuck, 1.0, 0.0, 1.0}});
  EXPECT_GT(wrong.offset.norm(), 1e-4);
  EXPECT_GT((wrong.matching - model.B).norm(), 0.1 * model.B.norm());
}

TEST(HinfSetReconfiguration, Follower1OutageOfOneOfAPair) {
  const HinfModel model = SentrySpeedHeading();
  const auto r = ReconfigureHinfAgentForSets(model, HinfAgentLaw{}, {}, {SetFault({2, 4}, FaultType::kLoe, 0.5)});
  ASSERT_TRUE(r.applied) << r.reason;
  ASSERT_EQ(r.checks.size(), 3u);  // 2 out, 4 out, both at 50 %
  for (const auto& c : r.checks) EXPECT_TRUE(c.ok) << c.name;
  EXPECT_LT(r.design.closed_loop_max_real, 0.0);
  const Applied two = Apply(model, r.law, {{2, FaultType::kOutage, 1.0, 0.0, 0.0}});
  const Applied four = Apply(model, r.law, {{4, FaultType::kOutage, 1.0, 0.0, 0.0}});
  EXPECT_LT((two.loop - four.loop).norm(), 1e-9 * two.loop.norm());
  EXPECT_LT(Eigen::EigenSolver<MatrixXd>(four.loop).eigenvalues().real().maxCoeff(), 0.0);
  // B_eff: the pair at a = 1/2, so B_eff K1 is the loop of every hypothesis.
  EXPECT_NEAR(r.B_eff(0, 1), 0.5 * model.B(0, 1), 1e-15);
}

TEST(HinfSetReconfiguration, RefusesAndKeepsTheLawInForce) {
  const HinfModel model = SentrySpeedHeading();
  HinfAgentLaw current;
  current.gains.K1 = MatrixXd::Constant(4, 4, 3.0);
  // Not a set of identical columns.
  auto r = ReconfigureHinfAgentForSets(model, current, {}, {SetFault({1, 2}, FaultType::kLoe, 0.5)});
  EXPECT_FALSE(r.applied);
  EXPECT_NE(r.reason.find("separable"), std::string::npos) << r.reason;
  EXPECT_EQ(r.law.gains.K1, current.gains.K1);
  EXPECT_FALSE(r.law.reconfigured);
  // A member reported alone and in a set.
  r = ReconfigureHinfAgentForSets(model, current, {{2, FaultType::kOutage, 1.0, 0.0, 0.0}}, {SetFault({2, 4}, FaultType::kLoe, 0.5)});
  EXPECT_FALSE(r.applied);
  EXPECT_NE(r.reason.find("alone and in a set"), std::string::npos) << r.reason;
  // The LMI with a gain cap too tight to certify (docs/design/ch4.md §6.1): the reason, the law kept.
  HinfReconfigurationOptions tight;
  tight.gain_bound = 0.1;
  r = ReconfigureHinfAgentForSets(model, current, {}, {SetFault({1, 3}, FaultType::kLoe, 0.85), SetFault({2, 4}, FaultType::kStuck, 0.5, 1.0)},
                                  tight);
  EXPECT_FALSE(r.applied);
  EXPECT_NE(r.reason.find("law in force is kept"), std::string::npos) << r.reason;
  EXPECT_EQ(r.law.gains.K1, current.gains.K1);
}

}  // namespace
}  // namespace fdir::supervisor_free
