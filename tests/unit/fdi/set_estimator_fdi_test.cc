// The estimator FDI on a model with identical columns of B (fdi/set_estimator_fdi.h): the section-4.3
// Sentry, thrusters 1 = 3 and 2 = 4.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <utility>
#include <stdexcept>

#include <algorithm>
#include <optional>
#include <string>
#include <vector>

#include "fdi/set_estimator_fdi.h"
#include "supervisor_free/actuator_sets.h"
#include "supervisor_free/riccati.h"
#include "fdi/zero_order_hold.h"

namespace fdi {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

MatrixXd SentryA() {
  return (MatrixXd(4, 4) << -0.0401, 0, 0, 0, 0, -0.709, -0.648, 0, 0, -1.770, 1.414, 0, 0, 0, 1.00, 0).finished();
}
MatrixXd SentryB() {
  return 1e-3 * (MatrixXd(4, 4) << 0.44, 0.44, 0.44, 0.44, 0.06, -0.06, 0.06, -0.06, 0.49, -0.49, 0.49, -0.49, 0, 0, 0, 0).finished();
}
MatrixXd SentryBw() { return (MatrixXd(4, 1) << 0.023, 0.017, 0.03, 0).finished(); }
VectorXd SpeedHeadingNoise() { return (VectorXd(4) << 0.005, 0.005, 0.0005, 0.001).finished(); }

TEST(StabilisingInjection, MovesOnlyTheUnstableModes) {
  const MatrixXd A = SentryA();
  const MatrixXd L = StabilisingInjection(A, 1.0);
  Eigen::VectorXd re = Eigen::EigenSolver<MatrixXd>(A - L).eigenvalues().real();
  std::sort(re.data(), re.data() + re.size());
  // eig(A) = {-1.1554, -0.0401, 0, 1.8604}: the heading mode moves to -1, the rest stays.
  EXPECT_NEAR(re(0), -1.1554, 1e-3);
  EXPECT_NEAR(re(1), -1.0, 1e-9);
  EXPECT_NEAR(re(2), -0.0401, 1e-9);
  EXPECT_NEAR(re(3), 0.0, 1e-9);
  EXPECT_TRUE(StabilisingInjection(-MatrixXd::Identity(3, 3)).isZero(0.0));
  EXPECT_THROW(StabilisingInjection(A, 0.0), std::invalid_argument);
}

TEST(SetEstimatorFdi, RefusesParallelColumnsAndAPresetStuckGain) {
  MatrixXd B = SentryB();
  B.col(3) *= 2.0;  // parallel to column 2, not identical
  EXPECT_THROW(SetEstimatorFdi(SentryA(), B, SentryBw(), 0.01, SpeedHeadingNoise()), std::invalid_argument);
  EstimatorFdiConfig c;
  c.stuck_gain = {0.5, 0.5};
  EXPECT_THROW(SetEstimatorFdi(SentryA(), SentryB(), SentryBw(), 0.01, SpeedHeadingNoise(), c), std::invalid_argument);
  EXPECT_THROW(SetEstimatorFdi(SentryA(), SentryB(), SentryBw(), 0.01, SpeedHeadingNoise(), {}, 0.0), std::invalid_argument);
}

// Open loop at cruise (22.8 per thruster, every thruster alike, with a slow common-mode wave), the
// true plant by the exact ZOH; thruster 4 fails at t = 2 s. (Open loop, the heading mode diverges
// after the fault, which also makes the other pair suspect for a while; the closed-loop team run is
// Ch4FollowerLaw.DISABLED_Scenario2RecoversWithItsOwnFdiReportingThrusterSets.)
TEST(SetEstimatorFdi, NamesTheSetNeverOneThruster) {
  const double h = 0.01;
  const MatrixXd A = SentryA(), B = SentryB();
  const ZeroOrderHold zoh = DiscretizeZeroOrderHold(A, B, h);
  SetEstimatorFdi fdi(A, B, SentryBw(), h, SpeedHeadingNoise(), {}, 10.0);
  EXPECT_EQ(fdi.sets(), (std::vector<std::vector<int>>{{1, 3}, {2, 4}}));
  VectorXd x = VectorXd::Zero(4);
  x(0) = 1.0;
  VectorXd sent;
  bool detected_set = false;
  for (int k = 0; k <= 500; ++k) {
    const double t = k * h;
    fdi.Observe(t, x, sent);
    for (const FdiEvent& e : fdi.TakeEvents()) {
      EXPECT_GE(e.t, 2.0) << "event before the fault";
      // Every event names a set (here every actuator is in one), by its first member.
      ASSERT_EQ(e.set.size(), 2u) << "an event that names no set";
      EXPECT_EQ(e.actuator, e.set.front());
      detected_set = detected_set || (e.kind != FdiEvent::Kind::kCleared && e.set == std::vector<int>{2, 4});
    }
    if (auto r = fdi.Update()) {
      EXPECT_TRUE(r->faults.empty()) << "named actuator " << r->faults[0].actuator;
      for (const auto& s : r->sets) EXPECT_EQ(s.actuators.size(), 2u);
    }
    if (t < 2.0) {
      EXPECT_TRUE(fdi.ProbingSignal(t).isZero(0.0));
    } else {
      // The common dither is split evenly between the members of a set; the member test adds a
      // zero-sum part of +-5 (amplitude 0.5 in units of 10) on a set it tests.
      const VectorXd d = fdi.ProbingSignal(t);
      for (const auto& [a, b] : {std::pair{0, 2}, std::pair{1, 3}}) {
        const double diff = std::fabs(d(b) - d(a));
        EXPECT_TRUE(diff < 1e-12 || std::fabs(diff - 10.0) < 1e-9) << "members " << a + 1 << ", " << b + 1 << ": " << diff;
      }
    }
    VectorXd u = VectorXd::Constant(4, 22.8 + 2.0 * std::sin(0.8 * t)) + fdi.ProbingSignal(t);
    sent = u;
    VectorXd applied = u;
    if (t >= 2.0) applied(3) = 0.0;
    x = zoh.Ad * x + zoh.Bd * applied;
  }
  EXPECT_TRUE(detected_set);
  // Both members carry the set's status: which one failed cannot be told.
  EXPECT_EQ(fdi.status()[1].state, fdi.status()[3].state);
  EXPECT_EQ(fdi.status()[0].state, fdi.status()[2].state);
  EXPECT_NE(fdi.status()[1].state, ChannelState::kHealthy);
}

// The member test (docs/design/ch4.md §11.2) in a closed loop at cruise: surge held at 1 m/s, yaw
// rate and heading by differential thrust (every member of a set commanded alike, as the chapter-4
// laws do), the true plant by the exact ZOH, noise-free; the fault at kFaultAt (after the detector's
// 5 s window has filled).
constexpr double kFaultAt = 6.0;
// u = 22.8 - K (x - x_ref): an LQR gain (Q = I, R = 1e-6 I), whose rows are equal for identical
// columns (members commanded alike) and whose gain margin keeps the loop stable with one member lost.
MatrixXd CruiseGain() {
  const MatrixXd B = SentryB();
  const auto care = fdir::supervisor_free::SolveCare(SentryA(), B, MatrixXd::Identity(4, 4), 1e-6 * MatrixXd::Identity(4, 4));
  return 1e6 * B.transpose() * care.P;
}

struct MemberRun {
  std::vector<FaultReport> reports;
  std::vector<FdiEvent> classified;     // kClassified events of a set (the set's, and the member test's)
  MemberTestStatus set24, set13;
  double max_member_dither = 0.0;       // max |d_k - d_l| / 2 over a set's members
  double last_dither13_t = -1.0, last_dither24_t = -1.0;  // newest time with a member part on {1, 3}, {2, 4}
  double probe_energy = 0.0;
};

MemberRun RunMemberCase(int actuator, double gamma, std::optional<double> stuck, double seconds, MemberTestConfig mc = {}) {
  const double h = 0.01;
  const MatrixXd A = SentryA(), B = SentryB();
  const ZeroOrderHold zoh = DiscretizeZeroOrderHold(A, B, h);
  SetEstimatorFdi fdi(A, B, SentryBw(), h, SpeedHeadingNoise(), {}, 10.0, mc);
  const MatrixXd K = CruiseGain();
  MatrixXd Bf = B;
  Bf.col(actuator - 1) *= stuck ? 0.0 : gamma;
  for (const MatrixXd& b : {B, Bf})
    EXPECT_LT(Eigen::EigenSolver<MatrixXd>(A - b * K).eigenvalues().real().maxCoeff(), -0.01) << "the test loop is not stable";
  VectorXd x = VectorXd::Zero(4), sent, x_ref = VectorXd::Zero(4);
  x(0) = 1.0, x_ref(0) = 1.0;
  MemberRun run;
  for (int k = 0; k * h <= seconds; ++k) {
    const double t = k * h;
    fdi.Observe(t, x, sent);
    for (const FdiEvent& e : fdi.TakeEvents())
      if (e.kind == FdiEvent::Kind::kClassified && !e.set.empty()) run.classified.push_back(e);
    if (auto r = fdi.Update()) run.reports.push_back(*r);
    const VectorXd d = fdi.ProbingSignal(t);
    const double member_part = std::max(std::fabs(d(1) - d(3)), std::fabs(d(0) - d(2))) / 2.0;
    run.max_member_dither = std::max(run.max_member_dither, member_part);
    if (d(0) != d(2)) run.last_dither13_t = t;
    if (d(1) != d(3)) run.last_dither24_t = t;
    VectorXd u = VectorXd::Constant(4, 22.8) - K * (x - x_ref) + d;
    sent = u;
    VectorXd applied = u;
    if (t >= kFaultAt) applied(actuator - 1) = stuck ? *stuck : gamma * u(actuator - 1);
    x = zoh.Ad * x + zoh.Bd * applied;
  }
  run.set13 = fdi.member_tests()[0];
  run.set24 = fdi.member_tests()[1];
  run.probe_energy = fdi.probe_energy();
  return run;
}

// One thruster out, either of a pair, or stuck, or at a loss: the dither tells which member, the
// set is reported with it, and the class of that member is right. Without the dither the same data
// leave "which member" open (the set is all the report may say).
TEST(SetEstimatorFdi, MemberTestTellsWhichThrusterOfThePairFailed) {
  struct Case {
    int actuator;
    double gamma;
    std::optional<double> stuck;
    fdir::supervisor_free::FaultType type;
  };
  using FT = fdir::supervisor_free::FaultType;
  for (const Case& c : {Case{2, 0.0, std::nullopt, FT::kOutage}, Case{4, 0.0, std::nullopt, FT::kOutage},
                        Case{3, 0.6, std::nullopt, FT::kLoe}, Case{2, 0.0, 10.0, FT::kStuck}}) {
    SCOPED_TRACE("thruster " + std::to_string(c.actuator));
    const MemberRun run = RunMemberCase(c.actuator, c.gamma, c.stuck, kFaultAt + 16.0);
    const MemberTestStatus& ms = c.actuator % 2 == 0 ? run.set24 : run.set13;
    ASSERT_EQ(ms.outcome, MemberTestStatus::Outcome::kMember) << ToString(ms.outcome);
    EXPECT_EQ(ms.member, c.actuator);
    EXPECT_EQ(ms.type, c.type);
    if (c.type == FT::kLoe) {
      EXPECT_NEAR(ms.effectiveness, c.gamma, 0.05);
    }
    if (c.type == FT::kStuck) {
      EXPECT_NEAR(ms.stuck_value, *c.stuck, 1.0);
    }
    EXPECT_GT(ms.t_decided, kFaultAt + MemberTestConfig{}.min_time);
    EXPECT_LT(ms.t_decided, kFaultAt + MemberTestConfig{}.max_time);
    ASSERT_FALSE(run.reports.empty());
    const FaultReport& r = run.reports.back();
    EXPECT_TRUE(r.faults.empty());
    ASSERT_EQ(r.sets.size(), 1u);
    EXPECT_EQ(r.sets[0].member, c.actuator);
    EXPECT_EQ(r.sets[0].type, c.type == FT::kOutage ? FT::kLoe : c.type);  // one member out = the set at 1/2
    if (c.type == FT::kOutage) {
      EXPECT_DOUBLE_EQ(r.sets[0].effectiveness, 0.5);
    }
    if (c.type == FT::kLoe) {
      EXPECT_NEAR(r.sets[0].effectiveness, (1.0 + c.gamma) / 2.0, 0.03);
    }
    // The open hypotheses shrink to that member's.
    const auto hyps = fdir::supervisor_free::SetHypotheses(4, r.sets[0]);
    ASSERT_EQ(hyps.size(), 1u);
    EXPECT_EQ(hyps[0].at(0).actuator, c.actuator);
    // The decision is an event naming the member and its set.
    EXPECT_TRUE(std::any_of(run.classified.begin(), run.classified.end(), [&](const FdiEvent& e) {
      return e.actuator == c.actuator && e.t == ms.t_decided && e.set == (c.actuator % 2 == 0 ? std::vector<int>{2, 4} : std::vector<int>{1, 3});
    }));
    // Bounded: +-5 per member, and only between the detection and the decision.
    EXPECT_NEAR(run.max_member_dither, 5.0, 1e-9);
    EXPECT_LE(c.actuator % 2 == 0 ? run.last_dither24_t : run.last_dither13_t, ms.t_decided);
    // The healthy pair (suspected for a while through the loop's coupling) names no member.
    const MemberTestStatus& other = c.actuator % 2 == 0 ? run.set13 : run.set24;
    EXPECT_NE(other.outcome, MemberTestStatus::Outcome::kMember) << "member " << other.member << " of the healthy pair";
    EXPECT_GT(r.probe_energy, 0.0);
    std::printf("thruster %d: member test decided %.2f s after the fault (contrast %.3f), dither energy %.4g\n", c.actuator,
                ms.t_decided - kFaultAt, ms.contrast.at(1), r.probe_energy);
  }
}

// Both members at the same loss: the zero-sum dither has no effect at all (the contrast is 0), so
// "which member" has no answer and none is given; the set stays the report.
TEST(SetEstimatorFdi, MemberTestNamesNoMemberWhenTheMembersAreAlike) {
  const double h = 0.01;
  const MatrixXd A = SentryA(), B = SentryB();
  const ZeroOrderHold zoh = DiscretizeZeroOrderHold(A, B, h);
  SetEstimatorFdi fdi(A, B, SentryBw(), h, SpeedHeadingNoise(), {}, 10.0);
  const MatrixXd K = CruiseGain();
  VectorXd x = VectorXd::Zero(4), sent, x_ref = VectorXd::Zero(4);
  x(0) = 1.0, x_ref(0) = 1.0;
  for (int k = 0; k * h <= kFaultAt + 23.0; ++k) {
    const double t = k * h;
    fdi.Observe(t, x, sent);
    fdi.TakeEvents();
    if (auto r = fdi.Update())
      for (const auto& set : r->sets) {
        EXPECT_EQ(set.member, 0) << "named member " << set.member;
      }
    VectorXd u = VectorXd::Constant(4, 22.8) - K * (x - x_ref) + fdi.ProbingSignal(t);
    sent = u;
    VectorXd applied = u;
    if (t >= kFaultAt) applied(1) *= 0.5, applied(3) *= 0.5;
    x = zoh.Ad * x + zoh.Bd * applied;
  }
  const MemberTestStatus& ms = fdi.member_tests()[1];
  std::printf("both at 50 %%: member test %s, contrast %.4f +- %.4f\n", ToString(ms.outcome), ms.contrast.at(1), ms.contrast_std.at(1));
  EXPECT_NE(ms.outcome, MemberTestStatus::Outcome::kMember);
  EXPECT_NE(ms.outcome, MemberTestStatus::Outcome::kOpen);  // stopped: decided alike, or at max_time
  ASSERT_EQ(ms.contrast.size(), 2u);
  EXPECT_NEAR(ms.contrast[1], 0.0, 0.05);
  const VectorXd d_end = fdi.ProbingSignal(kFaultAt + 23.0);
  EXPECT_LT(std::fabs(d_end(1) - d_end(3)), 1e-12);  // no member dither after the test
}

// Impose (the member test's way into the inner estimator) refuses what Decide would never make.
TEST(EstimatorFdi, ImposeRefusesABadChannelOrFault) {
  EstimatorFdi fdi(-MatrixXd::Identity(4, 4), 1e3 * SentryB().leftCols(2), SentryBw(), 0.01, SpeedHeadingNoise());
  fdir::supervisor_free::ActuatorFault f;
  f.type = fdir::supervisor_free::FaultType::kLoe;
  f.effectiveness = 0.5;
  EXPECT_THROW(fdi.Impose(3, 0.0, f, 1.0), std::invalid_argument);
  EXPECT_THROW(fdi.Impose(1, 0.0, f, 1.5), std::invalid_argument);
  f.effectiveness = 1.0;
  EXPECT_THROW(fdi.Impose(1, 0.0, f, 1.0), std::invalid_argument);
  f.type = fdir::supervisor_free::FaultType::kNone;
  EXPECT_THROW(fdi.Impose(1, 0.0, f, 1.0), std::invalid_argument);
  // A valid one is in force at once and reported.
  f.type = fdir::supervisor_free::FaultType::kOutage;
  fdi.Impose(2, 0.0, f, 0.9);
  const auto r = fdi.Update();
  ASSERT_TRUE(r.has_value());
  ASSERT_EQ(r->faults.size(), 1u);
  EXPECT_EQ(r->faults[0].actuator, 2);
  EXPECT_EQ(r->faults[0].type, fdir::supervisor_free::FaultType::kOutage);
}

TEST(SetEstimatorFdi, RefusesABadMemberTestConfiguration) {
  auto make = [](MemberTestConfig mc) { SetEstimatorFdi(SentryA(), SentryB(), SentryBw(), 0.01, SpeedHeadingNoise(), {}, 10.0, mc); };
  MemberTestConfig mc;
  mc.amplitude = -1.0;
  try {
    make(mc);
    ADD_FAILURE() << "a negative amplitude was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("member.amplitude"), std::string::npos) << e.what();
  }
  mc = {};
  mc.min_time = 30.0;  // beyond max_time 20
  EXPECT_THROW(make(mc), std::invalid_argument);
  mc = {};
  mc.tolerance = 0.0;
  EXPECT_THROW(make(mc), std::invalid_argument);
  mc = {};
  mc.amplitude = 0.0;  // off: allowed
  EXPECT_NO_THROW(make(mc));
}

}  // namespace
}  // namespace fdi
