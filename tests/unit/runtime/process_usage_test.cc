// The step-loop usage a process logs for bench/step_bench (runtime/process_usage.h).
#include <chrono>
#include <regex>
#include <string>
#include <thread>

#include <gtest/gtest.h>

#include "fdir/runtime/process_usage.h"

namespace fdir::runtime {
namespace {

// Spins on this thread for at least `seconds` of its CPU time.
void Burn(double seconds) {
  const ProcessUsage start = ProcessUsage::Now();
  volatile double sink = 0.0;
  while ((ProcessUsage::Now() - start).cpu_seconds < seconds)
    for (int i = 0; i < 1000; ++i) sink = sink + 1e-9 * i;
}

TEST(ProcessUsageTest, CountsTheCpuOfEveryThread) {
  const ProcessUsage start = ProcessUsage::Now();
  std::thread other([] { Burn(0.05); });
  other.join();
  Burn(0.05);
  std::this_thread::sleep_for(std::chrono::milliseconds(2));  // a wait: a voluntary switch
  const ProcessUsage used = ProcessUsage::Now() - start;
  EXPECT_GE(used.cpu_seconds, 0.1);  // the other thread's 50 ms count too
  EXPECT_LT(used.cpu_seconds, 5.0);
  EXPECT_GE(used.voluntary_switches, 1);
  EXPECT_GE(used.involuntary_switches, 0);
}

TEST(ProcessUsageTest, PerStepTextIsWhatStepBenchParses) {
  ProcessUsage used;
  used.cpu_seconds = 0.5;
  used.voluntary_switches = 3000;
  used.involuntary_switches = 1000;
  const std::string text = PerStepText(used, 2000);
  EXPECT_EQ(text, "step loop over 2000 steps: CPU 250.0 us, context switches 2.00 (1.50 voluntary) per step");
  // bench/step_bench's STEP_LOOP pattern.
  EXPECT_TRUE(std::regex_search(text, std::regex(R"(step loop over (\d+) steps: CPU ([\d.]+) us, context switches ([\d.]+) \(([\d.]+) voluntary\))")));
  EXPECT_EQ(PerStepText(used, 0), "step loop over 1 steps: CPU 500000.0 us, context switches 4000.00 (3000.00 voluntary) per step");
}

}  // namespace
}  // namespace fdir::runtime
