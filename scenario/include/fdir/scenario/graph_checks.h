// The scenario's communication graph in the form the design library takes,
// and the structural check run when a scenario is loaded.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "fdir/scenario/scenario.h"
#include "supervisor_free/graph.h"

namespace fdir::scenario {

/// Topology + vehicle ids + leader -> supervisor_free::Graph.
supervisor_free::Graph GraphOf(const Topology& topology, const std::vector<int>& vehicle_ids, std::optional<int> leader);
inline supervisor_free::Graph GraphOf(const Scenario& s) { return GraphOf(s.topology, s.VehicleIds(), s.LeaderId()); }

/// "" when the graph is usable by the consensus designs, else the reason:
/// leader-follower: every follower reachable from the leader (a directed
/// spanning tree rooted at it); leaderless: a spanning tree from some vehicle
/// (connected, when undirected).
std::string TopologyProblem(const Topology& topology, const std::vector<int>& vehicle_ids, std::optional<int> leader);

}  // namespace fdir::scenario
