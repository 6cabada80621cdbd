// Estimator FDI benchmark (figures, not a test): every fault type x actuator x noise level x
// vehicle (seed and initial state) in the closed loop of tests/unit/fdi/closed_loop_sim.h, plus
// false alarms per hour of healthy missions and the cost of an Observe call. Markdown on stdout.
//
//   fdi_bench [--hours H] [--seeds N]    (defaults: 10 h of healthy time per noise level, 3 vehicles)
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "closed_loop_sim.h"
#include "fdir/runtime/cli.h"
#include "fdir/runtime/exit_codes.h"

namespace {

using fdi::sim::InjectedFault;

struct Kind {
  const char* name;
  InjectedFault::Type type;
  double effectiveness;
  std::optional<double> stuck;
  double t_start;  // stuck at the held value: before the ramp ends, or it stays invisible
};

std::string Stat(const std::vector<double>& v) {
  if (v.empty()) return "-";
  const double mean = [&] { double s = 0; for (double x : v) s += x; return s / v.size(); }();
  char b[64];
  std::snprintf(b, sizeof b, "%.2f / %.2f", mean, *std::max_element(v.begin(), v.end()));
  return b;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"fdi_bench: the estimator FDI over every fault type, actuator, noise level and seed"};
  fdir::runtime::ConfigureApp(app, "fdi_bench");
  double hours = 10.0;
  int seeds = 3;
  fdir::runtime::AddNumberFlag(app, "--hours", &hours, fdir::runtime::NumberRule::kPositive,
                               "healthy hours per noise level (default 10)");
  fdir::runtime::AddIntFlag(app, "--seeds", &seeds, 1, 1000, "vehicles (seed and initial state) per case (default 3)");
  if (const auto status = fdir::runtime::ParseCommandLine(app, argc, argv)) return *status;
  const Kind kinds[] = {{"loe 0.5", InjectedFault::Type::kLoe, 0.5, std::nullopt, 100.0},
                        {"loe 0.3", InjectedFault::Type::kLoe, 0.3, std::nullopt, 100.0},
                        {"outage", InjectedFault::Type::kOutage, 1.0, std::nullopt, 100.0},
                        {"stuck 0.3", InjectedFault::Type::kStuck, 1.0, 0.3, 100.0},
                        {"stuck held", InjectedFault::Type::kStuck, 1.0, std::nullopt, 270.0}};
  const struct { const char* name; Eigen::VectorXd std; } noises[] = {{"default", fdi::DefaultNoiseStd()},
                                                                       {"high (3x)", fdi::HighNoiseStd()}};
  std::printf("## Estimator FDI (ch3 model, dt 0.05 s, current intensity 4e-4, fault 20 s into the run, %d vehicles)\n\n", seeds);
  std::printf("Delays in s after the fault (stuck held: after it became visible, |u_cmd - u_bar| >= 0.05 rad), mean / max; "
              "severity error |gamma - Gamma_hat| (LOE) or |u_bar - u_hat| (stuck), mean / max.\n\n");
  std::printf("| fault | act | noise | detected | detection | isolation | classified report | correct | severity error | bound xi_M |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|\n");
  double observe_s = 0;
  long steps = 0;
  for (const auto& noise : noises)
    for (const auto& kind : kinds)
      for (int actuator = 1; actuator <= 2; ++actuator) {
        std::vector<double> det, iso, rep, err, bound;
        int detected = 0, right = 0;
        for (int s = 0; s < seeds; ++s) {
          fdi::sim::SimConfig c;
          c.noise_std = noise.std;
          c.seed = 100 + 7 * s + actuator;
          c.t_start = kind.t_start;
          c.faults.push_back({c.t_start + 20.0, actuator, kind.type, kind.effectiveness, kind.stuck});
          const auto r = fdi::sim::RunClosedLoop(c);
          observe_s += r.observe_seconds;
          steps += r.steps;
          const auto o = fdi::sim::Evaluate(r, c, 0);
          const bool held = kind.type == InjectedFault::Type::kStuck && !kind.stuck;
          if (o.detection_delay) {
            ++detected;
            det.push_back(held ? o.visible_delay.value_or(NAN) : *o.detection_delay);
          }
          const double shift = held && !std::isnan(r.visible_at[0]) ? r.visible_at[0] - c.faults[0].t : 0.0;
          if (o.isolation_delay && !o.wrong_channel) iso.push_back(*o.isolation_delay - shift);
          if (o.report_delay) rep.push_back(*o.report_delay - shift);
          right += o.classified_right && !o.wrong_channel;
          if (o.classified_right && kind.type != InjectedFault::Type::kOutage) {
            err.push_back(o.severity_error);
            if (kind.type == InjectedFault::Type::kLoe) bound.push_back(o.bound);
          }
        }
        std::printf("| %s | %d | %s | %d/%d | %s | %s | %s | %d/%d | %s | %s |\n", kind.name, actuator, noise.name, detected,
                    seeds, Stat(det).c_str(), Stat(iso).c_str(), Stat(rep).c_str(), right, seeds,
                    kind.type == InjectedFault::Type::kOutage ? "-" : Stat(err).c_str(), Stat(bound).c_str());
      }
  std::printf("\n| noise | healthy time [h] | detections | false alarms per hour |\n|---|---|---|---|\n");
  for (const auto& noise : noises) {
    int alarms = 0;
    const int missions = std::max(1, static_cast<int>(std::lround(hours * 3.6)));  // 1000 s missions
    for (int i = 0; i < missions; ++i) {
      fdi::sim::SimConfig c;
      c.noise_std = noise.std;
      c.t_start = 0.0;
      c.duration = 1000.0;
      c.seed = 1000 + i;
      c.x0 = (Eigen::VectorXd(4) << 3, 0, 500, 2).finished();
      const auto r = fdi::sim::RunClosedLoop(c);
      observe_s += r.observe_seconds;
      steps += r.steps;
      alarms += fdi::sim::CountDetections(r);
    }
    const double h = missions * 1000.0 / 3600.0;
    std::printf("| %s | %.1f | %d | %.3f |\n", noise.name, h, alarms, alarms / h);
  }
  std::printf("\nObserve + Update: %.1f us per call (mean over %ld calls).\n", 1e6 * observe_s / steps, steps);
  return fdir::exit_code::kOk;
}
