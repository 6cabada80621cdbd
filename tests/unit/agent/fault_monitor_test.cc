// The estimator fault monitor (agent/src/fault_monitor.cc): fed the command the plant says it held,
// and surfacing the FDI's data gaps to the agent (which logs them) without raising a fault from them.
#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <random>
#include <string>

#include <gtest/gtest.h>
#include <unsupported/Eigen/MatrixFunctions>

#include "fdir/agent/fault_monitor.h"
#include "fdir/runtime/conversions.h"
#include "fdir/scenario/scenario.h"
#include "supervisor_free/zero_order_hold.h"

namespace fdir::agent {
namespace {

// Realtime with slow links: the first commands reach the plant late, so several measurements in a
// row say "no command held yet" (held_step -1, u_held zero). The monitor takes that zero as the
// applied command; it neither throws (it did: "u_commanded_prev has size 0") nor reports a fault.
TEST(EstimatorMonitor, MeasurementsBeforeTheFirstHeldCommandUseTheZeroThePlantHeld) {
  const scenario::Scenario s = scenario::LoadScenario(std::string(FDIR_SCENARIO_DIR) + "/ch3_leader_follower.yaml");
  ASSERT_EQ(s.fdi.mode, scenario::FdiMode::kEstimator);
  const int id = 3;
  const auto monitor = MakeFaultMonitor(s, id);
  const auto& model = s.ModelOf(id);
  const Eigen::VectorXd x0 = s.vehicles[static_cast<size_t>(id)].x0;
  const double h = s.timing.control_period;
  int news = 0;
  for (int k = 0; k < 5; ++k) {
    transport::Measurement m;
    m.vehicle = id;
    m.step = k;
    m.t = k * h;
    m.held_step = -1;
    m.m = static_cast<int32_t>(model.m());
    runtime::CopyTo(Eigen::VectorXd::Zero(model.m()), &m.u_held);
    // The motion of the free vehicle under u = 0 (exactly what the plant did).
    const Eigen::VectorXd x = (model.A * (k * h)).exp() * x0;
    FaultMonitorOutput out;
    ASSERT_NO_THROW(out = monitor->Observe(m, x, {})) << "step " << k;
    news += static_cast<int>(out.news.size());
    EXPECT_FALSE(out.report.has_value()) << "step " << k;
  }
  EXPECT_EQ(news, 0);
  // A wrong input count from the plant is refused, naming the field.
  transport::Measurement bad;
  bad.step = 5;
  bad.t = 5 * h;
  bad.m = -1;
  try {
    monitor->Observe(bad, x0, {});
    FAIL() << "accepted Measurement.m = -1";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("Measurement.m"), std::string::npos) << e.what();
  }
}

TEST(FaultMonitor, EstimatorReportsADataGapAndRaisesNoFaultFromIt) {
  const scenario::Scenario s = scenario::LoadScenario(std::string(FDIR_SCENARIO_DIR) + "/ch3_leader_follower.yaml");
  ASSERT_EQ(s.fdi.mode, scenario::FdiMode::kEstimator);
  const int id = 1;
  const auto monitor = MakeFaultMonitor(s, id);
  const auto& model = s.ModelOf(id);
  const double h = s.timing.control_period;
  const auto zoh = fdir::supervisor_free::DiscretizeZeroOrderHold(model.A, model.B, h);
  Eigen::VectorXd x = (Eigen::VectorXd(4) << 0, 0, 500, 0).finished();
  int gaps = 0, events = 0, reports = 0;
  for (long k = 0; k < 600; ++k) {
    const double t = k * h;
    const Eigen::Vector2d u(0.1 * std::sin(0.3 * t), 0.1 * std::cos(0.2 * t));
    transport::Measurement m;
    m.vehicle = id;
    m.step = k;
    m.t = t;
    if (k > 0) {
      m.held_step = k - 1;
      m.m = 2;
      const Eigen::Vector2d held(0.1 * std::sin(0.3 * (t - h)), 0.1 * std::cos(0.2 * (t - h)));
      runtime::CopyTo(held, &m.u_held);
    }
    Eigen::VectorXd y = x;
    if (t >= 10.0 && t < 11.0) y(0) = std::numeric_limits<double>::quiet_NaN();  // a heave-velocity dropout
    const FaultMonitorOutput out = monitor->Observe(m, y, {});
    for (const auto& gap : out.gaps) {
      ++gaps;
      EXPECT_NEAR(gap.t_begin, 10.0 - h, 1e-9);
      EXPECT_NEAR(gap.t_end, 11.0, 1e-9);
      EXPECT_FALSE(gap.reason.empty());
    }
    events += static_cast<int>(out.news.size());
    reports += out.report.has_value();
    x = zoh.Ad * x + zoh.Bd * u;
  }
  EXPECT_EQ(gaps, 1);
  EXPECT_EQ(events, 0);
  EXPECT_EQ(reports, 0);
}

// fdi.excitation (default true): the excitation on suspicion (fdi::WithExcitationOnSuspicion). On noisy
// measurements of a healthy vehicle the monitor then asks for a dither now and then, bounded by
// 0.15 rad and never raising a fault; with `fdi.excitation: false` it never does.
TEST(EstimatorMonitor, TheScenarioSwitchesTheExcitationOnSuspicion) {
  scenario::Scenario s = scenario::LoadScenario(std::string(FDIR_SCENARIO_DIR) + "/ch3_leader_follower.yaml");
  ASSERT_TRUE(s.fdi.excitation);  // the default
  const int id = 1;
  const auto& model = s.ModelOf(id);
  const double h = s.timing.control_period;
  const auto zoh = fdir::supervisor_free::DiscretizeZeroOrderHold(model.A, model.B, h);
  for (const bool on : {false, true}) {
    s.fdi.excitation = on;
    const auto monitor = MakeFaultMonitor(s, id);
    std::mt19937_64 rng(17);
    std::normal_distribution<double> normal;
    const Eigen::Vector4d noise(0.005, 0.0005, 0.01, 0.001);  // fdi::DefaultNoiseStd()
    Eigen::VectorXd x = (Eigen::VectorXd(4) << 0, 0, 500, 0).finished();
    Eigen::VectorXd held = Eigen::VectorXd::Zero(2);
    int dithered = 0, events = 0;
    double peak = 0.0;
    for (long k = 0; k < 2400; ++k) {  // 120 s
      const double t = k * h;
      transport::Measurement m;
      m.vehicle = id;
      m.step = k;
      m.t = t;
      if (k > 0) {
        m.held_step = k - 1;
        m.m = 2;
        runtime::CopyTo(held, &m.u_held);
      }
      Eigen::VectorXd y = x;
      for (int i = 0; i < 4; ++i) y(i) += noise(i) * normal(rng);
      events += static_cast<int>(monitor->Observe(m, y, {}).news.size());
      // The agent's command: its law's (a slow sinusoid here) plus the dither the monitor asks for.
      const Eigen::VectorXd probe = monitor->Probe(t, 2);
      dithered += probe.squaredNorm() > 0;
      peak = std::max(peak, probe.cwiseAbs().maxCoeff());
      held = Eigen::Vector2d(0.05 * std::sin(0.3 * t), 0.05 * std::cos(0.2 * t)) + probe;
      x = zoh.Ad * x + zoh.Bd * held;
    }
    EXPECT_EQ(events, 0) << on;
    if (on) {
      EXPECT_GT(dithered, 0);
      EXPECT_LE(peak, fdi::EstimatorFdiConfig{}.probe_amplitude_max);
    } else {
      EXPECT_EQ(dithered, 0);
    }
  }
}

// Realtime under load: the agent computes only the newest of a backlog of measurements. Fed only the
// computed ones, the FDI sees a data gap before every one of them and detects nothing (the outage of
// the stern plane below: no report in 40 s, gaps all the time); fed through SkippedMeasurements it
// sees every step, so its reports are those of a monitor fed every step (lockstep), bit for bit:
// the outage of actuator 2 is reported as an outage, with no data gap.
struct OutageRun {
  std::vector<fdi::FaultReport> reports;
  int gaps = 0;
};
enum class Feed { kEveryStep, kComputedOnly, kSkippedThenComputed };

OutageRun RunOutageUnderBacklog(Feed feed) {
  const scenario::Scenario s = scenario::LoadScenario(std::string(FDIR_SCENARIO_DIR) + "/ch3_leader_follower.yaml");
  const int id = 4;
  const auto monitor = MakeFaultMonitor(s, id);
  const auto& model = s.ModelOf(id);
  const double h = s.timing.control_period;
  const auto zoh = fdir::supervisor_free::DiscretizeZeroOrderHold(model.A, model.B, h);
  const double t_fault = 20.0;
  SkippedMeasurements skipped;
  OutageRun run;
  Eigen::VectorXd x = (Eigen::VectorXd(4) << 0, 0, 500, 0).finished();
  auto command = [](double t) { return Eigen::Vector2d(0.1 * std::sin(0.3 * t), 0.1 * std::cos(0.2 * t)); };
  for (long k = 0; k < 1200; ++k) {
    const double t = k * h;
    transport::Measurement m;
    m.vehicle = id;
    m.step = k;
    m.t = t;
    m.n = 4;
    runtime::CopyTo(x, &m.x);
    if (k > 0) {
      m.held_step = k - 1;
      m.m = 2;
      runtime::CopyTo(Eigen::VectorXd(command(t - h)), &m.u_held);
    }
    // From 10 s on the agent keeps up with one step in three (two skipped before each computed one).
    const bool computed = t < 10.0 || k % 3 == 0;
    std::optional<FaultMonitorOutput> out;
    if (feed == Feed::kEveryStep) out = monitor->Observe(m, x, {});
    else if (!computed) {
      if (feed == Feed::kSkippedThenComputed) skipped.Skip(m);
    } else if (feed == Feed::kComputedOnly) out = monitor->Observe(m, x, {});
    else out = skipped.ObserveThrough(*monitor, m, x);
    if (out) {
      run.gaps += static_cast<int>(out->gaps.size());
      if (out->report) run.reports.push_back(*out->report);
    }
    // The plant applies the command it holds; from t_fault on actuator 2 applies nothing.
    Eigen::Vector2d applied = command(t);
    if (t >= t_fault) applied(1) = 0.0;
    x = zoh.Ad * x + zoh.Bd * applied;
  }
  return run;
}

TEST(SkippedMeasurements, TheFdiOfAnAgentThatFallsBehindSeesEveryStepAndFindsTheOutage) {
  const OutageRun every = RunOutageUnderBacklog(Feed::kEveryStep);
  const OutageRun computed_only = RunOutageUnderBacklog(Feed::kComputedOnly);
  const OutageRun through = RunOutageUnderBacklog(Feed::kSkippedThenComputed);
  // The reference: every step seen; the outage is reported, as an outage of actuator 2.
  ASSERT_FALSE(every.reports.empty());
  const fdi::FaultReport& first = every.reports.front();
  ASSERT_EQ(first.faults.size(), 1u);
  EXPECT_EQ(first.faults[0].actuator, 2);
  EXPECT_EQ(first.faults[0].type, supervisor_free::FaultType::kOutage);
  EXPECT_NEAR(first.t_fault, 20.0, 0.5);
  EXPECT_LT(first.t_reported, 30.0);
  EXPECT_EQ(every.gaps, 0);
  // The old agent (computed steps only): a gap before every computed step, nothing found.
  EXPECT_GT(computed_only.gaps, 100);
  EXPECT_TRUE(computed_only.reports.empty());
  // Skipped steps fed first: the same reports as the reference, no gap.
  EXPECT_EQ(through.gaps, 0);
  ASSERT_EQ(through.reports.size(), every.reports.size());
  for (size_t r = 0; r < every.reports.size(); ++r) {
    EXPECT_EQ(through.reports[r].t_fault, every.reports[r].t_fault) << "report " << r;
    EXPECT_EQ(through.reports[r].t_reported, every.reports[r].t_reported) << "report " << r;
    ASSERT_EQ(through.reports[r].faults.size(), every.reports[r].faults.size()) << "report " << r;
    for (size_t f = 0; f < every.reports[r].faults.size(); ++f) {
      EXPECT_EQ(through.reports[r].faults[f].actuator, every.reports[r].faults[f].actuator);
      EXPECT_EQ(through.reports[r].faults[f].type, every.reports[r].faults[f].type);
    }
  }
}

TEST(SkippedMeasurements, StepsAtOrAfterTheComputedOneAreNotSeenAndTheOracleIsRefused) {
  const scenario::Scenario s = scenario::LoadScenario(std::string(FDIR_SCENARIO_DIR) + "/ch3_leader_follower.yaml");
  const auto monitor = MakeFaultMonitor(s, 1);
  const double h = s.timing.control_period;
  const Eigen::VectorXd x = (Eigen::VectorXd(4) << 0, 0, 500, 0).finished();
  auto measurement = [&](long k) {
    transport::Measurement m;
    m.vehicle = 1;
    m.step = k;
    m.t = k * h;
    m.n = 4;
    runtime::CopyTo(x, &m.x);
    m.m = 2;
    m.held_step = k - 1;
    return m;
  };
  SkippedMeasurements skipped;
  skipped.Skip(measurement(2));
  skipped.Skip(measurement(1));
  skipped.Skip(measurement(1));  // a duplicate
  skipped.Skip(measurement(3));  // not before the computed step
  // Steps 1, 2, 3 seen once, in order: an out-of-order or repeated sample would be a data gap.
  const FaultMonitorOutput out = skipped.ObserveThrough(*monitor, measurement(3), x);
  EXPECT_TRUE(out.gaps.empty());
  EXPECT_EQ(skipped.size(), 0u);
  const FaultMonitorOutput next = skipped.ObserveThrough(*monitor, measurement(4), x);
  EXPECT_TRUE(next.gaps.empty());

  scenario::Scenario oracle = s;
  oracle.fdi.mode = scenario::FdiMode::kOracle;
  const auto oracle_monitor = MakeFaultMonitor(oracle, 1);
  SkippedMeasurements for_oracle;
  try {
    for_oracle.ObserveThrough(*oracle_monitor, measurement(1), x);
    FAIL() << "the oracle monitor took a step without its fault log";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("oracle"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace fdir::agent
