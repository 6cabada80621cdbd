// The estimator fault monitor (agent/src/fault_monitor.cc): fed the command the plant says it held,
// and surfacing the FDI's data gaps to the agent (which logs them) without raising a fault from them.
#include <cmath>
#include <limits>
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

}  // namespace
}  // namespace fdir::agent
