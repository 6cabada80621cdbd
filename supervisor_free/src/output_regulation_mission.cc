// Chapter 6: the bound (6.38) along a mission of the continuous model (output_regulation.h,
// MissionBound; docs/design/ch6.md §10).
#include <algorithm>
#include <cmath>
#include <optional>
#include <string>

#include <unsupported/Eigen/MatrixFunctions>

#include "supervisor_free/output_regulation.h"

namespace fdir::supervisor_free {

using Eigen::MatrixXd;
using Eigen::VectorXd;

namespace {

std::vector<TruePlantInput> PlantsOf(const RegulationTeam& team, const std::vector<std::vector<ActuatorFault>>& active,
                                     std::string* reason) {
  std::vector<TruePlantInput> plants;
  for (int i = 0; i < team.size(); ++i) {
    std::string why;
    plants.push_back(MakeTruePlantInput(team.vehicles[static_cast<size_t>(i)], active[static_cast<size_t>(i)], &why));
    if (!why.empty() && reason->empty()) *reason = "vehicle " + std::to_string(team.ids[static_cast<size_t>(i)]) + ": " + why;
  }
  return plants;
}

// [z; w] after dt under z' = M z + Nw w + c, w' = S w: one exponential of the affine system.
void Propagate(const RegulationClosedLoop& loop, const MatrixXd& S, double dt, VectorXd& z, VectorXd& w) {
  if (dt <= 0.0) return;
  const Eigen::Index d = z.size(), r = w.size();
  MatrixXd F = MatrixXd::Zero(d + r + 1, d + r + 1);
  F.topLeftCorner(d, d) = loop.M;
  F.block(0, d, d, r) = loop.Nw;
  F.block(0, d + r, d, 1) = loop.c;
  F.block(d, d, r, r) = S;
  VectorXd s(d + r + 1);
  s << z, w, 1.0;
  const VectorXd next = (F * dt).exp() * s;
  z = next.head(d);
  w = next.segment(d, r);
}

// Replaces the fault on the same actuator (a later fault of a channel supersedes the earlier one).
void Put(std::vector<ActuatorFault>& list, const ActuatorFault& f) {
  for (ActuatorFault& g : list)
    if (g.actuator == f.actuator) {
      g = f;
      return;
    }
  list.push_back(f);
}

}  // namespace

MissionRegulationBound MissionBound(const RegulationTeam& team, const TeamRegulationDesign& healthy,
                                    const std::vector<RegulationFaultEvent>& events,
                                    const std::vector<RegulationWeights>& weights, const RegulationOptions& options,
                                    const std::vector<VectorXd>& x0, const Eigen::Ref<const VectorXd>& w0, double h) {
  MissionRegulationBound out;
  const int N = team.size();
  const size_t Nz = static_cast<size_t>(N);
  if (!healthy.ok() || healthy.designs.size() != Nz || healthy.controllers.size() != Nz) {
    out.reason = "MissionBound: healthy: a certified team design with one design per vehicle required";
    return out;
  }
  if (weights.size() != Nz || x0.size() != Nz) {
    out.reason = "MissionBound: weights and x0: one per vehicle required (" + std::to_string(N) + ")";
    return out;
  }
  if (w0.size() != team.r() || !w0.allFinite()) {
    out.reason = "MissionBound: w0 must have r = " + std::to_string(team.r()) + " finite entries";
    return out;
  }
  for (int i = 0; i < N; ++i)
    if (x0[static_cast<size_t>(i)].size() != team.vehicles[static_cast<size_t>(i)].A.rows() ||
        !x0[static_cast<size_t>(i)].allFinite()) {
      out.reason = "MissionBound: x0 of vehicle " + std::to_string(team.ids[static_cast<size_t>(i)]) + " must have n_i = " +
                   std::to_string(team.vehicles[static_cast<size_t>(i)].A.rows()) + " finite entries";
      return out;
    }
  std::vector<double> times;
  for (const RegulationFaultEvent& e : events) {
    if (e.index < 0 || e.index >= N) {
      out.reason = "MissionBound: event vehicle index " + std::to_string(e.index) + " out of range";
      return out;
    }
    if (!(std::isfinite(e.t) && e.t >= 0.0 && std::isfinite(e.t_report) && e.t_report >= e.t)) {
      out.reason = "MissionBound: vehicle " + std::to_string(team.ids[static_cast<size_t>(e.index)]) +
                   ": fault time " + std::to_string(e.t) + " and report time " + std::to_string(e.t_report) +
                   " must be finite with 0 <= t <= t_report";
      return out;
    }
    if (e.fault.type == FaultType::kNone) {
      out.reason = "MissionBound: a cleared fault is not part of the bound's mission (vehicle " +
                   std::to_string(team.ids[static_cast<size_t>(e.index)]) + ")";
      return out;
    }
    times.push_back(e.t);
    times.push_back(e.t_report);
  }
  std::sort(times.begin(), times.end());
  times.erase(std::unique(times.begin(), times.end()), times.end());

  // z = col_i [x_i; x_ci] (BuildRegulationClosedLoop's layout over every vehicle), X_c(0) = 0.
  std::vector<int> all;
  for (int i = 0; i < N; ++i) all.push_back(i);
  Eigen::Index dim = 0;
  for (const RegulatedVehicle& v : team.vehicles) dim += 2 * v.A.rows() + team.r();
  VectorXd z = VectorXd::Zero(dim), w = w0;
  {
    Eigen::Index o = 0;
    for (int i = 0; i < N; ++i) {
      const Eigen::Index n = team.vehicles[static_cast<size_t>(i)].A.rows();
      z.segment(o, n) = x0[static_cast<size_t>(i)];
      o += 2 * n + team.r();
    }
  }
  std::vector<VehicleRegulatorDesign> designs = healthy.designs;
  std::vector<RegulationController> controllers = healthy.controllers;
  std::vector<std::vector<ActuatorFault>> active(Nz), reported(Nz);
  out.t_fault = times.empty() ? 0.0 : times.front();
  out.t_reconfigured = 0.0;
  for (const RegulationFaultEvent& e : events) out.t_reconfigured = std::max(out.t_reconfigured, e.t_report);
  // The team's loop with the faults and the controllers now in force (nullopt: `out` says why).
  auto loop_in_force = [&]() -> std::optional<RegulationClosedLoop> {
    std::string why;
    const std::vector<TruePlantInput> plants = PlantsOf(team, active, &why);
    if (!why.empty()) {
      out.reason = "MissionBound: " + why;
      return std::nullopt;
    }
    return BuildRegulationClosedLoop(team, controllers, plants, all);
  };
  VectorXd z_f = z, w_f = w;
  double t = 0.0;
  for (double te : times) {
    const std::optional<RegulationClosedLoop> loop = loop_in_force();
    if (!loop) return out;
    if (loop->status != RegulationStatus::kOk) {
      out.status = loop->status;
      out.reason = "MissionBound: closed loop at t = " + std::to_string(t) + ": " + loop->reason;
      return out;
    }
    Propagate(*loop, team.exo.S, te - t, z, w);
    t = te;
    if (te == out.t_fault) {
      z_f = z;
      w_f = w;
    }
    std::vector<bool> dirty(Nz, false);
    for (const RegulationFaultEvent& e : events) {
      if (e.t == te) Put(active[static_cast<size_t>(e.index)], e.fault);
      if (e.t_report == te) {
        Put(reported[static_cast<size_t>(e.index)], e.fault);
        dirty[static_cast<size_t>(e.index)] = true;
      }
    }
    for (int i = 0; i < N; ++i) {
      if (!dirty[static_cast<size_t>(i)]) continue;
      // As the agent does: its neighbours' fault-free designs, its own design in force.
      TeamRegulationDesign local = healthy;
      local.designs[static_cast<size_t>(i)] = designs[static_cast<size_t>(i)];
      local.controllers[static_cast<size_t>(i)] = controllers[static_cast<size_t>(i)];
      const RegulationReconfiguration r = ReconfigureRegulationVehicle(team, local, i, reported[static_cast<size_t>(i)],
                                                                       weights[static_cast<size_t>(i)], options, h);
      if (!r.ok()) {
        out.status = r.status == RegulationStatus::kBadInput ? RegulationStatus::kBadInput : RegulationStatus::kUncertified;
        out.reason = "MissionBound: the re-design of vehicle " + std::to_string(team.ids[static_cast<size_t>(i)]) +
                     " at t = " + std::to_string(te) + " is refused (its gains stay, the bound does not exist): " +
                     r.reason;
        return out;
      }
      designs[static_cast<size_t>(i)] = r.design;
      controllers[static_cast<size_t>(i)] = r.controller;
      out.reconfigured.push_back(i);
    }
  }

  const std::optional<RegulationClosedLoop> loop = loop_in_force();
  if (!loop) return out;
  const TeamRegulatorSolution ss = SolveTeamRegulatorEquations(*loop, team.exo);
  if (ss.status != RegulationStatus::kOk) {
    out.status = ss.status;
    out.reason = "MissionBound: network regulator equations of the final loop: " + ss.reason;
    return out;
  }
  auto point = [&](double tp, const VectorXd& zp, const VectorXd& wp, RegulationBoundPoint* p) -> bool {
    VectorXd wa(wp.size() + 1);
    wa << wp, 1.0;
    const VectorXd dev = zp - ss.Z * wa.head(ss.Z.cols());
    const RegulationBound b = ComputeRegulationBound(team, designs, weights, dev);
    if (b.status != RegulationStatus::kOk) {
      out.status = b.status;
      out.reason = "MissionBound: " + b.reason;
      return false;
    }
    const RegulationCost J = ExactRegulationCost(*loop, weights, dev);
    if (J.status != RegulationStatus::kOk) {
      out.status = J.status;
      out.reason = "MissionBound: " + J.reason;
      return false;
    }
    *p = {tp, b.bound, b.thesis_bound, J.J};
    return true;
  };
  // The thesis' point: x(t_f) with X_c(t_f) = 0.
  VectorXd z_thesis = z_f;
  {
    Eigen::Index o = 0;
    for (int i = 0; i < N; ++i) {
      const Eigen::Index n = team.vehicles[static_cast<size_t>(i)].A.rows();
      z_thesis.segment(o + n, n + team.r()).setZero();
      o += 2 * n + team.r();
    }
  }
  if (!point(out.t_fault, z_thesis, w_f, &out.thesis_point)) return out;
  if (!point(out.t_reconfigured, z, w, &out.reached_point)) return out;
  out.status = RegulationStatus::kOk;
  return out;
}

}  // namespace fdir::supervisor_free
