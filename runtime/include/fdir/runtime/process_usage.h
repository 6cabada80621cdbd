// What a process's step loop costs the machine, for the benchmarks (bench/step_bench): the CPU
// time of all its threads (its own DDS receive threads included) and its context switches,
// between two samples taken by the process itself. perf stat over a whole run also counts the
// start-up (designs, discovery) and the monitor's plots, which dominate short runs; these figures
// count the steps alone.
#pragma once

#include <string>

namespace fdir::runtime {

struct ProcessUsage {
  double cpu_seconds = 0.0;          // user + system, every thread (CLOCK_PROCESS_CPUTIME_ID)
  long voluntary_switches = 0;       // waits (a futex, a socket): getrusage ru_nvcsw, every thread
  long involuntary_switches = 0;     // preemptions: ru_nivcsw

  /// The process's usage so far.
  static ProcessUsage Now();
  ProcessUsage operator-(const ProcessUsage& earlier) const;
};

/// The calling thread's CPU time so far, s (CLOCK_THREAD_CPUTIME_ID): a call's own cost, not
/// charged for the time it was preempted.
double ThreadCpuSeconds();

/// One log line's worth, per step: "step loop over N steps: CPU 123.4 us, context switches 5.67
/// (4.12 voluntary) per step". steps < 1 counts as 1. step_bench parses exactly this text.
std::string PerStepText(const ProcessUsage& used, long steps);

}  // namespace fdir::runtime
