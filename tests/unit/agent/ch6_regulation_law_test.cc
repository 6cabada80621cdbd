// The chapter-6 vehicle law driven through the VehicleLaw interface only (Share, Step,
// Reconfigure), one law per vehicle of scenarios/ch6/ch6_B_d3.yaml and the exo-system's law (the
// pinned vehicle gets its w(t_k) as it would from the wire), against exact (ZOH) plants:
// the team regulates to the ramp, the faults of scenario B unsettle it, the on-line re-designs from
// the fault reports recover it, and a report the vehicle cannot reconfigure leaves its gains as they were.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <memory>
#include <vector>

#include <unsupported/Eigen/MatrixFunctions>

#include "fdir/agent/laws/ch6_exo_law.h"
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
  // The exo-system is a source like a neighbour: its w(t_k) goes to the pinned vehicles only.
  const std::unique_ptr<VehicleLaw> exo = MakeVehicleLaw(s, s.exo->id);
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
    const VectorXd w = exo->Share(VectorXd(), t).x;
    std::vector<SharedState> shared;
    for (size_t i = 0; i < ids.size(); ++i) shared.push_back(laws[i]->Share(x[i], t));
    double err = 0.0;
    for (size_t i = 0; i < ids.size(); ++i) {
      LawInput in;
      in.t = t;
      in.x = x[i];
      if (sf::LocalRowsOf(graph, ids[i]).pinning > 0) in.x_leader = w;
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

TEST(Ch6ExoLaw, SharesTheExactExoStateAndIsHeardByThePinnedVehiclesOnly) {
  const scenario::Scenario s = scenario::LoadScenario(kB);  // ramp S = [[0, 1], [0, 0]], w0 = [0, 0.1], edge [0, 1]
  const std::unique_ptr<VehicleLaw> law = MakeVehicleLaw(s, s.exo->id);
  const auto* exo = dynamic_cast<const Ch6ExoLaw*>(law.get());
  ASSERT_NE(exo, nullptr) << "MakeVehicleLaw(exo.id) is not the exo-system's law";
  EXPECT_FALSE(law->Reconfigurable());
  EXPECT_EQ(exo->pinned(), std::vector<int>{1});
  EXPECT_NE(law->Describe().find("vehicle(s) 1"), std::string::npos) << law->Describe();
  // Exact at every step, whatever the step: the ramp's closed form w(t) = [w0_1 + t w0_2, w0_2], also
  // at the end of a 300-s mission (step 15000 of 20 ms), where integrating over the steps would drift.
  for (long k : {0L, 1L, 2500L, 15000L}) {
    const double t = static_cast<double>(k) * s.timing.control_period;
    const SharedState shared = law->Share(VectorXd::Constant(4, 7.0), t);  // no plant: x is ignored
    ASSERT_EQ(shared.x.size(), 2);
    EXPECT_FALSE(shared.u0.has_value());
    EXPECT_NEAR(shared.x(0), s.exo->w0(0) + t * s.exo->w0(1), 1e-12 * (1.0 + t));
    EXPECT_NEAR(shared.x(1), s.exo->w0(1), 1e-15);
  }
  LawInput in;
  in.t = 1.0;
  EXPECT_EQ(law->Step(in).u.size(), 0);  // it commands nothing
  EXPECT_THROW(law->Reconfigure(fdi::FaultReport{}), std::logic_error);
}

TEST(Ch6ExoLaw, AnExoHeardByNoVehicleIsRefusedWithTheReason) {
  scenario::Scenario s = scenario::LoadScenario(kB);
  std::erase_if(s.topology.edges, [&](const auto& e) { return e.first == s.exo->id; });
  try {
    Ch6ExoLaw law(s);
    FAIL() << "an exo-system that pins no vehicle was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("exo node 0 is heard by no vehicle"), std::string::npos) << e.what();
  }
}

TEST(Ch6RegulationLaw, APinnedVehicleUsesTheExoStateThatArrivedAndRefusesToStepWithoutIt) {
  const scenario::Scenario s = scenario::LoadScenario(kB);
  const VectorXd x = (VectorXd(4) << 0.1, -0.2, 3.0, 0.05).finished();
  LawInput in;
  in.t = 2.0;
  in.x = x;
  in.neighbours = {VectorXd::Zero(2)};  // vehicle 1 hears vehicle 5
  Ch6RegulationLaw pinned(s, 1);
  try {
    pinned.Step(in);
    FAIL() << "a pinned vehicle stepped without the exo state";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("vehicle 1 is pinned but no exo state w arrived for t = 2"), std::string::npos)
        << e.what();
  }
  in.x_leader = VectorXd::Zero(3);
  EXPECT_THROW(pinned.Step(in), std::invalid_argument);  // r = 2
  // e_1 = LL_11 y_1 - y_5 - R w: the w given, not one the vehicle evaluates (two laws, same state).
  Ch6RegulationLaw other(s, 1);
  in.x_leader = (VectorXd(2) << 0.2, 0.1).finished();
  const ControlOutput a = pinned.Step(in);
  in.x_leader = (VectorXd(2) << 1.2, 0.1).finished();
  const ControlOutput b = other.Step(in);
  ASSERT_EQ(a.e.size(), 1);
  EXPECT_NEAR(a.e(0) - b.e(0), 1.0, 1e-12);
  EXPECT_EQ(pinned.exo_samples(), 1);
  // An unpinned vehicle needs no exo state and counts none.
  Ch6RegulationLaw unpinned(s, 2);
  LawInput in2;
  in2.t = 2.0;
  in2.x = x;
  in2.neighbours = {VectorXd::Zero(2), VectorXd::Zero(2)};
  EXPECT_NO_THROW(unpinned.Step(in2));
  EXPECT_EQ(unpinned.exo_samples(), 0);
}

}  // namespace
}  // namespace fdir::agent
