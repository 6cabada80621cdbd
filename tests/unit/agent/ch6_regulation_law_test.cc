// The chapter-6 vehicle law driven through the VehicleLaw interface only (Share, Step,
// Reconfigure), one law per vehicle of scenarios/ch6/ch6_B_d3.yaml, against exact (ZOH) plants:
// the team regulates to the ramp, the faults of scenario B unsettle it, the on-line re-designs from
// the fault reports recover it, and a report the vehicle cannot reconfigure leaves its gains as they were.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <memory>
#include <vector>

#include <unsupported/Eigen/MatrixFunctions>

#include "fdir/agent/laws/ch6_regulation_law.h"
#include "fdir/scenario/graph_checks.h"
#include "fdir/scenario/scenario.h"
#include "supervisor_free/design_error.h"
#include "supervisor_free/zero_order_hold.h"

namespace fdir::agent {
namespace {

namespace sf = supervisor_free;
using Eigen::MatrixXd;
using Eigen::VectorXd;

const std::string kB = std::string(FDIR_SCENARIO_DIR) + "/ch6/ch6_B_d3.yaml";

sf::ZeroOrderHold Plant(const scenario::Model& m, const std::vector<sf::ActuatorFault>& faults, double h) {
  const sf::ChannelSets ch = sf::AnalyseFaults(m.m(), faults, 1.0);
  return sf::DiscretizeZeroOrderHold(m.A, sf::EffectiveInputMatrix(m.B, ch), h);
}

struct LawRun {
  double before_fault = 0.0, peak = 0.0, final_error = 0.0;
  bool reconfigured = true;
};

LawRun Simulate(bool reconfigure, double T) {
  const scenario::Scenario s = scenario::LoadScenario(kB);
  const double h = s.timing.control_period;
  const std::vector<int> ids = s.VehicleIds();
  const sf::Graph graph = scenario::GraphOf(s);
  std::vector<std::unique_ptr<Ch6RegulationLaw>> laws;
  std::vector<sf::ZeroOrderHold> plants;
  std::vector<VectorXd> x;
  std::map<int, std::vector<sf::ActuatorFault>> faults;
  for (const scenario::Fault& f : s.faults) faults[f.vehicle].push_back({f.actuator, f.type, f.effectiveness});
  for (int id : ids) {
    laws.push_back(std::make_unique<Ch6RegulationLaw>(s, id));
    plants.push_back(Plant(s.ModelOf(id), {}, h));
    x.push_back(s.VehicleById(id).x0);
  }
  LawRun run;
  const long steps = std::lround(T / h), k_f = std::lround(50.0 / h), k_r = std::lround((50.0 + s.fdi.delay) / h);
  for (long k = 0; k <= steps; ++k) {
    const double t = k * h;
    if (k == k_f)
      for (size_t i = 0; i < ids.size(); ++i)
        if (faults.count(ids[i])) plants[i] = Plant(s.ModelOf(ids[i]), faults[ids[i]], h);
    if (k == k_r && reconfigure)
      for (size_t i = 0; i < ids.size(); ++i) {
        if (!faults.count(ids[i])) continue;
        fdi::FaultReport report;
        report.t_fault = 50.0;
        report.t_reported = t;
        report.faults = faults[ids[i]];
        const auto r = laws[i]->Reconfigure(report);
        EXPECT_EQ(r.status, sf::DesignStatus::kCertified) << r.message;
        run.reconfigured &= r.status == sf::DesignStatus::kCertified;
      }
    std::vector<SharedState> shared;
    for (size_t i = 0; i < ids.size(); ++i) shared.push_back(laws[i]->Share(x[i], t));
    double err = 0.0;
    for (size_t i = 0; i < ids.size(); ++i) {
      LawInput in;
      in.t = t;
      in.x = x[i];
      for (int j : sf::InNeighbours(graph, ids[i])) in.neighbours.push_back(shared[static_cast<size_t>(sf::FollowerIndex(graph, j))].x);
      const ControlOutput out = laws[i]->Step(in);
      err = std::max(err, out.e.cwiseAbs().maxCoeff());
      x[i] = plants[i].Ad * x[i] + plants[i].Bd * out.u;
    }
    if (t >= 45.0 && t < 50.0) run.before_fault = std::max(run.before_fault, err);
    if (t >= 50.0) run.peak = std::max(run.peak, err);
    if (t >= T - 10.0) run.final_error = std::max(run.final_error, err);
  }
  return run;
}

TEST(Ch6RegulationLaw, RecoversFromScenarioBThroughItsFaultReports) {
  const LawRun healed = Simulate(true, 300.0);
  EXPECT_TRUE(healed.reconfigured);
  EXPECT_GT(healed.peak, healed.before_fault);
  EXPECT_LT(healed.final_error, 1e-2 * healed.peak);
  const LawRun broken = Simulate(false, 100.0);
  EXPECT_GT(broken.final_error, 1e3 * broken.before_fault);  // healthy gains on the faulty plants diverge
}

TEST(Ch6RegulationLaw, SharesOutputsOnlyAndKeepsItsGainWhenItCannotReconfigure) {
  const scenario::Scenario s = scenario::LoadScenario(kB);
  Ch6RegulationLaw law(s, 2);
  const VectorXd x = (VectorXd(4) << 0.1, -0.2, 3.0, 0.05).finished();
  const SharedState shared = law.Share(x, 0.0);
  ASSERT_EQ(shared.x.size(), 2);  // [y; yhat], m = 1
  EXPECT_DOUBLE_EQ(shared.x(0), 3.0);
  EXPECT_LT(law.certificate(), 0.0);
  const runtime::LoopInForce before = law.Loop();
  fdi::FaultReport report;
  report.faults = {{1, sf::FaultType::kOutage}, {2, sf::FaultType::kOutage}};
  const auto r = law.Reconfigure(report);
  EXPECT_EQ(r.status, sf::DesignStatus::kUncertified);
  EXPECT_NE(r.message.find("every actuator is lost"), std::string::npos) << r.message;
  EXPECT_TRUE(law.Loop().K.isApprox(before.K, 0.0));
  EXPECT_NE(law.Describe().find("chapter-6"), std::string::npos);
}

TEST(Ch6RegulationLaw, RefusesAControlPeriodItsNeighbourhoodCannotTake) {
  scenario::Scenario s = scenario::LoadScenario(kB);
  s.timing.control_period = 1.0;
  try {
    Ch6RegulationLaw law(s, 2);
    FAIL() << "a 1-s control period was accepted";
  } catch (const sf::DesignError& e) {
    EXPECT_NE(std::string(e.what()).find("timing.control_period: control period h = 1 s too long for vehicles {1, 2, 4}"),
              std::string::npos)
        << e.what();
  }
  s.timing.control_period = 0.02;
  EXPECT_NO_THROW(Ch6RegulationLaw(s, 2));
}

}  // namespace
}  // namespace fdir::agent
