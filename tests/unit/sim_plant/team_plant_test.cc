// TeamPlant: faults act on schedule and channel by channel (thesis §2.4).
#include <gtest/gtest.h>

#include "fdir/sim_plant/fault_validation.h"
#include "fdir/sim_plant/team_plant.h"

#include <cmath>
#include <string>

namespace fdir::sim_plant {
namespace {

// A leader and one follower on a double integrator with two inputs; `limits` is appended to the
// model (", u_max: [...]"), `faults` replaces the fault list.
scenario::Scenario TwoVehicles(const std::string& limits = "",
                               const std::string& faults = R"(
  - {t: 0.3, vehicle: 1, actuator: 1, type: loe, effectiveness: 0.5}
  - {t: 0.3, vehicle: 1, actuator: 2, type: stuck}
  - {t: 0.5, vehicle: 1, actuator: 1, type: outage}
  - {t: 0.7, vehicle: 1, actuator: 1, type: clear})") {
  return scenario::ParseScenario(R"(
name: t
timing: {control_period: 0.1, duration: 10}
models:
  m: {A: [[0, 1], [0, 0]], B: [[0, 0], [1, 1]])" + limits + R"(}
vehicles:
  - {id: 0, role: leader, model: m, x0: [0, 0]}
  - {id: 1, model: m, x0: [1, 0]}
leader: {reference: {points: [[0, 0, 0]]}}
topology: {edges: [[0, 1]]}
faults:)" + faults + "\n");
}

TEST(TeamPlant, FaultsActFromTheirStepChannelByChannel) {
  TeamPlant plant(TwoVehicles());
  Eigen::VectorXd u(2);
  u << 2.0, 4.0;
  std::vector<Eigen::VectorXd> applied;
  for (int k = 0; k < 8; ++k) {
    const auto faults = plant.ApplyDueFaults();
    if (k == 3) {
      EXPECT_EQ(faults.size(), 2u);
    }
    plant.SetCommand(1, u * (k + 1));
    applied.push_back(plant.Advance()[1].u_applied);
  }
  EXPECT_DOUBLE_EQ(applied[2](0), 6.0);        // healthy before t = 0.3
  EXPECT_DOUBLE_EQ(applied[3](0), 0.5 * 8.0);  // loe 0.5 from step 3
  EXPECT_DOUBLE_EQ(applied[3](1), 12.0);       // stuck at the value applied at the fault time (step 2)
  EXPECT_DOUBLE_EQ(applied[6](1), 12.0);       // and stays there
  EXPECT_DOUBLE_EQ(applied[5](0), 0.0);        // outage from t = 0.5
  EXPECT_DOUBLE_EQ(applied[7](0), 16.0);       // clear at t = 0.7
  EXPECT_DOUBLE_EQ(applied[7](1), 12.0);       // the other channel is still stuck
}

// Issue 14 item 4: a model's u_max saturates what the actuators produce (also a stuck value), per
// channel; without u_max nothing changes (FaultsActFromTheirStepChannelByChannel above).
TEST(TeamPlant, ActuatorLimitsSaturateEveryChannel) {
  TeamPlant plant(TwoVehicles(", u_max: [3, 0.5]", "\n  - {t: 0.3, vehicle: 1, actuator: 2, type: stuck, value: 1.0}"));
  std::vector<Eigen::VectorXd> applied;
  for (int k = 0; k < 5; ++k) {
    plant.ApplyDueFaults();
    Eigen::VectorXd u(2);
    u << (k % 2 ? -5.0 : 2.0), 0.25;
    plant.SetCommand(1, u);
    applied.push_back(plant.Advance()[1].u_applied);
  }
  EXPECT_DOUBLE_EQ(applied[0](0), 2.0);   // inside the limit
  EXPECT_DOUBLE_EQ(applied[1](0), -3.0);  // clamped to -u_max
  EXPECT_DOUBLE_EQ(applied[1](1), 0.25);
  EXPECT_DOUBLE_EQ(applied[3](1), 0.5);   // stuck at 1.0 rad, but the plane cannot pass its limit
  Actuators a(2);
  EXPECT_THROW(a.SetLimits(Eigen::VectorXd::Ones(3)), std::invalid_argument);
  EXPECT_THROW(a.SetLimits(Eigen::VectorXd::Zero(2)), std::invalid_argument);
}

TEST(TeamPlant, IntegratesEveryVehicleAndHoldsZeroForLost) {
  TeamPlant plant(TwoVehicles());
  Eigen::VectorXd u(2);
  u << 1.0, 0.0;
  plant.SetCommand(0, u);
  plant.MarkLost(1);
  plant.SetCommand(1, u);  // ignored: no controller any more
  const auto taken = plant.Advance();
  EXPECT_EQ(taken[1].u_commanded.norm(), 0.0);
  EXPECT_NEAR(plant.vehicle(0).x(1), 0.1, 1e-12);   // double integrator, u = 1 for 0.1 s
  EXPECT_NEAR(plant.vehicle(0).x(0), 0.005, 1e-12);
  EXPECT_NEAR(plant.vehicle(1).x(0), 1.0, 1e-12);
  EXPECT_EQ(plant.step(), 1);
}

}  // namespace
}  // namespace fdir::sim_plant

namespace fdir::sim_plant {
namespace {

// Every fault, from the scenario or from a command, passes FaultProblem first.
TEST(FaultValidation, NamesEachProblem) {
  TeamPlant plant(TwoVehicles());
  plant.Advance();  // t = 0.1 s
  auto fault = [](int vehicle, int actuator, scenario::FaultType type) {
    scenario::Fault f;
    f.t = 1.0;
    f.vehicle = vehicle;
    f.actuator = actuator;
    f.type = type;
    return f;
  };
  EXPECT_EQ(FaultProblem(fault(1, 2, scenario::FaultType::kOutage), plant), "");
  EXPECT_EQ(FaultProblem(fault(7, 1, scenario::FaultType::kOutage), plant), "unknown vehicle 7");
  EXPECT_NE(FaultProblem(fault(1, 3, scenario::FaultType::kOutage), plant).find("out of range 1..2"), std::string::npos);
  auto loe = fault(1, 1, scenario::FaultType::kLoe);
  loe.effectiveness = 0.0;
  EXPECT_NE(FaultProblem(loe, plant).find("outside (0, 1]"), std::string::npos);
  loe.effectiveness = std::nan("");
  EXPECT_NE(FaultProblem(loe, plant).find("outside (0, 1]"), std::string::npos);
  auto stuck = fault(1, 1, scenario::FaultType::kStuck);
  stuck.value = INFINITY;
  EXPECT_NE(FaultProblem(stuck, plant).find("non-finite"), std::string::npos);
  auto past = fault(1, 1, scenario::FaultType::kOutage);
  past.t = 0.05;
  EXPECT_NE(FaultProblem(past, plant).find("in the past"), std::string::npos);
  auto late = fault(1, 1, scenario::FaultType::kOutage);
  late.t = 1200;
  EXPECT_EQ(FaultProblem(late, plant), "");  // no mission end given
  EXPECT_EQ(FaultProblem(late, plant, 1000.0), "time 1200 s is after the end of the mission (1000 s)");
}

}  // namespace
}  // namespace fdir::sim_plant

namespace fdir::sim_plant {
namespace {

scenario::Scenario Disturbed(const std::string& disturbance) {
  return scenario::ParseScenario(R"(
name: d
timing: {control_period: 0.1, duration: 2000}
models:
  m: {A: [[0, 1], [0, -1]], B: [[0], [1]], Bw: [[0], [1]]}
vehicles:
  - {id: 0, model: m, x0: [0, 0]}
  - {id: 1, model: m, x0: [0, 0]}
topology: {edges: [[0, 1]]}
)" + disturbance);
}

TEST(Disturbance, NoneMeansTheIdealModel) {
  TeamPlant plant(Disturbed(""));
  for (int k = 0; k < 100; ++k) plant.Advance();
  EXPECT_EQ(plant.vehicle(1).x.norm(), 0.0);
  EXPECT_EQ((plant.Measure(1) - plant.vehicle(1).x).norm(), 0.0);
}

TEST(Disturbance, MeasurementNoiseHasTheGivenSpreadAndIsReproducible) {
  TeamPlant a(Disturbed("disturbance: {measurement_noise_std: [0.5, 0.0], seed: 7}"));
  TeamPlant b(Disturbed("disturbance: {measurement_noise_std: [0.5, 0.0], seed: 7}"));
  TeamPlant c(Disturbed("disturbance: {measurement_noise_std: [0.5, 0.0], seed: 8}"));
  double sum = 0, sum2 = 0;
  const int samples = 20000;
  bool same = true, differs = false;
  for (int k = 0; k < samples; ++k) {
    const Eigen::VectorXd ya = a.Measure(0), yb = b.Measure(0), yc = c.Measure(0);
    same = same && ya == yb;
    differs = differs || ya != yc;
    EXPECT_EQ(ya(1), 0.0);  // no noise on the second state
    sum += ya(0);
    sum2 += ya(0) * ya(0);
  }
  EXPECT_TRUE(same);
  EXPECT_TRUE(differs);
  EXPECT_NEAR(sum / samples, 0.0, 0.02);
  EXPECT_NEAR(std::sqrt(sum2 / samples), 0.5, 0.02);
}

TEST(Disturbance, CurrentIsARandomWalkThroughBw) {
  // Over many independent vehicles-worth of streams, Var w(T) = q T.
  const double q = 0.04, T = 100.0;
  double sum2 = 0;
  const int runs = 200;
  for (int seed = 0; seed < runs; ++seed) {
    TeamPlant plant(Disturbed("disturbance: {current_intensity: 0.04, seed: " + std::to_string(seed) + "}"));
    for (int k = 0; k < static_cast<int>(T / 0.1); ++k) plant.Advance();
    sum2 += plant.vehicle(1).current(0) * plant.vehicle(1).current(0);
    EXPECT_NE(plant.vehicle(1).x.norm(), 0.0);  // the current moved the vehicle
  }
  EXPECT_NEAR(sum2 / runs, q * T, 0.25 * q * T);
}

TEST(Disturbance, ScenarioChecks) {
  EXPECT_THROW(Disturbed("disturbance: {measurement_noise_std: [0.5]}"), scenario::ScenarioError);
  EXPECT_THROW(Disturbed("disturbance: {measurement_noise_std: -1}"), scenario::ScenarioError);
  EXPECT_THROW(Disturbed("disturbance: {current_intensity: -0.1}"), scenario::ScenarioError);
  EXPECT_THROW(Disturbed("disturbance: {noise: 1}"), scenario::ScenarioError);
}

}  // namespace
}  // namespace fdir::sim_plant
