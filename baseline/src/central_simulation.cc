// The baseline's simulator: the runtime's plant, leader and oracle FDI in one loop, with the
// supervisor's team gain in place of the agents.
#include <chrono>
#include <cmath>
#include <map>
#include <optional>

#include "fdi/oracle_fdi.h"
#include "fdir/agent/consensus_controller.h"
#include "fdir/agent/gain_designer.h"
#include "fdir/baseline/central_supervisor.h"
#include "fdir/sim_plant/team_plant.h"
#include "supervisor_free/design_error.h"
#include "supervisor_free/team_cost.h"

namespace fdir::baseline {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;
using supervisor_free::DesignError;

/// The fault as the agent's oracle learns it when the plant applies it (agent_node.cc RunOracle):
/// a stuck fault without a value freezes at the vehicle's last command.
fdi::TrueFault ToTrueFault(const sim_plant::AppliedFault& applied, const VectorXd& last_command) {
  const scenario::Fault& f = applied.fault;
  fdi::TrueFault truth;
  truth.t = applied.t;
  truth.actuator = f.actuator;
  truth.type = f.type;
  truth.effectiveness = f.effectiveness;
  truth.stuck_value = f.value.value_or(last_command(f.actuator - 1));
  truth.delay = f.delay;
  return truth;
}

/// What vehicle `id`'s actuators really produce per commanded unit: B diag(1 | Gamma | 0).
MatrixXd TrueInputMatrix(const MatrixXd& B, const sim_plant::Actuators& actuators) {
  MatrixXd out = B;
  for (int k = 0; k < actuators.size(); ++k) {
    const auto& c = actuators.channel(k);
    using supervisor_free::FaultType;
    out.col(k) *= c.kind == FaultType::kNone ? 1.0 : c.kind == FaultType::kLoe ? c.effectiveness : 0.0;
  }
  return out;
}

double MsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

class Simulation {
 public:
  Simulation(const scenario::Scenario& s, TeamErrorModel model, TeamGains gains, bool redesign, const SimulationOptions& options)
      : s_(s), model_(std::move(model)), gains_(std::move(gains)), options_(options), plant_(s) {
    const int N = model_.N();
    if (model_.leader) leader_.emplace(agent::DesignLeaderGain(s), s.ModelOf(*model_.leader).C, *s.reference);
    oracles_.resize(static_cast<size_t>(N));
    if (redesign && s.fdi.mode == scenario::FdiMode::kOracle)
      for (auto& o : oracles_) o.emplace(s.fdi.delay, s.fdi.severity_error);
    estimates_.resize(static_cast<size_t>(N));
    last_command_.assign(static_cast<size_t>(N), VectorXd::Zero(model_.m));
    for (int i = 0; i < N; ++i) index_[model_.ids[static_cast<size_t>(i)]] = i;
  }

  CentralResult Run() {
    const int N = model_.N(), n = model_.n, m = model_.m;
    const auto healthy = CertifyTeamGain(model_, gains_.K, TrueInputs(), options_.min_decay);
    if (!healthy.certified)
      throw DesignError("SimulateCentral: the initial team gain is not certified: max Re eig = " + std::to_string(healthy.margin));
    result_.healthy_margin = healthy.margin;
    const long steps = s_.timing.Steps();
    std::vector<std::vector<double>> stage(static_cast<size_t>(N));
    for (auto& v : stage) v.reserve(static_cast<size_t>(steps) + 1);
    std::vector<VectorXd> y(static_cast<size_t>(N));
    VectorXd y0, u0 = VectorXd::Zero(m);
    for (long k = 0; k <= steps; ++k) {
      const double t = plant_.time();
      for (const auto& applied : plant_.ApplyDueFaults()) {
        const auto it = index_.find(applied.fault.vehicle);
        if (it != index_.end() && oracles_[static_cast<size_t>(it->second)])
          oracles_[static_cast<size_t>(it->second)]->OnTrueFault(ToTrueFault(applied, last_command_[static_cast<size_t>(it->second)]));
      }
      for (int i = 0; i < N; ++i) y[static_cast<size_t>(i)] = plant_.Measure(model_.ids[static_cast<size_t>(i)]);
      if (model_.leader) y0 = plant_.Measure(*model_.leader);
      RunFdi(t);
      agent::ControlOutput leader_out;
      if (leader_) {
        leader_out = leader_->Compute(y0, t);
        u0 = leader_out.u;
        plant_.SetCommand(*model_.leader, u0);
      }
      const VectorXd e = TeamError(model_, y, y0);
      const VectorXd u_fb = gains_.K * e;
      for (int i = 0; i < N; ++i) {
        const auto si = static_cast<size_t>(i);
        VectorXd u = u_fb.segment(i * m, m) + gains_.bias[si];
        if (model_.leader) u += gains_.feedforward[si] * u0;
        plant_.SetCommand(model_.ids[si], u);
        last_command_[si] = u;
        stage[si].push_back(supervisor_free::StageCost(e.segment(i * n, n), u_fb.segment(i * m, m), model_.Q, model_.R));
        if (k == steps) result_.final_consensus_error = std::max(result_.final_consensus_error, e.segment(i * n, n).norm());
        if (options_.record_trajectory)
          result_.trajectory.push_back({t, model_.ids[si], plant_.vehicle(model_.ids[si]).x, u, e.segment(i * n, n)});
      }
      if (leader_ && options_.record_trajectory)
        result_.trajectory.push_back({t, *model_.leader, plant_.vehicle(*model_.leader).x, u0, leader_out.e});
      plant_.Advance();
    }
    result_.steps = steps + 1;
    for (int i = 0; i < N; ++i) {
      const double J_i = supervisor_free::TrapezoidIntegral(stage[static_cast<size_t>(i)], s_.timing.control_period);
      result_.J_per_vehicle[model_.ids[static_cast<size_t>(i)]] = J_i;
      result_.J += J_i;
    }
    return std::move(result_);
  }

  void SetInitialValue(const std::vector<VectorXd>& x0, const VectorXd& x_leader) {
    result_.healthy_lqr_value = LqrValue(model_, gains_, TeamError(model_, x0, x_leader));
  }

 private:
  std::vector<MatrixXd> TrueInputs() const {
    std::vector<MatrixXd> out;
    for (int i = 0; i < model_.N(); ++i)
      out.push_back(TrueInputMatrix(model_.B[static_cast<size_t>(i)], plant_.vehicle(model_.ids[static_cast<size_t>(i)]).actuators));
    return out;
  }

  /// Every vehicle's FDI reports of this step; one team re-design for all of them.
  void RunFdi(double t) {
    std::vector<std::pair<int, fdi::FaultReport>> reports;
    for (int i = 0; i < model_.N(); ++i) {
      auto& oracle = oracles_[static_cast<size_t>(i)];
      if (!oracle) continue;
      if (auto report = oracle->Update(t)) {
        estimates_[static_cast<size_t>(i)] = report->faults;
        reports.emplace_back(model_.ids[static_cast<size_t>(i)], *report);
      }
    }
    if (reports.empty()) return;
    CentralReconfiguration r;
    const auto t0 = std::chrono::steady_clock::now();
    try {
      std::vector<supervisor_free::ChannelSets> channels;
      for (const auto& faults : estimates_) channels.push_back(supervisor_free::AnalyseFaults(model_.m, faults));
      TeamGains next = DesignCentralGains(model_, channels);
      const auto c = CertifyTeamGain(model_, next.K, TrueInputs(), options_.min_decay);
      r.margin = c.margin;
      r.certified = c.certified;
      if (c.certified)
        gains_ = std::move(next);
      else
        r.note = "not certified with the true actuators (max Re eig = " + std::to_string(c.margin) + "); previous gain kept";
    } catch (const DesignError& e) {
      r.margin = std::nan("");
      r.note = std::string(e.what()) + "; previous gain kept";
    }
    r.solve_ms = MsSince(t0);
    for (const auto& [id, report] : reports) {
      r.vehicle = id;
      r.t_fault = report.t_fault;
      r.t_reported = report.t_reported;
      result_.reconfigurations.push_back(r);
    }
  }

  const scenario::Scenario& s_;
  TeamErrorModel model_;
  TeamGains gains_;
  SimulationOptions options_;
  sim_plant::TeamPlant plant_;
  std::optional<agent::LeaderController> leader_;
  std::vector<std::optional<fdi::OracleFdi>> oracles_;  // per follower (Laplacian order)
  std::vector<std::vector<supervisor_free::ActuatorFault>> estimates_;  // latest report per follower
  std::vector<VectorXd> last_command_;
  std::map<int, int> index_;  // vehicle id -> Laplacian index
  CentralResult result_;
};

CentralResult Simulate(const scenario::Scenario& s, TeamErrorModel model, TeamGains gains, bool redesign,
                       const SimulationOptions& options) {
  std::vector<VectorXd> x0;
  for (int id : model.ids) x0.push_back(s.VehicleById(id).x0);
  const VectorXd x_leader = model.leader ? s.VehicleById(*model.leader).x0 : VectorXd();
  Simulation sim(s, std::move(model), std::move(gains), redesign, options);
  sim.SetInitialValue(x0, x_leader);
  return sim.Run();
}

}  // namespace

CentralResult SimulateCentral(const scenario::Scenario& s, const SimulationOptions& options) {
  TeamErrorModel model = TeamErrorModelOf(s);
  std::vector<supervisor_free::ChannelSets> healthy(static_cast<size_t>(model.N()), supervisor_free::AnalyseFaults(model.m, {}));
  TeamGains gains = DesignCentralGains(model, healthy);
  return Simulate(s, std::move(model), std::move(gains), true, options);
}

CentralResult SimulateWithGains(const scenario::Scenario& s, const TeamGains& gains, const SimulationOptions& options) {
  return Simulate(s, TeamErrorModelOf(s), gains, false, options);
}

}  // namespace fdir::baseline
