// Communication graph of the team -> Laplacian blocks, pinning and the local rows of one agent.
//
// Conventions (docs/design/ch3.md §1). An edge {from, to} means that vehicle `to` receives the state of vehicle
// `from`; with `undirected = true` every edge is used both ways (Assumption 3.2). Vehicle ids are
// arbitrary non-negative ints; the Laplacian index of a follower (LF) or agent (LL) is its rank in
// ascending id order (FollowerIds). Edge weights are 0/1; a repeated edge counts once.
//
//   adjacency  G = [g_ij]  N x N, g_ij = 1 iff follower i receives from follower j
//   pinning    g_i0        N,     g_i0 = 1 iff follower i receives from the leader
//   degree     d_i = g_i0 + sum_j g_ij  (LF),  d_i = sum_j g_ij  (LL)      (in-degree)
//   LF:  L21 = -[g_10 .. g_N0]'  (N x 1),   L22 = diag(d) - G  (N x N)
//   LL:  L = diag(d) - G  (N x N), L 1 = 0
// Directed graphs give non-symmetric L22 / L (Laplacian of the in-edges); all functions accept them.
// Every function is pure (no I/O, no global state) and throws DesignError on invalid input.
#pragma once

#include <complex>
#include <optional>
#include <vector>

#include <Eigen/Dense>

namespace fdir::supervisor_free {

/// `to` receives from `from` (both ways if the graph is undirected).
struct Edge {
  int from = 0;
  int to = 0;
};

struct Graph {
  std::vector<int> vehicles;  ///< optional: followers/agents with no edge (ids in edges are added)
  std::vector<Edge> edges;
  bool undirected = true;
  std::optional<int> leader;  ///< leader-follower (LF) if set, leaderless (LL) otherwise
};

/// LF split of the Laplacian (rows of the followers, leader column first in [L21 L22]).
struct FollowerLaplacian {
  std::vector<int> ids;  ///< follower ids; row/column k of L22 is follower ids[k]
  Eigen::VectorXd L21;   ///< N, = -pinning
  Eigen::MatrixXd L22;   ///< N x N, = diag(d) - G; SPD for an undirected graph whose every
                         ///< component has a pinned node
};

/// What agent i knows of the graph (docs/design/ch3.md §2): its row l_i and the rows l_j of its neighbours.
struct LocalRows {
  int self = 0;                 ///< id of agent i
  std::vector<int> neighbours;  ///< N_i: follower ids i receives from, ascending (leader excluded)
  std::vector<int> columns;     ///< ids labelling the N' columns: LF [leader, followers...], LL agents
  Eigen::MatrixXd rows;         ///< Rows_i, (p+1) x N'; row 0 = l_i, row k = l_{neighbours[k-1]};
                                ///< LF: rows of [L21 L22], N' = N + 1; LL: rows of L, N' = N
  double degree = 0.0;          ///< d_i = l_ii
  double pinning = 0.0;         ///< g_i0 (0 in LL)
  bool leader_follower = false;
};

/// Follower (LF) or agent (LL) ids in Laplacian order (ascending). @throws DesignError on negative
/// ids, self-loops, or a leader id listed in `vehicles`.
std::vector<int> FollowerIds(const Graph& graph);

/// Laplacian index of `id` in FollowerIds(graph). @throws DesignError if id is not a follower/agent.
int FollowerIndex(const Graph& graph, int id);

/// G, N x N, G(i, j) = 1 iff follower i receives from follower j (leader edges excluded).
Eigen::MatrixXd AdjacencyMatrix(const Graph& graph);

/// g_i0, N (all zero for a leaderless graph).
Eigen::VectorXd PinningVector(const Graph& graph);

/// LF split L21 (N x 1), L22 (N x N). @throws DesignError if the graph has no leader.
FollowerLaplacian FollowerLaplacianOf(const Graph& graph);

/// LL Laplacian L = diag(d) - G (N x N). @throws DesignError if the graph has a leader
/// (use WithoutLeader to study the same followers leaderless).
Eigen::MatrixXd LaplacianOf(const Graph& graph);

/// The same graph with the leader and its edges removed (LL version of an LF team).
Graph WithoutLeader(const Graph& graph);

/// `graph` without the vehicles `gone` (lost ones): their edges go with them. A gone leader stays
/// the graph's leader with no edges, so no spanning tree is rooted at it; ids not in the graph are
/// ignored.
Graph WithoutVehicles(const Graph& graph, const std::vector<int>& gone);

/// True iff every follower/agent is reachable from `root` along directed edges (from -> to).
/// `root` may be the leader. @throws DesignError if root is not in the graph.
bool HasSpanningTreeRootedAt(const Graph& graph, int root);

/// True iff some follower/agent roots a directed spanning tree (LL consensus condition: L has a
/// simple zero eigenvalue). For an undirected graph this is connectivity.
bool HasSpanningTree(const Graph& graph);

/// True iff the followers/agents form one component when edge directions are ignored
/// (leader excluded). Consensus of a directed LL team needs HasSpanningTree, not only this.
bool IsConnected(const Graph& graph);

/// N_i: follower ids that `id` receives from (leader excluded, ascending).
std::vector<int> InNeighbours(const Graph& graph, int id);

/// Rows_i of agent `id` (see LocalRows).
LocalRows LocalRowsOf(const Graph& graph, int id);

/// The eigenvalues the healthy design has to stabilise: LF all eigenvalues of L22 (must have
/// positive real parts), LL the N - 1 non-zero eigenvalues of L (exactly one zero eigenvalue
/// required). Sorted by real part; real (zero imaginary part) for undirected graphs.
/// @throws DesignError naming the violated condition (LF: some eigenvalue of L22 has Re <= 0, i.e.
/// no spanning tree rooted at the leader; LL: L has more than one zero eigenvalue).
std::vector<std::complex<double>> ConsensusEigenvalues(const Graph& graph);

/// Same from a Laplacian block directly: leader_follower ? eig(L) : non-zero eig(L).
std::vector<std::complex<double>> ConsensusEigenvalues(const Eigen::MatrixXd& L,
                                                       bool leader_follower);

}  // namespace fdir::supervisor_free
