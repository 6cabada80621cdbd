#include "closed_loop_sim.h"

#include <chrono>
#include <ctime>
#include <cmath>
#include <optional>
#include <random>

#include "fdi/output_error_regression.h"
#include "fdi/zero_order_hold.h"

namespace fdi::sim {

using fdir::supervisor_free::FaultType;

VehicleModel Ch3Model() {
  VehicleModel v;
  v.A = (Eigen::MatrixXd(4, 4) << -0.51, 0.56, 0, 0.001, 0.22, -0.35, 0, -0.01, 1, 0, 0, 1, 0, 1, 0, 0).finished();
  v.B = (Eigen::MatrixXd(4, 2) << 0.143, 0.118, -0.126, 0.156, 0, 0, 0, 0).finished();
  v.Bw = (Eigen::MatrixXd(4, 1) << 0.0402, 0.0311, 0, 0).finished();
  return v;
}

VehicleModel Ch5Model() {
  VehicleModel v;
  v.A = (Eigen::MatrixXd(4, 4) << -0.61, 0.68, 0, 0.001, 0.27, -0.43, 0, -0.01, 1, 0, 0, 1, 0, 1, 0, 0).finished();
  v.B = (Eigen::MatrixXd(4, 2) << 0.205, 0.17, -0.18, 0.22, 0, 0, 0, 0).finished();
  v.Bw = (Eigen::MatrixXd(4, 1) << 0.0402, 0.0311, 0, 0).finished();
  return v;
}

double DepthReference(double t) {
  if (t < 100) return 500;
  if (t < 300) return 500 + 50 * (t - 100) / 200;
  if (t < 600) return 550;
  if (t < 800) return 550 - 50 * (t - 600) / 200;
  return 500;
}

namespace {

// Discrete LQR gain, u = -K x, by Riccati iteration (once per run, 4 x 4).
Eigen::MatrixXd Lqr(const Eigen::MatrixXd& Ad, const Eigen::MatrixXd& Bd, double q) {
  const Eigen::Index n = Ad.rows(), m = Bd.cols();
  const Eigen::MatrixXd Q = q * Eigen::MatrixXd::Identity(n, n), R = Eigen::MatrixXd::Identity(m, m);
  Eigen::MatrixXd P = Q;
  for (int i = 0; i < 200000; ++i) {
    const Eigen::MatrixXd K = (R + Bd.transpose() * P * Bd).ldlt().solve(Bd.transpose() * P * Ad);
    const Eigen::MatrixXd next = Q + Ad.transpose() * P * (Ad - Bd * K);
    const double change = (next - P).norm();
    P = 0.5 * (next + next.transpose());
    if (change < 1e-10 * P.norm()) break;
  }
  return (R + Bd.transpose() * P * Bd).ldlt().solve(Bd.transpose() * P * Ad);
}

}  // namespace

SimRecord RunClosedLoop(const SimConfig& c, const EstimatorFdiConfig& fdi_config) {
  const auto plant = DiscretizeZeroOrderHold(c.model.A, c.model.B, c.dt);
  const auto current = DiscretizeZeroOrderHold(c.model.A, c.model.Bw, c.dt);
  Eigen::MatrixXd K = Lqr(plant.Ad, plant.Bd, c.state_weight);
  const Eigen::Index n = c.model.A.rows(), m = c.model.B.cols(), q = c.model.Bw.cols();
  std::mt19937_64 rng(c.seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  Eigen::VectorXd x = c.x0;
  if (x.size() == 0) {
    x = Eigen::VectorXd::Zero(n);
    x(2) = DepthReference(c.t_start);
    for (Eigen::Index i = 0; i < n; ++i) x(i) += (i == 2 ? 1.0 : 0.05) * normal(rng);
  }
  Eigen::VectorXd w = Eigen::VectorXd::Zero(q);
  for (Eigen::Index i = 0; i < q; ++i) w(i) = 0.1 * normal(rng);  // some current already flowing

  EstimatorFdi fdi(c.model.A, c.model.B, c.model.Bw, c.dt, c.noise_std, fdi_config);
  SimRecord rec;
  rec.held_values.assign(c.faults.size(), 0.0);
  rec.visible_at.assign(c.faults.size(), NAN);
  rec.identifiable_at.assign(c.faults.size(), NAN);
  // Per fault, the ideal test (SimRecord::identifiable_at): an output-error regression of the
  // fault's known signature e_j (amplitude theta, truly 1) against the nuisance the FDI must also
  // estimate, an input bias and the random-walk current (knots every second, the same prior), over
  // ideal_pre s before the fault and up to ideal_max s after it. Only its covariance is needed
  // (the regressors do not depend on the data), so the measurements passed are zeros.
  constexpr double ideal_pre = 4.0, ideal_max = 40.0;
  const int knot_len = static_cast<int>(std::lround(1.0 / c.dt)), pre_len = static_cast<int>(std::lround(ideal_pre / c.dt));
  const int knots = static_cast<int>(std::lround((ideal_pre + ideal_max) / 1.0)) + 2, theta_col = static_cast<int>(m);
  Eigen::MatrixXd Bd_ext(n, m + q);
  Bd_ext << plant.Bd, current.Bd;
  struct Ideal {
    OutputErrorRegression regression;
    int samples = 0;
  };
  std::vector<std::optional<Ideal>> ideal(c.faults.size());
  auto ideal_step = [&](Ideal& id, int actuator, double e) {  // one step with input error e on the actuator (0-based)
    Eigen::MatrixXd P = Eigen::MatrixXd::Zero(m + q, m + 1 + knots * q);
    P.topLeftCorner(m, m).setIdentity();
    P(actuator, theta_col) = e;
    const int knot = id.samples / knot_len;
    const double f = static_cast<double>(id.samples - knot * knot_len) / knot_len;
    for (Eigen::Index i = 0; i < q; ++i) {
      if (knot >= 1 && knot <= knots) P(m + i, m + 1 + (knot - 1) * q + i) += 1.0 - f;
      if (knot + 1 <= knots) P(m + i, m + 1 + knot * q + i) += f;
    }
    id.regression.Add(Eigen::VectorXd::Zero(m + q), P, Eigen::VectorXd::Zero(n));
    ++id.samples;
  };
  std::vector<int> latest(m, -1);  // per actuator, the newest injected fault
  // Per channel the applied-input model: u_applied = gain u + offset.
  Eigen::VectorXd gain = Eigen::VectorXd::Ones(m), offset = Eigen::VectorXd::Zero(m);
  Eigen::VectorXd u_prev(0), u_applied_prev = Eigen::VectorXd::Zero(m), dither_prev = Eigen::VectorXd::Zero(m);
  std::size_t next_fault = 0;
  const int steps = static_cast<int>(std::lround(c.duration / c.dt));
  for (int k = 0; k <= steps; ++k) {
    const double t = c.t_start + k * c.dt;
    Eigen::VectorXd y = x;
    for (Eigen::Index i = 0; i < n; ++i) y(i) += c.noise_std(i) * normal(rng);
    const auto t0 = std::chrono::steady_clock::now();
    timespec c0{}, c1{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &c0);
    fdi.Observe(t, y, u_prev);
    auto report = fdi.Update();
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &c1);
    rec.observe_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    rec.observe_cpu_seconds += static_cast<double>(c1.tv_sec - c0.tv_sec) + 1e-9 * static_cast<double>(c1.tv_nsec - c0.tv_nsec);
    if (report) {
      rec.reports.push_back({t, *report});
      if (c.reconfigure) {
        Eigen::VectorXd eff = Eigen::VectorXd::Ones(m);
        for (const auto& f : report->faults) eff(f.actuator - 1) = f.type == FaultType::kLoe ? f.effectiveness : 0.0;
        K = Lqr(plant.Ad, plant.Bd * eff.asDiagonal(), c.state_weight);
      }
    }
    for (auto& e : fdi.TakeEvents()) rec.events.push_back(e);
    if (k == steps) break;

    Eigen::VectorXd ref = Eigen::VectorXd::Zero(n);
    ref(2) = DepthReference(t);
    Eigen::VectorXd u = -K * (y - ref);
    if (c.probing) {
      const Eigen::VectorXd d = fdi.ProbingSignal(t);
      u += d;
      // What was applied, summed here on its own (not with fdi::ProbeAccount): the tests compare the FDI's account with it.
      bool on = false;
      for (Eigen::Index a = 0; a < m; ++a) {
        rec.applied_probe_energy += d(a) * d(a) * c.dt;
        rec.applied_probe_peak = std::max(rec.applied_probe_peak, std::fabs(d(a)));
        if (d(a) != 0.0 && dither_prev(a) == 0.0) ++rec.applied_probes;
        on = on || d(a) != 0.0;
      }
      if (on) rec.applied_probe_time += c.dt;
      dither_prev = d;
    }
    rec.max_abs_command = std::max(rec.max_abs_command, u.cwiseAbs().maxCoeff());
    rec.mean_abs_command += u.cwiseAbs().mean() / steps;

    while (next_fault < c.faults.size() && c.faults[next_fault].t <= t + 1e-9) {
      const auto& f = c.faults[next_fault];
      const int a = f.actuator - 1;
      rec.held_values[next_fault] = u_applied_prev(a);
      switch (f.type) {
        case InjectedFault::Type::kLoe: gain(a) = f.effectiveness, offset(a) = 0; break;
        case InjectedFault::Type::kOutage: gain(a) = 0, offset(a) = 0; break;
        case InjectedFault::Type::kStuck: gain(a) = 0, offset(a) = f.stuck_value.value_or(u_applied_prev(a)); break;
        case InjectedFault::Type::kNone: gain(a) = 1, offset(a) = 0; break;
      }
      if (f.type == InjectedFault::Type::kStuck) rec.held_values[next_fault] = offset(a);
      latest[a] = static_cast<int>(next_fault);
      ++next_fault;
    }
    const Eigen::VectorXd applied = gain.cwiseProduct(u) + offset;
    for (Eigen::Index a = 0; a < m; ++a)
      if (latest[a] >= 0 && std::isnan(rec.visible_at[latest[a]]) && std::fabs(applied(a) - u(a)) >= 0.05) rec.visible_at[latest[a]] = t;
    for (std::size_t i = 0; i < next_fault; ++i) {  // the ideal test of every fault begun (on its newest stretch)
      const int a = c.faults[i].actuator - 1;
      if (c.faults[i].type == InjectedFault::Type::kNone || latest[a] != static_cast<int>(i) ||
          !std::isnan(rec.identifiable_at[i]) || t > c.faults[i].t + ideal_max)
        continue;
      if (!ideal[i]) {
        ideal[i] = Ideal{OutputErrorRegression(plant.Ad, Bd_ext, c.noise_std, static_cast<int>(m + 1 + knots * q))};
        ideal[i]->regression.Start(Eigen::VectorXd::Zero(n));
        for (int j = 0; j < knots * q; ++j) {  // the current's random-walk prior, as the FDI's
          const int col = static_cast<int>(n + m + 1) + j;
          ideal[i]->regression.AddPrior(col, j >= q ? col - static_cast<int>(q) : -1, c.current_intensity * 1.0);
        }
        for (int j = 0; j < pre_len; ++j) ideal_step(*ideal[i], a, 0.0);
      }
      ideal_step(*ideal[i], a, applied(a) - u(a));
      const auto sol = ideal[i]->regression.Solve();
      const double var = sol.ok ? sol.covariance(n + theta_col, n + theta_col) : INFINITY;
      if (var > 0 && 1.0 / std::sqrt(var) >= c.ideal_z) rec.identifiable_at[i] = t + c.dt;  // seen in the sample at t + dt
    }
    x = plant.Ad * x + plant.Bd * applied + current.Bd * w;
    for (Eigen::Index i = 0; i < q; ++i) w(i) += std::sqrt(c.current_intensity * c.dt) * normal(rng);
    u_prev = u;
    u_applied_prev = applied;
  }
  rec.steps = steps + 1;
  rec.probe_energy = fdi.probe_energy();
  rec.probe_time = fdi.probe_time();
  rec.probe_peak = fdi.probe_peak();
  rec.excitations = fdi.excitations();
  rec.probes = fdi.probes();
  return rec;
}

FaultOutcome Evaluate(const SimRecord& record, const SimConfig& config, int fault_index) {
  const InjectedFault& f = config.faults.at(fault_index);
  // Until the next fault on the same actuator (faults on the other one may come at the same instant).
  double t_end = INFINITY;
  for (std::size_t i = fault_index + 1; i < config.faults.size() && std::isinf(t_end); ++i)
    if (config.faults[i].actuator == f.actuator) t_end = config.faults[i].t;
  FaultOutcome o;
  for (const auto& e : record.events) {
    if (e.t < f.t - 1e-9 || e.t >= t_end) continue;
    if (e.actuator == f.actuator && e.kind == FdiEvent::Kind::kDetected && !o.detection_delay) {
      o.detection_delay = e.t - f.t;
      if (!std::isnan(record.visible_at[fault_index])) o.visible_delay = e.t - record.visible_at[fault_index];
    }
    if (e.kind == FdiEvent::Kind::kIsolated) {
      if (e.actuator == f.actuator) {
        if (!o.isolation_delay) o.isolation_delay = e.t - f.t;
      } else {
        o.wrong_channel = true;
      }
    }
  }
  const FaultType want = f.type == InjectedFault::Type::kLoe ? FaultType::kLoe
                         : f.type == InjectedFault::Type::kOutage ? FaultType::kOutage : FaultType::kStuck;
  for (const auto& r : record.reports) {
    if (r.t < f.t - 1e-9 || r.t >= t_end) continue;
    std::optional<fdir::supervisor_free::ActuatorFault> mine;
    for (const auto& a : r.report.faults)
      if (a.actuator == f.actuator) mine = a;
    if (mine && mine->type == want && f.type != InjectedFault::Type::kNone && !o.report_delay) o.report_delay = r.t - f.t;
    if (!mine && f.type == InjectedFault::Type::kNone && !o.report_delay) o.report_delay = r.t - f.t;
    o.final_estimate = mine;
  }
  if (f.type == InjectedFault::Type::kNone) {
    o.classified_right = o.report_delay.has_value() && !o.final_estimate;
    return o;
  }
  if (o.final_estimate) {
    o.classified_right = o.final_estimate->type == want;
    if (want == FaultType::kLoe) {
      o.severity_error = std::fabs(f.effectiveness - o.final_estimate->effectiveness);
      o.bound = o.final_estimate->bound;
    } else if (want == FaultType::kStuck) {
      o.severity_error = std::fabs(record.held_values[fault_index] - o.final_estimate->stuck_value);
    }
  }
  return o;
}

int CountDetections(const SimRecord& record) {
  int count = 0;
  for (const auto& e : record.events) count += e.kind == FdiEvent::Kind::kDetected;
  return count;
}

}  // namespace fdi::sim
