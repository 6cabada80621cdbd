// Micro-benchmark of the estimator FDI's per-step cost (figures, not a test): CPU microseconds per
// Observe + Update call in healthy running (the detectors only, every step of every vehicle) and
// through fault episodes, on the closed loop of tests/unit/fdi/closed_loop_sim.h, and a digest of
// everything the FDI said (every event with its full channel status and every report, bit for bit),
// so that a change meant only to make it faster can be shown to change no number: the digests of
// two builds must be equal.
//
//   fdi_step_bench [--repeats R] [--excitation]
//     --repeats     runs of every case; the CPU figure is the median (default 3)
//     --excitation  the excitation on suspicion on (fdi::WithExcitationOnSuspicion); the digest then
//                   differs from the passive FDI's, by design
//
// CPU time is this thread's (CLOCK_THREAD_CPUTIME_ID) around Observe + Update only, so the
// figures are comparable on a loaded machine (a preempted call is not charged for the wait).
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "closed_loop_sim.h"
#include "fdir/runtime/cli.h"
#include "fdir/runtime/exit_codes.h"

namespace {

using fdi::sim::InjectedFault;

// FNV-1a over the bytes of the values the FDI produced.
struct Digest {
  std::uint64_t h = 1469598103934665603ull;
  void Bytes(const void* p, std::size_t n) {
    const auto* b = static_cast<const unsigned char*>(p);
    for (std::size_t i = 0; i < n; ++i) h = (h ^ b[i]) * 1099511628211ull;
  }
  void D(double v) { Bytes(&v, sizeof v); }
  void I(long long v) { Bytes(&v, sizeof v); }
};

void Add(Digest& d, const fdi::ChannelStatus& s) {
  d.I(static_cast<int>(s.state));
  for (double v : {s.confidence, s.t_detected, s.t_isolated, s.t_fault_start, s.effectiveness, s.bound, s.stuck_value,
                   s.a_estimate, s.c_estimate, s.a_std, s.c_std})
    d.D(v);
  for (auto o : s.open) d.I(static_cast<int>(o));
}

void Add(Digest& d, const fdi::sim::SimRecord& r) {
  for (const auto& e : r.events) {
    d.I(static_cast<int>(e.kind));
    d.I(e.actuator);
    d.D(e.t);
    Add(d, e.status);
  }
  for (const auto& tr : r.reports) {
    d.D(tr.t);
    d.D(tr.report.t_fault);
    d.D(tr.report.t_reported);
    for (const auto& f : tr.report.faults) {
      d.I(f.actuator);
      d.I(static_cast<int>(f.type));
      d.D(f.effectiveness);
      d.D(f.bound);
      d.D(f.stuck_value);
    }
    for (double c : tr.report.confidence) d.D(c);
  }
  d.D(r.probe_energy);
  d.D(r.probe_time);
}

struct Case {
  std::string name;
  fdi::sim::SimConfig config;
};

std::vector<Case> Cases() {
  std::vector<Case> cases;
  auto healthy = [&](const char* name, fdi::sim::VehicleModel model, Eigen::VectorXd noise) {
    Case c{name, {}};
    c.config.model = std::move(model);
    c.config.noise_std = std::move(noise);
    c.config.t_start = 0.0;
    c.config.duration = 1000.0;
    c.config.seed = 1000;
    c.config.x0 = (Eigen::VectorXd(4) << 3, 0, 500, 2).finished();
    cases.push_back(c);
  };
  healthy("healthy ch3, 1000 s", fdi::sim::Ch3Model(), fdi::DefaultNoiseStd());
  healthy("healthy ch5 (current), 1000 s", fdi::sim::Ch5Model(), fdi::DefaultNoiseStd());
  healthy("healthy ch3 3x noise, 1000 s", fdi::sim::Ch3Model(), fdi::HighNoiseStd());
  auto fault = [&](const char* name, InjectedFault f, fdi::sim::VehicleModel model) {
    Case c{name, {}};
    c.config.model = std::move(model);
    c.config.t_start = 100.0;  // the depth ramp: excited commands
    c.config.duration = 60.0;
    c.config.seed = 7;
    f.t = c.config.t_start + 20.0;
    c.config.faults = {f};
    cases.push_back(c);
  };
  fault("loe 0.5 on 1, 60 s", {0, 1, InjectedFault::Type::kLoe, 0.5, std::nullopt}, fdi::sim::Ch3Model());
  fault("outage on 2, 60 s", {0, 2, InjectedFault::Type::kOutage, 1.0, std::nullopt}, fdi::sim::Ch3Model());
  fault("stuck 0.3 on 1, 60 s", {0, 1, InjectedFault::Type::kStuck, 1.0, 0.3}, fdi::sim::Ch3Model());
  fault("stuck held on 2, 60 s", {0, 2, InjectedFault::Type::kStuck, 1.0, std::nullopt}, fdi::sim::Ch3Model());
  fault("loe 0.3 on 2, ch5, 60 s", {0, 2, InjectedFault::Type::kLoe, 0.3, std::nullopt}, fdi::sim::Ch5Model());
  return cases;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"fdi_step_bench: CPU per Observe + Update call of the estimator FDI, and a digest of its outputs"};
  fdir::runtime::ConfigureApp(app, "fdi_step_bench");
  int repeats = 3;
  fdir::runtime::AddIntFlag(app, "--repeats", &repeats, 1, 100, "runs of every case; the CPU figure is their median (default 3)");
  bool excitation = false;
  app.add_flag("--excitation", excitation, "the excitation on suspicion on (fdi::WithExcitationOnSuspicion; default: off, the library default)");
  if (const auto status = fdir::runtime::ParseCommandLine(app, argc, argv)) return *status;
  const fdi::EstimatorFdiConfig fdi_config =
      excitation ? fdi::WithExcitationOnSuspicion(fdi::EstimatorFdiConfig{}) : fdi::EstimatorFdiConfig{};
  if (excitation) std::printf("Excitation on suspicion: on\n\n");
  std::printf("| case | calls | CPU us per call (median of %d) | events | reports | digest |\n|---|---|---|---|---|---|\n", repeats);
  Digest all;
  for (const auto& c : Cases()) {
    std::vector<double> us;
    Digest d;
    fdi::sim::SimRecord last;
    for (int r = 0; r < repeats; ++r) {
      last = fdi::sim::RunClosedLoop(c.config, fdi_config);
      us.push_back(1e6 * last.observe_cpu_seconds / std::max(1, last.steps));
      Digest one;
      Add(one, last);
      if (r > 0 && one.h != d.h) {
        std::printf("%s: the digest differs between two runs of the same case (not deterministic)\n", c.name.c_str());
        return fdir::exit_code::kFailed;
      }
      d = one;
    }
    std::sort(us.begin(), us.end());
    all.I(static_cast<long long>(d.h));
    std::printf("| %s | %d | %.1f | %zu | %zu | %016llx |\n", c.name.c_str(), last.steps, us[us.size() / 2], last.events.size(),
                last.reports.size(), static_cast<unsigned long long>(d.h));
  }
  std::printf("\nDigest of every case: %016llx (equal digests: the same outputs, bit for bit)\n",
              static_cast<unsigned long long>(all.h));
  return fdir::exit_code::kOk;
}
