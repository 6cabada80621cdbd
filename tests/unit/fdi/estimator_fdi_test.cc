// The estimator FDI in closed loop (closed_loop_sim.h): every fault type on every actuator is
// detected, isolated and classified with a bound that covers the truth; no alarm on healthy
// missions; concurrent, subsequent and cleared faults; determinism; argument checks.
#include <algorithm>
#include <cmath>
#include <limits>
#include <cstdio>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "closed_loop_sim.h"
#include "fdi/estimator_fdi.h"
#include "fdi/output_error_regression.h"
#include "fdi/probe_account.h"
#include "fdi/zero_order_hold.h"

namespace fdi {
namespace {

using fdir::supervisor_free::FaultType;
using sim::InjectedFault;

InjectedFault Fault(double t, int actuator, InjectedFault::Type type, double effectiveness = 1.0,
                    std::optional<double> stuck = std::nullopt) {
  InjectedFault f;
  f.t = t;
  f.actuator = actuator;
  f.type = type;
  f.effectiveness = effectiveness;
  f.stuck_value = stuck;
  return f;
}

// What every report must satisfy for the designer (supervisor_free/faults.h).
void ExpectReportsValid(const sim::SimRecord& r) {
  for (const auto& tr : r.reports) {
    ASSERT_EQ(tr.report.confidence.size(), tr.report.faults.size());
    for (std::size_t i = 0; i < tr.report.faults.size(); ++i) {
      const auto& f = tr.report.faults[i];
      EXPECT_GE(tr.report.confidence[i], 0.0);
      EXPECT_LE(tr.report.confidence[i], 1.0);
      if (f.type == FaultType::kLoe) {
        EXPECT_GT(f.effectiveness, 0.0);
        EXPECT_LE(f.effectiveness, 1.0);
        EXPECT_GE(f.effectiveness - 2 * f.bound, 0.0);
      }
    }
  }
}

struct Case {
  const char* name;
  InjectedFault::Type type;
  double effectiveness;
  std::optional<double> stuck;
};

class EveryFault : public ::testing::TestWithParam<std::tuple<Case, int>> {};

TEST_P(EveryFault, DetectedIsolatedAndClassified) {
  const auto& [c, actuator] = GetParam();
  sim::SimConfig config;
  config.seed = 10 + actuator;
  // A stuck-at-the-held-value fault is invisible until the command moves: inject it before the ramp ends.
  const bool held = c.type == InjectedFault::Type::kStuck && !c.stuck;
  if (held) config.t_start = 270.0;
  if (c.type == InjectedFault::Type::kLoe) config.t_start = 80.0;  // at the ramp's start: an LOE shows in proportion to |u|
  config.faults = {Fault(config.t_start + 20.0, actuator, c.type, c.effectiveness, c.stuck)};
  const auto record = sim::RunClosedLoop(config);
  ExpectReportsValid(record);
  const auto o = sim::Evaluate(record, config, 0);
  ASSERT_TRUE(o.detection_delay) << c.name;
  ASSERT_TRUE(o.isolation_delay) << c.name;
  EXPECT_FALSE(o.wrong_channel);
  if (c.type != InjectedFault::Type::kLoe && !held) {
    EXPECT_LE(*o.detection_delay, 2.0);
    EXPECT_LE(*o.isolation_delay, 5.0);
  }
  // Frozen below stuck_min is the FDI's indifference zone between outage and stuck: either is right.
  if (held && std::fabs(record.held_values[0]) < EstimatorFdiConfig{}.stuck_min) {
    ASSERT_TRUE(o.final_estimate) << c.name;
    EXPECT_NE(o.final_estimate->type, FaultType::kLoe);
    if (o.final_estimate->type == FaultType::kStuck) {
      EXPECT_LE(o.severity_error, 0.05);
    }
    EXPECT_EQ(sim::CountDetections(record), 1);
    return;
  }
  ASSERT_TRUE(o.report_delay) << c.name;
  EXPECT_TRUE(o.classified_right);
  if (c.type == InjectedFault::Type::kLoe) {
    EXPECT_LE(o.severity_error, o.bound);
  }
  // The held value is estimated from data where the frozen and the commanded value part slowly: looser.
  if (c.type == InjectedFault::Type::kStuck) {
    EXPECT_LE(o.severity_error, held ? 0.2 : 0.05);
  }
  EXPECT_EQ(sim::CountDetections(record), 1);  // one detection, no spurious second one
}

const Case kCases[] = {
    {"loe50", InjectedFault::Type::kLoe, 0.5, std::nullopt},
    {"loe30", InjectedFault::Type::kLoe, 0.3, std::nullopt},
    {"outage", InjectedFault::Type::kOutage, 1.0, std::nullopt},
    {"stuck_given", InjectedFault::Type::kStuck, 1.0, 0.3},
    {"stuck_held", InjectedFault::Type::kStuck, 1.0, std::nullopt},
};
INSTANTIATE_TEST_SUITE_P(Faults, EveryFault, ::testing::Combine(::testing::ValuesIn(kCases), ::testing::Values(1, 2)),
                         [](const auto& info) {
                           return std::string(std::get<0>(info.param).name) + "_actuator" +
                                  std::to_string(std::get<1>(info.param));
                         });

TEST(EstimatorFdi, NoAlarmOnHealthyMissions) {
  for (std::uint64_t seed : {1, 2, 3}) {
    sim::SimConfig config;
    config.t_start = 0.0;
    config.duration = 1000.0;
    config.seed = seed;
    config.x0 = (Eigen::VectorXd(4) << 3, 0, 500, 2).finished();  // the leader's x0 of docs/design/ch3.md §9
    const auto record = sim::RunClosedLoop(config);
    EXPECT_EQ(sim::CountDetections(record), 0) << "seed " << seed;
    EXPECT_TRUE(record.reports.empty());
  }
}

// The excitation on suspicion (EstimatorFdiConfig::excitation_threshold): an outage of the stern
// plane at rest, where its command is small, is found sooner with it than without (the dither
// makes the loss visible to the recent-gain test), and what it cost is reported with every report.
TEST(EstimatorFdi, ExcitationOnSuspicionFindsAnOutageAtRestSooner) {
  EstimatorFdiConfig on;
  on.excitation_threshold = 2.5;
  on.probe_snr = 1.25;
  double sum_on = 0.0, sum_off = 0.0;
  for (int seed = 0; seed < 3; ++seed) {
    sim::SimConfig config;
    config.seed = 1062 + 7 * seed;  // fdi_bench's rest-phase vehicles
    config.t_start = 400.0;
    config.faults = {Fault(420.0, 2, InjectedFault::Type::kOutage, 1.0, std::nullopt)};
    const auto with = sim::RunClosedLoop(config, on);
    const auto without = sim::RunClosedLoop(config);
    const auto o_on = sim::Evaluate(with, config, 0), o_off = sim::Evaluate(without, config, 0);
    ASSERT_TRUE(o_on.report_delay && o_off.report_delay) << seed;
    EXPECT_TRUE(o_on.classified_right) << seed;
    EXPECT_FALSE(o_on.wrong_channel) << seed;
    sum_on += *o_on.report_delay, sum_off += *o_off.report_delay;
    EXPECT_GT(with.excitations, 0);
    EXPECT_EQ(without.excitations, 0);
    EXPECT_LE(without.probe_peak, EstimatorFdiConfig{}.probe_amplitude_max);
    EXPECT_LE(with.probe_peak, on.probe_amplitude_max);
    ASSERT_FALSE(with.reports.empty());
    EXPECT_GT(with.reports.back().report.probe_energy, 0.0);  // the cost travels with the report
    EXPECT_GT(with.reports.back().report.probe_time, 0.0);
    EXPECT_EQ(with.reports.back().report.probe_peak, with.probe_peak);
  }
  std::printf("outage of the stern plane at rest, mean classified report: %.2f s with the excitation on suspicion, %.2f s without\n",
              sum_on / 3, sum_off / 3);
  EXPECT_LT(sum_on, sum_off);
}

// Healthy missions with the excitation on: suspicions excite (bounded: at most excitation_time each,
// and excitation_time apart), never an alarm.
TEST(EstimatorFdi, ExcitationOnSuspicionRaisesNoAlarmOnHealthyMissions) {
  EstimatorFdiConfig on;
  on.excitation_threshold = 2.5;
  on.probe_snr = 1.25;
  for (const bool high : {false, true}) {
    sim::SimConfig config;
    config.noise_std = high ? HighNoiseStd() : DefaultNoiseStd();
    config.t_start = 0.0;
    config.duration = 400.0;
    config.seed = 1000;
    config.x0 = (Eigen::VectorXd(4) << 3, 0, 500, 2).finished();
    const auto r = sim::RunClosedLoop(config, on);
    EXPECT_EQ(sim::CountDetections(r), 0) << high;
    EXPECT_GT(r.excitations, 0) << high;
    // Each excitation lasts at most excitation_time (the dither is on only while one is open).
    EXPECT_LE(r.probe_time, r.excitations * on.excitation_time + 1e-9) << high;
    EXPECT_LE(r.probe_peak, on.probe_amplitude_max) << high;
  }
}

// The account of a dither (fdi::ProbeAccount, what the FDI and the agent report): energy, time on,
// peak and onsets of a hand-made sequence; a sign change of a running square wave is no onset.
TEST(ProbeAccount, CountsEnergyTimePeakAndOnsets) {
  const double a = 0.1, b = 0.08, dt = 0.5;
  const std::vector<Eigen::Vector2d> d = {{0, 0}, {a, 0}, {a, 0}, {-a, b}, {0, b}, {0, 0}, {a, 0}};
  ProbeAccount account;
  for (const auto& step : d) account.Add(step, dt);
  EXPECT_DOUBLE_EQ(account.energy, dt * (4 * a * a + 2 * b * b));
  EXPECT_DOUBLE_EQ(account.seconds, 5 * dt);
  EXPECT_EQ(account.peak, a);
  EXPECT_EQ(account.probes, 3);  // channel 1 at steps 1 and 6, channel 2 at step 3
}

// What the FDI reports its dither cost (FaultReport, probe_*(), probes()) is what was added to the
// commands: the closed loop sums the dither it applied on its own, step by step. A healthy mission
// (each suspicion one onset) and an outage at rest (the episode's probe besides), both noise levels.
TEST(EstimatorFdi, TheReportedDitherCostIsWhatWasApplied) {
  const EstimatorFdiConfig on = WithExcitationOnSuspicion(EstimatorFdiConfig{});
  for (const bool fault : {false, true}) {
    for (const bool high : {false, true}) {
      sim::SimConfig config;
      config.noise_std = high ? HighNoiseStd() : DefaultNoiseStd();
      config.seed = 1062;
      config.t_start = 400.0;  // at rest
      config.duration = fault ? 60.0 : 200.0;
      if (fault) config.faults = {Fault(420.0, 2, InjectedFault::Type::kOutage, 1.0, std::nullopt)};
      const auto r = sim::RunClosedLoop(config, on);
      const std::string label = std::string(fault ? "outage" : "healthy") + (high ? ", 3x noise" : ", default noise");
      ASSERT_GT(r.applied_probe_time, 0.0) << label;
      EXPECT_NEAR(r.probe_energy, r.applied_probe_energy, 1e-12 * r.applied_probe_energy) << label;
      EXPECT_NEAR(r.probe_time, r.applied_probe_time, 1e-9) << label;
      EXPECT_EQ(r.probe_peak, r.applied_probe_peak) << label;
      EXPECT_EQ(r.probes, r.applied_probes) << label;
      EXPECT_LE(r.probe_peak, on.probe_amplitude_max) << label;
      if (!fault) {
        EXPECT_EQ(r.probes, r.excitations) << label;  // no episode: every dither is a suspicion's
      } else {
        ASSERT_FALSE(r.reports.empty()) << label;
        const FaultReport& last = r.reports.back().report;  // what it had cost by that report: a part of the whole
        EXPECT_GT(last.probes, 0) << label;
        EXPECT_LE(last.probes, r.probes) << label;
        EXPECT_LE(last.probe_energy, r.probe_energy) << label;
        EXPECT_LE(last.probe_time, r.probe_time) << label;
      }
      std::printf("%s: %d dither onsets (%d suspicions), %.2f s, energy %.4f rad^2 s, peak %.3f rad\n", label.c_str(),
                  r.probes, r.excitations, r.probe_time, r.probe_energy, r.probe_peak);
    }
  }
}

// The patrol (EstimatorFdiConfig::excitation_patrol): each channel is excited at least every
// excitation_patrol seconds, suspicion or not (2 s each, and never sooner than 2 s after the last
// ended), and nothing is detected on a healthy mission. An LOE 0.5 of the stern plane at rest, which
// raises no suspicion for seconds, is then reported sooner.
TEST(EstimatorFdi, ThePatrolExcitesEveryChannelAtItsIntervalAndFindsAnLoeAtRestSooner) {
  const EstimatorFdiConfig suspicion = WithExcitationOnSuspicion(EstimatorFdiConfig{});
  EstimatorFdiConfig patrol = suspicion;
  patrol.excitation_patrol = 6.0;
  sim::SimConfig healthy;
  healthy.t_start = 400.0;
  healthy.duration = 60.0;
  healthy.seed = 1062;
  const auto none = sim::RunClosedLoop(healthy, suspicion), patrolled = sim::RunClosedLoop(healthy, patrol);
  EXPECT_EQ(sim::CountDetections(patrolled), 0);
  // From the first look (after the 5 s detection window): at least every 6 s, at most every 4 s per channel.
  EXPECT_GE(patrolled.probes, 2 * 9);
  EXPECT_LE(patrolled.probes, 2 * 14);
  EXPECT_GT(patrolled.probes, none.probes);
  EXPECT_LE(patrolled.probe_time, patrolled.probes * patrol.excitation_time + 1e-9);
  std::printf("healthy 60 s at rest: %d dither onsets with the patrol, %d without\n", patrolled.probes, none.probes);
  double with = 0.0, without = 0.0;
  for (int seed = 0; seed < 2; ++seed) {
    sim::SimConfig config;
    config.seed = 1062 + 7 * seed;
    config.t_start = 400.0;
    config.duration = 40.0;
    config.faults = {Fault(420.0, 2, InjectedFault::Type::kLoe, 0.5, std::nullopt)};
    const auto a = sim::Evaluate(sim::RunClosedLoop(config, patrol), config, 0);
    const auto b = sim::Evaluate(sim::RunClosedLoop(config, suspicion), config, 0);
    ASSERT_TRUE(a.report_delay) << seed;
    EXPECT_TRUE(a.classified_right) << seed;
    EXPECT_FALSE(a.wrong_channel) << seed;
    with += *a.report_delay;
    without += b.report_delay.value_or(config.duration - 20.0);
  }
  std::printf("LOE 0.5 of the stern plane at rest, mean classified report: %.2f s with the patrol, %.2f s without\n",
              with / 2, without / 2);
  EXPECT_LT(with, without);
}

// A fault striking while the excitation on suspicion dithers a channel (fdi_bench's vehicles, ramp,
// fault 20 s in; each case was classified wrongly before the episode accounted for the dither):
// * stuck 0.3 of the bow plane while the stern plane is dithered, both noise levels: the stern
//   plane's recent-gain test fell with the bow plane's step and the stern plane was isolated;
// * LOE 0.3 / 0.5 and an outage of the stern plane, its own dither begun 0.1 s before: the change
//   time was placed on the excursion that raised the suspicion, 1.15 s early, and the fault was
//   reported stuck at 0.06 (LOE) or the healthy bow plane isolated.
// Each must be attributed to the right channel and classified right, or left open: never guessed.
struct DitherCase {
  const char* name;
  int actuator;
  InjectedFault::Type type;
  double effectiveness;
  std::optional<double> stuck;
  std::uint64_t seed;
  bool high_noise;
};
class FaultDuringADither : public ::testing::TestWithParam<DitherCase> {};
TEST_P(FaultDuringADither, IsAttributedToItsChannelOrLeftOpen) {
  const DitherCase& dc = GetParam();
  EstimatorFdiConfig on;
  on.excitation_threshold = 2.5;
  on.probe_snr = 1.25;
  sim::SimConfig config;
  config.seed = dc.seed;
  config.noise_std = dc.high_noise ? HighNoiseStd() : DefaultNoiseStd();
  config.faults = {Fault(120.0, dc.actuator, dc.type, dc.effectiveness, dc.stuck)};
  const auto record = sim::RunClosedLoop(config, on);
  ExpectReportsValid(record);
  // The case is what it says: a dither was on when the fault struck.
  bool dithered = false;
  for (const auto& e : record.events)
    if (e.kind == FdiEvent::Kind::kDetected && e.status.t_excited >= 0 && e.status.t_excited <= 120.0 + 1e-9) dithered = true;
  EXPECT_TRUE(dithered) << dc.name;
  const auto o = sim::Evaluate(record, config, 0);
  EXPECT_FALSE(o.wrong_channel) << dc.name;
  // Right, or no class at all (open): never another class.
  if (o.final_estimate) {
    EXPECT_TRUE(o.classified_right) << dc.name << ": reported " << fdir::supervisor_free::ToString(o.final_estimate->type);
  }
  if (o.final_estimate && dc.type == InjectedFault::Type::kLoe) {
    EXPECT_LE(o.severity_error, o.bound) << dc.name;
  }
}
INSTANTIATE_TEST_SUITE_P(
    Excitation, FaultDuringADither,
    ::testing::Values(DitherCase{"stuck03_bow_stern_dithered", 1, InjectedFault::Type::kStuck, 1.0, 0.3, 108, false},
                      DitherCase{"stuck05_bow_stern_dithered_3x", 1, InjectedFault::Type::kStuck, 1.0, 0.5, 108, true},
                      DitherCase{"loe03_stern_own_dither", 2, InjectedFault::Type::kLoe, 0.3, std::nullopt, 102, false},
                      DitherCase{"loe05_stern_own_dither", 2, InjectedFault::Type::kLoe, 0.5, std::nullopt, 102, false},
                      DitherCase{"outage_stern_own_dither_3x", 2, InjectedFault::Type::kOutage, 1.0, std::nullopt, 102, true}),
    [](const auto& info) { return std::string(info.param.name); });

TEST(EstimatorFdi, ConcurrentFaultsOnBothChannels) {
  sim::SimConfig config;
  config.faults = {Fault(120.0, 2, InjectedFault::Type::kOutage), Fault(120.0, 1, InjectedFault::Type::kLoe, 0.5)};
  const auto record = sim::RunClosedLoop(config);
  ExpectReportsValid(record);
  ASSERT_FALSE(record.reports.empty());
  const auto& last = record.reports.back().report;
  ASSERT_EQ(last.faults.size(), 2u);
  EXPECT_EQ(last.faults[0].actuator, 1);
  EXPECT_EQ(last.faults[0].type, FaultType::kLoe);
  EXPECT_LE(std::fabs(last.faults[0].effectiveness - 0.5), last.faults[0].bound);
  EXPECT_EQ(last.faults[1].actuator, 2);
  EXPECT_EQ(last.faults[1].type, FaultType::kOutage);
}

// Two cases of bench/fdi_bench (seeds and phases as there) that were classified wrongly at 3x noise.
// An LOE 0.3 of the stern plane at a small command during the ramp, detected 18.6 s after it began:
// the change-time search covered only 15 s, took tau 7 s late, the changed stretch before it was
// fitted as healthy and every class was rejected; in the next episode that misfit leaked into the
// healthy bow plane, which was classified LOE 0.92. A best tau at the far end of the search now
// repeats it over change_search_max.
TEST(EstimatorFdi, AChangeOlderThanTheSearchIsFoundAndNothingElseIsBlamed) {
  sim::SimConfig config;
  config.noise_std = HighNoiseStd();
  config.seed = 100 + 7 * 5 + 2;
  config.t_start = 100.0;
  config.faults = {Fault(120.0, 2, InjectedFault::Type::kLoe, 0.3)};
  const auto record = sim::RunClosedLoop(config);
  ExpectReportsValid(record);
  const auto o = sim::Evaluate(record, config, 0);
  ASSERT_TRUE(o.detection_delay);
  EXPECT_GT(*o.detection_delay, EstimatorFdiConfig{}.change_search);  // the case: detected later than the search reaches
  EXPECT_FALSE(o.wrong_channel);
  ASSERT_TRUE(o.final_estimate);
  EXPECT_EQ(o.final_estimate->type, FaultType::kLoe);
  EXPECT_LE(o.severity_error, o.bound);
  for (const auto& tr : record.reports)
    for (const auto& f : tr.report.faults) EXPECT_EQ(f.actuator, 2) << "at " << tr.t;
}

// An outage of the stern plane concurrent with an LOE 0.5 of the bow plane, at rest: both lost
// classes stayed open for the whole episode (offset -0.024 +- 0.008 rad, pulled by the current), and
// the episode's end reported "stuck at -0.024" on a 3-sigma test, weaker than every other class
// decision. At the end it is now stuck only when the point (0, 0) fails the class test (D > class_chi2).
TEST(EstimatorFdi, AnOutageLeftOpenToTheEpisodesEndIsNotCalledStuckOnAWeakerTest) {
  sim::SimConfig config;
  config.noise_std = HighNoiseStd();
  config.seed = 100 + 7 * 0 + 2 + 31 + 1000;
  config.t_start = 400.0;
  config.faults = {Fault(420.0, 2, InjectedFault::Type::kOutage), Fault(420.0, 1, InjectedFault::Type::kLoe, 0.5)};
  const auto record = sim::RunClosedLoop(config);
  ExpectReportsValid(record);
  const auto outage = sim::Evaluate(record, config, 0), loe = sim::Evaluate(record, config, 1);
  ASSERT_TRUE(outage.final_estimate);
  EXPECT_EQ(outage.final_estimate->type, FaultType::kOutage);
  for (const auto& tr : record.reports)
    for (const auto& f : tr.report.faults) {
      if (f.actuator == 2) {
        EXPECT_NE(f.type, FaultType::kStuck) << "at " << tr.t;
      }
    }
  ASSERT_TRUE(loe.final_estimate);
  EXPECT_EQ(loe.final_estimate->type, FaultType::kLoe);
}

TEST(EstimatorFdi, SubsequentFaultAndClear) {
  sim::SimConfig config;
  config.duration = 150.0;
  config.faults = {Fault(120.0, 2, InjectedFault::Type::kOutage), Fault(170.0, 1, InjectedFault::Type::kLoe, 0.5),
                   Fault(210.0, 1, InjectedFault::Type::kNone)};
  const auto record = sim::RunClosedLoop(config);
  ExpectReportsValid(record);
  const auto outage = sim::Evaluate(record, config, 0);
  EXPECT_TRUE(outage.classified_right);
  const auto loe = sim::Evaluate(record, config, 1);
  ASSERT_TRUE(loe.final_estimate);
  EXPECT_TRUE(loe.classified_right);
  EXPECT_LE(loe.severity_error, loe.bound);
  const auto clear = sim::Evaluate(record, config, 2);
  EXPECT_TRUE(clear.classified_right) << "the repaired actuator leaves the report";
  ASSERT_FALSE(record.reports.empty());
  const auto& last = record.reports.back().report;
  ASSERT_EQ(last.faults.size(), 1u);  // only the outage is still in force
  EXPECT_EQ(last.faults[0].actuator, 2);
  EXPECT_EQ(last.faults[0].type, FaultType::kOutage);
}

TEST(EstimatorFdi, EventsComeBeforeTheReport) {
  sim::SimConfig config;
  config.faults = {Fault(120.0, 1, InjectedFault::Type::kOutage)};
  const auto record = sim::RunClosedLoop(config);
  ASSERT_GE(record.events.size(), 3u);
  EXPECT_EQ(record.events[0].kind, FdiEvent::Kind::kDetected);
  EXPECT_EQ(record.events[1].kind, FdiEvent::Kind::kIsolated);
  EXPECT_EQ(record.events[2].kind, FdiEvent::Kind::kClassified);
  EXPECT_EQ(record.events[2].status.state, ChannelState::kOutage);
  ASSERT_FALSE(record.reports.empty());
  EXPECT_GE(record.reports[0].t, record.events[2].t);
  EXPECT_LE(record.events[0].status.t_fault_start, record.events[0].t);
  EXPECT_NEAR(record.reports[0].report.t_fault, 120.0, 1.5);  // the estimated start of the fault
}

TEST(EstimatorFdi, DeterministicBitForBit) {
  sim::SimConfig config;
  config.noise_std = HighNoiseStd();
  config.faults = {Fault(120.0, 2, InjectedFault::Type::kOutage)};
  const auto a = sim::RunClosedLoop(config), b = sim::RunClosedLoop(config);
  ASSERT_EQ(a.reports.size(), b.reports.size());
  ASSERT_FALSE(a.reports.empty());
  for (std::size_t i = 0; i < a.reports.size(); ++i) {
    EXPECT_EQ(a.reports[i].t, b.reports[i].t);
    ASSERT_EQ(a.reports[i].report.faults.size(), b.reports[i].report.faults.size());
    for (std::size_t j = 0; j < a.reports[i].report.faults.size(); ++j) {
      EXPECT_EQ(a.reports[i].report.faults[j].effectiveness, b.reports[i].report.faults[j].effectiveness);
      EXPECT_EQ(a.reports[i].report.faults[j].bound, b.reports[i].report.faults[j].bound);
      EXPECT_EQ(a.reports[i].report.confidence[j], b.reports[i].report.confidence[j]);
    }
  }
  ASSERT_EQ(a.events.size(), b.events.size());
  for (std::size_t i = 0; i < a.events.size(); ++i) {
    EXPECT_EQ(a.events[i].t, b.events[i].t);
    EXPECT_EQ(a.events[i].status.confidence, b.events[i].status.confidence);
  }
}

TEST(EstimatorFdi, ProbingOnlyOnSuspectedChannelsAndBounded) {
  // Open loop, channel 2 dead from t = 5 s: the dither appears on channel 2 only, bounded, and stops.
  const auto m = sim::Ch3Model();
  const auto zoh = DiscretizeZeroOrderHold(m.A, m.B, 0.05);
  EstimatorFdiConfig cfg;
  EstimatorFdi fdi(m.A, m.B, Eigen::MatrixXd(4, 0), 0.05, DefaultNoiseStd(), cfg);
  EXPECT_EQ(fdi.ProbingSignal(0.0).norm(), 0.0);  // nothing suspected
  Eigen::VectorXd x = (Eigen::VectorXd(4) << 0, 0, 500, 0).finished(), u_prev(0);
  bool probed = false;
  for (int k = 0; k < 1200; ++k) {
    const double t = 0.05 * k;
    fdi.Observe(t, x, u_prev);  // exact measurements: the thresholds still hold
    const Eigen::VectorXd d = fdi.ProbingSignal(t);
    EXPECT_EQ(d(0), 0.0);
    EXPECT_LE(std::fabs(d(1)), cfg.probe_amplitude_max);
    probed = probed || d(1) != 0.0;
    const Eigen::Vector2d u = Eigen::Vector2d(0.2 * std::sin(0.3 * t), 0.2 * std::cos(0.2 * t)) + d;
    const Eigen::Vector2d applied(u(0), t >= 5.0 ? 0.0 : u(1));
    x = zoh.Ad * x + zoh.Bd * applied;
    u_prev = u;
  }
  EXPECT_TRUE(probed);
  EXPECT_EQ(fdi.status()[1].state, ChannelState::kOutage);
  EXPECT_EQ(fdi.ProbingSignal(60.0).norm(), 0.0);  // classified: no more dither
}

TEST(EstimatorFdi, RejectsBadArgumentsNamingThem) {
  const auto m = sim::Ch3Model();
  auto message = [](auto&& f) {
    try {
      f();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no throw");
  };
  EXPECT_NE(message([&] { EstimatorFdi(m.A, m.B.topRows(3), m.Bw, 0.05, DefaultNoiseStd()); }).find("B"), std::string::npos);
  EXPECT_NE(message([&] { EstimatorFdi(m.A, m.B, m.Bw, 0.0, DefaultNoiseStd()); }).find("dt"), std::string::npos);
  EXPECT_NE(message([&] { EstimatorFdi(m.A, m.B, m.Bw, 0.05, Eigen::VectorXd::Zero(4)); }).find("noise_std"), std::string::npos);
  EstimatorFdi fdi(m.A, m.B, m.Bw, 0.05, DefaultNoiseStd());
  const Eigen::VectorXd x = (Eigen::VectorXd(4) << 0, 0, 500, 0).finished();
  EXPECT_NE(message([&] { fdi.Observe(0.0, Eigen::VectorXd::Zero(3), {}); }).find("x_measured_k"), std::string::npos);
  fdi.Observe(0.0, x, {});
  EXPECT_NE(message([&] { fdi.Observe(0.05, x, Eigen::VectorXd::Zero(3)); }).find("u_commanded_prev"), std::string::npos);
  EXPECT_NE(message([&] { fdi.Observe(0.0, x, Eigen::VectorXd::Zero(2)); }).find("t_k"), std::string::npos);
  EXPECT_EQ(fdi.steps(), 1);  // rejected calls change nothing
  fdi.Observe(0.05, x, Eigen::VectorXd::Zero(2));
  EXPECT_EQ(fdi.steps(), 2);
}

TEST(EstimatorFdi, RefusesABadConfigurationNamingTheField) {
  const auto m = sim::Ch3Model();
  auto message = [&](auto&& edit) {
    EstimatorFdiConfig c;
    edit(c);
    try {
      EstimatorFdi(m.A, m.B, m.Bw, 0.05, DefaultNoiseStd(), c);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no throw");
  };
  auto names = [&](auto&& edit, const char* field) {
    const std::string what = message(edit);
    EXPECT_NE(what.find(std::string("config.") + field), std::string::npos) << what;
  };
  // Out of range.
  names([](auto& c) { c.detection_threshold = 1.0; }, "detection_threshold");
  names([](auto& c) { c.detection_post = 0.0; }, "detection_post");
  names([](auto& c) { c.class_chi2 = NAN; }, "class_chi2");
  names([](auto& c) { c.current_intensity = 0.0; }, "current_intensity");
  names([](auto& c) { c.current_knot = 0.01; }, "current_knot");  // shorter than a sample
  names([](auto& c) { c.probe_amplitude_max = -0.1; }, "probe_amplitude_max");
  names([](auto& c) { c.isolation_threshold = 2.0; }, "isolation_threshold");
  names([](auto& c) { c.excitation_threshold = 6.0; }, "excitation_threshold");  // not below detection_threshold
  names([](auto& c) { c.excitation_threshold = 1.0; }, "excitation_threshold");  // fires on every other look
  names([](auto& c) { c.excitation_time = 0.0; }, "excitation_time");
  names([](auto& c) { c.excitation_window = NAN; }, "excitation_window");
  names([](auto& c) { c.excitation_threshold = 2.5, c.probe_snr = 0.0; }, "probe_snr");  // no dither to excite with
  names([](auto& c) { c.excitation_patrol = 6.0; }, "excitation_patrol");  // no recent-gain test without the suspicion
  names([](auto& c) { c.excitation_threshold = 2.5, c.excitation_patrol = 3.0; }, "excitation_patrol");  // < 2 excitation_time
  names([](auto& c) { c.excitation_threshold = 2.5, c.excitation_patrol = -1.0; }, "excitation_patrol");
  // Inconsistent with another field.
  names([](auto& c) { c.detection_post = 6.0; }, "detection_post");  // > detection_window
  names([](auto& c) { c.refine_window = 10.0; }, "refine_window");   // < change_search
  names([](auto& c) { c.change_search_max = 10.0; }, "change_search_max");  // < change_search
  names([](auto& c) { c.lost_max = 0.97; }, "lost_max");             // no room for LOE below 1 - loe_min
  names([](auto& c) { c.gain_window = 2.0; }, "gain_window");         // shorter than detection_window
  names([](auto& c) { c.unflagged_persistence = 0.1; }, "unflagged_persistence");
  EXPECT_NE(message([](auto& c) { c.detection_post = 6.0; }).find("6.0"), std::string::npos);  // and the value
  // The noise levels: by index, with the value.
  Eigen::VectorXd noise = DefaultNoiseStd();
  noise(2) = -1.0;
  try {
    EstimatorFdi(m.A, m.B, m.Bw, 0.05, noise);
    ADD_FAILURE() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("noise_std(2)"), std::string::npos) << e.what();
  }
  EXPECT_EQ(message([](auto&) {}), "no throw");  // the defaults are valid
}

// Feeds the FDI an exact open-loop simulation of the ch3 model; `applied` maps (t, command) to the applied input.
template <typename Command, typename Applied, typename Measure>
void OpenLoop(double t0, int steps, Eigen::VectorXd& x, Command&& command, Applied&& applied,
              Measure&& measure) {
  const auto m = sim::Ch3Model();
  const auto zoh = DiscretizeZeroOrderHold(m.A, m.B, 0.05);
  Eigen::VectorXd u_prev(0);
  for (int k = 0; k < steps; ++k) {
    const double t = t0 + 0.05 * k;
    measure(t, x, u_prev);
    const Eigen::Vector2d u = command(t);
    x = zoh.Ad * x + zoh.Bd * applied(t, u);
    u_prev = u;
  }
}

TEST(EstimatorFdi, NaNAndMissingSamplesAreGapsAndRaiseNoFault) {
  const auto m = sim::Ch3Model();
  EstimatorFdi fdi(m.A, m.B, Eigen::MatrixXd(4, 0), 0.05, DefaultNoiseStd());
  Eigen::VectorXd x = (Eigen::VectorXd(4) << 0, 0, 500, 0).finished();
  auto command = [](double t) { return Eigen::Vector2d(0.2 * std::sin(0.3 * t), 0.2 * std::cos(0.2 * t)); };
  auto healthy = [](double, const Eigen::Vector2d& u) { return u; };
  int gaps_seen = 0;
  OpenLoop(0.0, 2400, x, command, healthy, [&](double t, const Eigen::VectorXd& xk, const Eigen::VectorXd& u_prev) {
    Eigen::VectorXd y = xk;
    if (t >= 30.0 && t < 31.0) y(1) = NAN;                             // a sensor dropout: NaN for 1 s
    if (t >= 60.0 && t < 62.0) return;                                 // samples missing for 2 s
    if (t >= 90.0 && t < 90.2) y.setConstant(std::numeric_limits<double>::infinity());
    fdi.Observe(t, y, u_prev);
    for (const auto& g : fdi.TakeDataGaps()) {
      ++gaps_seen;
      EXPECT_FALSE(g.reason.empty());
      EXPECT_LE(g.t_begin, g.t_end);
    }
    if (t > 30.02 && t < 30.98) {
      EXPECT_TRUE(fdi.in_gap());
      ASSERT_TRUE(fdi.current_gap());
      EXPECT_NEAR(fdi.current_gap()->t_begin, 29.95, 1e-9);
    }
  });
  EXPECT_EQ(gaps_seen, 3);
  for (const auto& e : fdi.TakeEvents()) ADD_FAILURE() << "event " << ToString(e.kind) << " at " << e.t;
  EXPECT_FALSE(fdi.Update().has_value());
  EXPECT_FALSE(fdi.in_gap());
  for (const auto& st : fdi.status()) EXPECT_EQ(st.state, ChannelState::kHealthy);
}

TEST(EstimatorFdi, ResumesAfterAGapAndStillFindsAFault) {
  const auto m = sim::Ch3Model();
  EstimatorFdi fdi(m.A, m.B, Eigen::MatrixXd(4, 0), 0.05, DefaultNoiseStd());
  Eigen::VectorXd x = (Eigen::VectorXd(4) << 0, 0, 500, 0).finished();
  auto command = [](double t) { return Eigen::Vector2d(0.2 * std::sin(0.3 * t), 0.2 * std::cos(0.2 * t)); };
  auto outage2 = [](double t, const Eigen::Vector2d& u) { return Eigen::Vector2d(u(0), t >= 40.0 ? 0.0 : u(1)); };
  OpenLoop(0.0, 1200, x, command, outage2, [&](double t, const Eigen::VectorXd& xk, const Eigen::VectorXd& u_prev) {
    Eigen::VectorXd y = xk;
    if (t >= 20.0 && t < 21.0) y(0) = NAN;
    fdi.Observe(t, y, u_prev);
  });
  EXPECT_EQ(fdi.TakeDataGaps().size(), 1u);
  EXPECT_EQ(fdi.status()[1].state, ChannelState::kOutage);
  EXPECT_EQ(fdi.status()[0].state, ChannelState::kHealthy);
}

TEST(EstimatorFdi, NeverGuessesWithoutExcitationAndListsTheOpenClasses) {
  // Channel 1 loses half its effectiveness at a constant command, and the probe is not applied:
  // LOE at 0.5 and stuck at half the command explain the data equally, so the FDI must not decide.
  // When the command starts to move (t = 40 s, inside the episode), stuck is rejected and the LOE reported.
  const auto m = sim::Ch3Model();
  EstimatorFdi fdi(m.A, m.B, Eigen::MatrixXd(4, 0), 0.05, DefaultNoiseStd());
  Eigen::VectorXd x = (Eigen::VectorXd(4) << 0, 0, 500, 0).finished();
  auto command = [](double t) {
    return Eigen::Vector2d(t < 40.0 ? 0.3 : 0.3 + 0.15 * std::sin(1.5 * (t - 40.0)), 0.0);
  };
  auto loe1 = [](double t, const Eigen::Vector2d& u) { return Eigen::Vector2d(t >= 20.0 ? 0.5 * u(0) : u(0), u(1)); };
  bool ambiguous_seen = false;
  OpenLoop(0.0, 1300, x, command, loe1, [&](double t, const Eigen::VectorXd& xk, const Eigen::VectorXd& u_prev) {
    fdi.Observe(t, xk, u_prev);
    const auto& st = fdi.status()[0];
    if (t < 40.0 && st.state != ChannelState::kHealthy) {
      EXPECT_TRUE(st.state == ChannelState::kSuspected || st.state == ChannelState::kAmbiguous) << ToString(st.state);
      EXPECT_FALSE(fdi.Update().has_value()) << "a class was reported at t = " << t;
      if (st.state == ChannelState::kAmbiguous && t > 25.0) {
        ambiguous_seen = true;
        const auto open = [&](ChannelState s) { return std::find(st.open.begin(), st.open.end(), s) != st.open.end(); };
        EXPECT_TRUE(open(ChannelState::kLoe));
        EXPECT_TRUE(open(ChannelState::kStuck));
        EXPECT_FALSE(open(ChannelState::kHealthy));
      }
    }
  });
  EXPECT_TRUE(ambiguous_seen);
  EXPECT_EQ(fdi.status()[0].state, ChannelState::kLoe);
  EXPECT_NEAR(fdi.status()[0].effectiveness, 0.5, fdi.status()[0].bound);
  EXPECT_EQ(fdi.status()[1].state, ChannelState::kHealthy);
}

// ch3/lf_E_d50_100 in estimator mode, open loop: exact measurements (no sensor noise, no current),
// a command held constant up to the fault, and a controller that reacts once the state leaves its
// healthy course. The fault is detected one to three samples after it begins, when every tau of the
// constant stretch still explains those few samples; the change time must be found again once the
// post-fault samples separate them, and the fault classified right with its start.
void ExpectFoundAfterAConstantCommand(InjectedFault::Type type, double effectiveness) {
  const auto m = sim::Ch3Model();
  const auto zoh = DiscretizeZeroOrderHold(m.A, m.B, 0.05);
  EstimatorFdi fdi(m.A, m.B, Eigen::MatrixXd(4, 0), 0.05, DefaultNoiseStd());
  Eigen::VectorXd x = (Eigen::VectorXd(4) << 0.1, -0.05, 500, 0.2).finished(), healthy = x;
  const Eigen::Vector2d held(0.2, 0.5);
  const Eigen::MatrixXd react = (Eigen::MatrixXd(2, 4) << 2, 1, 0, 0, 1, 3, 0, 0).finished();
  const double t_fault = 20.0;
  Eigen::VectorXd u_prev(0);
  std::optional<FaultReport> report;
  for (int k = 0; k <= 30 * 20 && !report; ++k) {
    const double t = 0.05 * k;
    fdi.Observe(t, x, u_prev);
    if (auto r = fdi.Update()) report = r;
    const Eigen::Vector2d u = held - react * (x - healthy);  // exactly `held` until the fault shows
    Eigen::Vector2d applied = u;
    if (t >= t_fault - 1e-9) applied(1) = type == InjectedFault::Type::kOutage ? 0.0 : effectiveness * u(1);
    x = zoh.Ad * x + zoh.Bd * applied;
    healthy = zoh.Ad * healthy + zoh.Bd * held;
    u_prev = u;
  }
  ASSERT_TRUE(report) << ToString(fdi.status()[1].state);
  EXPECT_LE(report->t_reported, t_fault + 3.0);
  EXPECT_NEAR(report->t_fault, t_fault, 0.051);
  ASSERT_EQ(report->faults.size(), 1u);
  EXPECT_EQ(report->faults[0].actuator, 2);
  EXPECT_EQ(report->faults[0].type, type);
  if (type == InjectedFault::Type::kLoe) {
    EXPECT_NEAR(report->faults[0].effectiveness, effectiveness, report->faults[0].bound);
  }
  EXPECT_EQ(fdi.status()[0].state, ChannelState::kHealthy);
}

TEST(EstimatorFdi, OutageDetectedAtOnceAfterAConstantCommandOnExactMeasurements) {
  ExpectFoundAfterAConstantCommand(InjectedFault::Type::kOutage, 0.0);
}

TEST(EstimatorFdi, LoeDetectedAtOnceAfterAConstantCommandOnExactMeasurements) {
  ExpectFoundAfterAConstantCommand(InjectedFault::Type::kLoe, 0.5);
}

TEST(ZeroOrderHold, MatchesTheDoubleIntegratorClosedForm) {
  const Eigen::MatrixXd A = (Eigen::MatrixXd(2, 2) << 0, 1, 0, 0).finished();
  const Eigen::MatrixXd B = (Eigen::MatrixXd(2, 1) << 0, 1).finished();
  const auto zoh = DiscretizeZeroOrderHold(A, B, 0.1);
  EXPECT_NEAR(zoh.Ad(0, 1), 0.1, 1e-15);
  EXPECT_NEAR(zoh.Bd(0, 0), 0.005, 1e-15);  // dt^2 / 2
  EXPECT_NEAR(zoh.Bd(1, 0), 0.1, 1e-15);
  EXPECT_THROW(DiscretizeZeroOrderHold(A, B, 0.0), std::invalid_argument);
}

TEST(OutputErrorRegression, RecoversAKnownInputModelExactly) {
  const auto m = sim::Ch3Model();
  const auto zoh = DiscretizeZeroOrderHold(m.A, m.B, 0.05);
  // u_applied = [0.4 u1 + 0.1; u2 - 0.05]: theta_in = [a1, c1, c2].
  OutputErrorRegression r(zoh.Ad, zoh.Bd, DefaultNoiseStd(), 3);
  Eigen::VectorXd x = (Eigen::VectorXd(4) << 0.1, -0.01, 500, 0.02).finished();
  r.Start(x);
  for (int j = 0; j < 200; ++j) {
    const Eigen::Vector2d u(std::sin(0.1 * j), std::cos(0.07 * j));
    Eigen::MatrixXd P = Eigen::MatrixXd::Zero(2, 3);
    P << u(0), 1, 0, 0, 0, 1;
    x = zoh.Ad * x + zoh.Bd * Eigen::Vector2d(0.4 * u(0) + 0.1, u(1) - 0.05);
    r.Add(Eigen::Vector2d(0, u(1)), P, x);
  }
  const auto s = r.Solve();
  ASSERT_TRUE(s.ok);
  EXPECT_NEAR(s.theta.head(4).norm(), 0.0, 1e-6);  // x0 was measured exactly
  EXPECT_NEAR(s.theta(4), 0.4, 1e-6);
  EXPECT_NEAR(s.theta(5), 0.1, 1e-6);
  EXPECT_NEAR(s.theta(6), -0.05, 1e-6);
}

}  // namespace
}  // namespace fdi
