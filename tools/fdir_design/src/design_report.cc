#include "fdir/design_tool/design_report.h"

#include "fdir/design_tool/ch6_design.h"

#include "design_store/scenario_inputs.h"
#include "supervisor_free/switching_bounds.h"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "ch4_report.h"
#include "fdir/scenario/graph_checks.h"
#include "report_json.h"
#include "supervisor_free/certification.h"
#include "supervisor_free/design_error.h"
#include "supervisor_free/graph.h"
#include "supervisor_free/healthy_design.h"
#include "supervisor_free/reconfiguration.h"
#include "supervisor_free/stuck_compensation.h"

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

json Lambdas(const std::vector<std::complex<double>>& lambdas) {
  bool real = true;
  for (const auto& l : lambdas) real = real && l.imag() == 0.0;
  json out = json::array();
  for (const auto& l : lambdas) out.push_back(real ? Number(l.real()) : json::array({Number(l.real()), Number(l.imag())}));
  return out;
}

const char* MethodName(sf::HealthyMethod method) {
  return method == sf::HealthyMethod::kTheorem31 ? "theorem_3_1" : "riccati_consensus_fallback";
}

// The chapter-3 designs assume identical agents (one A, B for the whole team, leader included).
const scenario::Model& TeamModel(const scenario::Scenario& s) {
  const scenario::Model& first = s.ModelOf(s.vehicles.front().id);
  for (const scenario::Vehicle& v : s.vehicles) {
    const scenario::Model& m = s.ModelOf(v.id);
    if (m.A != first.A || m.B != first.B)
      throw sf::DesignError("fdir_design: the chapter 3 designs need identical vehicles, but vehicle " +
                            std::to_string(v.id) + " uses model '" + m.name + "', which differs from model '" +
                            first.name + "' of vehicle " + std::to_string(s.vehicles.front().id));
  }
  return first;
}

json FaultJson(const sf::ActuatorFault& f, const std::string& spec) {
  json j = {{"actuator", f.actuator}, {"type", sf::ToString(f.type)}, {"spec", spec}};
  if (f.type == sf::FaultType::kLoe) {
    j["effectiveness"] = Number(f.effectiveness);
    j["bound"] = Number(f.bound);
  }
  if (f.type == sf::FaultType::kStuck) j["value"] = Number(f.stuck_value);
  return j;
}

json HealthyJson(const sf::HealthyDesign& h) {
  std::string note = h.note;
  if (note.empty()) {
    std::ostringstream s;
    s << "Theorem 3.1 max-trace SDP gain certified: max Re eig(A + lambda_k B K) = " << h.certificate.margin
      << " < -" << h.certificate.min_decay;
    note = s.str();
  }
  json j = {{"method", MethodName(h.method)},
            {"note", note},
            {"certificate", Number(h.certificate.margin)},
            {"certified", h.certificate.certified},
            {"theorem31_certificate", Number(h.theorem31_certificate.margin)},
            {"sdp_status", h.sdp.message},
            {"solve_ms", Number(h.solve_ms)}};
  return j;
}

// Whole-team spectrum (docs/design/ch3.md §8 V) with `self` on its new loop and every other vehicle healthy.
sf::Certificate TeamCertificate(const sf::Graph& graph, const MatrixXd& A,
                                const MatrixXd& B, const MatrixXd& K_healthy, int self, const MatrixXd& B_eff,
                                const MatrixXd& K) {
  const bool lf = graph.leader.has_value();
  const MatrixXd L = lf ? sf::FollowerLaplacianOf(graph).L22 : sf::LaplacianOf(graph);
  const std::vector<int> ids = sf::FollowerIds(graph);
  std::vector<sf::AgentLoop> loops;
  for (int id : ids) loops.push_back(id == self ? sf::AgentLoop{B_eff, K} : sf::AgentLoop{B, K_healthy});
  return sf::CertifyTeam(A, L, loops, lf);
}

}  // namespace

DesignReport RunDesign(const DesignRequest& request, const scenario::Scenario& s) {
  const scenario::Model& model = TeamModel(s);
  const MatrixXd& A = model.A;
  const MatrixXd& B = model.B;
  const MatrixXd& Q = s.design.Q;
  const MatrixXd& R = s.design.R;
  const Eigen::Index n = A.rows(), m = B.cols();
  const sf::Graph graph = scenario::GraphOf(s);
  const bool lf = graph.leader.has_value();
  const sf::HealthyDesign healthy = sf::DesignHealthy(A, B, Q, R, graph);

  DesignReport report;
  json& j = report.json;
  j["scenario"] = s.name;
  j["architecture"] = lf ? "leader_follower" : "leaderless";
  j["lambdas"] = Lambdas(healthy.lambdas);
  if (request.vehicle) j["vehicle"] = *request.vehicle;

  if (request.faults.empty()) {
    const json h = HealthyJson(healthy);
    j["P"] = Rows(healthy.P);
    j["K"] = Rows(healthy.K);
    // k_i0 = 1 (L22 1 + L21 = 0): the leader input is fed forward unchanged; no leader in LL.
    j["feedforward"] = Rows(lf ? MatrixXd(MatrixXd::Identity(m, m)) : MatrixXd(MatrixXd::Zero(m, m)));
    j["stuck_compensation"] = Vector(VectorXd::Zero(m));
    j["stuck_residual"] = Vector(VectorXd::Zero(n));
    j["certificate"] = Number(healthy.certificate.margin);
    j["mode"] = "healthy";
    j["method"] = h["method"];
    j["note"] = h["note"];
    j["status"] = healthy.certificate.certified ? "certified" : "uncertified";
    j["theorem31_certificate"] = h["theorem31_certificate"];
    j["sdp_status"] = h["sdp_status"];
    j["solve_ms"] = Number(healthy.solve_ms);
    report.exit_code = healthy.certificate.certified ? exit_code::kOk : exit_code::kUncertified;
    return report;
  }

  const int id = *request.vehicle;
  const sf::AgentDesignContext ctx = sf::MakeHealthyContext(A, B, Q, R, graph, id, healthy);
  const sf::ReconfigurationResult r = sf::ReconfigureAgent(ctx, request.faults, request.mode);
  const sf::ChannelSets ch = sf::AnalyseFaults(static_cast<int>(m), request.faults);
  const bool certified = r.status == sf::DesignStatus::kCertified;

  json faults = json::array();
  for (size_t k = 0; k < request.faults.size(); ++k) faults.push_back(FaultJson(request.faults[k], request.fault_specs[k]));
  json attempts = json::array();
  for (const sf::ReconfigurationAttempt& a : r.attempts)
    attempts.push_back({{"mode", sf::ToString(a.mode)},
                        {"designed", a.designed},
                        {"certificate", a.designed ? Number(a.certificate.margin) : json(nullptr)},
                        {"certified", a.designed && a.certificate.certified},
                        {"message", a.message},
                        {"solve_ms", Number(a.solve_ms)}});
  const sf::Certificate team = TeamCertificate(graph, A, B, healthy.K, id, r.B_eff, r.K);

  j["faults"] = faults;
  j["P"] = Rows(r.P);
  j["K"] = Rows(r.K);
  j["feedforward"] = Rows(r.FF);
  j["stuck_compensation"] = Vector(r.ubar);
  j["stuck_residual"] = Vector(r.Pi);
  j["certificate"] = Number(r.certificate.margin);
  j["mode"] = certified ? sf::ToString(r.mode_used) : "healthy";
  j["requested_mode"] = sf::ToString(request.mode);
  j["status"] = sf::ToString(r.status);
  j["solve_ms"] = Number(r.solve_ms);
  j["message"] = r.message;
  j["attempts"] = attempts;
  j["stuck_method"] = sf::ToString(r.stuck_method);
  j["channels"] = {{"usable", OneBased(ch.usable)},
                   {"lost", OneBased(ch.lost)},
                   {"stuck", OneBased(ch.stuck)},
                   {"effectiveness", Vector(ch.gamma_hat)},
                   {"bound", Vector(ch.xi_bound)}};
  j["B_eff"] = Rows(r.B_eff);
  j["degree"] = Number(ctx.rows.degree);
  j["neighbours"] = ctx.rows.neighbours;
  j["team_certificate"] = Number(team.margin);
  j["healthy"] = HealthyJson(healthy);
  report.exit_code = certified ? exit_code::kOk : exit_code::kUncertified;
  return report;
}

std::string HumanSummary(const json& j) {
  auto num = [](const json& v) {
    if (v.is_null()) return std::string("nan");
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.6g", v.get<double>() + 0.0);  // + 0.0: no "-0"
    return std::string(buf);
  };
  auto vec = [&](const json& v) {
    std::string s = "(";
    for (size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + num(v[i]);
    return s + ")";
  };
  auto mat = [&](const std::string& name, const json& M) {
    std::string s;
    for (size_t i = 0; i < M.size(); ++i) s += "  " + (i ? std::string(name.size(), ' ') : name) + (i ? "   " : " = ") + vec(M[i]) + "\n";
    return s;
  };
  std::ostringstream o;
  o << "scenario " << j.value("scenario", "") << " (" << j.value("architecture", "") << ")";
  if (!j.contains("faults")) {
    o << ": healthy design, method " << j["method"].get<std::string>() << "\n";
    o << "  " << j["note"].get<std::string>() << "\n";
  } else {
    o << ": vehicle " << j["vehicle"].get<int>() << " after";
    for (const json& f : j["faults"]) o << " [" << f["spec"].get<std::string>() << "]";
    o << "\n  mode " << j["mode"].get<std::string>() << " (requested " << j["requested_mode"].get<std::string>()
      << "), " << j["message"].get<std::string>() << "\n";
  }
  o << "  status " << j["status"].get<std::string>() << ", certificate (max Re eig) " << num(j["certificate"]);
  if (j.contains("team_certificate")) o << ", team " << num(j["team_certificate"]);
  o << ", solve " << num(j["solve_ms"]) << " ms\n";
  o << mat("P", j["P"]) << mat("K", j["K"]) << mat("feedforward", j["feedforward"]);
  o << "  stuck compensation " << vec(j["stuck_compensation"]);
  if (j.contains("stuck_method")) o << " [" << j["stuck_method"].get<std::string>() << "]";
  o << ", residual " << vec(j["stuck_residual"]) << "\n";
  return o.str();
}

namespace {

// fdir_design --ch5-offline: compute (or keep an up-to-date) chapter-5 switching design and store it.
int RunCh5Offline(const DesignRequest& request, const scenario::Scenario& s, std::ostream& out, std::ostream& err) {
  design_store::Ch5DesignInputs inputs;
  try {
    inputs = design_store::Ch5InputsOf(s);
  } catch (const std::exception& e) {
    err << "fdir_design: --ch5-offline: " << e.what() << "\n";
    return exit_code::kBadInput;
  }
  const std::string path = request.out_path.empty() ? design_store::Ch5DesignPath(s) : request.out_path;
  design_store::StoredCh5Design design;
  bool kept = false;
  if (request.if_stale) {
    try {
      design = design_store::Load(path, inputs);
      kept = true;
    } catch (const design_store::DesignStoreError&) {
      // missing or stale: compute it below
    }
  }
  try {
    if (!kept) {
      design = design_store::ComputeCh5Design(inputs);
      design_store::Save(path, design);
    }
  } catch (const std::exception& e) {
    err << "fdir_design: chapter-5 design failed: " << e.what() << "\n";
    return exit_code::kFailed;
  }
  nlohmann::json j = {{"file", path},
                      {"method", design.method},
                      {"M", design.M},
                      {"certified", design.certificate.certified},
                      {"lyapunov_max_eig", design.certificate.lyapunov_max_eig},
                      {"closed_loop_max_real", design.certificate.closed_loop_max_real},
                      {"bmi_residual", design.bmi_residual},
                      {"bound", design.bound},
                      {"lambda_bar", design.lambda_bar},
                      {"iterations", design.iterations},
                      {"solve_ms", design.solve_ms},
                      {"input_hash", design.input_hash},
                      {"recomputed", !kept}};
  if (request.u0_max) {
    // A-priori bound of the virtual layer's cost over the mission (docs/design/ch5.md §4), from t_0.
    const sf::AugmentedModel model = sf::BuildAugmentedModel(inputs.A, inputs.B, inputs.F);
    const sf::SwitchingTopology topology = sf::BuildSwitchingTopology(inputs.graphs, inputs.graph_names);
    const double horizon = s.timing.duration;
    if (design.method == "hull") {
      sf::ConvexHullDesign hull;
      hull.M = design.M;
      hull.P = design.P;
      hull.Qa = design.Qa;
      const sf::HullCostBound b = sf::ConvexHullCostBound(model, topology, hull, inputs.x0, *request.u0_max, horizon);
      j["bound_J1"] = {{"V", b.V}, {"delta_bound", b.delta_bound}, {"J1", b.J1}, {"G", b.G}};
    } else {
      sf::QuadraticSwitchingDesign quad;
      quad.Pa = design.Pa;
      quad.Qa = design.Qa;
      const sf::QuadraticCostBound b = sf::QuadraticSwitchingCostBound(model, topology, quad, inputs.x0, *request.u0_max, horizon);
      j["bound_J1"] = {{"V", b.V}, {"delta_bound", b.delta_bound}, {"J1", b.J1}, {"G", b.G}};
    }
    j["u0_max"] = *request.u0_max;
  }
  if (request.json) {
    out << j.dump() << "\n";
  } else {
    out << "chapter-5 design (" << design.method << (design.method == "hull" ? ", M = " + std::to_string(design.M) : "")
        << ") in " << design.solve_ms << " ms, " << (design.certificate.certified ? "certified" : "NOT certified")
        << " for every graph; bound " << design.bound << "; stored in " << path << " (hash " << design.input_hash << ")\n";
  }
  return design.certificate.certified ? exit_code::kOk : exit_code::kUncertified;
}

}  // namespace

int RunDesignTool(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  DesignRequest request;
  try {
    request = ParseDesignArgs(args);
  } catch (const runtime::UsageError& e) {
    err << "fdir_design: " << e.what() << "\n" << Usage();
    return exit_code::kBadInput;
  }
  if (request.help) {
    out << Usage();
    return exit_code::kOk;
  }
  if (request.version) {
    out << runtime::VersionLine("fdir_design") << "\n";
    return exit_code::kOk;
  }
  scenario::Scenario s;
  try {
    s = scenario::LoadScenario(request.scenario_path);
  } catch (const scenario::ScenarioError& e) {
    err << "fdir_design: invalid scenario: " << e.what() << "\n";
    return exit_code::kBadInput;
  }
  if (request.ch5_offline) return RunCh5Offline(request, s, out, err);
  if (!request.mode_given)
    request.mode = s.design.reconfiguration == scenario::ReconfigurationMode::kThesis
                       ? supervisor_free::ReconfigurationMode::kThesis
                       : supervisor_free::ReconfigurationMode::kLocal;
  try {
    ValidateRequest(request, s);
  } catch (const runtime::UsageError& e) {
    err << "fdir_design: " << e.what() << "\n";
    return exit_code::kBadInput;
  }
  if (request.analyse && s.design.method != "ch4_hinf") {
    err << "fdir_design: --analyse: the Cases I-V are the chapter-4 analysis; scenario '" << s.name << "' has design.method "
        << s.design.method << "\n";
    return exit_code::kBadInput;
  }
  // Chapter 6 (heterogeneous output regulation) has its own design and report (ch6_design.h).
  const bool ch6 = s.design.ch6.has_value();
  if (ch6 && request.mode_given) {
    err << "fdir_design: --mode: method ch6_output_regulation has one re-design (P1 + P2); drop --mode\n";
    return exit_code::kBadInput;
  }
  DesignReport report;
  const bool ch4 = s.design.method == "ch4_hinf";
  try {
    report = ch6 ? RunCh6Design(request, s) : ch4 ? RunCh4Design(request, s) : RunDesign(request, s);
  } catch (const supervisor_free::DesignError& e) {
    err << "fdir_design: design failed: " << e.what() << "\n";
    return exit_code::kFailed;
  } catch (const std::exception& e) {
    err << "fdir_design: design failed (unexpected error): " << e.what() << "\n";
    return exit_code::kFailed;
  }
  if (request.json) {
    out << report.json.dump() << "\n";
  } else {
    out << (ch6 ? Ch6HumanSummary(report.json) : ch4 ? Ch4HumanSummary(report.json) : HumanSummary(report.json));
  }
  if (ch6 && report.exit_code != exit_code::kOk) {
    err << "fdir_design: " << report.json["status"].get<std::string>() << ": " << report.json["reason"].get<std::string>() << "\n";
    return report.exit_code;
  }
  if (report.exit_code == exit_code::kUncertified)
    err << "fdir_design: not certified"
        << (report.json.contains("vehicle") ? " (vehicle " + std::to_string(report.json["vehicle"].get<int>()) + ")" : "")
        << ": " << report.json.value("message", report.json.value("note", "")) << "\n";
  return report.exit_code;
}

}  // namespace fdir::design_tool
