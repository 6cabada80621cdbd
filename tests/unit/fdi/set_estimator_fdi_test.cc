// The estimator FDI on a model with identical columns of B (fdi/set_estimator_fdi.h): the section-4.3
// Sentry, thrusters 1 = 3 and 2 = 4.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "fdi/set_estimator_fdi.h"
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
      // The dither is split evenly between the members of a set: they stay commanded alike.
      const VectorXd d = fdi.ProbingSignal(t);
      EXPECT_EQ(d(1), d(3));
      EXPECT_EQ(d(0), d(2));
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

}  // namespace
}  // namespace fdi
