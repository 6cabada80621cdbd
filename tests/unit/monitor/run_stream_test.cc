// The streamed results (run_stream.h): a resumed monitor reloads trajectory.csv and events.jsonl
// exactly, cuts off a step the kill left half written, and reports the steps no monitor heard.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "fdir/monitor/results_writer.h"
#include "fdir/monitor/run_stream.h"

namespace fdir::monitor {
namespace {

scenario::Scenario ShortTeam() {
  std::ifstream in(std::string(FDIR_SCENARIO_DIR) + "/ch3_leader_follower.yaml");
  std::stringstream s;
  s << in.rdbuf();
  std::string text = s.str();
  const size_t at = text.find("duration: 1000.0");
  text.replace(at, 16, "duration: 0.3");  // steps 0..6
  return scenario::ParseScenario(text, "short.yaml");
}

// Step k of every vehicle, with numbers that need all 17 digits to round-trip.
void AddStep(RunRecord* record, long k) {
  const auto& s = record->scenario();
  for (int id : s.VehicleIds()) {
    transport::PlantTruth truth;
    truth.vehicle = id;
    truth.step = k;
    truth.t = static_cast<double>(k) * s.timing.control_period;
    truth.n = 4;
    truth.m = 2;
    for (int i = 0; i < 4; ++i) truth.x[static_cast<size_t>(i)] = std::sqrt(2.0) * (id + 1) + k / 3.0 + i;
    truth.u_commanded[0] = 1.0 / 7.0 + k;
    truth.u_applied[0] = 0.5 / 7.0 + k;
    record->Add(truth);
    transport::Telemetry t;
    t.vehicle = id;
    t.step = k;
    t.t = truth.t;
    t.n = 4;
    t.m = 2;
    for (int i = 0; i < 4; ++i) t.e[static_cast<size_t>(i)] = std::exp(-0.1 * k) / (id + 1.0) + i;
    t.u_feedback[1] = std::cbrt(3.0) * k;
    // The dither's running account (the agent's): grows with k, differs per vehicle.
    t.probe_energy = 0.001 * k * (id + 1);
    t.probe_time = 0.05 * k;
    t.probe_peak = 0.01 * (id + 1);
    t.probes = static_cast<int32_t>(k + id);
    record->Add(t);
  }
}

std::string Read(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

class RunStreamTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() / ("run_stream_test_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string Path(const char* name) const { return (dir_ / name).string(); }
  std::filesystem::path dir_;
};

TEST_F(RunStreamTest, ResumeReloadsEveryStepExactlyAndReportsTheGap) {
  const scenario::Scenario s = ShortTeam();
  RunRecord first(s);
  {
    EventLog events(Path("events.jsonl"), false);
    transport::FaultApplied fault;
    fault.step = 1;
    fault.t = 0.05;
    fault.vehicle = 3;
    fault.actuator = 2;
    fault.type = transport::kFaultOutage;
    fault.scenario_index = 0;
    first.Add(fault);
    events.Fault(fault);
    events.Flush();
    TrajectoryStream stream(&first, Path("trajectory.csv"), false);
    for (long k = 0; k <= 2; ++k) AddStep(&first, k);
    EXPECT_TRUE(stream.Advance(0, false).empty());
    EXPECT_EQ(stream.next_step(), 3);
  }
  const std::string written = Read(Path("trajectory.csv"));
  EXPECT_NE(written.find(",healthy,outage,"), std::string::npos) << written;  // vehicle 3 from step 1
  // A kill in the middle of step 3's rows: half a step, the last line without its newline.
  {
    std::ofstream out(Path("trajectory.csv"), std::ios::app);
    out << "0.15000000000000002,0,1,2,3,4,5,6,7,8,9,10\n0.15000000000000002,1,1,2";
  }
  RunRecord second(s);
  const ResumedEvents resumed = LoadEvents(Path("events.jsonl"), &second);
  ASSERT_EQ(second.applied_faults().size(), 1u);
  EXPECT_EQ(second.applied_faults()[0].type, transport::kFaultOutage);
  TrajectoryStream stream(&second, Path("trajectory.csv"), true);
  EXPECT_EQ(stream.next_step(), 3);
  EXPECT_EQ(Read(Path("trajectory.csv")), written) << "the half-written step must be cut off";
  // Every number back to the bit: the figures of the reloaded record are those of the original.
  const TeamFigures a = ComputeFigures(first, 0), b = ComputeFigures(second, 0);
  EXPECT_EQ(a.J, b.J);
  EXPECT_EQ(a.final_consensus_error, b.final_consensus_error);
  EXPECT_EQ(second.steps_recorded(), 3);
  // Step 3 was never heard; step 4 arrives: 3 is a gap, 4 is written, the fault state carries on.
  AddStep(&second, 4);
  const std::vector<StepGap> gaps = stream.Advance(0, false);
  ASSERT_EQ(gaps.size(), 1u);
  EXPECT_EQ(gaps[0].first, 3);
  EXPECT_EQ(gaps[0].last, 3);
  EXPECT_EQ(stream.next_step(), 5);
  const std::string after = Read(Path("trajectory.csv"));
  const std::string step4 = after.substr(written.size());
  EXPECT_EQ(std::count(step4.begin(), step4.end(), '\n'), static_cast<long>(s.vehicles.size()));
  EXPECT_NE(step4.find(",healthy,outage,"), std::string::npos) << step4;
  // final: steps 5 and 6 were never heard and nothing later was: the end of the recording, no gap.
  EXPECT_TRUE(stream.Advance(0, true).empty());
  EXPECT_EQ(stream.next_step(), 5);
  (void)resumed;
}

// A resumed monitor reloads the team fields of an FDIR report, the stuck-compensation choice and both
// predicted steady cost rates (issue 14 item 3) included, bit for bit (a NaN rate as NaN).
TEST_F(RunStreamTest, ResumeReloadsTheTeamAndStuckFieldsOfAnFdirReport) {
  const scenario::Scenario s = ShortTeam();
  transport::FdirStatus r;
  r.vehicle = 3;
  r.step = 2;
  r.t = 0.1;
  r.event = transport::kFdirReconfigured;
  r.m = 2;
  r.n = 4;
  r.t_reconfigured = 0.1;
  r.certified = 1;
  r.team_state = transport::kTeamCommitted;
  r.team_margin = -0.15934712345678901;
  r.team_evaluations = 3;
  const std::string why = "local re-design team-certified";
  std::copy(why.begin(), why.end(), r.team_reason.begin());
  r.stuck_choice = transport::kStuckUncompensated;
  r.steady_rate_compensated = 494.70123456789012;
  r.steady_rate_uncompensated = std::nan("");
  r.probe_energy = 0.38912345678901234;
  r.probe_time = 38.300000000000004;
  r.probe_peak = 0.1;
  r.probes = 25;
  {
    EventLog events(Path("events.jsonl"), false);
    events.Fdir(r);
    events.Flush();
  }
  RunRecord record(s);
  LoadEvents(Path("events.jsonl"), &record);
  ASSERT_EQ(record.fdir_reports().size(), 1u);
  const transport::FdirStatus& b = record.fdir_reports()[0];
  EXPECT_EQ(b.team_state, r.team_state);
  EXPECT_EQ(b.team_margin, r.team_margin);
  EXPECT_EQ(b.stuck_choice, transport::kStuckUncompensated);
  EXPECT_EQ(b.steady_rate_compensated, r.steady_rate_compensated);
  EXPECT_TRUE(std::isnan(b.steady_rate_uncompensated));
  EXPECT_EQ(b.probe_energy, r.probe_energy);  // the dither's cost before the report
  EXPECT_EQ(b.probe_time, r.probe_time);
  EXPECT_EQ(b.probe_peak, r.probe_peak);
  EXPECT_EQ(b.probes, r.probes);
  // A report without a stuck choice stays without one.
  r.stuck_choice = transport::kStuckNotEvaluated;
  {
    EventLog events(Path("events2.jsonl"), false);
    events.Fdir(r);
    events.Flush();
  }
  RunRecord plain(s);
  LoadEvents(Path("events2.jsonl"), &plain);
  ASSERT_EQ(plain.fdir_reports().size(), 1u);
  EXPECT_EQ(plain.fdir_reports()[0].stuck_choice, transport::kStuckNotEvaluated);
  EXPECT_EQ(plain.fdir_reports()[0].steady_rate_compensated, 0.0);
}

// summary.json "excitation": per vehicle, what its last telemetry says the dither cost (cumulative
// totals: a later step without telemetry does not reset them); a vehicle never heard has no entry.
TEST_F(RunStreamTest, TheSummaryReportsEachVehiclesDitherFromItsLastTelemetry) {
  const scenario::Scenario s = ShortTeam();
  RunRecord record(s);
  for (long k = 0; k <= 3; ++k) AddStep(&record, k);
  transport::PlantTruth truth;  // step 4: the plant's truth only (the agents' telemetry lost)
  for (int id : s.VehicleIds()) {
    truth.vehicle = id;
    truth.step = 4;
    truth.t = 0.2;
    truth.n = 4;
    truth.m = 2;
    record.Add(truth);
  }
  RunOutcome outcome;
  outcome.status = "finished";
  WriteSummary(record, outcome, Path("summary.json"));
  const nlohmann::json j = nlohmann::json::parse(Read(Path("summary.json")));
  ASSERT_TRUE(j.contains("excitation")) << j.dump();
  for (int id : s.VehicleIds()) {
    const nlohmann::json& e = j["excitation"][std::to_string(id)];
    EXPECT_EQ(e["energy"].get<double>(), 0.001 * 3 * (id + 1)) << id;
    EXPECT_EQ(e["seconds"].get<double>(), 0.05 * 3) << id;
    EXPECT_EQ(e["peak"].get<double>(), 0.01 * (id + 1)) << id;
    EXPECT_EQ(e["probes"].get<int>(), 3 + id) << id;
    EXPECT_EQ(e["through_t"].get<double>(), 3 * s.timing.control_period) << id;
  }
  RunRecord silent(s);
  WriteSummary(silent, outcome, Path("summary2.json"));
  EXPECT_TRUE(nlohmann::json::parse(Read(Path("summary2.json")))["excitation"].empty());
}

TEST_F(RunStreamTest, ResumeRefusesAnotherScenariosTrajectory) {
  const scenario::Scenario s = ShortTeam();
  {
    std::ofstream out(Path("trajectory.csv"));
    out << "t,id,x1\n0,0,1\n";
  }
  RunRecord record(s);
  EXPECT_THROW(TrajectoryStream(&record, Path("trajectory.csv"), true), std::runtime_error);
}

}  // namespace
}  // namespace fdir::monitor
