// Chapter 5 (docs/design/ch5.md): the set of switching graphs of a scenario and the integral-augmented agent.
//
// Switching topology (docs/design/ch5.md §1.2). Graphs G^1..G^q over the same leader and followers; an edge
// {from, to} means `to` receives from `from` (directed in-edges, graph.h). Per graph k
//   L^k = [[0, 0], [L21^k, L22^k]],  L21^k = -col{g_i0^k} (N),  L22^k = diag(d^k) - [g_ij^k] (N x N)
// in follower order (ascending ids, the union over all graphs). Every graph must have a directed
// spanning tree rooted at the leader (Assumption 5.1), otherwise DesignError names the graph and
// the unreachable vehicles. The constant of the local cost split (5.21) is
//   lambda_M = max_k lambda_max(L22^k' L22^k),   lambda_bar = max(1, lambda_M).
//
// Augmented agent (docs/design/ch5.md §1.3, F in R^{p x n} of full row rank -- [I]):
//   A^a = [[A, 0_{n x p}], [F, 0_{p x p}]]  (n_a x n_a, n_a = n + p),   B^a = [B; 0_{p x m}]  (n_a x m)
// (A^a, B^a) is stabilisable only if rank [[A, B], [F, 0]] = n + p; with F full rank n x n and m < n
// this is impossible (the n integral columns of A^a are zero, rank <= n + m < 2n, docs/design/ch5.md §6.1), and
// BuildAugmentedModel rejects it.
//
// Virtual team loop (5.17), K_2 = blkdiag(K_2i) (N m x N n_a):
//   ebar^a' = (I_N (x) A^a + (L22^k (x) B^a) K_2) ebar^a + (L21^k (x) B^a) u_0.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Dense>

#include "supervisor_free/graph.h"

namespace fdir::supervisor_free {

struct SwitchingTopology {
  std::vector<std::string> names;     ///< q graph names (G1.. by default)
  int leader = 0;
  std::vector<int> follower_ids;      ///< N, ascending; row i of every L22^k is follower_ids[i]
  std::vector<Eigen::VectorXd> L21;   ///< q vectors, N
  std::vector<Eigen::MatrixXd> L22;   ///< q matrices, N x N (non-symmetric for directed graphs)
  double lambda_M = 0.0;              ///< max_k lambda_max(L22^k' L22^k)
  double lambda_bar = 1.0;            ///< max(1, lambda_M)
  int num_graphs() const { return static_cast<int>(L22.size()); }
  int num_followers() const { return static_cast<int>(follower_ids.size()); }
};

/// @param graphs q >= 1 graphs, all with the same leader; @param names q names or empty (G1..Gq).
/// @throws DesignError if a graph has no leader, leaders differ, a name count mismatches, or a graph
/// has no directed spanning tree rooted at the leader (message: graph name and unreachable ids).
SwitchingTopology BuildSwitchingTopology(const std::vector<Graph>& graphs,
                                         const std::vector<std::string>& names = {});

struct AugmentedModel {
  Eigen::MatrixXd A, B, F;  ///< n x n, n x m, p x n
  Eigen::MatrixXd Aa, Ba;   ///< n_a x n_a, n_a x m
  int n = 0, m = 0, p = 0;
  int na() const { return n + p; }
};

/// rank [[A, B], [F, 0]] (SVD, relative tolerance 1e-10). B may be any n x m_r column subset.
int IntegralRank(const Eigen::Ref<const Eigen::MatrixXd>& A, const Eigen::Ref<const Eigen::MatrixXd>& B,
                 const Eigen::Ref<const Eigen::MatrixXd>& F);

/// @param A n x n, @param B n x m, @param F p x n, 1 <= p.
/// @throws DesignError on dimension mismatch or rank [[A, B], [F, 0]] < n + p (the message explains
/// why F cannot be full rank n x n).
AugmentedModel BuildAugmentedModel(const Eigen::Ref<const Eigen::MatrixXd>& A,
                                   const Eigen::Ref<const Eigen::MatrixXd>& B,
                                   const Eigen::Ref<const Eigen::MatrixXd>& F);

/// diag(Q, eps Q2), n_a x n_a. @throws DesignError unless Q (n x n) and Q2 (p x p) are SPD, eps > 0.
Eigen::MatrixXd AugmentedWeight(const Eigen::Ref<const Eigen::MatrixXd>& Q,
                                const Eigen::Ref<const Eigen::MatrixXd>& Q2, double eps);

/// blkdiag(K_2i), N m x N n_a. @throws DesignError if the K_2i are not all m x n_a of one size.
Eigen::MatrixXd StackedGain(const std::vector<Eigen::MatrixXd>& K2);

/// I_N (x) A^a + (L22 (x) B^a) blkdiag(K_2i), N n_a x N n_a.
Eigen::MatrixXd VirtualClosedLoop(const AugmentedModel& model, const Eigen::Ref<const Eigen::MatrixXd>& L22,
                                  const std::vector<Eigen::MatrixXd>& K2);

/// max Re eig(VirtualClosedLoop) for every graph (q values).
std::vector<double> VirtualClosedLoopMaxReal(const AugmentedModel& model, const SwitchingTopology& topology,
                                             const std::vector<Eigen::MatrixXd>& K2);

/// ebar^a(t0) = col{[ebar_i; 0_p]}, ebar = (L22^k (x) I_n) xbar + (L21^k (x) I_n) x0: the virtual
/// consensus error of graph `graph_index` (0-based) with zero integral states. @param xbar N n
/// (follower order), @param x0 n (leader). Returns N n_a.
Eigen::VectorXd InitialVirtualError(const SwitchingTopology& topology, int graph_index, int p,
                                    const Eigen::Ref<const Eigen::VectorXd>& xbar,
                                    const Eigen::Ref<const Eigen::VectorXd>& x0);

}  // namespace fdir::supervisor_free
