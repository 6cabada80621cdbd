// The chapter-4 vehicle law (agent/include/fdir/agent/laws/ch4_follower_law.h) in an in-process
// lockstep team on the section-4.3 scenarios: every follower's law from MakeVehicleLaw, the leader
// driven by the chapter-4 leader law u_0 = K1 x_0 + F0 r (docs/design/ch4.md §7; the runtime's
// leader-tracking law barely moves this model), each plant advanced by the exact zero-order hold
// with the true fault, only shared states exchanged, no disturbance. Scenario 2 recovers (surge
// within 10 % of the leader's), scenario 1 does not.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "fdir/agent/fault_monitor.h"
#include "fdir/agent/laws/ch4_follower_law.h"
#include "fdir/agent/laws/ch4_leader_law.h"
#include "fdir/agent/vehicle_law.h"
#include "fdir/runtime/conversions.h"
#include "fdir/scenario/ch4_inputs.h"
#include "fdir/scenario/graph_checks.h"
#include "fdir/scenario/scenario.h"
#include "supervisor_free/zero_order_hold.h"

namespace fdir::agent {
namespace {

namespace sf = supervisor_free;
using Eigen::VectorXd;

const std::string kDir = std::string(FDIR_SCENARIO_DIR) + "/ch4/";

struct TeamRun {
  double worst_relative_surge_error = 0.0;  // over the last 10 s ([90, 100] s), max over the judged followers
  double max_state = 0.0;
  double leader_max_surge = 0.0;
  int reconfigured = 0;
  // Own FDI (fdi.mode estimator): every report each follower's monitor issued, with its time.
  std::map<int, std::vector<fdi::FaultReport>> reports;
  std::map<int, double> first_detection;  // vehicle -> t of its first detection event
};

// `monitored`: the followers that run their own FDI (fdi.mode estimator; empty: all of them). The
// others keep their healthy law, as a follower whose FDI never reports does.
// `judged`: the followers whose surge error counts (empty: all).
TeamRun RunTeam(const scenario::Scenario& s, const std::vector<int>& monitored = {}, const std::vector<int>& judged = {}) {
  const bool own_fdi = s.fdi.mode == scenario::FdiMode::kEstimator;
  const double h = s.timing.control_period;
  const auto& model = s.ModelOf(0);
  const sf::ZeroOrderHold zoh = sf::DiscretizeZeroOrderHold(model.A, model.B, h);
  const sf::Graph graph = scenario::GraphOf(s);
  std::map<int, std::unique_ptr<VehicleLaw>> laws;
  std::map<int, VectorXd> x;
  std::map<int, VectorXd> sent;  // each vehicle's last command (what the FDI sees the plant hold)
  const int leader = *s.LeaderId();
  for (const auto& v : s.vehicles) {
    if (v.id != leader) laws[v.id] = MakeVehicleLaw(s, v.id);
    x[v.id] = v.x0;
  }
  const std::unique_ptr<VehicleLaw> leader_law = MakeVehicleLaw(s, leader);  // Ch4LeaderLaw
  std::map<int, std::unique_ptr<FaultMonitor>> monitors;
  if (own_fdi)
    for (const auto& [id, law] : laws)
      if (monitored.empty() || std::find(monitored.begin(), monitored.end(), id) != monitored.end())
        monitors[id] = MakeFaultMonitor(s, id);
  TeamRun run;
  const long steps = s.timing.Steps();
  for (long k = 0; k < steps; ++k) {
    const double t = k * h;
    std::map<int, SharedState> shared;
    for (const auto& [id, law] : laws) shared[id] = law->Share(x[id], t);
    shared[leader].x = x[leader];
    for (auto& [id, monitor] : monitors) {
      transport::Measurement meas;
      meas.vehicle = id;
      meas.step = k;
      meas.t = t;
      if (sent.count(id)) {  // the plant held last step's command, as in lockstep
        meas.held_step = k - 1;
        meas.m = static_cast<int32_t>(sent[id].size());
        runtime::CopyTo(sent[id], &meas.u_held);
      }
      const FaultMonitorOutput found = monitor->Observe(meas, x[id], {});
      for (const auto& e : found.news)
        if (e.kind == fdi::FdiEvent::Kind::kDetected && !run.first_detection.count(id)) run.first_detection[id] = e.t;
      if (!found.report) continue;
      run.reports[id].push_back(*found.report);
      run.reconfigured += laws[id]->Reconfigure(*found.report).status == sf::DesignStatus::kCertified;
    }
    if (!own_fdi && std::abs(t - 30.0) < 0.5 * h)  // oracle report at t_f + delay
      for (int id : {1, 2}) {
        fdi::FaultReport report;
        report.t_reported = t;
        for (const auto& f : s.faults)
          if (f.vehicle == id) {
            sf::ActuatorFault a;
            a.actuator = f.actuator;
            a.type = f.type;
            a.effectiveness = f.effectiveness;
            a.stuck_value = f.value.value_or(0.0);
            report.faults.push_back(a);
          }
        run.reconfigured += laws[id]->Reconfigure(report).status == sf::DesignStatus::kCertified;
      }
    std::map<int, VectorXd> u;
    {
      LawInput in;
      in.t = t;
      in.x = x[leader];
      u[leader] = leader_law->Step(in).u;
    }
    for (const auto& [id, law] : laws) {
      LawInput in;
      in.t = t;
      in.x = x[id];
      for (int j : sf::InNeighbours(graph, id)) in.neighbours.push_back(shared[j].x);
      for (const auto& e : graph.edges)
        if (e.from == leader && e.to == id) in.x_leader = shared[leader].x;
      u[id] = law->Step(in).u;
      if (monitors.count(id)) {
        u[id] += monitors[id]->Probe(t, static_cast<int>(u[id].size()));
        sent[id] = u[id];
      }
    }
    for (auto& [id, xi] : x) {
      VectorXd hcmd = u[id];
      for (const auto& f : s.faults) {
        if (f.vehicle != id || t < f.t) continue;
        if (f.type == sf::FaultType::kLoe) hcmd(f.actuator - 1) *= f.effectiveness;
        if (f.type == sf::FaultType::kOutage) hcmd(f.actuator - 1) = 0.0;
        if (f.type == sf::FaultType::kStuck) hcmd(f.actuator - 1) = f.value.value_or(0.0);
      }
      xi = zoh.Ad * xi + zoh.Bd * hcmd;
      run.max_state = std::max(run.max_state, xi.cwiseAbs().maxCoeff());
      if (id == leader) run.leader_max_surge = std::max(run.leader_max_surge, std::abs(xi(0)));
    }
    if (t >= s.timing.duration - 10.0)  // the last 10 s ([90, 100] s of the section-4.3 mission)
      for (const auto& [id, xi] : x)
        if (id != leader && (judged.empty() || std::find(judged.begin(), judged.end(), id) != judged.end()))
          run.worst_relative_surge_error =
              std::max(run.worst_relative_surge_error, std::abs(xi(0) - x[leader](0)) / std::abs(x[leader](0)));
  }
  return run;
}

TEST(Ch4FollowerLaw, SharesItsAuxiliaryStateAndDescribesTheDesign) {
  const scenario::Scenario s = scenario::LoadScenario(kDir + "s2_reconfiguration.yaml");
  Ch4FollowerLaw law(s, 3);
  EXPECT_EQ(law.Share(VectorXd::Constant(4, 9.0), 0.0).x, s.VehicleById(3).x0);
  EXPECT_FALSE(law.Share(VectorXd::Zero(4), 0.0).u0.has_value());
  EXPECT_NE(law.Describe().find("chapter-4"), std::string::npos);
  EXPECT_LT(law.certificate(), 0.0);
  EXPECT_EQ(law.Loop().K.rows(), 4);
}

TEST(Ch4LeaderLaw, ChosenForCh4HinfAndHoldsPiRAsAnEquilibrium) {
  const scenario::Scenario s = scenario::LoadScenario(kDir + "s2_reconfiguration.yaml");
  const std::unique_ptr<VehicleLaw> law = MakeVehicleLaw(s, 0);
  const auto* ch4 = dynamic_cast<const Ch4LeaderLaw*>(law.get());
  ASSERT_NE(ch4, nullptr) << law->Describe();
  EXPECT_FALSE(law->Reconfigurable());
  EXPECT_LT(law->certificate(), 0.0);  // A + B K0 Hurwitz
  const auto& m = s.ModelOf(0);
  // At t = 40 s the reference is 1 m/s: x = Pi r must be an equilibrium, A x + B u0 = 0.
  LawInput in;
  in.t = 40.0;
  in.x = ch4->law().Pi * s.reference->Evaluate(40.0);
  EXPECT_NEAR(in.x(0), 1.0, 1e-12);
  const ControlOutput out = law->Step(in);
  EXPECT_LT((m.A * in.x + m.B * out.u).norm(), 1e-9);
  EXPECT_LT(out.e.norm(), 1e-12);  // on the reference: no tracking error
  // The leader shares its real state and its input.
  const SharedState shared = law->Share(in.x, 40.0);
  EXPECT_EQ(shared.x, in.x);
  ASSERT_TRUE(shared.u0.has_value());
  EXPECT_LT((*shared.u0 - out.u).norm(), 1e-12);
  // Another method keeps the project's leader-tracking law.
  scenario::Scenario other = s;
  other.design.method = "ch3_cost";
  EXPECT_EQ(dynamic_cast<const Ch4LeaderLaw*>(MakeVehicleLaw(other, 0).get()), nullptr);
  EXPECT_FALSE(LeaderStateToEveryFollower(s));
  EXPECT_TRUE(LeaderStateToEveryFollower(other));
}

TEST(Ch4FollowerLaw, RefusesAControlPeriodBeyondTheSampledDataLimit) {
  scenario::Scenario s = scenario::LoadScenario(kDir + "s2_reconfiguration.yaml");
  s.timing.control_period = 0.05;
  try {
    Ch4FollowerLaw law(s, 1);
    ADD_FAILURE() << "accepted h = 0.05 s";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("the limit is"), std::string::npos) << e.what();
  }
}

// Scenario 2 with every follower's own FDI, the mission cut at 45 s (20 s after the faults; the
// whole 100 s gives the same reports at about 25 s of CPU). Thruster 2 out on follower 1 and, on
// follower 2, thruster 1 at 70 % and thruster 2 stuck at 1: with the members of a pair commanded
// alike no data tell them apart, and "one member out" and "one member stuck near 0" give the same
// data; the member test's zero-sum dither tells the member (docs/design/ch4.md §11.2), the sets are
// reported with it, both re-designs are certified, the team is back within 10 % and the healthy
// followers report nothing.
TEST(Ch4FollowerLaw, Scenario2RecoversWithItsOwnFdiReportingThrusterSets) {
  scenario::Scenario s = scenario::LoadScenario(kDir + "s2_reconfiguration.yaml");
  s.fdi.mode = scenario::FdiMode::kEstimator;
  s.timing.duration = 45.0;
  const TeamRun run = RunTeam(s);
  // Healthy followers: no report at all (no false alarm).
  for (int id : {3, 4, 5}) EXPECT_EQ(run.reports.count(id), 0u) << "vehicle " << id;
  // Every report names sets only (no single fault).
  for (const auto& [id, reports] : run.reports)
    for (const auto& r : reports) EXPECT_TRUE(r.faults.empty()) << "vehicle " << id << " named actuator " << r.faults[0].actuator;
  ASSERT_EQ(run.reports.count(1), 1u);
  ASSERT_EQ(run.reports.count(2), 1u);
  // Follower 1: thruster 2 out = the set {2, 4} at half its effectiveness, member 2.
  const fdi::FaultReport& r1 = run.reports.at(1).back();
  ASSERT_EQ(r1.sets.size(), 1u);
  EXPECT_EQ(r1.sets[0].actuators, (std::vector<int>{2, 4}));
  EXPECT_EQ(r1.sets[0].type, sf::FaultType::kLoe);
  EXPECT_NEAR(r1.sets[0].effectiveness, 0.5, 0.03);
  EXPECT_EQ(r1.sets[0].member, 2);
  // Follower 2: thruster 1 at 70 % = {1, 3} at 0.85; thruster 2 stuck at 1 = {2, 4}, one member stuck at 1.
  const fdi::FaultReport& r2 = run.reports.at(2).back();
  ASSERT_EQ(r2.sets.size(), 2u);
  for (const auto& set : r2.sets) {
    if (set.actuators == std::vector<int>{1, 3}) {
      EXPECT_EQ(set.type, sf::FaultType::kLoe);
      EXPECT_NEAR(set.effectiveness, 0.85, 0.03);
      EXPECT_EQ(set.member, 1);
    } else {
      EXPECT_EQ(set.actuators, (std::vector<int>{2, 4}));
      EXPECT_EQ(set.type, sf::FaultType::kStuck);
      EXPECT_NEAR(set.stuck_value, 1.0, 0.3);
      EXPECT_EQ(set.member, 2);
    }
  }
  for (int id : {1, 2}) {
    ASSERT_EQ(run.first_detection.count(id), 1u);
    EXPECT_GT(run.first_detection.at(id), 25.0);
    EXPECT_LT(run.first_detection.at(id), 27.0);
    const fdi::FaultReport& r = run.reports.at(id).back();
    EXPECT_LT(r.t_reported, 25.0 + 20.0);  // bounded by the member test's max_time
    EXPECT_GT(r.probe_energy, 0.0);
  }
  EXPECT_EQ(run.reconfigured, 2);
  EXPECT_LT(run.worst_relative_surge_error, 0.10);
  std::printf("own FDI: detection at %.2f s (f. 1), %.2f s (f. 2); reports at %.2f s, %.2f s; {2,4} a = %.4f member %d (f. 1); "
              "dither energy %.4g / %.4g over %.2f / %.2f s; worst surge error over [35, 45] s %.4g\n",
              run.first_detection.at(1), run.first_detection.at(2), r1.t_reported, r2.t_reported, r1.sets[0].effectiveness,
              r1.sets[0].member, r1.probe_energy, r2.probe_energy, r1.probe_time, r2.probe_time, run.worst_relative_surge_error);
}

TEST(Ch4FollowerLaw, Scenario2RecoversAndScenario1DoesNot) {
  const TeamRun s2 = RunTeam(scenario::LoadScenario(kDir + "s2_reconfiguration.yaml"));
  EXPECT_EQ(s2.reconfigured, 2);
  EXPECT_LT(s2.worst_relative_surge_error, 0.10);
  EXPECT_GT(s2.leader_max_surge, 1.4);  // the leader follows the 1.5 m/s reference
  const TeamRun s1 = RunTeam(scenario::LoadScenario(kDir + "s1_no_reconfiguration.yaml"));
  EXPECT_EQ(s1.reconfigured, 0);
  EXPECT_GT(s1.worst_relative_surge_error, 0.10);
  std::printf("scenario 2: worst surge error %.4g, max |x| %.3g, leader max surge %.3g; scenario 1: %.4g, max |x| %.3g\n",
              s2.worst_relative_surge_error, s2.max_state, s2.leader_max_surge, s1.worst_relative_surge_error, s1.max_state);
}

}  // namespace
}  // namespace fdir::agent
