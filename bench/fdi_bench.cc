// Estimator FDI benchmark (figures, not a test): every fault type x actuator x phase of the leader's
// mission x noise level x vehicle (seed and initial state) in the closed loop of
// tests/unit/fdi/closed_loop_sim.h, concurrent faults on both actuators, the confusion matrix of the
// final classifications, the cost of the probing dither, false alarms per hour of healthy missions
// and the cost of an Observe + Update call. Markdown on stdout.
//
//   fdi_bench [--hours H] [--seeds N] [--quick]
//     --hours  healthy time per noise level for the false-alarm count (default 10)
//     --seeds  vehicles (seed and initial state) per case (default 10)
//     --quick  only the ramp phase and the faults of the original table (for iterating)
//     --only   only the cases whose row starts with this text, e.g. "outage | 2 | rest" (for iterating)
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <string>
#include <vector>

#include "closed_loop_sim.h"
#include "fdir/runtime/cli.h"
#include "fdir/runtime/exit_codes.h"

namespace {

using fdi::sim::InjectedFault;
using fdir::supervisor_free::FaultType;

struct Kind {
  const char* name;
  InjectedFault::Type type;
  double effectiveness;
  std::optional<double> stuck;  // none with kStuck: frozen at the held value
  bool original;                // in the issue-18 table (--quick)
};

struct Phase {
  const char* name;
  double t_start;       // mission time of the run's first step; the fault comes 20 s later
  double t_start_held;  // the same for stuck at the held value (it must see the command move)
};

std::string Stat(const std::vector<double>& v) {
  if (v.empty()) return "-";
  double s = 0;
  for (double x : v) s += x;
  char b[64];
  std::snprintf(b, sizeof b, "%.2f / %.2f", s / v.size(), *std::max_element(v.begin(), v.end()));
  return b;
}

// Columns of the confusion matrix: what the last report says of the faulty actuator.
enum Col { kNone, kLoeCol, kOutageCol, kStuckCol, kCols };
const char* kColNames[kCols] = {"none (healthy / undecided)", "loe", "outage", "stuck"};
int ColOf(const std::optional<fdir::supervisor_free::ActuatorFault>& f) {
  if (!f) return kNone;
  return f->type == FaultType::kLoe ? kLoeCol : f->type == FaultType::kOutage ? kOutageCol : kStuckCol;
}
int TrueCol(InjectedFault::Type t) {
  return t == InjectedFault::Type::kLoe ? kLoeCol : t == InjectedFault::Type::kOutage ? kOutageCol : kStuckCol;
}

struct Accumulator {
  int runs = 0, visible = 0, detected = 0, right = 0, wrong = 0, in_time = 0;
  int identifiable = 0, identifiable_in_time = 0;  // identifiable by the target (ideal test), and of those in time
  std::vector<double> ideal, det, iso, rep, err, bound, probe_j, probe_t;
};

// Target of issue 18 for the classified report (s after the fault, or after it became visible).
double Target(InjectedFault::Type t, bool high_noise) {
  if (high_noise) return 10.0;
  return t == InjectedFault::Type::kLoe ? 6.0 : 3.0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"fdi_bench: the estimator FDI over every fault type, actuator, noise level and seed"};
  fdir::runtime::ConfigureApp(app, "fdi_bench");
  double hours = 10.0;
  int seeds = 10;
  bool quick = false;
  std::string only;
  fdir::runtime::AddNumberFlag(app, "--hours", &hours, fdir::runtime::NumberRule::kNonNegative,
                               "healthy hours per noise level (default 10)");
  fdir::runtime::AddIntFlag(app, "--seeds", &seeds, 1, 1000, "vehicles (seed and initial state) per case (default 10)");
  fdir::runtime::AddSwitch(app, "--quick", &quick, "only the cases of the issue-18 table");
  app.add_option("--only", only, "only the cases whose row starts with this text, e.g. \"outage | 2 | rest\"");
  fdi::EstimatorFdiConfig config;
  app.add_option("--excitation-threshold", config.excitation_threshold, "EstimatorFdiConfig::excitation_threshold (0: no excitation on suspicion)");
  app.add_option("--excitation-time", config.excitation_time, "EstimatorFdiConfig::excitation_time (s)");
  app.add_option("--probe-snr", config.probe_snr, "EstimatorFdiConfig::probe_snr");
  app.add_option("--excitation-patrol", config.excitation_patrol, "EstimatorFdiConfig::excitation_patrol (s; 0: off)");
  if (const auto status = fdir::runtime::ParseCommandLine(app, argc, argv)) return *status;
  try {
    fdi::ValidateConfig(config, 0.05);
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "fdi_bench: %s\n", e.what());
    return fdir::exit_code::kBadInput;
  }
  const fdi::EstimatorFdiConfig fdi_config = config;
  const Kind kinds[] = {{"loe 0.3", InjectedFault::Type::kLoe, 0.3, std::nullopt, true},
                        {"loe 0.5", InjectedFault::Type::kLoe, 0.5, std::nullopt, true},
                        {"loe 0.7", InjectedFault::Type::kLoe, 0.7, std::nullopt, false},
                        {"loe 0.9", InjectedFault::Type::kLoe, 0.9, std::nullopt, false},
                        {"outage", InjectedFault::Type::kOutage, 1.0, std::nullopt, true},
                        {"stuck +0.1", InjectedFault::Type::kStuck, 1.0, 0.1, false},
                        {"stuck -0.1", InjectedFault::Type::kStuck, 1.0, -0.1, false},
                        {"stuck 0.3", InjectedFault::Type::kStuck, 1.0, 0.3, true},
                        {"stuck +0.5", InjectedFault::Type::kStuck, 1.0, 0.5, false},
                        {"stuck -0.5", InjectedFault::Type::kStuck, 1.0, -0.5, false},
                        {"stuck held", InjectedFault::Type::kStuck, 1.0, std::nullopt, true}};
  // Ramp: the leader's depth ramp (100-300 s); rest: the 550 m plateau (300-600 s), where the commands
  // only hold the trim and the current (an LOE or an outage there can be invisible: see "visible").
  const Phase phases[] = {{"ramp", 100.0, 270.0}, {"rest", 400.0, 400.0}};
  const struct { const char* name; Eigen::VectorXd std; bool high; } noises[] = {
      {"default", fdi::DefaultNoiseStd(), false}, {"3x", fdi::HighNoiseStd(), true}};

  std::printf("## Estimator FDI (ch3 model, dt 0.05 s, current intensity 4e-4, fault 20 s into the run, %d vehicles per case; "
              "excitation_threshold %g, excitation_time %g s, probe_snr %g, excitation_patrol %g s)\n\n",
              seeds, fdi_config.excitation_threshold, fdi_config.excitation_time, fdi_config.probe_snr,
              fdi_config.excitation_patrol);
  std::printf("Delays in s after the fault (stuck held: after it became visible, |u_cmd - u_bar| >= 0.05 rad), mean / max. "
              "visible: the applied input differed from the command by >= 0.05 rad at some step (an LOE or outage at a "
              "near-zero command is not, and cannot be detected). correct: the last report gives the actuator the "
              "right class (a stuck fault frozen below stuck_min = %.2f rad may be reported as an outage, the FDI's "
              "indifference zone), wrong: another class, or another actuator isolated. in time: correct with the classified "
              "report within the issue-18 target (3 s outage / stuck, 6 s LOE at default noise, 10 s at 3x) and, for an LOE, "
              "the truth inside the reported bound. ideal: when the ideal test (known plant, fault start and signature, "
              "no current to estimate) reaches z = 5.5, the FDI's detection threshold: no detector at that false-alarm "
              "rate can see the fault sooner; identifiable: visible faults the ideal test detects within the target, and "
              "of those in time. Severity "
              "error |gamma - Gamma_hat| (LOE) or |u_bar - u_hat| (stuck), mean / max; xi_M the reported LOE bound. "
              "probe: the dither's energy int |d|^2 dt (rad^2 s, its direct share of J with R = I) and duration (s).\n\n",
              fdi_config.stuck_min);
  std::printf("| fault | act | phase | noise | visible | ideal | detected | detection | isolation | classified report | correct | wrong | in time | identifiable: in time | severity error | bound xi_M | probe J / s |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  double observe_s = 0, observe_cpu_s = 0;
  long steps = 0;
  std::map<std::string, std::vector<std::vector<int>>> confusion;  // per noise: [true][reported]
  for (const auto& noise : noises) confusion[noise.name].assign(kCols, std::vector<int>(kCols, 0));
  struct Summary { int visible = 0, right = 0, wrong = 0, in_time = 0, identifiable = 0, identifiable_in_time = 0; };
  std::map<std::string, Summary> summary;

  auto run_case = [&](const char* label, const char* act_label, const Phase& phase, const auto& noise,
                      const std::vector<InjectedFault>& pattern, bool held_case) {
    const std::string row = std::string(label) + " | " + act_label + " | " + phase.name + " | " + noise.name;
    if (row.compare(0, only.size(), only) != 0) return;
    Accumulator acc;
    for (int s = 0; s < seeds; ++s) {
      fdi::sim::SimConfig c;
      c.noise_std = noise.std;
      c.seed = 100 + 7 * s + pattern.front().actuator + 31 * (pattern.size() - 1) + (phase.t_start > 200 ? 1000 : 0);
      c.t_start = held_case ? phase.t_start_held : phase.t_start;
      for (InjectedFault f : pattern) {
        f.t = c.t_start + 20.0;
        c.faults.push_back(f);
      }
      const auto r = fdi::sim::RunClosedLoop(c, fdi_config);
      observe_s += r.observe_seconds;
      observe_cpu_s += r.observe_cpu_seconds;
      steps += r.steps;
      acc.probe_j.push_back(r.probe_energy);
      acc.probe_t.push_back(r.probe_time);
      for (std::size_t i = 0; i < c.faults.size(); ++i) {
        const InjectedFault& f = c.faults[i];
        ++acc.runs;
        const auto o = fdi::sim::Evaluate(r, c, static_cast<int>(i));
        const bool visible = !std::isnan(r.visible_at[i]);
        const bool held = f.type == InjectedFault::Type::kStuck && !f.stuck_value;
        const double shift = held && visible ? r.visible_at[i] - f.t : 0.0;
        if (!visible) continue;
        ++acc.visible;
        // The ideal test (closed_loop_sim.h: known plant, start and signature) could detect it from here on.
        const double ideal = r.identifiable_at[i] - f.t - shift;
        if (!std::isnan(ideal)) acc.ideal.push_back(ideal);
        const bool identifiable = !std::isnan(ideal) && ideal <= Target(f.type, noise.high);
        acc.identifiable += identifiable;
        if (o.detection_delay) {
          ++acc.detected;
          acc.det.push_back(held ? o.visible_delay.value_or(NAN) : *o.detection_delay);
        }
        if (o.isolation_delay) acc.iso.push_back(*o.isolation_delay - shift);
        const int got = ColOf(o.final_estimate);
        int want = TrueCol(f.type);
        // Frozen below stuck_min: the FDI's indifference zone, outage or stuck (at its value) are both right.
        if (f.type == InjectedFault::Type::kStuck && std::fabs(r.held_values[i]) < fdi_config.stuck_min && got == kOutageCol)
          want = kOutageCol;
        confusion[noise.name][TrueCol(f.type)][got]++;
        // Concurrent faults isolate the other actuator on purpose: wrong_channel only counts alone.
        const bool wrong_channel = o.wrong_channel && c.faults.size() == 1;
        const bool right = got == want && !wrong_channel;
        // The first report of the right class, counted from when the fault was visible (stuck held).
        std::optional<double> report;
        for (const auto& tr : r.reports) {
          if (tr.t < f.t - 1e-9) continue;
          bool has = false;
          for (const auto& a : tr.report.faults) has = has || (a.actuator == f.actuator && ColOf(a) == want);
          if (has) {
            report = tr.t - f.t - shift;
            break;
          }
        }
        if (report) acc.rep.push_back(*report);
        acc.right += right;
        acc.wrong += !right && got != kNone;
        acc.wrong += wrong_channel && got == kNone;
        // In time: the right class within the target and, for an LOE, the truth inside the reported bound.
        const bool severity_ok = f.type != InjectedFault::Type::kLoe ||
                                 (o.final_estimate && std::fabs(f.effectiveness - o.final_estimate->effectiveness) <= o.final_estimate->bound);
        if (right && report && *report <= Target(f.type, noise.high) && severity_ok) {
          ++acc.in_time;
          acc.identifiable_in_time += identifiable;
        }
        if (right && o.final_estimate && f.type == InjectedFault::Type::kLoe) {
          acc.err.push_back(std::fabs(f.effectiveness - o.final_estimate->effectiveness));
          acc.bound.push_back(o.final_estimate->bound);
        }
        if (right && o.final_estimate && o.final_estimate->type == FaultType::kStuck)
          acc.err.push_back(std::fabs(r.held_values[i] - o.final_estimate->stuck_value));
      }
    }
    char probe[64];
    std::snprintf(probe, sizeof probe, "%.3f / %.1f", [&] { double s = 0; for (double x : acc.probe_j) s += x; return s / acc.probe_j.size(); }(),
                  [&] { double s = 0; for (double x : acc.probe_t) s += x; return s / acc.probe_t.size(); }());
    std::printf("| %s | %s | %s | %s | %d/%d | %s | %d/%d | %s | %s | %s | %d/%d | %d | %d/%d | %d/%d | %s | %s | %s |\n", label,
                act_label, phase.name, noise.name, acc.visible, acc.runs, Stat(acc.ideal).c_str(), acc.detected, acc.visible,
                Stat(acc.det).c_str(), Stat(acc.iso).c_str(), Stat(acc.rep).c_str(), acc.right, acc.visible, acc.wrong,
                acc.in_time, acc.visible, acc.identifiable_in_time, acc.identifiable, Stat(acc.err).c_str(),
                Stat(acc.bound).c_str(), probe);
    Summary& sum = summary[noise.name];
    sum.visible += acc.visible, sum.right += acc.right, sum.wrong += acc.wrong, sum.in_time += acc.in_time;
    sum.identifiable += acc.identifiable, sum.identifiable_in_time += acc.identifiable_in_time;
  };

  for (const auto& noise : noises)
    for (const auto& phase : phases) {
      if (quick && std::strcmp(phase.name, "ramp")) continue;
      for (const auto& kind : kinds) {
        if (quick && !kind.original) continue;
        const bool held = kind.type == InjectedFault::Type::kStuck && !kind.stuck;
        if (held && !std::strcmp(phase.name, "rest")) continue;  // the command never leaves the held value at rest
        for (int actuator = 1; actuator <= 2; ++actuator) {
          InjectedFault f;
          f.actuator = actuator;
          f.type = kind.type;
          f.effectiveness = kind.effectiveness;
          f.stuck_value = kind.stuck;
          run_case(kind.name, actuator == 1 ? "1" : "2", phase, noise, {f}, held);
        }
      }
      if (quick) continue;
      // Concurrent faults on both actuators of one vehicle, at the same instant.
      InjectedFault outage2{0, 2, InjectedFault::Type::kOutage, 1.0, std::nullopt};
      InjectedFault loe1{0, 1, InjectedFault::Type::kLoe, 0.5, std::nullopt};
      InjectedFault stuck1{0, 1, InjectedFault::Type::kStuck, 1.0, 0.3};
      InjectedFault loe2{0, 2, InjectedFault::Type::kLoe, 0.7, std::nullopt};
      run_case("outage + loe 0.5", "2 + 1", phase, noise, {outage2, loe1}, false);
      run_case("stuck 0.3 + loe 0.7", "1 + 2", phase, noise, {stuck1, loe2}, false);
    }

  std::printf("\n### Totals over the visible faults\n\n| noise | visible | correct | wrong | in time |\n|---|---|---|---|---|\n");
  for (const auto& noise : noises) {
    const Summary& s = summary[noise.name];
    std::printf("| %s | %d | %d (%.1f %%) | %d | %d (%.1f %%) |\n", noise.name, s.visible, s.right,
                100.0 * s.right / std::max(1, s.visible), s.wrong, s.in_time, 100.0 * s.in_time / std::max(1, s.visible));
  }
  // The timing target split by what the data allow: a fault the ideal test cannot detect within the
  // target (an LOE at a small command) is counted on its own row, not hidden among the others.
  std::printf("\n### In time, split by what is identifiable within the target (ideal test, z = 5.5)\n\n"
              "| noise | faults | identifiable within the target | of those in time | not identifiable within the target | of those in time |\n"
              "|---|---|---|---|---|---|\n");
  for (const auto& noise : noises) {
    const Summary& s = summary[noise.name];
    const int rest = s.visible - s.identifiable, rest_in_time = s.in_time - s.identifiable_in_time;
    std::printf("| %s | %d | %d | %d (%.1f %%) | %d | %d |\n", noise.name, s.visible, s.identifiable, s.identifiable_in_time,
                100.0 * s.identifiable_in_time / std::max(1, s.identifiable), rest, rest_in_time);
  }
  std::printf("\n### Confusion matrix (visible faults; rows: injected, columns: the last report for that actuator)\n\n");
  for (const auto& noise : noises) {
    std::printf("%s noise:\n\n| injected \\ reported |", noise.name);
    for (int j = 0; j < kCols; ++j) std::printf(" %s |", kColNames[j]);
    std::printf("\n|---|");
    for (int j = 0; j < kCols; ++j) std::printf("---|");
    std::printf("\n");
    for (int i = kLoeCol; i < kCols; ++i) {
      std::printf("| %s |", kColNames[i]);
      for (int j = 0; j < kCols; ++j) std::printf(" %d |", confusion[noise.name][i][j]);
      std::printf("\n");
    }
    std::printf("\n");
  }

  std::printf("Healthy missions: detections are false alarms; an excitation (a suspicion, EstimatorFdiConfig::excitation_threshold) "
              "is not an alarm but costs its dither: count, time and energy (rad^2 s, its direct share of J with R = I) per hour, "
              "and the largest |dither| (rad).\n\n");
  std::printf("| noise | healthy time [h] | detections | false alarms per hour | excitations per hour | dither s per hour | dither energy per hour | peak dither |\n|---|---|---|---|---|---|---|---|\n");
  for (const auto& noise : noises) {
    int alarms = 0, excitations = 0;
    double dither_s = 0.0, dither_j = 0.0, peak = 0.0;
    const int missions = std::max(1, static_cast<int>(std::lround(hours * 3.6)));  // 1000 s missions
    for (int i = 0; i < missions; ++i) {
      fdi::sim::SimConfig c;
      c.noise_std = noise.std;
      c.t_start = 0.0;
      c.duration = 1000.0;
      c.seed = 1000 + i;
      c.x0 = (Eigen::VectorXd(4) << 3, 0, 500, 2).finished();
      const auto r = fdi::sim::RunClosedLoop(c, fdi_config);
      observe_s += r.observe_seconds;
      observe_cpu_s += r.observe_cpu_seconds;
      steps += r.steps;
      alarms += fdi::sim::CountDetections(r);
      excitations += r.excitations;
      dither_s += r.probe_time;
      dither_j += r.probe_energy;
      peak = std::max(peak, r.probe_peak);
    }
    const double h = missions * 1000.0 / 3600.0;
    std::printf("| %s | %.1f | %d | %.3f | %.1f | %.1f | %.4f | %.3f |\n", noise.name, h, alarms, alarms / h, excitations / h,
                dither_s / h, dither_j / h, peak);
  }
  std::printf("\nObserve + Update: %.1f us per call (mean over %ld calls; wall time on a shared machine), %.1f us of CPU "
              "(this thread's, comparable under load).\n",
              1e6 * observe_s / steps, steps, 1e6 * observe_cpu_s / steps);
  return fdir::exit_code::kOk;
}
