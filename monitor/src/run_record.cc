#include "fdir/monitor/run_record.h"

#include <algorithm>
#include <cmath>
#include <map>

#include <unsupported/Eigen/MatrixFunctions>

#include "fdir/runtime/wire_codec.h"
#include "fdir/scenario/graph_in_force.h"
#include "supervisor_free/team_cost.h"

namespace fdir::monitor {

void RunRecord::Add(const transport::FdirStatus& fdir) {
  runtime::FdiModeName(fdir.fdi_mode);
  runtime::DesignModeName(fdir.design_mode);
  if (fdir.event < transport::kFdirDetected || fdir.event > transport::kFdirCleared)
    throw runtime::WireError("unknown FDIR event " + std::to_string(fdir.event) + " from vehicle " + std::to_string(fdir.vehicle));
  fdir_reports_.push_back(fdir);
}

RunRecord::RunRecord(const scenario::Scenario& scenario) : scenario_(scenario) {
  const size_t steps = static_cast<size_t>(scenario.timing.Steps()) + 1;
  for (int id : scenario.VehicleIds()) {
    records_[id].resize(steps);
    latest_truth_[id] = latest_telemetry_[id] = -1;
  }
}

StepRecord* RunRecord::Slot(int vehicle, long step) {
  auto it = records_.find(vehicle);
  if (it == records_.end() || step < 0 || step >= static_cast<long>(it->second.size())) {
    ++ignored_;
    return nullptr;
  }
  return &it->second[static_cast<size_t>(step)];
}

void RunRecord::Add(const transport::PlantTruth& truth) {
  if (StepRecord* r = Slot(truth.vehicle, truth.step)) {
    r->truth = truth;
    r->has_truth = true;
    latest_truth_[truth.vehicle] = std::max(latest_truth_[truth.vehicle], static_cast<long>(truth.step));
  }
}

void RunRecord::Add(const transport::Telemetry& telemetry) {
  if (StepRecord* r = Slot(telemetry.vehicle, telemetry.step)) {
    r->telemetry = telemetry;
    r->has_telemetry = true;
    latest_telemetry_[telemetry.vehicle] = std::max(latest_telemetry_[telemetry.vehicle], static_cast<long>(telemetry.step));
  }
}

std::vector<std::pair<transport::FaultCommand, double>> RunRecord::AcceptedFaultCommands() const {
  std::vector<std::pair<transport::FaultCommand, double>> accepted;
  for (const auto& ack : fault_acks_) {
    const auto command = fault_commands_.find(ack.request_id);
    if (ack.accepted && command != fault_commands_.end()) accepted.emplace_back(command->second, ack.t_apply);
  }
  return accepted;
}

std::vector<transport::GraphState> RunRecord::GraphSwitches() const {
  std::vector<transport::GraphState> out;
  for (const auto& [seq, g] : graph_states_) out.push_back(g);
  std::stable_sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.step_from < b.step_from; });
  return out;
}

bool RunRecord::Complete(long last_step, uint64_t lost_mask) const {
  for (const auto& [id, steps] : records_) {
    const bool lost = lost_mask & (uint64_t{1} << id);
    for (long k = 0; k <= last_step && k < static_cast<long>(steps.size()); ++k) {
      const auto& r = steps[static_cast<size_t>(k)];
      if (!r.has_truth || (!lost && !r.has_telemetry)) return false;
    }
  }
  return true;
}

long RunRecord::steps_recorded() const {
  long count = 0;
  const auto& any = records_.begin()->second;
  for (size_t k = 0; k < any.size(); ++k) {
    bool all = true;
    for (const auto& [id, steps] : records_) all = all && steps[k].has_truth;
    if (!all) break;
    ++count;
  }
  return count;
}

namespace {

// Chapter 5 (agents share virtual states): the real consensus error is not known to any agent,
// so the monitor evaluates it from the plant's truth and the graph in force at each step:
//   e_i = sum_{j in N_i(t)} (x_i - x_j) + g_i0(t) (x_i - x_0).
class TrueConsensusError {
 public:
  explicit TrueConsensusError(const RunRecord& record) : record_(record) {
    for (const transport::GraphState& g : record.GraphSwitches()) {
      std::map<int, std::vector<int>> in;
      for (int k = 0; k < g.edge_count && k < transport::kMaxGraphEdges; ++k) {
        in[g.edge_to[static_cast<size_t>(k)]].push_back(g.edge_from[static_cast<size_t>(k)]);
        if (!g.directed) in[g.edge_from[static_cast<size_t>(k)]].push_back(g.edge_to[static_cast<size_t>(k)]);
      }
      graphs_.push_back({g.step_from, g.seq, std::move(in)});
    }
  }
  bool available() const { return !graphs_.empty(); }

  Eigen::VectorXd At(int id, long step) const {
    const auto found = scenario::GraphInForce(graphs_.begin(), graphs_.end(), step, [](const Graph& g) {
      return scenario::GraphChangeKey{g.step_from, g.seq};
    });
    const Graph* in_force = found == graphs_.end() ? nullptr : &*found;
    const int n = record_.scenario().ModelOf(id).n();
    auto x = [&](int v) {
      return Eigen::Map<const Eigen::VectorXd>(record_.steps(v)[static_cast<size_t>(step)].truth.x.data(), n);
    };
    Eigen::VectorXd e = Eigen::VectorXd::Zero(n);
    if (!in_force) return e;
    const auto it = in_force->in.find(id);
    if (it != in_force->in.end())
      for (int j : it->second) e += x(id) - x(j);
    return e;
  }

 private:
  struct Graph {
    long step_from;
    int seq;
    std::map<int, std::vector<int>> in;  // receiver -> senders (the leader included: pinning)
  };
  const RunRecord& record_;
  std::vector<Graph> graphs_;
};

}  // namespace

int ErrorSizeOf(const scenario::Scenario& s, int id) {
  const scenario::Model& model = s.ModelOf(id);
  return s.design.ch6 ? model.p() : model.n();
}

const Eigen::MatrixXd& InputWeightOf(const scenario::Scenario& s, int id) {
  return s.design.ch6 ? s.design.ch6->R.at(id) : s.design.R;
}

TeamFigures ComputeFigures(const RunRecord& record, uint64_t lost_mask) {
  const auto& s = record.scenario();
  TeamFigures figures;
  // Chapter 5: J = 1/2 int e' Q e dt of the real consensus error (thesis 5.3), from the truth.
  const TrueConsensusError true_error(record);
  const bool from_truth = s.design.ch5.has_value() && true_error.available();
  const double dt = s.timing.control_period;
  const long last = record.steps_recorded() - 1;
  const auto leader = s.LeaderId();
  for (int id : s.FollowerIds()) {
    const auto& steps = record.steps(id);
    const int n = ErrorSizeOf(s, id), m = s.ModelOf(id).m();
    const Eigen::MatrixXd& R = InputWeightOf(s, id);
    // Stage cost from the agent's own report of e and of its feedback command. Realtime: a step the
    // agent did not compute (it acted on a newer measurement) has no telemetry; the stage cost is
    // interpolated linearly over such a gap (the trapezoid over the reported steps), instead of the
    // integral stopping at the first gap. It ends at the last reported step (a lost vehicle's
    // telemetry ends); lockstep reports every step, so its J is unchanged to the bit.
    std::vector<double> stage;
    long gap_from = -1;  // first step of the current gap, -1: none
    for (long k = 0; k <= last; ++k) {
      const auto& r = steps[static_cast<size_t>(k)];
      if (from_truth) {
        stage.push_back(supervisor_free::StageCost(true_error.At(id, k), Eigen::VectorXd::Zero(m), s.design.Q, s.design.R));
        continue;
      }
      if (!r.has_telemetry) {
        if (!stage.empty() && gap_from < 0) gap_from = k;
        continue;
      }
      const Eigen::Map<const Eigen::VectorXd> e(r.telemetry.e.data(), n);
      // The feedback the plant applied: when Command(k) came late (realtime) it held the command
      // of PlantTruth.command_step, whose feedback part that step's telemetry gives.
      const transport::Telemetry* applied = &r.telemetry;
      if (r.has_truth && r.truth.command_step >= 0 && r.truth.command_step < k &&
          steps[static_cast<size_t>(r.truth.command_step)].has_telemetry)
        applied = &steps[static_cast<size_t>(r.truth.command_step)].telemetry;
      const Eigen::Map<const Eigen::VectorXd> u(applied->u_feedback.data(), m);
      const double cost = supervisor_free::StageCost(e, u, s.design.Q, R);
      if (gap_from >= 0) {
        const double before = stage.back(), span = static_cast<double>(k - gap_from + 1);
        for (long g = gap_from; g < k; ++g) stage.push_back(before + (cost - before) * static_cast<double>(g - gap_from + 1) / span);
        gap_from = -1;
      }
      stage.push_back(cost);
    }
    figures.J_per_vehicle[id] = supervisor_free::TrapezoidIntegral(stage, dt);
    figures.J += figures.J_per_vehicle[id];
    if (lost_mask & (uint64_t{1} << id)) continue;
    if (from_truth && last >= 0) {
      figures.final_consensus_error = std::max(figures.final_consensus_error, true_error.At(id, last).norm());
    } else if (last >= 0 && steps[static_cast<size_t>(last)].has_telemetry) {
      const Eigen::Map<const Eigen::VectorXd> e(steps[static_cast<size_t>(last)].telemetry.e.data(), n);
      figures.final_consensus_error = std::max(figures.final_consensus_error, e.norm());
    }
  }
  if (last >= 0) {
    // Output agreement at the end: against the leader (LF) or the team mean (LL).
    auto output = [&](int id) {
      const auto& r = record.steps(id)[static_cast<size_t>(last)];
      const int n = s.ModelOf(id).n();
      return Eigen::VectorXd(s.ModelOf(id).C * Eigen::Map<const Eigen::VectorXd>(r.truth.x.data(), n));
    };
    Eigen::VectorXd target;
    if (s.exo) {
      // Chapter 6: against the exo-system's reference v(T) = R e^{S T} w0.
      const double T = record.steps(s.vehicles.front().id)[static_cast<size_t>(last)].truth.t;
      target = s.exo->R * (s.exo->S * T).exp() * s.exo->w0;
    } else if (leader) {
      target = output(*leader);
    } else {
      target = Eigen::VectorXd::Zero(s.ModelOf(s.vehicles.front().id).p());
      for (int id : s.FollowerIds()) target += output(id) / static_cast<double>(s.FollowerIds().size());
    }
    for (int id : s.FollowerIds())
      if (!(lost_mask & (uint64_t{1} << id)))
        figures.final_output_error = std::max(figures.final_output_error, (output(id) - target).norm());
  }
  return figures;
}

}  // namespace fdir::monitor
