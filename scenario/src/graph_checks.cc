#include "fdir/scenario/graph_checks.h"

#include <set>

namespace fdir::scenario {

supervisor_free::Graph GraphOf(const Topology& topology, const std::vector<int>& vehicle_ids, std::optional<int> leader) {
  supervisor_free::Graph g;
  for (int id : vehicle_ids)
    if (!leader || id != *leader) g.vehicles.push_back(id);
  for (const auto& [from, to] : topology.edges) g.edges.push_back({from, to});
  g.undirected = !topology.directed;
  g.leader = leader;
  return g;
}

std::string TopologyProblem(const Topology& topology, const std::vector<int>& vehicle_ids, std::optional<int> leader) {
  const supervisor_free::Graph g = GraphOf(topology, vehicle_ids, leader);
  if (leader) {
    if (!supervisor_free::HasSpanningTreeRootedAt(g, *leader)) {
      // Name the followers the leader cannot reach, so the user knows which edge is missing.
      std::set<int> reached = {*leader};
      for (bool grew = true; grew;) {
        grew = false;
        for (const auto& e : g.edges) {
          // Undirected edges act both ways, except that the leader listens to no one.
          if (reached.count(e.from) && e.to != *leader && reached.insert(e.to).second) grew = true;
          if (g.undirected && reached.count(e.to) && e.from != *leader && reached.insert(e.from).second) grew = true;
        }
      }
      std::string unreachable;
      for (int id : g.vehicles)
        if (!reached.count(id)) unreachable += (unreachable.empty() ? "" : ", ") + std::to_string(id);
      return "has no spanning tree rooted at the leader (vehicle " + std::to_string(*leader) +
             "): it cannot reach vehicle(s) " + unreachable;
    }
  } else if (vehicle_ids.size() > 1 && !supervisor_free::HasSpanningTree(g)) {
    return "has no spanning tree: the leaderless team is not connected";
  }
  return "";
}

}  // namespace fdir::scenario
