// A single-vehicle closed-loop simulation for the estimator FDI (tests and bench/fdi_bench):
// the exact ZOH plant of sim_plant, a discrete LQR tracking the ch3 depth trapezoid (so the
// commands are excited as in the team runs), white measurement noise, a random-walk ocean current
// through Bw, faults injected at given times, the FDI fed exactly what an agent has (its noisy
// measurement and the command it sent), the FDI's probing dither added to the command, and (as an
// agent would) the LQR redesigned on every report so that the loop stays bounded.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include <Eigen/Dense>

#include "supervisor_free/faults.h"

#include "fdi/estimator_fdi.h"

namespace fdi::sim {

struct VehicleModel {
  Eigen::MatrixXd A, B, Bw;
};
/// Thesis section 3.3.1 (a22 = -0.35 as in scenarios/ch3_leader_follower.yaml); Bw of chapter 5 (ch3 gives none).
VehicleModel Ch3Model();
/// Chapter 5: A, B and Bw = [0.0402, 0.0311, 0, 0]^T.
VehicleModel Ch5Model();

struct InjectedFault {
  using Type = fdir::supervisor_free::FaultType;  // the project's one fault vocabulary (kNone: cleared)
  double t = 0.0;
  int actuator = 1;  // 1-based
  Type type = Type::kLoe;
  double effectiveness = 1.0;         // kLoe
  std::optional<double> stuck_value;  // kStuck; none: frozen at the value held when the fault began
};

struct SimConfig {
  VehicleModel model = Ch3Model();
  double dt = 0.05;
  double t_start = 100.0;   // mission time of the first step (the trapezoid ramps 100 -> 300 s)
  double duration = 60.0;   // s
  Eigen::VectorXd noise_std = DefaultNoiseStd();
  double current_intensity = 4e-4;  // (m/s)^2 / s (scenarios/ch5_switching.yaml), w_{k+1} = w_k + sqrt(intensity dt) N(0, 1)
  Eigen::VectorXd x0;       // empty: [0, 0, z_ref(t_start), 0] plus a seed-dependent perturbation
  std::uint64_t seed = 1;
  std::vector<InjectedFault> faults;  // time order
  bool probing = true;      // add EstimatorFdi::ProbingSignal to the command
  double state_weight = 1.0;  // LQR Q = state_weight I, R = I
  double ideal_z = 5.5;       // SimRecord::identifiable_at: the ideal test's threshold (the FDI's detection_threshold)
  bool reconfigure = true;    // on every FDI report, redesign the LQR for B diag(Gamma_hat) (0 on lost channels)
};

struct TimedReport {
  double t;
  FaultReport report;
};

struct SimRecord {
  std::vector<TimedReport> reports;
  std::vector<FdiEvent> events;
  std::vector<double> visible_at;   // per injected fault: first time |applied - commanded| >= 0.05 rad on its actuator (NaN: never)
  std::vector<double> held_values;  // per injected fault: the command held when it began (the stuck value if none given)
  /// Per injected fault: the first time the ideal test could detect it (NaN: not within 40 s). The
  /// ideal test knows the plant, the fault's start and its exact signature (the applied-minus-
  /// commanded input it caused, e_j, amplitude theta = 1) and estimates only what the FDI must
  /// also estimate besides: an input bias and the random-walk current (knots every second, the
  /// same prior), from 4 s before the fault on. Its statistic theta_hat / sigma(theta) has mean
  /// z = 1 / sigma(theta); identifiable_at is the first t with z >= ideal_z. No detector at that
  /// false-alarm rate sees the fault sooner (the FDI also has to find tau, the class and the size).
  std::vector<double> identifiable_at;
  double max_abs_command = 0.0;
  double mean_abs_command = 0.0;
  double observe_seconds = 0.0;     // wall time in Observe + Update (bench figure only)
  double observe_cpu_seconds = 0.0; // this thread's CPU time in Observe + Update (bench figure only: not wall, so comparable under load)
  double probe_energy = 0.0;        // EstimatorFdi::probe_energy at the end (rad^2 s)
  double probe_time = 0.0;          // EstimatorFdi::probe_time at the end (s)
  double probe_peak = 0.0;          // EstimatorFdi::probe_peak at the end (rad)
  int excitations = 0;              // EstimatorFdi::excitations at the end (suspicions opened)
  int probes = 0;                   // EstimatorFdi::probes at the end (dither onsets)
  // The dither the simulation added to the commands (config.probing), summed on their own: energy
  // sum |d|^2 dt (rad^2 s), time with d != 0 (s), largest |d_k| (rad), onsets per channel.
  double applied_probe_energy = 0.0, applied_probe_time = 0.0, applied_probe_peak = 0.0;
  int applied_probes = 0;
  int steps = 0;
};

/// Depth reference of docs/design/ch3.md §9: 500 m, ramp to 550 m over 100-300 s, back to 500 m over 600-800 s.
double DepthReference(double t);

SimRecord RunClosedLoop(const SimConfig& config, const EstimatorFdiConfig& fdi_config = {});

/// What happened to one injected fault (from the events and reports after it began, until the next
/// fault on the same actuator).
struct FaultOutcome {
  std::optional<double> detection_delay;  // s, first "detected" event on its actuator
  std::optional<double> visible_delay;    // s, the same counted from when the fault became visible (visible_at)
  std::optional<double> isolation_delay;  // s, first "isolated" event on its actuator
  std::optional<double> report_delay;     // s, first report that lists its actuator with the right type
  bool wrong_channel = false;             // another actuator isolated after it began
  std::optional<fdir::supervisor_free::ActuatorFault> final_estimate;  // its actuator in the last report
  bool classified_right = false;          // final estimate has the right type
  double severity_error = 0.0;            // |gamma - Gamma_hat| (LOE) or |u_bar - u_hat| (stuck)
  double bound = 0.0;                     // xi_M (LOE)
};
FaultOutcome Evaluate(const SimRecord& record, const SimConfig& config, int fault_index);

/// Detections in a run (every "detected" event).
int CountDetections(const SimRecord& record);

}  // namespace fdi::sim
