// The scenario's communication graphs in the form the design library takes,
// and the structural checks run when a scenario is loaded.
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "fdir/scenario/scenario.h"
#include "supervisor_free/graph.h"

namespace fdir::scenario {

using EdgeList = std::vector<std::pair<int, int>>;

/// Edges + vehicle ids + leader -> supervisor_free::Graph.
supervisor_free::Graph GraphOf(const EdgeList& edges, bool directed, const std::vector<int>& vehicle_ids,
                               std::optional<int> leader);
inline supervisor_free::Graph GraphOf(const Topology& topology, const std::vector<int>& vehicle_ids, std::optional<int> leader) {
  return GraphOf(topology.edges, topology.directed, vehicle_ids, leader);
}
/// The single graph, or the one in force at t = 0 of a switching topology (root: leader or exo node).
inline supervisor_free::Graph GraphOf(const Scenario& s) { return GraphOf(s.topology, s.VehicleIds(), s.RootId()); }

/// Followers (ascending) that `graph` does not connect to the leader along
/// directed edges; empty when it has a spanning tree rooted at the leader.
std::vector<int> UnreachableFromLeader(const supervisor_free::Graph& graph);

/// "" when the graph is usable by the consensus designs, else the reason:
/// leader-follower: every follower reachable from the leader (a directed
/// spanning tree rooted at it); leaderless: a spanning tree from some vehicle
/// (connected, when undirected).
std::string TopologyProblem(const EdgeList& edges, bool directed, const std::vector<int>& vehicle_ids,
                            std::optional<int> leader);
inline std::string TopologyProblem(const Topology& topology, const std::vector<int>& vehicle_ids, std::optional<int> leader) {
  return TopologyProblem(topology.edges, topology.directed, vehicle_ids, leader);
}

}  // namespace fdir::scenario
