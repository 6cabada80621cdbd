#include "supervisor_free/certification.h"

#include <algorithm>
#include <limits>
#include <string>

#include "linalg.h"
#include "supervisor_free/design_error.h"

namespace fdir::supervisor_free {
namespace {

using Eigen::MatrixXd;

Certificate Make(double margin, double min_decay, Eigen::Index dim) {
  Certificate c;
  c.margin = margin;
  c.min_decay = min_decay;
  c.dimension = dim;
  c.certified = margin < -min_decay;  // NaN margin -> not certified
  return c;
}

}  // namespace

Certificate CertifyIdenticalGain(const Eigen::Ref<const Eigen::MatrixXd>& A,
                                 const Eigen::Ref<const Eigen::MatrixXd>& B,
                                 const Eigen::Ref<const Eigen::MatrixXd>& K,
                                 const std::vector<std::complex<double>>& lambdas,
                                 double min_decay) {
  const char* where = "CertifyIdenticalGain";
  internal::RequireSquare(A, where, "A");
  const Eigen::Index n = A.rows();
  if (B.rows() != n) internal::RequireSize(B, n, B.cols(), where, "B");
  internal::RequireSize(K, B.cols(), n, where, "K");
  if (lambdas.empty()) throw DesignError("CertifyIdenticalGain: no Laplacian eigenvalues given");
  const MatrixXd BK = B * K;
  double margin = -std::numeric_limits<double>::infinity();
  for (const auto& lam : lambdas) {
    if (lam.imag() == 0.0) {
      margin = std::max(margin, internal::MaxRealEig(MatrixXd(A + lam.real() * BK)));
    } else {
      const Eigen::MatrixXcd M = A.cast<std::complex<double>>() + lam * BK.cast<std::complex<double>>();
      margin = std::max(margin, internal::MaxRealEig(M));
    }
  }
  return Make(margin, min_decay, n * static_cast<Eigen::Index>(lambdas.size()));
}

Eigen::MatrixXd TeamClosedLoopMatrix(const Eigen::Ref<const Eigen::MatrixXd>& A,
                                     const Eigen::Ref<const Eigen::MatrixXd>& L_alpha,
                                     const std::vector<AgentLoop>& loops) {
  const char* where = "TeamClosedLoopMatrix";
  internal::RequireSquare(A, where, "A");
  internal::RequireSquare(L_alpha, where, "L_alpha");
  const Eigen::Index n = A.rows(), N = L_alpha.rows();
  if (static_cast<Eigen::Index>(loops.size()) != N)
    throw DesignError("TeamClosedLoopMatrix: " + std::to_string(loops.size()) +
                      " agent loops given for an L_alpha of size " + std::to_string(N));
  std::vector<MatrixXd> BK;
  for (size_t j = 0; j < loops.size(); ++j) {
    const std::string name = "loops[" + std::to_string(j) + "]";
    if (loops[j].B_eff.rows() != n || loops[j].K.cols() != n ||
        loops[j].B_eff.cols() != loops[j].K.rows())
      throw DesignError("TeamClosedLoopMatrix: " + name + " has B_eff " +
                        std::to_string(loops[j].B_eff.rows()) + " x " +
                        std::to_string(loops[j].B_eff.cols()) + " and K " +
                        std::to_string(loops[j].K.rows()) + " x " + std::to_string(loops[j].K.cols()) +
                        ", expected n x m_j and m_j x n with n = " + std::to_string(n));
    BK.push_back(loops[j].B_eff * loops[j].K);
  }
  return internal::Kron(MatrixXd::Identity(N, N), A) +
         internal::Kron(L_alpha, MatrixXd::Identity(n, n)) * internal::BlockDiag(BK);
}

Certificate CertifyTeam(const Eigen::Ref<const Eigen::MatrixXd>& A,
                        const Eigen::Ref<const Eigen::MatrixXd>& L_alpha,
                        const std::vector<AgentLoop>& loops, bool leader_follower,
                        double min_decay) {
  const MatrixXd M = TeamClosedLoopMatrix(A, L_alpha, loops);
  if (leader_follower) return Make(internal::MaxRealEig(M), min_decay, M.rows());
  // Restrict to the invariant subspace range(L (x) I_n): M_r = V' M V, V orthonormal.
  const Eigen::Index n = A.rows();
  const MatrixXd V = internal::Kron(internal::RangeBasis(L_alpha), MatrixXd::Identity(n, n));
  const MatrixXd Mr = V.transpose() * M * V;
  return Make(internal::MaxRealEig(Mr), min_decay, Mr.rows());
}

Eigen::MatrixXd LocalLaplacian(const LocalRows& rows) {
  const Eigen::Index p1 = static_cast<Eigen::Index>(rows.neighbours.size()) + 1;
  if (rows.rows.rows() != p1 || rows.rows.cols() != static_cast<Eigen::Index>(rows.columns.size()))
    throw DesignError("LocalLaplacian: Rows_i is " + std::to_string(rows.rows.rows()) + " x " +
                      std::to_string(rows.rows.cols()) + ", inconsistent with " +
                      std::to_string(rows.neighbours.size()) + " neighbours and " +
                      std::to_string(rows.columns.size()) + " columns");
  std::vector<int> set{rows.self};
  set.insert(set.end(), rows.neighbours.begin(), rows.neighbours.end());
  std::vector<Eigen::Index> col(set.size());
  for (size_t a = 0; a < set.size(); ++a) {
    // In LF column 0 is the leader; it is never in S (the leader is exogenous).
    const size_t first = rows.leader_follower ? 1 : 0;
    auto it = std::find(rows.columns.begin() + static_cast<std::ptrdiff_t>(first), rows.columns.end(),
                        set[a]);
    if (it == rows.columns.end())
      throw DesignError("LocalLaplacian: vehicle " + std::to_string(set[a]) +
                        " has no column in Rows_i");
    col[a] = it - rows.columns.begin();
  }
  MatrixXd Ls(p1, p1);
  for (Eigen::Index a = 0; a < p1; ++a)
    for (Eigen::Index b = 0; b < p1; ++b) Ls(a, b) = rows.rows(a, col[static_cast<size_t>(b)]);
  return Ls;
}

Certificate CertifyLocal(const Eigen::Ref<const Eigen::MatrixXd>& A, const LocalRows& rows,
                         const AgentLoop& self, const std::vector<AgentLoop>& neighbours,
                         double min_decay) {
  if (neighbours.size() != rows.neighbours.size())
    throw DesignError("CertifyLocal: " + std::to_string(neighbours.size()) +
                      " neighbour loops given, Rows_i lists " +
                      std::to_string(rows.neighbours.size()) + " neighbours");
  const MatrixXd Ls = LocalLaplacian(rows);
  std::vector<AgentLoop> loops{self};
  loops.insert(loops.end(), neighbours.begin(), neighbours.end());
  // LL with S = whole team: the local Laplacian is singular (rows sum to zero) -> disagreement space.
  const bool whole_team = !rows.leader_follower && Ls.rows() == static_cast<Eigen::Index>(rows.columns.size());
  return CertifyTeam(A, Ls, loops, !whole_team, min_decay);
}

}  // namespace fdir::supervisor_free
