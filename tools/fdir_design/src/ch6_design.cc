#include "fdir/design_tool/ch6_design.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "fdir/runtime/exit_codes.h"
#include "fdir/scenario/graph_checks.h"
#include "supervisor_free/design_error.h"

namespace fdir::design_tool {
namespace {

namespace sf = supervisor_free;
using Eigen::MatrixXd;
using Eigen::VectorXd;
using nlohmann::json;

json Number(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

json Rows(const MatrixXd& M) {
  json rows = json::array();
  for (Eigen::Index i = 0; i < M.rows(); ++i) {
    json row = json::array();
    for (Eigen::Index j = 0; j < M.cols(); ++j) row.push_back(Number(M(i, j)));
    rows.push_back(row);
  }
  return rows;
}

json Vector(const VectorXd& v) {
  json out = json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) out.push_back(Number(v(i)));
  return out;
}

json OneBased(const std::vector<int>& channels) {
  json out = json::array();
  for (int k : channels) out.push_back(k + 1);
  return out;
}

const char* StatusText(sf::RegulationStatus status) {
  return status == sf::RegulationStatus::kOk ? "certified" : sf::ToString(status);
}

int ExitCode(sf::RegulationStatus status) {
  if (status == sf::RegulationStatus::kOk) return exit_code::kOk;
  return status == sf::RegulationStatus::kUncertified ? exit_code::kUncertified : exit_code::kFailed;
}

json VehicleJson(const sf::RegulationTeam& team, int index, const sf::VehicleRegulatorDesign& d) {
  json j = {{"id", team.ids[static_cast<size_t>(index)]}, {"status", StatusText(d.status)}, {"reason", d.reason}};
  if (d.input.status == sf::RegulationStatus::kOk) {
    j["channels"] = {{"usable", OneBased(d.input.channels.usable)},
                     {"lost", OneBased(d.input.channels.lost)},
                     {"stuck", OneBased(d.input.channels.stuck)},
                     {"effectiveness", Vector(d.input.channels.gamma_hat)}};
    j["Br"] = Rows(d.input.Br);
    j["ur"] = Vector(d.input.ur);
    j["stuck_residual"] = Vector(d.input.residual);
    j["exact_stuck_compensation"] = d.input.exact;
  }
  if (!d.ok()) return j;
  j["Cc1"] = Rows(d.Cc1);
  j["Cc2"] = Rows(d.Cc2);
  j["Bc1"] = Rows(d.Bc1);
  j["Bc2"] = Rows(d.Bc2);
  j["X2"] = Rows(d.X2);
  j["eta2"] = Number(d.eta2);
  j["P"] = Rows(d.P);
  j["degree"] = Number(d.degree);
  j["mu"] = Number(d.mu);
  j["regulator_X"] = Rows(d.regulator.X);
  j["regulator_U"] = Rows(d.regulator.U);
  j["solve_ms"] = Number(d.solve_us / 1e3);
  return j;
}

json CertificateJson(const sf::RegulationCertificate& c) {
  return {{"abar1", Number(c.abar1_margin)}, {"abar3", Number(c.abar3_margin)}, {"margin", Number(c.margin)},
          {"stiffness", Number(c.stiffness)}, {"certified", c.certified()}, {"reason", c.reason}};
}

json SampledJson(const sf::SampledLoopCheck& c) {
  return {{"h", Number(c.h)}, {"spectral_radius", Number(c.spectral_radius)}, {"certified", c.certified()},
          {"reason", c.reason}};
}

std::vector<int> AllMembers(const sf::RegulationTeam& team) {
  std::vector<int> all;
  for (int i = 0; i < team.size(); ++i) all.push_back(i);
  return all;
}

std::vector<sf::TruePlantInput> AssumedPlants(const sf::RegulationTeam& team,
                                              const std::vector<sf::VehicleRegulatorDesign>& designs) {
  std::vector<sf::TruePlantInput> plants;
  for (int i = 0; i < team.size(); ++i)
    plants.push_back(sf::PlantAssumedBy(team.vehicles[static_cast<size_t>(i)], designs[static_cast<size_t>(i)]));
  return plants;
}

json PointJson(const sf::RegulationBoundPoint& p) {
  return {{"t", Number(p.t)}, {"bound", Number(p.bound)}, {"thesis_bound", Number(p.thesis_bound)},
          {"exact", Number(p.exact)}};
}

// The bound (6.38) of the scenario's mission (MissionBound): its faults at their times, each reported
// after its oracle delay (the fault's own delay, else fdi.delay), from the scenario's x0 and w0.
json BoundJson(const scenario::Scenario& s, const scenario::Ch6Problem& p, const sf::TeamRegulationDesign& healthy) {
  json j = {{"status", "not computed"}, {"reason", ""}};
  if (!healthy.ok()) {
    j["reason"] = "the healthy design failed";
    return j;
  }
  const sf::Graph graph = scenario::GraphOf(s);
  std::vector<sf::RegulationFaultEvent> events;
  for (const scenario::Fault& f : s.faults) {
    if (f.type == sf::FaultType::kNone) {
      j["reason"] = "the scenario clears a fault (vehicle " + std::to_string(f.vehicle) +
                    "): the bound is stated for faults that stay";
      return j;
    }
    sf::RegulationFaultEvent e;
    e.index = sf::FollowerIndex(graph, f.vehicle);
    e.fault.actuator = f.actuator;
    e.fault.type = f.type;
    if (f.type == sf::FaultType::kLoe) e.fault.effectiveness = f.effectiveness;
    if (f.type == sf::FaultType::kStuck) e.fault.stuck_value = f.value.value_or(0.0);  // Ch6ProblemOf requires a value
    e.t = f.t;
    e.t_report = f.t + f.delay.value_or(s.fdi.delay);
    events.push_back(e);
  }
  std::vector<Eigen::VectorXd> x0;
  for (int id : p.team.ids) x0.push_back(s.VehicleById(id).x0);
  const sf::MissionRegulationBound b =
      sf::MissionBound(p.team, healthy, events, p.weights, p.options, x0, s.exo->w0, p.control_period);
  j["status"] = StatusText(b.status);
  j["reason"] = b.reason;
  j["t_fault"] = Number(b.t_fault);
  j["t_reconfigured"] = Number(b.t_reconfigured);
  json ids = json::array();
  for (int i : b.reconfigured) ids.push_back(p.team.ids[static_cast<size_t>(i)]);
  j["reconfigured"] = ids;
  if (b.status == sf::RegulationStatus::kOk) {
    j["thesis_point"] = PointJson(b.thesis_point);
    j["reached_point"] = PointJson(b.reached_point);
  }
  return j;
}

}  // namespace

DesignReport RunCh6Design(const DesignRequest& request, const scenario::Scenario& s) {
  const auto t0 = std::chrono::steady_clock::now();
  const scenario::Ch6Problem p = scenario::Ch6ProblemOf(s);
  const int N = p.team.size();
  const sf::TeamRegulationDesign healthy =
      sf::DesignTeamRegulation(p.team, std::vector<std::vector<sf::ActuatorFault>>(static_cast<size_t>(N)), p.weights,
                               p.options);
  DesignReport report;
  json& j = report.json;
  j["scenario"] = s.name;
  j["method"] = "ch6_output_regulation";
  j["kappa"] = Number(p.options.kappa);
  if (p.kappa_min) j["kappa_min"] = Number(*p.kappa_min);
  j["control_period"] = Number(p.control_period);
  j["observer_lmi"] = p.options.observer_form == sf::ObserverLmiForm::kThesis ? "thesis" : "corrected";

  if (request.faults.empty()) {
    sf::SampledLoopCheck sampled;
    sampled.reason = "not checked: the healthy design failed";
    if (healthy.ok())
      sampled = sf::CheckControlPeriod(p.team, healthy.controllers, AssumedPlants(p.team, healthy.designs),
                                       AllMembers(p.team), p.control_period);
    sf::RegulationStatus status = healthy.status;
    std::string reason = healthy.reason;
    if (healthy.ok() && !sampled.certified()) {
      status = sampled.status;
      reason = sampled.reason;
    }
    j["mode"] = "healthy";
    j["status"] = StatusText(status);
    j["reason"] = reason;
    j["certificate"] = CertificateJson(healthy.certificate);
    j["sampled"] = SampledJson(sampled);
    j["mu"] = Vector(healthy.mu.mu);
    json vehicles = json::array(), gershgorin = json::array();
    for (size_t i = 0; i < healthy.designs.size(); ++i)
      vehicles.push_back(VehicleJson(p.team, static_cast<int>(i), healthy.designs[i]));
    for (size_t i = 0; i < healthy.gershgorin.size(); ++i)
      gershgorin.push_back({{"id", p.team.ids[i]},
                            {"lhs", Number(healthy.gershgorin[i].lhs)},
                            {"rhs", Number(healthy.gershgorin[i].rhs)},
                            {"holds", healthy.gershgorin[i].holds}});
    j["vehicles"] = vehicles;
    j["gershgorin"] = gershgorin;
    j["bound"] = BoundJson(s, p, healthy);
    j["solve_ms"] = Number(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    report.exit_code = ExitCode(status);
    return report;
  }

  const int id = *request.vehicle;
  const int index = sf::FollowerIndex(scenario::GraphOf(s), id);
  j["mode"] = "reconfigured";
  j["vehicle"] = id;
  j["healthy_status"] = StatusText(healthy.status);
  json faults = json::array();
  for (size_t k = 0; k < request.faults.size(); ++k) {
    const sf::ActuatorFault& f = request.faults[k];
    json fj = {{"actuator", f.actuator}, {"type", sf::ToString(f.type)}, {"spec", request.fault_specs[k]}};
    if (f.type == sf::FaultType::kLoe) fj["effectiveness"] = Number(f.effectiveness);
    if (f.type == sf::FaultType::kStuck) fj["value"] = Number(f.stuck_value);
    faults.push_back(fj);
  }
  j["faults"] = faults;
  if (!healthy.ok()) {
    j["status"] = StatusText(healthy.status);
    j["reason"] = "the healthy design the re-design starts from failed: " + healthy.reason;
    j["certificate"] = CertificateJson(healthy.certificate);
    j["sampled"] = SampledJson({});
    j["vehicles"] = json::array();
    j["solve_ms"] = Number(0.0);
    report.exit_code = exit_code::kFailed;
    return report;
  }
  const sf::RegulationReconfiguration r = sf::ReconfigureRegulationVehicle(
      p.team, healthy, index, request.faults, p.weights[static_cast<size_t>(index)], p.options, p.control_period);
  json members = json::array();
  for (int k : sf::LocalMembers(p.team, index)) members.push_back(p.team.ids[static_cast<size_t>(k)]);
  j["members"] = members;
  j["status"] = StatusText(r.status);
  j["reason"] = r.reason;
  j["certificate"] = CertificateJson(r.certificate);
  j["sampled"] = SampledJson(r.sampled);
  j["vehicles"] = json::array({VehicleJson(p.team, index, r.design)});
  j["solve_ms"] = Number(r.solve_us / 1e3);
  report.exit_code = ExitCode(r.status);
  return report;
}

std::string Ch6HumanSummary(const json& j) {
  auto num = [](const json& v) {
    if (v.is_null()) return std::string("nan");
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.6g", v.get<double>() + 0.0);
    return std::string(buf);
  };
  std::ostringstream o;
  o << "scenario " << j.value("scenario", "") << " (ch6_output_regulation, kappa " << num(j["kappa"]) << ")";
  if (j["mode"] == "healthy") {
    o << ": healthy team design\n";
  } else {
    o << ": vehicle " << j["vehicle"].get<int>() << " after";
    for (const json& f : j["faults"]) o << " [" << f["spec"].get<std::string>() << "]";
    o << ", certified with vehicles " << j["members"].dump() << "\n";
  }
  o << "  status " << j["status"].get<std::string>();
  if (!j["reason"].get<std::string>().empty()) o << ": " << j["reason"].get<std::string>();
  o << "\n  max Re eig(Abar_1) " << num(j["certificate"]["abar1"]) << ", max Re eig(Abar_3) " << num(j["certificate"]["abar3"])
    << ", max |eig| " << num(j["certificate"]["stiffness"]) << "; sampled at h = " << num(j["control_period"])
    << " s: spectral radius " << num(j["sampled"]["spectral_radius"]) << "; " << num(j["solve_ms"]) << " ms\n";
  if (j.contains("bound")) {
    const json& b = j["bound"];
    o << "  bound (6.38), corrected: " << b["status"].get<std::string>();
    if (!b["reason"].get<std::string>().empty()) o << ": " << b["reason"].get<std::string>();
    if (b.contains("thesis_point"))
      o << "\n    at t_f = " << num(b["thesis_point"]["t"]) << " s (X_c(t_f) = 0, the thesis' point): J^ub "
        << num(b["thesis_point"]["bound"]) << ", printed (6.38) " << num(b["thesis_point"]["thesis_bound"])
        << ", exact J^f " << num(b["thesis_point"]["exact"]) << "\n    at the last report t = "
        << num(b["reached_point"]["t"]) << " s (state reached): J^ub " << num(b["reached_point"]["bound"])
        << ", printed (6.38) " << num(b["reached_point"]["thesis_bound"]) << ", exact J^f "
        << num(b["reached_point"]["exact"]);
    o << "\n";
  }
  for (const json& v : j["vehicles"]) {
    o << "  vehicle " << v["id"].get<int>() << ": " << v["status"].get<std::string>();
    if (v.contains("eta2"))
      o << ", usable channels " << v["channels"]["usable"].dump() << ", eta_2 " << num(v["eta2"]) << ", u^r "
        << v["ur"].dump() << (v["exact_stuck_compensation"].get<bool>() ? "" : " (least squares, (6.6) fails)");
    o << "\n";
  }
  return o.str();
}

}  // namespace fdir::design_tool
