// Chapter 4 reconfiguration R1-R10 and the Cases I-V analysis (supervisor_free/hinf_reconfiguration.h,
// hinf_analysis.h) on the section-4.3 faults, including the decoupling property z = C xi^f = 0.
#include "supervisor_free/hinf_reconfiguration.h"

#include <cmath>

#include <gtest/gtest.h>

#include "case_study_ch4.h"
#include "supervisor_free/hinf_analysis.h"
#include "supervisor_free/zero_order_hold.h"

namespace fdir::supervisor_free {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;
using testing::Agent1Faults;
using testing::Agent2Faults;
using testing::SentrySpeedHeading;

const HinfHealthyDesign& Healthy() {
  static const HinfHealthyDesign d = [] {
    HinfHealthyOptions o;
    o.u0_bound = 93.0;
    return DesignHinfHealthy(SentrySpeedHeading(), testing::Ch4Graph(), o);
  }();
  return d;
}

// What the plant applies for a command u under the true fault: h = Gamma u on R, u_s on S, 0 on O.
VectorXd Apply(const std::vector<ActuatorFault>& truth, const VectorXd& u) {
  VectorXd h = u;
  for (const auto& f : truth) {
    const int k = f.actuator - 1;
    if (f.type == FaultType::kLoe) h(k) *= f.effectiveness;
    if (f.type == FaultType::kOutage) h(k) = 0.0;
    if (f.type == FaultType::kStuck) h(k) = f.stuck_value;
  }
  return h;
}

// One faulty follower and its auxiliary system, both advanced by the exact ZOH at h with the command
// held, as the runtime does; u^a is a prescribed signal (the neighbours' effect). Returns max |z|
// over [0, T] and the final xi.
struct AgentRun {
  double max_z = 0.0;
  double max_xi = 0.0;
  VectorXd xi;
};
AgentRun Simulate(const HinfAgentLaw& law, const std::vector<ActuatorFault>& truth, const VectorXd& xi0, double T,
             double h = 0.01) {
  const HinfModel m = SentrySpeedHeading();
  const ZeroOrderHold zoh = DiscretizeZeroOrderHold(m.A, m.B, h);
  VectorXd xa = (VectorXd(4) << 1.0, 0.0, 0.0, 0.2).finished();
  VectorXd x = xa + xi0;
  AgentRun run;
  for (int k = 0; k * h < T; ++k) {
    const double t = k * h;
    // A cruise input plus a turn: exercises both the common and the differential mode.
    VectorXd ua = VectorXd::Constant(4, 22.78);
    ua += 5.0 * std::sin(0.7 * t) * (VectorXd(4) << 1, -1, 1, -1).finished();
    const VectorXd u = law.Command(x - xa, ua);
    x = zoh.Ad * x + zoh.Bd * Apply(truth, u);
    xa = zoh.Ad * xa + zoh.Bd * ua;
    run.max_z = std::max(run.max_z, std::abs((m.C * (x - xa))(0)));
    run.max_xi = std::max(run.max_xi, (x - xa).norm());
  }
  run.xi = x - xa;
  return run;
}

HinfAgentLaw HealthyLaw(int index) {
  HinfAgentLaw law;
  law.gains = Healthy().AgentGains(index);
  return law;
}

TEST(HinfReconfiguration, Agent2LoeAndStuckMatchesTheReference) {
  const HinfModel m = SentrySpeedHeading();
  const auto r = DesignHinfReconfiguration(m, Agent2Faults());
  ASSERT_TRUE(r.ok()) << r.reason;
  EXPECT_EQ(r.working, (std::vector<int>{0, 2, 3}));
  EXPECT_EQ(r.stuck, (std::vector<int>{1}));
  EXPECT_TRUE(r.outage.empty());
  EXPECT_EQ(r.v_star.dimension(), 3);  // Ker C: surge is the only row outside V*
  EXPECT_NEAR((r.T.transpose() * r.T - MatrixXd::Identity(4, 4)).norm(), 0.0, 1e-12);
  EXPECT_LT(r.output_leak, 1e-12);
  // R5: Im B = Im Bhat_r, so the matching is exact on the whole space, not only outside V*.
  EXPECT_TRUE(r.exact_matching);
  EXPECT_NEAR((r.B_r_hat * r.K2r - m.B).norm() / m.B.norm(), 0.0, 1e-9);
  // R6: the stuck thruster 2 is cancelled exactly by thruster 4 (same column): u^C = -1 on it.
  EXPECT_TRUE(r.stuck_exact);
  EXPECT_EQ(r.stuck_method, StuckMethod::kExact);
  EXPECT_NEAR((r.B_s * VectorXd::Constant(1, 1.0) + r.B_r_hat * r.uC).norm(), 0.0, 1e-15);
  // R7/R8: the regularised SDP (sigma_u = 1e3, y_b = 1, x_lo = 0.1): alpha = 884 in the reference.
  EXPECT_NEAR(r.alpha, 884.0, 0.01 * 884.0);
  EXPECT_NEAR(r.gamma_f, 1.0 / std::sqrt(r.alpha), 1e-12);
  EXPECT_EQ(r.sdp_variables, 20 - 3);  // 20 scalars minus the 1 x 3 equality (4.47)
  // R9: (4.47) holds, and the poles are the reference's [-7, -0.59].
  EXPECT_LT(r.equality_residual, 1e-8);
  Eigen::EigenSolver<MatrixXd> es(m.A + r.B_r_hat * r.K1r);
  EXPECT_NEAR(es.eigenvalues().real().maxCoeff(), -0.59, 0.02);
  EXPECT_NEAR(es.eigenvalues().real().minCoeff(), -7.0, 0.3);
  EXPECT_GT(r.K1r.norm(), 5e3);
  EXPECT_LT(r.K1r.norm(), 2e4);
  EXPECT_TRUE(r.certified);
}

TEST(HinfReconfiguration, Agent1OutageIsCertified) {
  const HinfModel m = SentrySpeedHeading();
  const auto r = DesignHinfReconfiguration(m, Agent1Faults());
  ASSERT_TRUE(r.ok()) << r.reason;
  EXPECT_EQ(r.outage, (std::vector<int>{1}));
  EXPECT_EQ(r.uC.norm(), 0.0);
  EXPECT_TRUE(r.exact_matching);
  EXPECT_LT(r.closed_loop_max_real, -0.5);
  // Thrusters 1/3 share a column: the allocation is not unique, what the actuators produce is.
  EXPECT_NEAR((r.B_r_hat * r.K2r - m.B).norm() / m.B.norm(), 0.0, 1e-9);
}

TEST(HinfReconfiguration, LiteralLmiNeedsTheGainCap) {
  // (4.45) as printed: the supremum of alpha (~1364) is approached only with unbounded gains.
  const HinfModel m = SentrySpeedHeading();
  HinfReconfigurationOptions literal;
  literal.regularise = false;
  const auto lit = DesignHinfReconfiguration(m, Agent2Faults(), literal);
  const auto reg = DesignHinfReconfiguration(m, Agent2Faults());
  ASSERT_TRUE(reg.ok()) << reg.reason;
  EXPECT_GT(lit.alpha, reg.alpha);
  EXPECT_NEAR(lit.alpha, 1364.0, 0.02 * 1364.0);
  EXPECT_GT(lit.K1r.norm(), 100.0 * reg.K1r.norm());
  // The literal gains are unusable at the control period of 0.01 s: the sampled loop (exact ZOH)
  // is unstable, the regularised one is not.
  auto sampled_radius = [&](const HinfReconfiguration& r) {
    const ZeroOrderHold zoh = DiscretizeZeroOrderHold(m.A, r.B_r_hat, 0.01);
    return Eigen::EigenSolver<MatrixXd>(zoh.Ad + zoh.Bd * r.K1r, false).eigenvalues().cwiseAbs().maxCoeff();
  };
  EXPECT_GT(sampled_radius(lit), 1.0);
  EXPECT_LT(sampled_radius(reg), 1.0);
  // alpha grows with the cap y_b; y_b = 0.3 gives a smaller alpha and smaller gains...
  HinfReconfigurationOptions tight;
  tight.gain_bound = 0.3;
  const auto t = DesignHinfReconfiguration(m, Agent2Faults(), tight);
  ASSERT_TRUE(t.ok()) << t.reason;
  EXPECT_LT(t.alpha, reg.alpha);
  EXPECT_LT(t.K1r.norm(), reg.K1r.norm());
  // ...and y_b = 0.1 leaves no H-infinity bound (alpha < 0): the certificate refuses it and the
  // agent keeps the law in force.
  tight.gain_bound = 0.1;
  const auto refused = ReconfigureHinfAgent(m, HinfAgentLaw{}, Agent2Faults(), tight);
  EXPECT_EQ(refused.status, HinfStatus::kCertificateFailed) << refused.reason;
  EXPECT_FALSE(refused.applied);
  EXPECT_FALSE(refused.law.reconfigured);
  EXPECT_NE(refused.reason.find("alpha"), std::string::npos) << refused.reason;
}

TEST(HinfReconfiguration, DecouplingZIsZeroAfterAnExactReconfiguration) {
  // Theorem 4.2: exact FDI, no disturbance, xi^f(t_r) in V*: the faulty agent's surge equals its
  // auxiliary surge at every sample, whatever u^a does, while the heading error (in V*) is nonzero.
  const HinfModel m = SentrySpeedHeading();
  const auto result = ReconfigureHinfAgent(m, HealthyLaw(1), Agent2Faults());
  ASSERT_TRUE(result.applied) << result.reason;
  const VectorXd xi0 = (VectorXd(4) << 0.0, 0.05, -0.02, 0.1).finished();  // in V* = {u = 0}
  const AgentRun exact = Simulate(result.law, Agent2Faults(), xi0, 30.0);
  EXPECT_LT(exact.max_z, 1e-10);
  EXPECT_GT(exact.max_xi, 0.05);
  EXPECT_LT(exact.xi.norm(), 1e-3);  // and the V* part decays with A + B_r K1r
  // The same law with a wrong effectiveness estimate (scenario 3) does not decouple...
  const auto wrong = ReconfigureHinfAgent(m, HealthyLaw(1), Agent2Faults(0.6, 0.9));
  ASSERT_TRUE(wrong.applied) << wrong.reason;
  EXPECT_GT(Simulate(wrong.law, Agent2Faults(), xi0, 30.0).max_z, 1e-4);
  // ...and the healthy law through the faulty actuators (scenario 1) diverges.
  const AgentRun none = Simulate(HealthyLaw(1), Agent2Faults(), xi0, 60.0);
  EXPECT_GT(none.max_z, 1.0);
}

TEST(HinfReconfiguration, FailuresKeepTheLawInForce) {
  const HinfModel m = SentrySpeedHeading();
  // Every actuator lost: invalid report.
  std::vector<ActuatorFault> all;
  for (int k = 1; k <= 4; ++k) all.push_back({k, FaultType::kOutage, 1.0, 0.0, 0.0});
  auto res = ReconfigureHinfAgent(m, HealthyLaw(0), all);
  EXPECT_FALSE(res.applied);
  EXPECT_EQ(res.status, HinfStatus::kInvalidInput);
  EXPECT_FALSE(res.law.reconfigured);
  EXPECT_NE(res.reason.find("kept"), std::string::npos) << res.reason;
  // An infeasible LMI: X >= 1e6 I with gains capped at 1e-12 cannot satisfy Theta + X X < 0.
  HinfReconfigurationOptions impossible;
  impossible.x_lower = 1e6;
  impossible.gain_bound = 1e-12;
  res = ReconfigureHinfAgent(m, HealthyLaw(0), Agent1Faults(), impossible);
  EXPECT_FALSE(res.applied);
  EXPECT_EQ(res.status, HinfStatus::kLmiInfeasible) << res.reason;
  EXPECT_FALSE(res.law.reconfigured);
  EXPECT_EQ(res.law.Command(VectorXd::Ones(4), VectorXd::Zero(4)), HealthyLaw(0).gains.K1 * VectorXd::Ones(4));
  // A matched disturbance is refused here too.
  HinfModel matched = m;
  matched.Bw = m.B.col(0);
  EXPECT_EQ(DesignHinfReconfiguration(matched, Agent1Faults()).status, HinfStatus::kMatchedDisturbance);
}

TEST(HinfAnalysis, CaseIVToleranceUsesSigmaMax) {
  const HinfModel m = SentrySpeedHeading();
  const auto r = DesignHinfReconfiguration(m, Agent2Faults());
  ASSERT_TRUE(r.ok()) << r.reason;
  const LoeTolerance tol = AnalyseLoeTolerance(m, r);
  ASSERT_EQ(tol.status, HinfStatus::kOk) << tol.reason;
  EXPECT_EQ(tol.actuators, (std::vector<int>{1}));
  EXPECT_NEAR(tol.epsilon_bar, 0.0696, 0.002);
  // The printed sigma_min form claims a range 30 times larger (> 1: even Gamma <= 0).
  EXPECT_GT(tol.epsilon_bar_sigma_min, 1.0);
  // The sigma_max bound is sufficient: every true Gamma within it keeps the loop stable.
  for (double g : {0.7 - tol.epsilon_bar, 0.7 + tol.epsilon_bar}) {
    MatrixXd Br;
    VectorXd us;
    ASSERT_TRUE(TrueFaultInputs(m, r, Agent2Faults(g, 1.0), &Br, &us).empty());
    EXPECT_LT(AnalyseRecoveryRate(m, r, Agent2Faults(g, 1.0)).max_real, 0.0);
  }
  // Healthy channels only: no LOE actuator to bound.
  EXPECT_EQ(AnalyseLoeTolerance(m, DesignHinfReconfiguration(m, Agent1Faults())).status, HinfStatus::kInvalidInput);
}

TEST(HinfAnalysis, CaseIIIOffsetOfScenario3MatchesTheSimulation) {
  const HinfModel m = SentrySpeedHeading();
  const auto wrong = DesignHinfReconfiguration(m, Agent2Faults(0.6, 0.9));
  ASSERT_TRUE(wrong.ok()) << wrong.reason;
  const VectorXd ua = VectorXd::Constant(4, 22.78);
  const SteadyOffset off = AnalyseSteadyOffset(m, wrong, Agent2Faults(), ua);
  ASSERT_EQ(off.status, HinfStatus::kOk) << off.reason;
  EXPECT_GT(std::abs(off.z_ss(0)), 1e-4);
  // Exact estimates: no offset.
  const auto exact = DesignHinfReconfiguration(m, Agent2Faults());
  EXPECT_LT(AnalyseSteadyOffset(m, exact, Agent2Faults(), ua).z_ss.norm(), 1e-9);
  // Simulated steady state of xi' = A_c xi + (B_r K2r - B) u^a + eta agrees.
  MatrixXd Br;
  VectorXd us;
  ASSERT_TRUE(TrueFaultInputs(m, wrong, Agent2Faults(), &Br, &us).empty());
  const MatrixXd Ac = m.A + Br * wrong.K1r;
  const VectorXd w = (Br * wrong.K2r - m.B) * ua + off.eta;
  const ZeroOrderHold zoh = DiscretizeZeroOrderHold(Ac, w, 0.01);
  VectorXd xi = VectorXd::Zero(4);
  for (int k = 0; k < 6000; ++k) xi = zoh.Ad * xi + zoh.Bd.col(0);
  EXPECT_NEAR((m.C * xi)(0), off.z_ss(0), 1e-6 * std::max(1.0, std::abs(off.z_ss(0))));
  // A wrong fault location is refused.
  EXPECT_EQ(AnalyseSteadyOffset(m, wrong, Agent1Faults(), ua).status, HinfStatus::kInvalidInput);
}

TEST(HinfAnalysis, CaseVRecoveryDelay) {
  const HinfModel m = SentrySpeedHeading();
  const auto& h = Healthy();
  ASSERT_TRUE(h.ok()) << h.reason;
  const VectorXd xa = (VectorXd(4) << 1.0, 0, 0, 0).finished();
  const VectorXd ua = VectorXd::Constant(4, 0.0401 / (4 * 0.44e-3));
  const VectorXd xmax = (VectorXd(4) << 2.0, 1.0, 1.0, 1.0).finished();
  const RecoveryDelay agent2 = AnalyseRecoveryDelay(m, h.K1, Agent2Faults(), xa, xa, ua, xmax, 0.01, 300.0);
  ASSERT_EQ(agent2.status, HinfStatus::kOk) << agent2.reason;
  EXPECT_NEAR(agent2.max_real, 0.111, 2e-3);
  ASSERT_TRUE(agent2.reached);
  EXPECT_GT(agent2.delay, 0.0);
  EXPECT_LT(agent2.delay, 300.0);
  // A larger envelope tolerates a longer delay; with the healthy actuators nothing is ever left.
  const VectorXd wide = 10.0 * xmax;
  EXPECT_GT(AnalyseRecoveryDelay(m, h.K1, Agent2Faults(), xa, xa, ua, wide, 0.01, 300.0).delay, agent2.delay);
  const RecoveryDelay healthy = AnalyseRecoveryDelay(m, h.K1, {}, xa, xa, ua, xmax, 0.01, 300.0);
  EXPECT_FALSE(healthy.reached);
  EXPECT_TRUE(std::isinf(healthy.delay));
}

TEST(HinfAnalysis, GammaHatSweepOfScenario3) {
  const HinfModel m = SentrySpeedHeading();
  const std::vector<double> grid = {0.3, 0.5, 0.6, 0.7, 0.8, 0.87, 0.95, 1.0};
  const GammaSweep sweep = SweepLoeEstimate(m, Agent2Faults(0.6, 0.9), Agent2Faults(), 1, grid);
  ASSERT_EQ(sweep.status, HinfStatus::kOk) << sweep.reason;
  ASSERT_EQ(sweep.points.size(), grid.size());
  for (const auto& p : sweep.points) EXPECT_TRUE(p.stable()) << p.gamma_hat << " " << p.true_max_real;
  // This design family stays stable past the thesis' observed threshold 0.87 (not reproduced).
  EXPECT_EQ(sweep.stable_low, 0.3);
  EXPECT_EQ(sweep.stable_high, 1.0);
  EXPECT_TRUE(sweep.contiguous);
  EXPECT_LE(sweep.consistent_low, 0.7);
  EXPECT_GE(sweep.consistent_high, 0.7);
  EXPECT_EQ(SweepLoeEstimate(m, Agent1Faults(), Agent2Faults(), 1, grid).status, HinfStatus::kInvalidInput);
}

}  // namespace
}  // namespace fdir::supervisor_free
