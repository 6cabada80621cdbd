#include "supervisor_free/graph.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <string>

#include "linalg.h"
#include "supervisor_free/design_error.h"

namespace fdir::supervisor_free {
namespace {

// Validated view of a Graph: ids in Laplacian order and the set of directed (from, to) pairs.
struct Topology {
  std::vector<int> ids;                // followers / agents, ascending
  std::set<std::pair<int, int>> arcs;  // (from, to), both ways if undirected, no duplicates
  std::optional<int> leader;

  int IndexOf(int id, const char* where) const {
    auto it = std::lower_bound(ids.begin(), ids.end(), id);
    if (it == ids.end() || *it != id)
      throw DesignError(std::string(where) + ": vehicle " + std::to_string(id) +
                        " is not a follower/agent of the graph");
    return static_cast<int>(it - ids.begin());
  }
  bool Has(int id) const { return std::binary_search(ids.begin(), ids.end(), id); }
};

Topology Build(const Graph& g) {
  Topology t;
  t.leader = g.leader;
  if (g.leader && *g.leader < 0) throw DesignError("Graph: leader id is negative");
  std::set<int> ids;
  for (int v : g.vehicles) {
    if (v < 0) throw DesignError("Graph: vehicle id " + std::to_string(v) + " is negative");
    if (g.leader && v == *g.leader)
      throw DesignError("Graph: the leader id " + std::to_string(v) + " is listed among vehicles");
    ids.insert(v);
  }
  for (const Edge& e : g.edges) {
    if (e.from < 0 || e.to < 0)
      throw DesignError("Graph: edge " + std::to_string(e.from) + "->" + std::to_string(e.to) +
                        " has a negative id");
    if (e.from == e.to)
      throw DesignError("Graph: self-loop on vehicle " + std::to_string(e.from));
    for (int v : {e.from, e.to})
      if (!(g.leader && v == *g.leader)) ids.insert(v);
    t.arcs.insert({e.from, e.to});
    if (g.undirected) t.arcs.insert({e.to, e.from});
  }
  t.ids.assign(ids.begin(), ids.end());
  return t;
}

bool IsLeader(const Topology& t, int v) { return t.leader && *t.leader == v; }

// Vertices reachable from root along arcs (root included).
std::set<int> Reachable(const Topology& t, int root) {
  std::set<int> seen{root};
  std::vector<int> stack{root};
  while (!stack.empty()) {
    const int v = stack.back();
    stack.pop_back();
    for (auto it = t.arcs.begin(); it != t.arcs.end(); ++it)
      if (it->first == v && seen.insert(it->second).second) stack.push_back(it->second);
  }
  return seen;
}

Eigen::MatrixXd Adjacency(const Topology& t) {
  const int N = static_cast<int>(t.ids.size());
  Eigen::MatrixXd G = Eigen::MatrixXd::Zero(N, N);
  for (const auto& [from, to] : t.arcs)
    if (!IsLeader(t, from) && !IsLeader(t, to))
      G(t.IndexOf(to, "AdjacencyMatrix"), t.IndexOf(from, "AdjacencyMatrix")) = 1.0;
  return G;
}

Eigen::VectorXd Pinning(const Topology& t) {
  Eigen::VectorXd g = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(t.ids.size()));
  // Arcs into the leader are meaningless for the follower rows and are ignored.
  for (const auto& [from, to] : t.arcs)
    if (IsLeader(t, from) && !IsLeader(t, to)) g(t.IndexOf(to, "PinningVector")) = 1.0;
  return g;
}

Eigen::MatrixXd InLaplacian(const Topology& t) {
  const Eigen::MatrixXd G = Adjacency(t);
  Eigen::VectorXd d = G.rowwise().sum();
  if (t.leader) d += Pinning(t);
  Eigen::MatrixXd L = -G;
  L.diagonal() += d;
  return L;
}

}  // namespace

std::vector<int> FollowerIds(const Graph& graph) { return Build(graph).ids; }

int FollowerIndex(const Graph& graph, int id) { return Build(graph).IndexOf(id, "FollowerIndex"); }

Eigen::MatrixXd AdjacencyMatrix(const Graph& graph) { return Adjacency(Build(graph)); }

Eigen::VectorXd PinningVector(const Graph& graph) { return Pinning(Build(graph)); }

FollowerLaplacian FollowerLaplacianOf(const Graph& graph) {
  if (!graph.leader)
    throw DesignError("FollowerLaplacianOf: the graph has no leader (use LaplacianOf for LL)");
  const Topology t = Build(graph);
  if (t.ids.empty()) throw DesignError("FollowerLaplacianOf: the graph has no followers");
  FollowerLaplacian out;
  out.ids = t.ids;
  out.L21 = -Pinning(t);
  out.L22 = InLaplacian(t);
  return out;
}

Eigen::MatrixXd LaplacianOf(const Graph& graph) {
  if (graph.leader)
    throw DesignError("LaplacianOf: the graph has a leader (use FollowerLaplacianOf, or "
                      "WithoutLeader for the leaderless version)");
  const Topology t = Build(graph);
  if (t.ids.empty()) throw DesignError("LaplacianOf: the graph has no agents");
  return InLaplacian(t);
}

Graph WithoutLeader(const Graph& graph) {
  Graph out;
  out.undirected = graph.undirected;
  out.vehicles = FollowerIds(graph);  // keeps followers that were only pinned
  for (const Edge& e : graph.edges)
    if (!(graph.leader && (e.from == *graph.leader || e.to == *graph.leader)))
      out.edges.push_back(e);
  return out;
}

Graph WithoutVehicles(const Graph& graph, const std::vector<int>& gone) {
  auto is_gone = [&](int id) { return std::find(gone.begin(), gone.end(), id) != gone.end(); };
  Graph out;
  out.undirected = graph.undirected;
  out.leader = graph.leader;
  for (int id : FollowerIds(graph))  // followers that were only pinned stay, as in WithoutLeader
    if (!is_gone(id)) out.vehicles.push_back(id);
  for (const Edge& e : graph.edges)
    if (!is_gone(e.from) && !is_gone(e.to)) out.edges.push_back(e);
  return out;
}

bool HasSpanningTreeRootedAt(const Graph& graph, int root) {
  const Topology t = Build(graph);
  if (!IsLeader(t, root) && !t.Has(root))
    throw DesignError("HasSpanningTreeRootedAt: root " + std::to_string(root) +
                      " is not in the graph");
  const std::set<int> seen = Reachable(t, root);
  return std::all_of(t.ids.begin(), t.ids.end(), [&](int v) { return seen.count(v) > 0; });
}

bool HasSpanningTree(const Graph& graph) {
  const Topology t = Build(graph);
  for (int r : t.ids) {
    const std::set<int> seen = Reachable(t, r);
    if (std::all_of(t.ids.begin(), t.ids.end(), [&](int v) { return seen.count(v) > 0; }))
      return true;
  }
  return false;
}

bool IsConnected(const Graph& graph) {
  Graph undirected = graph.leader ? WithoutLeader(graph) : graph;
  undirected.undirected = true;
  const Topology t = Build(undirected);
  if (t.ids.empty()) return false;
  return Reachable(t, t.ids.front()).size() == t.ids.size();
}

std::vector<int> InNeighbours(const Graph& graph, int id) {
  const Topology t = Build(graph);
  t.IndexOf(id, "InNeighbours");
  std::vector<int> out;
  for (const auto& [from, to] : t.arcs)
    if (to == id && !IsLeader(t, from)) out.push_back(from);
  std::sort(out.begin(), out.end());
  return out;
}

LocalRows LocalRowsOf(const Graph& graph, int id) {
  const Topology t = Build(graph);
  const int i = t.IndexOf(id, "LocalRowsOf");
  LocalRows out;
  out.self = id;
  out.neighbours = InNeighbours(graph, id);
  out.leader_follower = t.leader.has_value();
  // LF rows are rows of [L21 L22] (leader column first); LL rows are rows of L.
  Eigen::MatrixXd full;
  if (t.leader) {
    const Eigen::MatrixXd L22 = InLaplacian(t);
    full.resize(L22.rows(), L22.cols() + 1);
    full << -Pinning(t), L22;
    out.columns.push_back(*t.leader);
  } else {
    full = InLaplacian(t);
  }
  out.columns.insert(out.columns.end(), t.ids.begin(), t.ids.end());
  out.rows.resize(static_cast<Eigen::Index>(out.neighbours.size()) + 1, full.cols());
  out.rows.row(0) = full.row(i);
  for (size_t k = 0; k < out.neighbours.size(); ++k)
    out.rows.row(static_cast<Eigen::Index>(k) + 1) =
        full.row(t.IndexOf(out.neighbours[k], "LocalRowsOf"));
  out.degree = full(i, t.leader ? i + 1 : i);
  out.pinning = t.leader ? -full(i, 0) : 0.0;
  return out;
}

std::vector<std::complex<double>> ConsensusEigenvalues(const Eigen::MatrixXd& L,
                                                       bool leader_follower) {
  internal::RequireSquare(L, "ConsensusEigenvalues", "L");
  std::vector<std::complex<double>> lam;
  if (internal::AsymmetryOf(L) == 0.0) {
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(L, Eigen::EigenvaluesOnly);
    for (Eigen::Index k = 0; k < L.rows(); ++k) lam.emplace_back(es.eigenvalues()(k), 0.0);
  } else {
    Eigen::EigenSolver<Eigen::MatrixXd> es(L, false);
    for (Eigen::Index k = 0; k < L.rows(); ++k) lam.push_back(es.eigenvalues()(k));
  }
  std::sort(lam.begin(), lam.end(), [](auto a, auto b) {
    return a.real() != b.real() ? a.real() < b.real() : a.imag() < b.imag();
  });
  const double tol = 1e-9 * std::max(1.0, L.cwiseAbs().maxCoeff()) * static_cast<double>(L.rows());
  if (leader_follower) {
    if (lam.front().real() <= tol)
      throw DesignError("ConsensusEigenvalues: L22 has an eigenvalue with real part " +
                        std::to_string(lam.front().real()) +
                        " <= 0: the followers have no spanning tree rooted at the leader");
    return lam;
  }
  std::vector<std::complex<double>> nonzero;
  int zeros = 0;
  for (auto l : lam) {
    if (std::abs(l) <= tol)
      ++zeros;
    else
      nonzero.push_back(l);
  }
  if (zeros != 1)
    throw DesignError("ConsensusEigenvalues: L has " + std::to_string(zeros) +
                      " zero eigenvalues, expected exactly one (the graph has no spanning tree)");
  return nonzero;
}

std::vector<std::complex<double>> ConsensusEigenvalues(const Graph& graph) {
  if (graph.leader) return ConsensusEigenvalues(FollowerLaplacianOf(graph).L22, true);
  return ConsensusEigenvalues(LaplacianOf(graph), false);
}

}  // namespace fdir::supervisor_free
