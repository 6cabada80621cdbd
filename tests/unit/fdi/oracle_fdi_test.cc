// The oracle FDI reports what the thesis' tables assume: the true fault after Δ,
// with the prescribed severity error and a bound that covers it.
#include <cmath>

#include <gtest/gtest.h>

#include "fdi/oracle_fdi.h"

namespace fdi {
namespace {

using fdir::supervisor_free::FaultType;

TrueFault Loe(double t, int actuator, double effectiveness) {
  TrueFault f;
  f.t = t;
  f.actuator = actuator;
  f.type = fdir::supervisor_free::FaultType::kLoe;
  f.effectiveness = effectiveness;
  return f;
}

TEST(OracleFdi, ReportsAfterTheDelayWithBoundedSeverityError) {
  OracleFdi oracle(20.0, 0.1);
  oracle.OnTrueFault(Loe(200.0, 1, 0.5));
  EXPECT_FALSE(oracle.Update(200.0));
  EXPECT_FALSE(oracle.Update(219.95));
  const auto report = oracle.Update(220.0);
  ASSERT_TRUE(report);
  EXPECT_DOUBLE_EQ(report->t_fault, 200.0);
  EXPECT_DOUBLE_EQ(report->t_reported, 220.0);
  ASSERT_EQ(report->faults.size(), 1u);
  const auto& f = report->faults[0];
  EXPECT_EQ(f.type, FaultType::kLoe);
  EXPECT_DOUBLE_EQ(f.effectiveness, 0.55);          // Γ̂ = 1.1 Γ (docs/design/ch3.md §9)
  EXPECT_NEAR(f.bound, 0.055, 1e-15);               // ξ_M = 0.1 Γ̂
  EXPECT_LE(std::fabs(0.5 - f.effectiveness), f.bound + 1e-15);  // the truth is inside the bound
  EXPECT_FALSE(oracle.Update(230.0));               // reported once
}

TEST(OracleFdi, KeepsEveryChannelInForceAndClears) {
  OracleFdi oracle(0.0, 0.0);
  TrueFault outage;
  outage.t = 10;
  outage.actuator = 2;
  outage.type = fdir::supervisor_free::FaultType::kOutage;
  oracle.OnTrueFault(outage);
  oracle.OnTrueFault(Loe(10, 1, 0.3));
  auto report = oracle.Update(10.0);
  ASSERT_TRUE(report);
  ASSERT_EQ(report->faults.size(), 2u);  // concurrent faults in one report, by actuator
  EXPECT_EQ(report->faults[0].actuator, 1);
  EXPECT_EQ(report->faults[1].type, FaultType::kOutage);
  TrueFault clear;
  clear.t = 50;
  clear.actuator = 2;
  clear.type = fdir::supervisor_free::FaultType::kNone;
  oracle.OnTrueFault(clear);
  report = oracle.Update(50.0);
  ASSERT_TRUE(report);
  ASSERT_EQ(report->faults.size(), 1u);
  EXPECT_EQ(report->faults[0].actuator, 1);
}

TEST(OracleFdi, PerFaultDelaysReorderReports) {
  OracleFdi oracle(100.0, 0.0);
  TrueFault first = Loe(200, 1, 0.5);               // default Δ = 100 -> reported at 300
  TrueFault second = Loe(210, 2, 0.5);
  second.delay = 1.0;                               // reported at 211
  oracle.OnTrueFault(first);
  oracle.OnTrueFault(second);
  auto report = oracle.Update(211.0);
  ASSERT_TRUE(report);
  ASSERT_EQ(report->faults.size(), 1u);
  EXPECT_EQ(report->faults[0].actuator, 2);
  report = oracle.Update(300.0);
  ASSERT_TRUE(report);
  EXPECT_EQ(report->faults.size(), 2u);
}

TEST(OracleFdi, StuckValueIsExactAndArgumentsChecked) {
  OracleFdi oracle(5.0, 0.2);
  TrueFault stuck;
  stuck.t = 1;
  stuck.actuator = 2;
  stuck.type = fdir::supervisor_free::FaultType::kStuck;
  stuck.stuck_value = 1.0;
  oracle.OnTrueFault(stuck);
  const auto report = oracle.Update(6.0);
  ASSERT_TRUE(report);
  EXPECT_DOUBLE_EQ(report->faults[0].stuck_value, 1.0);
  EXPECT_THROW(OracleFdi(-1.0, 0.0), std::invalid_argument);
  EXPECT_THROW(OracleFdi(1.0, NAN), std::invalid_argument);
}

}  // namespace
}  // namespace fdi
