// ComputeFigures on a chapter-6 team: each vehicle's error has its own output size and its
// input weight is its own R_i; the final output error is measured against the exo reference.
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "fdir/monitor/run_record.h"

namespace fdir::monitor {
namespace {

scenario::Scenario ScenarioB() {
  std::ifstream in(std::string(FDIR_SCENARIO_DIR) + "/ch6/ch6_B_d3.yaml");
  std::stringstream s;
  s << in.rdbuf();
  std::string text = s.str();
  text.replace(text.find("duration: 300.0"), 15, "duration: 0.04");  // steps 0, 1, 2
  text.erase(text.find("faults:"), text.find("fdi:") - text.find("faults:"));  // faults at 50 s lie outside
  text.replace(text.find("  delay: 3\n"), 11, "  delay: 0.04\n");  // within the (shortened) mission
  return scenario::ParseScenario(text, "ch6_B.yaml");
}

// The plant's truth of vehicle id at step k (n = 4, state zero).
transport::PlantTruth TruthAt(const scenario::Scenario& s, int id, long k) {
  transport::PlantTruth truth;
  truth.vehicle = id;
  truth.step = k;
  truth.t = static_cast<double>(k) * s.timing.control_period;
  truth.n = 4;
  return truth;
}

// Vehicle id's telemetry of step k: a one-entry error e0, two inputs (zero unless set by the caller).
transport::Telemetry TelemetryAt(const transport::PlantTruth& truth, double e0) {
  transport::Telemetry t;
  t.vehicle = truth.vehicle;
  t.step = truth.step;
  t.t = truth.t;
  t.n = 1;
  t.e[0] = e0;
  t.m = 2;
  return t;
}

TEST(RunRecordCh6, CostUsesEachVehiclesOutputErrorAndOwnInputWeight) {
  const scenario::Scenario s = ScenarioB();
  ASSERT_TRUE(s.design.ch6.has_value());
  RunRecord record(s);
  for (int id : s.VehicleIds()) {
    EXPECT_EQ(ErrorSizeOf(s, id), 1) << "vehicle " << id;  // depth only, not n = 4
    for (long k = 0; k <= 2; ++k) {
      transport::PlantTruth truth = TruthAt(s, id, k);
      truth.x[2] = 0.0;  // depth 0: the ramp's v(0.04) = 0.004 is the final output error
      record.Add(truth);
      transport::Telemetry t = TelemetryAt(truth, 2.0);
      t.e[1] = 1000.0;  // beyond the error's size: must not count
      t.u_feedback[0] = 1.0;
      record.Add(t);
    }
  }
  const TeamFigures f = ComputeFigures(record, 0);
  for (int id : s.VehicleIds()) {
    const double Q = s.design.Q(0, 0), R = InputWeightOf(s, id)(0, 0);
    // Constant stage cost 1/2 (Q e^2 + R u^2) over 0.04 s.
    EXPECT_NEAR(f.J_per_vehicle.at(id), 0.5 * (4.0 * Q + R) * 0.04, 1e-12) << "vehicle " << id;
  }
  EXPECT_NEAR(f.final_output_error, 0.1 * 0.04, 1e-12);
  EXPECT_NEAR(f.final_consensus_error, 2.0, 1e-12);
}

// Realtime: an agent that acted on a newer measurement reported no telemetry for the skipped step.
// J integrates over the whole run, the stage cost interpolated over the gap, instead of stopping
// at it; it ends at a vehicle's last report.
TEST(RunRecordCh6, CostBridgesStepsWithoutTelemetry) {
  const scenario::Scenario s = ScenarioB();
  RunRecord record(s);
  const int skipped = s.VehicleIds().front();
  for (int id : s.VehicleIds())
    for (long k = 0; k <= 2; ++k) {
      transport::PlantTruth truth = TruthAt(s, id, k);
      truth.command_step = k;
      record.Add(truth);
      if (id == skipped && k == 1) continue;  // no telemetry for step 1
      record.Add(TelemetryAt(truth, k == 0 ? 2.0 : 4.0));
    }
  const TeamFigures f = ComputeFigures(record, 0);
  const double Q = s.design.Q(0, 0), h = s.timing.control_period;
  const double s0 = 0.5 * Q * 4.0, s2 = 0.5 * Q * 16.0;
  // Stage at step 1 interpolated: (s0 + s2) / 2; the trapezoid over 0..2.
  EXPECT_NEAR(f.J_per_vehicle.at(skipped), 0.5 * h * (s0 + (s0 + s2) / 2) + 0.5 * h * ((s0 + s2) / 2 + s2), 1e-12);
  const int other = s.VehicleIds().back();
  EXPECT_NEAR(f.J_per_vehicle.at(other), 0.5 * h * (s0 + s2) + 0.5 * h * (s2 + s2), 1e-12);
}

}  // namespace
}  // namespace fdir::monitor
