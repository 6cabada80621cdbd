#include "fdir/graph_switcher/graph_schedule.h"

#include <algorithm>
#include <cmath>

#include "fdir/scenario/graph_checks.h"
#include "fdir/scenario/graph_in_force.h"
#include "fdir/transport/text_field.h"

namespace fdir::graph_switcher {

std::vector<PlannedSwitch> ScheduledSwitches(const scenario::Scenario& s) {
  std::vector<PlannedSwitch> out;
  for (const auto& entry : s.Switches(s.timing.duration)) {
    PlannedSwitch p;
    p.seq = static_cast<int32_t>(out.size());
    p.graph = entry.graph;
    p.step_from = s.timing.StepAt(entry.t);
    p.t_switch = static_cast<double>(p.step_from) * s.timing.control_period;
    out.push_back(p);
  }
  return out;
}

std::optional<int32_t> InForce(const std::vector<PlannedSwitch>& switches, long step) {
  const auto best = scenario::GraphInForce(switches.begin(), switches.end(), step, [](const PlannedSwitch& p) {
    return scenario::GraphChangeKey{p.step_from, p.seq};
  });
  if (best == switches.end()) return std::nullopt;
  return best->seq;
}

long OperatorStepFrom(const scenario::Timing& timing, long current_step, double t_apply) {
  const long lead = static_cast<long>(std::ceil(kOperatorLead / timing.control_period - 1e-9));
  return std::max(current_step + lead, timing.StepAt(t_apply));
}

std::vector<int> FollowersToConfirm(const scenario::Scenario& s, const PlannedSwitch& change, uint64_t lost) {
  std::vector<int> out;
  for (const auto& set : MakeNeighbourSets(s, change))
    if (set.count > 0 && !(set.vehicle < 64 && (lost >> set.vehicle) & 1u)) out.push_back(set.vehicle);
  return out;
}

std::string SwitchProblem(const scenario::Scenario& s, const std::string& name, double t_apply, double now) {
  const auto index = s.topology.GraphIndex(name);
  if (!index) {
    std::string known;
    for (const auto& g : s.GraphNames()) known += (known.empty() ? "" : ", ") + g;
    return "unknown graph '" + name + "'; known: " + (known.empty() ? "(none: the scenario has no topology.graphs)" : known);
  }
  if (!std::isfinite(t_apply)) return "t_apply is not a finite time";
  if (t_apply < now - 1e-9) return "t_apply " + std::to_string(t_apply) + " s is in the past (the run is at t = " + std::to_string(now) + " s)";
  if (t_apply > s.timing.duration)
    return "t_apply " + std::to_string(t_apply) + " s is after the end of the mission (" + std::to_string(s.timing.duration) + " s)";
  const auto& g = s.topology.graphs[static_cast<size_t>(*index)];
  const std::string problem = scenario::TopologyProblem(g.edges, s.topology.directed, s.VehicleIds(), s.LeaderId());
  if (!problem.empty()) return "graph '" + name + "' " + problem;
  return "";
}

std::optional<std::string> NameOf(const transport::GraphName& name) {
  const auto nul = std::find(name.begin(), name.end(), '\0');
  if (nul == name.end()) return std::nullopt;
  return std::string(name.begin(), nul);
}

transport::GraphState MakeGraphState(const scenario::Scenario& s, const PlannedSwitch& change) {
  const auto& g = s.topology.graphs.at(static_cast<size_t>(change.graph));
  transport::GraphState out;
  out.seq = change.seq;
  out.graph_index = change.graph;
  transport::SetText(out.name, g.name);  // loader: <= 31 characters
  out.step_from = change.step_from;
  out.t_switch = change.t_switch;
  out.directed = s.topology.directed ? 1 : 0;
  out.edge_count = static_cast<int32_t>(g.edges.size());  // loader: <= kMaxGraphEdges
  for (size_t k = 0; k < g.edges.size(); ++k) {
    out.edge_from[k] = g.edges[k].first;
    out.edge_to[k] = g.edges[k].second;
  }
  return out;
}

std::vector<transport::NeighbourSet> MakeNeighbourSets(const scenario::Scenario& s, const PlannedSwitch& change) {
  const supervisor_free::Graph graph = s.GraphNamed(s.topology.graphs.at(static_cast<size_t>(change.graph)).name);
  const Eigen::VectorXd pinning = supervisor_free::PinningVector(graph);
  std::vector<transport::NeighbourSet> out;
  for (int id : s.FollowerIds()) {
    transport::NeighbourSet n;
    n.vehicle = id;
    n.seq = change.seq;
    n.step_from = change.step_from;
    n.t_switch = change.t_switch;
    n.pinned = pinning(supervisor_free::FollowerIndex(graph, id)) > 0 ? 1 : 0;
    const std::vector<int> in = supervisor_free::InNeighbours(graph, id);
    n.count = static_cast<int32_t>(in.size());
    std::copy(in.begin(), in.end(), n.in_neighbours.begin());
    out.push_back(n);
  }
  return out;
}

}  // namespace fdir::graph_switcher
