#include "fdir/monitor/team_verification.h"

#include <algorithm>
#include <map>

#include "fdir/runtime/wire_codec.h"
#include "fdir/scenario/graph_checks.h"
#include "supervisor_free/certification.h"
#include "supervisor_free/healthy_design.h"

namespace fdir::monitor {

namespace sf = supervisor_free;
using Eigen::MatrixXd;

std::vector<AppliedFault> AllFaults(const RunRecord& record) {
  std::vector<AppliedFault> out;
  for (const auto& f : record.scenario().faults) out.push_back({f, "scenario"});
  for (const auto& [c, t_apply] : record.AcceptedFaultCommands()) {
    scenario::Fault f = runtime::FaultOf(c, t_apply);  // accepted: the plant knew its type
    f.t = t_apply;                                      // the time the plant acknowledged
    out.push_back({f, "fault_inject"});
  }
  return out;
}

bool TeamVerificationApplies(const scenario::Scenario& s) {
  if (s.design.method != "ch3_cost" || s.topology.Switching() || s.vehicles.empty()) return false;
  const scenario::Model& first = s.ModelOf(s.vehicles.front().id);
  return std::all_of(s.vehicles.begin(), s.vehicles.end(), [&](const scenario::Vehicle& v) {
    const scenario::Model& m = s.ModelOf(v.id);
    return m.A == first.A && m.B == first.B;
  });
}

std::vector<TeamCheck> VerifyTeam(const RunRecord& record) {
  const scenario::Scenario& s = record.scenario();
  if (!TeamVerificationApplies(s)) return {};
  const scenario::Model& model = s.ModelOf(s.vehicles.front().id);
  const MatrixXd& A = model.A;
  const MatrixXd& B = model.B;
  const int n = model.n(), m = model.m();
  const sf::Graph graph = scenario::GraphOf(s);
  const bool lf = graph.leader.has_value();
  const MatrixXd L = lf ? sf::FollowerLaplacianOf(graph).L22 : sf::LaplacianOf(graph);
  const std::vector<int> ids = sf::FollowerIds(graph);
  // The agents' own healthy design: the same deterministic call they make at start.
  const sf::HealthyDesign healthy = sf::DesignHealthy(A, B, s.design.Q, s.design.R, graph);

  std::map<int, MatrixXd> gain;
  std::map<int, Eigen::VectorXd> gamma;
  for (int id : ids) {
    gain[id] = healthy.K;
    gamma[id] = Eigen::VectorXd::Ones(m);
  }
  auto check = [&](long step, const std::string& event, int vehicle) {
    std::vector<sf::AgentLoop> loops;
    for (int id : ids) loops.push_back({B * gamma[id].asDiagonal(), gain[id]});
    const sf::Certificate c = sf::CertifyTeam(A, L, loops, lf);
    return TeamCheck{step, static_cast<double>(step) * s.timing.control_period, event, vehicle, c.margin, c.certified};
  };

  // One timeline of steps: faults act from the step at or after their time, a
  // reported gain from the step of its report.
  struct Event {
    long step;
    int order;  // 0 fault, 1 gain: a fault and a gain in one step give the state after both
    int vehicle;
    const scenario::Fault* fault;
    const transport::FdirStatus* report;
  };
  const std::vector<AppliedFault> faults = AllFaults(record);
  std::vector<Event> events;
  for (const auto& f : faults)
    if (gamma.count(f.fault.vehicle))
      events.push_back({s.timing.StepAt(f.fault.t), 0, f.fault.vehicle, &f.fault, nullptr});
  for (const auto& r : record.fdir_reports())
    if (gain.count(r.vehicle) && (r.event == transport::kFdirReconfigured || r.event == transport::kFdirCleared) &&
        r.m == m && r.n == n)
      events.push_back({r.step, 1, r.vehicle, nullptr, &r});
  std::stable_sort(events.begin(), events.end(), [](const Event& a, const Event& b) {
    return a.step != b.step ? a.step < b.step : a.order != b.order ? a.order < b.order : a.vehicle < b.vehicle;
  });

  std::vector<TeamCheck> checks = {check(0, "healthy", -1)};
  for (const Event& e : events) {
    if (e.fault) {
      double& g = gamma[e.vehicle](e.fault->actuator - 1);
      switch (e.fault->type) {
        case scenario::FaultType::kLoe: g = e.fault->effectiveness; break;
        case scenario::FaultType::kOutage:
        case scenario::FaultType::kStuck: g = 0.0; break;  // a stuck channel no longer follows its command
        case scenario::FaultType::kNone: g = 1.0; break;
      }
    } else {
      gain[e.vehicle] = Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
          e.report->K.data(), m, n);
    }
    checks.push_back(check(e.step, e.fault ? "fault" : "gain", e.vehicle));
  }
  return checks;
}

}  // namespace fdir::monitor
