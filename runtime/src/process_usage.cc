#include "fdir/runtime/process_usage.h"

#include <sys/resource.h>

#include <algorithm>
#include <ctime>

#include <spdlog/fmt/fmt.h>

namespace fdir::runtime {

ProcessUsage ProcessUsage::Now() {
  ProcessUsage u;
  timespec cpu{};
  if (clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &cpu) == 0)
    u.cpu_seconds = static_cast<double>(cpu.tv_sec) + 1e-9 * static_cast<double>(cpu.tv_nsec);
  rusage r{};
  if (getrusage(RUSAGE_SELF, &r) == 0) {  // RUSAGE_SELF: the sum over the process's threads
    u.voluntary_switches = r.ru_nvcsw;
    u.involuntary_switches = r.ru_nivcsw;
  }
  return u;
}

ProcessUsage ProcessUsage::operator-(const ProcessUsage& earlier) const {
  return {cpu_seconds - earlier.cpu_seconds, voluntary_switches - earlier.voluntary_switches,
          involuntary_switches - earlier.involuntary_switches};
}

double ThreadCpuSeconds() {
  timespec cpu{};
  if (clock_gettime(CLOCK_THREAD_CPUTIME_ID, &cpu) != 0) return 0.0;
  return static_cast<double>(cpu.tv_sec) + 1e-9 * static_cast<double>(cpu.tv_nsec);
}

std::string PerStepText(const ProcessUsage& used, long steps) {
  const double n = static_cast<double>(std::max(1L, steps));
  return fmt::format("step loop over {} steps: CPU {:.1f} us, context switches {:.2f} ({:.2f} voluntary) per step",
                     std::max(1L, steps), 1e6 * used.cpu_seconds / n,
                     static_cast<double>(used.voluntary_switches + used.involuntary_switches) / n,
                     static_cast<double>(used.voluntary_switches) / n);
}

}  // namespace fdir::runtime
