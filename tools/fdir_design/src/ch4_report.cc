#include "ch4_report.h"

#include <cmath>
#include <sstream>

#include "fdir/scenario/ch4_inputs.h"
#include "fdir/scenario/graph_checks.h"
#include "report_json.h"
#include "supervisor_free/hinf_analysis.h"
#include "supervisor_free/local_redesign.h"

namespace fdir::design_tool {
namespace {

namespace sf = supervisor_free;
using Eigen::MatrixXd;
using Eigen::VectorXd;
using nlohmann::json;
using report_json::Number;
using report_json::OneBased;
using report_json::Rows;
using report_json::Vector;

json FaultsJson(const std::vector<sf::ActuatorFault>& faults) {
  json out = json::array();
  for (const auto& f : faults) {
    json j = {{"actuator", f.actuator}, {"type", sf::ToString(f.type)}};
    if (f.type == sf::FaultType::kLoe) j["effectiveness"] = Number(f.effectiveness);
    if (f.type == sf::FaultType::kStuck) j["value"] = Number(f.stuck_value);
    out.push_back(j);
  }
  return out;
}

json HealthyJson(const sf::HinfHealthyDesign& d, const sf::SampledDataCheck& sampled, double h_max) {
  json j = {{"status", sf::ToString(d.status)}, {"reason", d.reason}, {"solve_ms", Number(d.solve_ms)}};
  if (!d.ok()) return j;
  const auto& c = d.certificate;
  j.update({{"ids", d.ids},
            {"L22", Rows(d.L22)},
            {"L21", Vector(d.L21)},
            {"d0_star", d.d0_star},
            {"lambda_m", Number(d.lambda_m)},
            {"c2", Vector(d.c2)},
            {"c3", Number(d.c3)},
            {"c1", Number(d.c1)},
            {"c4_inv", Number(d.c4_inv)},
            {"gamma_min", Number(d.gamma_search.gamma_min)},
            {"gamma", Number(d.gamma)},
            {"P", Rows(d.P)},
            {"K", Rows(d.K)},
            {"K1", Rows(d.K1)},
            {"u0_bound", Number(d.u0_bound)},
            {"c0", Vector(d.c0)},
            {"layer_width", Number(d.layer_width)},
            {"certificate",
             {{"certified", c.certified},
              {"P_min_eig", Number(c.P_min_eig)},
              {"riccati_inequality_max_eig", Number(c.riccati_inequality_max_eig)},
              {"xi_loop_max_real", Number(c.xi_loop_max_real)},
              {"auxiliary_loop_max_real", Number(c.auxiliary_loop.margin)},
              {"c0_min", Number(c.c0_min)},
              {"l22_margin", Number(c.l22_margin)},
              {"coupling_margin", Number(c.coupling_margin)}}},
            {"sampled",
             {{"h", Number(sampled.h)},
              {"xi_loop_radius", Number(sampled.xi_loop_radius)},
              {"auxiliary_radius", Number(sampled.auxiliary_radius)},
              {"layer_radius", Number(sampled.layer_radius)},
              {"ok", sampled.ok()}}},
            {"max_control_period", Number(h_max)}});
  return j;
}

json ReconfigurationJson(const sf::HinfReconfiguration& r) {
  std::vector<int> dims = r.v_star.dimensions;
  return {{"status", sf::ToString(r.status)},
          {"reason", r.reason},
          {"working", OneBased(r.working)},
          {"stuck", OneBased(r.stuck)},
          {"outage", OneBased(r.outage)},
          {"v_star_dimension", r.v_star.dimension()},
          {"v_star_dimensions", dims},
          {"T", Rows(r.T)},
          {"K1r", Rows(r.K1r)},
          {"K2r", Rows(r.K2r)},
          {"uC", Vector(r.uC)},
          {"alpha", Number(r.alpha)},
          {"gamma_f", Number(r.gamma_f)},
          {"exact_matching", r.exact_matching},
          {"matching_residual", Number(r.matching_residual)},
          {"stuck_method", sf::ToString(r.stuck_method)},
          {"stuck_exact", r.stuck_exact},
          {"stuck_residual", Number(r.stuck_residual)},
          {"equality_residual", Number(r.equality_residual)},
          {"closed_loop_max_real", Number(r.closed_loop_max_real)},
          {"certified", r.certified},
          {"sdp_status", r.sdp.message},
          {"sdp_variables", r.sdp_variables},
          {"solve_ms", Number(r.solve_ms)}};
}

json AnalysisJson(const scenario::Scenario& s, const sf::HinfModel& model, const sf::HinfHealthyDesign& healthy,
                  const sf::HinfReconfiguration& design, const std::vector<sf::ActuatorFault>& reported,
                  const std::vector<sf::ActuatorFault>& truth, double t_fault) {
  json a;
  // The team's steady cruise at the reference: x^a = Pi r, u^a = Gamma r (regulator equations).
  const sf::LeaderLaw law = sf::MakeLeaderLaw(model, healthy.K1);
  auto cruise = [&](double t, VectorXd* x, VectorXd* u) {
    const VectorXd r = s.reference ? s.reference->Evaluate(t) : VectorXd::Zero(model.C.rows());
    *x = law.Pi * r;
    *u = law.F0 * r + law.K0 * *x;
  };
  const sf::RecoveryRate rate = sf::AnalyseRecoveryRate(model, design, truth);
  a["case_I"] = {{"status", sf::ToString(rate.status)}, {"reason", rate.reason}, {"max_real", Number(rate.max_real)},
                 {"time_constant", Number(rate.time_constant)}};
  a["case_II"] = {{"exact_matching", design.exact_matching}, {"matching_residual", Number(design.matching_residual)}};
  VectorXd x_end, u_end;
  cruise(s.timing.duration, &x_end, &u_end);
  const sf::SteadyOffset off = sf::AnalyseSteadyOffset(model, design, truth, u_end);
  a["case_III"] = {{"status", sf::ToString(off.status)}, {"reason", off.reason}, {"u_a", Vector(u_end)},
                   {"eta", Vector(off.eta)}, {"z_ss", Vector(off.z_ss)}, {"xi_ss", Vector(off.xi_ss)}};
  if (off.status == sf::HinfStatus::kOk && x_end.size() && model.C.rows() == 1 && (model.C * x_end)(0) != 0.0)
    a["case_III"]["relative_output_offset"] = Number(off.z_ss(0) / (model.C * x_end)(0));
  const sf::LoeTolerance tol = sf::AnalyseLoeTolerance(model, design);
  a["case_IV"] = {{"status", sf::ToString(tol.status)},   {"reason", tol.reason},
                  {"actuators", tol.actuators},           {"beta", Vector(tol.beta)},
                  {"sigma_max", Number(tol.sigma_max)},   {"sigma_min", Number(tol.sigma_min)},
                  {"epsilon_bar", Number(tol.epsilon_bar)}, {"epsilon_bar_sigma_min", Number(tol.epsilon_bar_sigma_min)}};
  if (tol.status == sf::HinfStatus::kOk) {
    json ranges = json::array();
    for (size_t k = 0; k < tol.actuators.size(); ++k)
      for (const auto& f : reported)
        if (f.actuator == tol.actuators[k])
          ranges.push_back({{"actuator", f.actuator}, {"low", Number(f.effectiveness - tol.epsilon_bar)},
                            {"high", Number(f.effectiveness + tol.epsilon_bar)}});
    a["case_IV"]["gamma_hat_range"] = ranges;
  }
  const scenario::Ch4Design& d = *s.design.ch4;
  if (d.envelope.size() == model.A.rows()) {
    VectorXd x_f, u_f;
    cruise(t_fault, &x_f, &u_f);
    const sf::RecoveryDelay delay = sf::AnalyseRecoveryDelay(model, healthy.K1, truth, x_f, x_f, u_f, d.envelope,
                                                             s.timing.control_period, s.timing.duration - t_fault);
    a["case_V"] = {{"status", sf::ToString(delay.status)}, {"reason", delay.reason},
                   {"max_real", Number(delay.max_real)},   {"reached", delay.reached},
                   {"max_delay", Number(delay.delay)},     {"state", delay.reached ? json(delay.state + 1) : json(nullptr)},
                   {"envelope", Vector(d.envelope)},       {"horizon", Number(s.timing.duration - t_fault)}};
  } else {
    a["case_V"] = {{"status", "not computed"}, {"reason", "design.ch4.envelope (the state envelope x^M) is not given"}};
  }
  // Gamma-hat sweep for every LOE actuator of the report.
  json sweeps = json::array();
  std::vector<double> grid;
  for (int k = 5; k <= 100; ++k) grid.push_back(0.01 * k);
  for (const auto& f : reported) {
    if (f.type != sf::FaultType::kLoe) continue;
    const sf::GammaSweep sw = sf::SweepLoeEstimate(model, reported, truth, f.actuator, grid, scenario::Ch4ReconfigurationOptions(s));
    json pts = json::array();
    for (const auto& p : sw.points)
      pts.push_back({{"gamma_hat", Number(p.gamma_hat)}, {"status", sf::ToString(p.status)},
                     {"true_max_real", Number(p.true_max_real)}, {"epsilon_bar", Number(p.epsilon_bar)}});
    sweeps.push_back({{"actuator", f.actuator}, {"status", sf::ToString(sw.status)}, {"reason", sw.reason},
                      {"gamma_true", Number(sw.gamma_true)}, {"stable_low", Number(sw.stable_low)},
                      {"stable_high", Number(sw.stable_high)}, {"contiguous", sw.contiguous},
                      {"consistent_low", Number(sw.consistent_low)}, {"consistent_high", Number(sw.consistent_high)},
                      {"points", pts}});
  }
  a["gamma_sweep"] = sweeps;
  return a;
}

}  // namespace

DesignReport RunCh4Design(const DesignRequest& request, const scenario::Scenario& s) {
  DesignReport out;
  json& j = out.json;
  j["scenario"] = s.name;
  j["method"] = "ch4_hinf";
  const sf::HinfModel model = scenario::Ch4Model(s);
  const sf::HinfHealthyDesign healthy = scenario::Ch4HealthyDesign(s);
  sf::SampledDataCheck sampled;
  double h_max = 0.0;
  if (healthy.ok()) {
    sampled = sf::CheckSampledData(model, healthy, s.timing.control_period);
    h_max = sf::MaxControlPeriod(model, healthy);
  }
  j["healthy"] = HealthyJson(healthy, sampled, h_max);
  if (!healthy.ok()) {
    j["status"] = "refused";
    j["message"] = "healthy design: " + std::string(sf::ToString(healthy.status)) + ": " + healthy.reason;
    out.exit_code = exit_code::kFailed;
    return out;
  }
  if (!sampled.ok()) {
    std::ostringstream os;
    os << "timing.control_period = " << s.timing.control_period << " s is too long for this design: the sampled loops "
       << "are unstable (spectral radii xi " << sampled.xi_loop_radius << ", auxiliary " << sampled.auxiliary_radius
       << ", boundary layer " << sampled.layer_radius << "); the limit is " << h_max << " s";
    j["status"] = "refused";
    j["message"] = os.str();
    out.exit_code = exit_code::kFailed;
    return out;
  }
  j["status"] = "certified";
  j["message"] = "";
  if (!request.vehicle) return out;

  const int id = *request.vehicle;
  const auto ids = healthy.ids;
  const int index = static_cast<int>(std::find(ids.begin(), ids.end(), id) - ids.begin());
  j["vehicle"] = id;
  j["index"] = index;
  const std::vector<sf::ActuatorFault> reported = request.faults.empty() ? scenario::Ch4ReportedFaults(s, id) : request.faults;
  std::vector<sf::ActuatorFault> truth = scenario::Ch4TrueFaults(s, id);
  if (truth.empty()) truth = reported;
  double t_fault = 0.0;
  for (const auto& f : s.faults)
    if (f.vehicle == id) t_fault = std::max(t_fault, f.t);
  j["faults"] = FaultsJson(reported);
  j["truth"] = FaultsJson(truth);
  j["t_fault"] = t_fault;
  try {
    j["unreconfigured_max_real"] = Number(sf::HealthyLawUnderFaultMaxReal(model.A, model.B, healthy.K1, truth));
  } catch (const std::exception& e) {
    j["unreconfigured_max_real"] = nullptr;
  }
  if (reported.empty()) return out;
  sf::HinfAgentLaw current;
  current.gains = healthy.AgentGains(index);
  const sf::HinfReconfigureResult res =
      sf::ReconfigureHinfAgent(model, current, reported, scenario::Ch4ReconfigurationOptions(s));
  j["reconfiguration"] = ReconfigurationJson(res.design);
  j["reconfiguration"]["applied"] = res.applied;
  if (!res.applied) {
    j["status"] = "uncertified";
    j["message"] = res.reason;
    out.exit_code = exit_code::kUncertified;
  }
  if (request.analyse) j["analysis"] = AnalysisJson(s, model, healthy, res.design, reported, truth, t_fault);
  return out;
}

std::string Ch4HumanSummary(const json& j) {
  std::ostringstream os;
  os << "scenario " << j["scenario"].get<std::string>() << ": chapter-4 design, " << j["status"].get<std::string>();
  if (!j["message"].get<std::string>().empty()) os << " (" << j["message"].get<std::string>() << ")";
  os << "\n";
  const json& h = j["healthy"];
  if (h.contains("gamma")) {
    os << "  healthy: c3 = " << h["c3"] << ", gamma_min = " << h["gamma_min"] << ", gamma = " << h["gamma"]
       << ", u0M = " << h["u0_bound"] << ", c0 = " << h["c0"].dump() << "\n"
       << "  certificate: xi loop " << h["certificate"]["xi_loop_max_real"] << ", auxiliary loop "
       << h["certificate"]["auxiliary_loop_max_real"] << "; control period " << h["sampled"]["h"] << " s (limit "
       << h["max_control_period"] << " s)\n";
  }
  if (j.contains("reconfiguration")) {
    const json& r = j["reconfiguration"];
    os << "  vehicle " << j["vehicle"] << ": " << r["status"].get<std::string>() << ", dim V* = " << r["v_star_dimension"]
       << ", alpha = " << r["alpha"] << ", gamma_f = " << r["gamma_f"] << ", max Re eig(A + B_r K1r) = "
       << r["closed_loop_max_real"] << ", " << r["solve_ms"] << " ms\n";
  }
  if (j.contains("analysis")) {
    const json& a = j["analysis"];
    os << "  Case IV: epsilon_bar = " << a["case_IV"]["epsilon_bar"] << " (sigma_max; the thesis' sigma_min form: "
       << a["case_IV"]["epsilon_bar_sigma_min"] << ")\n";
    if (a["case_V"].contains("max_delay")) os << "  Case V: max recovery delay " << a["case_V"]["max_delay"] << " s\n";
    for (const auto& sw : a["gamma_sweep"])
      os << "  Gamma_hat sweep, actuator " << sw["actuator"] << ": stable for " << sw["stable_low"] << " .. " << sw["stable_high"]
         << "\n";
  }
  return os.str();
}

}  // namespace fdir::design_tool
