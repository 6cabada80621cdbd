// The estimator fault monitor surfaces the FDI's data gaps to the agent (which logs them) and
// raises no fault from them.
#include <cmath>
#include <limits>
#include <string>

#include <gtest/gtest.h>

#include "fdir/agent/fault_monitor.h"
#include "fdir/runtime/conversions.h"
#include "fdir/scenario/scenario.h"
#include "supervisor_free/zero_order_hold.h"

namespace fdir::agent {
namespace {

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
