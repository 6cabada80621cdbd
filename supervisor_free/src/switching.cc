#include "supervisor_free/switching.h"

#include <algorithm>
#include <set>
#include <sstream>

#include "linalg.h"
#include "supervisor_free/design_error.h"

namespace fdir::supervisor_free {

using Eigen::MatrixXd;
using Eigen::VectorXd;

SwitchingTopology BuildSwitchingTopology(const std::vector<Graph>& graphs,
                                         const std::vector<std::string>& names) {
  const char* where = "BuildSwitchingTopology";
  if (graphs.empty()) throw DesignError(std::string(where) + ": no graph given");
  if (!names.empty() && names.size() != graphs.size())
    throw DesignError(std::string(where) + ": " + std::to_string(names.size()) + " names for " +
                      std::to_string(graphs.size()) + " graphs");
  SwitchingTopology t;
  for (size_t k = 0; k < graphs.size(); ++k)
    t.names.push_back(names.empty() ? std::string("G").append(std::to_string(k + 1)) : names[k]);  // (GCC 12 -Wrestrict false positive on "G" + string&&)
  std::set<int> ids;
  for (size_t k = 0; k < graphs.size(); ++k) {
    if (!graphs[k].leader)
      throw DesignError(std::string(where) + ": graph " + t.names[k] + " has no leader");
    if (*graphs[k].leader != *graphs.front().leader)
      throw DesignError(std::string(where) + ": graph " + t.names[k] + " has leader " +
                        std::to_string(*graphs[k].leader) + ", graph " + t.names[0] + " has " +
                        std::to_string(*graphs.front().leader));
    for (int id : FollowerIds(graphs[k])) ids.insert(id);
  }
  t.leader = *graphs.front().leader;
  t.follower_ids.assign(ids.begin(), ids.end());
  const Eigen::Index N = static_cast<Eigen::Index>(ids.size());
  for (size_t k = 0; k < graphs.size(); ++k) {
    Graph g = graphs[k];
    g.vehicles = t.follower_ids;  // same follower set (and order) in every graph
    const FollowerLaplacian fl = FollowerLaplacianOf(g);
    // Reachability from the leader: pinned followers, then i reached if it receives from a reached j.
    std::vector<bool> reached(static_cast<size_t>(N));
    for (Eigen::Index i = 0; i < N; ++i) reached[static_cast<size_t>(i)] = fl.L21(i) < 0.0;
    for (bool grew = true; grew;) {
      grew = false;
      for (Eigen::Index i = 0; i < N; ++i) {
        if (reached[static_cast<size_t>(i)]) continue;
        for (Eigen::Index j = 0; j < N; ++j)
          if (j != i && fl.L22(i, j) < 0.0 && reached[static_cast<size_t>(j)]) {
            reached[static_cast<size_t>(i)] = grew = true;
            break;
          }
      }
    }
    std::ostringstream unreachable;
    for (Eigen::Index i = 0; i < N; ++i)
      if (!reached[static_cast<size_t>(i)])
        unreachable << (unreachable.tellp() > 0 ? ", " : "") << t.follower_ids[static_cast<size_t>(i)];
    if (unreachable.tellp() > 0)
      throw DesignError(std::string(where) + ": graph " + t.names[k] +
                        " has no directed spanning tree rooted at the leader " +
                        std::to_string(t.leader) + ": vehicles " + unreachable.str() +
                        " are unreachable from it (Assumption 5.1)");
    t.L21.push_back(fl.L21);
    t.L22.push_back(fl.L22);
    const Eigen::SelfAdjointEigenSolver<MatrixXd> es(fl.L22.transpose() * fl.L22, Eigen::EigenvaluesOnly);
    t.lambda_M = std::max(t.lambda_M, es.eigenvalues().maxCoeff());
  }
  t.lambda_bar = std::max(1.0, t.lambda_M);
  return t;
}

int IntegralRank(const Eigen::Ref<const MatrixXd>& A, const Eigen::Ref<const MatrixXd>& B,
                 const Eigen::Ref<const MatrixXd>& F) {
  const Eigen::Index n = A.rows(), m = B.cols(), p = F.rows();
  MatrixXd M = MatrixXd::Zero(n + p, n + m);
  M.topLeftCorner(n, n) = A;
  M.topRightCorner(n, m) = B;
  M.bottomLeftCorner(p, n) = F;
  return static_cast<int>(internal::RangeBasis(M).cols());
}

AugmentedModel BuildAugmentedModel(const Eigen::Ref<const MatrixXd>& A, const Eigen::Ref<const MatrixXd>& B,
                                   const Eigen::Ref<const MatrixXd>& F) {
  const char* where = "BuildAugmentedModel";
  internal::RequireSquare(A, where, "A");
  const Eigen::Index n = A.rows();
  if (B.rows() != n || B.cols() < 1) internal::RequireSize(B, n, std::max<Eigen::Index>(1, B.cols()), where, "B");
  if (F.cols() != n || F.rows() < 1) internal::RequireSize(F, std::max<Eigen::Index>(1, F.rows()), n, where, "F");
  for (const auto* X : {&A, &B, &F}) internal::RequireFinite(*X, where, "model matrix");
  AugmentedModel out;
  out.n = static_cast<int>(n);
  out.m = static_cast<int>(B.cols());
  out.p = static_cast<int>(F.rows());
  out.A = A;
  out.B = B;
  out.F = F;
  const int rank = IntegralRank(A, B, F);
  if (rank < out.na()) {
    std::ostringstream os;
    os << where << ": rank [[A, B], [F, 0]] = " << rank << " < n + p = " << out.na()
       << ": (A^a, B^a) is not stabilisable, the integral states of F cannot be regulated";
    if (out.p > out.m)
      os << " (p = " << out.p << " > m = " << out.m
         << ": the thesis' full-rank n x n F is impossible, rank <= n + m; use F in R^{p x n} with "
            "p <= m and full row rank, e.g. F = [0 0 1 0], ch5.md §1.3/§6.1)";
    throw DesignError(os.str());
  }
  out.Aa = MatrixXd::Zero(out.na(), out.na());
  out.Aa.topLeftCorner(n, n) = A;
  out.Aa.bottomLeftCorner(out.p, n) = F;
  out.Ba = MatrixXd::Zero(out.na(), out.m);
  out.Ba.topRows(n) = B;
  return out;
}

MatrixXd AugmentedWeight(const Eigen::Ref<const MatrixXd>& Q, const Eigen::Ref<const MatrixXd>& Q2, double eps) {
  internal::RequireSpd(Q, "AugmentedWeight", "Q");
  internal::RequireSpd(Q2, "AugmentedWeight", "Q2");
  if (!(eps > 0.0)) throw DesignError("AugmentedWeight: eps must be > 0");
  return internal::BlockDiag({MatrixXd(Q), MatrixXd(eps * Q2)});
}

MatrixXd StackedGain(const std::vector<MatrixXd>& K2) {
  if (K2.empty()) throw DesignError("StackedGain: no follower gain");
  for (const MatrixXd& K : K2)
    internal::RequireSize(K, K2.front().rows(), K2.front().cols(), "StackedGain", "K_2i");
  return internal::BlockDiag(K2);
}

MatrixXd VirtualClosedLoop(const AugmentedModel& model, const Eigen::Ref<const MatrixXd>& L22,
                           const std::vector<MatrixXd>& K2) {
  internal::RequireSquare(L22, "VirtualClosedLoop", "L22");
  const Eigen::Index N = L22.rows();
  if (static_cast<Eigen::Index>(K2.size()) != N)
    throw DesignError("VirtualClosedLoop: " + std::to_string(K2.size()) + " gains for " + std::to_string(N) +
                      " followers");
  for (const MatrixXd& K : K2) internal::RequireSize(K, model.m, model.na(), "VirtualClosedLoop", "K_2i");
  return internal::Kron(MatrixXd::Identity(N, N), model.Aa) +
         internal::Kron(MatrixXd(L22), model.Ba) * StackedGain(K2);
}

std::vector<double> VirtualClosedLoopMaxReal(const AugmentedModel& model, const SwitchingTopology& topology,
                                             const std::vector<MatrixXd>& K2) {
  std::vector<double> out;
  for (const MatrixXd& L22 : topology.L22) out.push_back(internal::MaxRealEig(VirtualClosedLoop(model, L22, K2)));
  return out;
}

VectorXd InitialVirtualError(const SwitchingTopology& topology, int graph_index, int p,
                             const Eigen::Ref<const VectorXd>& xbar, const Eigen::Ref<const VectorXd>& x0) {
  if (graph_index < 0 || graph_index >= topology.num_graphs())
    throw DesignError("InitialVirtualError: graph index " + std::to_string(graph_index) + " out of range");
  const Eigen::Index N = topology.num_followers(), n = x0.size();
  if (xbar.size() != N * n || p < 0)
    throw DesignError("InitialVirtualError: xbar must have N n = " + std::to_string(N * n) + " entries");
  const MatrixXd In = MatrixXd::Identity(n, n);
  const VectorXd e = internal::Kron(topology.L22[static_cast<size_t>(graph_index)], In) * xbar +
                     internal::Kron(MatrixXd(topology.L21[static_cast<size_t>(graph_index)]), In) * x0;
  VectorXd out = VectorXd::Zero(N * (n + p));
  for (Eigen::Index i = 0; i < N; ++i) out.segment(i * (n + p), n) = e.segment(i * n, n);
  return out;
}

}  // namespace fdir::supervisor_free
