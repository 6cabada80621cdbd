#include "fdir/scenario/graph_checks.h"

#include <set>
#include <stdexcept>

namespace fdir::scenario {

supervisor_free::Graph GraphOf(const EdgeList& edges, bool directed, const std::vector<int>& vehicle_ids,
                               std::optional<int> leader) {
  supervisor_free::Graph g;
  for (int id : vehicle_ids)
    if (!leader || id != *leader) g.vehicles.push_back(id);
  for (const auto& [from, to] : edges) g.edges.push_back({from, to});
  g.undirected = !directed;
  g.leader = leader;
  return g;
}

std::vector<int> UnreachableFromLeader(const supervisor_free::Graph& g) {
  std::vector<int> unreachable;
  if (!g.leader) return unreachable;
  const int leader = *g.leader;
  std::set<int> reached = {leader};
  for (bool grew = true; grew;) {
    grew = false;
    for (const auto& e : g.edges) {
      // Undirected edges act both ways, except that the leader listens to no one.
      if (reached.count(e.from) && e.to != leader && reached.insert(e.to).second) grew = true;
      if (g.undirected && reached.count(e.to) && e.from != leader && reached.insert(e.from).second) grew = true;
    }
  }
  for (int id : supervisor_free::FollowerIds(g))
    if (!reached.count(id)) unreachable.push_back(id);
  return unreachable;
}

std::string TopologyProblem(const EdgeList& edges, bool directed, const std::vector<int>& vehicle_ids,
                            std::optional<int> leader) {
  const supervisor_free::Graph g = GraphOf(edges, directed, vehicle_ids, leader);
  if (leader) {
    const std::vector<int> unreachable = UnreachableFromLeader(g);
    if (!unreachable.empty()) {
      std::string list;
      for (int id : unreachable) list += (list.empty() ? "" : ", ") + std::to_string(id);
      return "has no spanning tree rooted at the leader (vehicle " + std::to_string(*leader) +
             "): it cannot reach vehicle(s) " + list;
    }
  } else if (vehicle_ids.size() > 1 && !supervisor_free::HasSpanningTree(g)) {
    return "has no spanning tree: the leaderless team is not connected";
  }
  return "";
}

std::vector<std::string> Scenario::GraphNames() const {
  std::vector<std::string> names;
  for (const auto& g : topology.graphs) names.push_back(g.name);
  return names;
}

supervisor_free::Graph Scenario::GraphNamed(const std::string& name) const {
  const auto index = topology.GraphIndex(name);
  if (!index) throw std::out_of_range("no graph named '" + name + "' in topology.graphs");
  return GraphOf(topology.graphs[static_cast<size_t>(*index)].edges, topology.directed, VehicleIds(), RootId());
}

supervisor_free::Graph Scenario::GraphAt(double t) const {
  if (!topology.Switching()) return GraphOf(*this);
  const auto& g = topology.graphs[static_cast<size_t>(topology.GraphIndexAt(t))];
  return GraphOf(g.edges, topology.directed, VehicleIds(), RootId());
}

}  // namespace fdir::scenario
