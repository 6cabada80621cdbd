#include "supervisor_free/reconfiguration_lmi.h"

#include <string>

#include "linalg.h"
#include "supervisor_free/design_error.h"

namespace fdir::supervisor_free {
namespace {

using Eigen::MatrixXd;
using internal::Kron;

void Check(const ReconfigurationLmiData& d, const char* where) {
  internal::RequireSquare(d.A, where, "A");
  const Eigen::Index n = d.A.rows();
  internal::RequireSize(d.Q, n, n, where, "Q");
  if (d.F_half.rows() != n || d.F_half.cols() < 1)
    throw DesignError(std::string(where) + ": F_half must be n x m_a with m_a >= 1");
  if (!(d.degree > 0.0)) throw DesignError(std::string(where) + ": d_i must be > 0");
  if (d.H.size() != d.W.size())
    throw DesignError(std::string(where) + ": H and W have different neighbour counts");
  if (d.rows.rows() != static_cast<Eigen::Index>(d.H.size()) + 1)
    throw DesignError(std::string(where) + ": Rows_i has " + std::to_string(d.rows.rows()) +
                      " rows for " + std::to_string(d.H.size()) + " neighbours (expected p + 1)");
  for (size_t j = 0; j < d.H.size(); ++j) {
    internal::RequireSize(d.H[j], n, n, where, "H[" + std::to_string(j) + "]");
    internal::RequireSize(d.W[j], n, n, where, "W[" + std::to_string(j) + "]");
  }
}

// M_lin(P) - the affine (p+1)n x (p+1)n matrix of the header.
MatrixXd MLin(const ReconfigurationLmiData& d, const MatrixXd& P) {
  const Eigen::Index n = d.A.rows(), p = static_cast<Eigen::Index>(d.H.size());
  MatrixXd M = MatrixXd::Zero((p + 1) * n, (p + 1) * n);
  M.topLeftCorner(n, n) = d.A.transpose() * P + P * d.A + d.Q;
  for (Eigen::Index j = 0; j < p; ++j) {
    const MatrixXd PH = P * d.H[static_cast<size_t>(j)];
    M.block(0, (j + 1) * n, n, n) = PH;
    M.block((j + 1) * n, 0, n, n) = PH.transpose();
    M.block((j + 1) * n, (j + 1) * n, n, n) = d.Q + d.W[static_cast<size_t>(j)];
  }
  return internal::Symmetrize(M);
}

// Symmetric PSD square root of the rank-one l'l: l'l / |l|.
MatrixXd SqrtOuter(const Eigen::RowVectorXd& l) {
  const double nl = l.norm();
  if (nl == 0.0) return MatrixXd::Zero(l.size(), l.size());
  return l.transpose() * l / nl;
}

int AddPGreaterThanEps(SdpProblem& problem, const SymmetricBasis& basis, double epsilon) {
  const int n = basis.n;
  return AddAffineMatrixBlock(problem, basis, 0, [&](const MatrixXd& P) {
    return MatrixXd(P - epsilon * MatrixXd::Identity(n, n));
  });
}

// Phi1(P) and its Schur column in the Kronecker form.
MatrixXd KroneckerA(const ReconfigurationLmiData& d, const MatrixXd& P) {
  const Eigen::Index n = d.A.rows(), ma = d.F_half.cols();
  const Eigen::Index Np = d.rows.cols(), p1 = d.rows.rows();
  const MatrixXd Ml = MLin(d, P);
  MatrixXd Phi = MatrixXd::Zero(Np * n, Np * n);
  for (Eigen::Index a = 0; a < p1; ++a)
    for (Eigen::Index b = 0; b < p1; ++b) {
      const MatrixXd blk = Ml.block(a * n, b * n, n, n);
      if (blk.cwiseAbs().maxCoeff() == 0.0) continue;
      Phi += Kron(d.rows.row(a).transpose() * d.rows.row(b), blk);
    }
  const MatrixXd S = d.degree * Kron(SqrtOuter(d.rows.row(0)), P * d.F_half);
  MatrixXd M(Np * (n + ma), Np * (n + ma));
  M << internal::Symmetrize(Phi), S, S.transpose(), MatrixXd::Identity(Np * ma, Np * ma);
  return M;
}

}  // namespace

MatrixXd RiccatiWeight(const ReconfigurationLmiData& d) {
  Check(d, "RiccatiWeight");
  MatrixXd G = d.degree * d.degree * d.F_half * d.F_half.transpose();
  for (size_t j = 0; j < d.H.size(); ++j) {
    const MatrixXd QW = internal::Symmetrize(d.Q + d.W[j]);
    G += d.H[j] * Eigen::LLT<MatrixXd>(QW).solve(d.H[j].transpose());
  }
  return internal::Symmetrize(G);
}

SdpSolution SolveLocalLmi(const ReconfigurationLmiData& d, double epsilon, const SdpOptions& sdp) {
  Check(d, "SolveLocalLmi");
  const Eigen::Index n = d.A.rows(), ma = d.F_half.cols(), p1 = d.rows.rows();
  // Z = U (x) I_n with U an orthonormal basis of range(Rows_i) (U = I if full row rank).
  const MatrixXd U = internal::RangeBasis(d.rows);
  const MatrixXd Z = (U.cols() == p1) ? MatrixXd::Identity(p1 * n, p1 * n)
                                       : MatrixXd(Kron(U, MatrixXd::Identity(n, n)));
  const SymmetricBasis basis(static_cast<int>(n));
  SdpProblem problem(basis.size());
  AddAffineMatrixBlock(problem, basis, 0, [&](const MatrixXd& P) {
    MatrixXd S = MatrixXd::Zero(p1 * n, ma);
    S.topRows(n) = d.degree * P * d.F_half;
    const MatrixXd ZS = Z.transpose() * S;
    const Eigen::Index r = Z.cols();
    MatrixXd M(r + ma, r + ma);
    M << internal::Symmetrize(Z.transpose() * MLin(d, P) * Z), ZS, ZS.transpose(),
        MatrixXd::Identity(ma, ma);
    return M;
  });
  AddPGreaterThanEps(problem, basis, epsilon);
  problem.SetObjective(basis.TraceObjective());
  return problem.Solve(sdp);
}

SdpSolution SolveKroneckerLmi(const ReconfigurationLmiData& d, double epsilon, const SdpOptions& sdp) {
  Check(d, "SolveKroneckerLmi");
  const SymmetricBasis basis(static_cast<int>(d.A.rows()));
  SdpProblem problem(basis.size());
  AddAffineMatrixBlock(problem, basis, 0, [&](const MatrixXd& P) { return KroneckerA(d, P); });
  AddPGreaterThanEps(problem, basis, epsilon);
  problem.SetObjective(basis.TraceObjective());
  return problem.Solve(sdp);
}

SdpSolution SolveNeighbourProtectionLmi(const ReconfigurationLmiData& d,
                                        const NeighbourProtectionData& pr, bool include_a,
                                        double epsilon, const SdpOptions& sdp) {
  Check(d, "SolveNeighbourProtectionLmi");
  const Eigen::Index n = d.A.rows(), Np = d.rows.cols(), p1 = d.rows.rows();
  internal::RequireSize(pr.P_healthy, n, n, "SolveNeighbourProtectionLmi", "P_healthy");
  internal::RequireSize(pr.F, n, n, "SolveNeighbourProtectionLmi", "F");
  internal::RequireSize(pr.E_tilde, n, n, "SolveNeighbourProtectionLmi", "E_tilde");
  if (pr.E_half.rows() != n) throw DesignError("SolveNeighbourProtectionLmi: E_half must have n rows");
  if (p1 < 2) throw DesignError("SolveNeighbourProtectionLmi: agent i has no neighbour");
  const SymmetricBasis basis(static_cast<int>(n));
  SdpProblem problem(basis.size());
  if (include_a)
    AddAffineMatrixBlock(problem, basis, 0, [&](const MatrixXd& P) { return KroneckerA(d, P); });
  const MatrixXd& Ph = pr.P_healthy;
  const double di = d.degree;
  const Eigen::RowVectorXd li = d.rows.row(0);
  const Eigen::Index me = pr.E_half.cols();
  for (Eigen::Index l = 1; l < p1; ++l) {
    const Eigen::RowVectorXd ll = d.rows.row(l);
    const MatrixXd Lil = li.transpose() * ll, Lli = ll.transpose() * li, Lll = ll.transpose() * ll;
    const MatrixXd SqLii = SqrtOuter(li);
    AddAffineMatrixBlock(problem, basis, 0, [&, Lil, Lli, Lll, SqLii](const MatrixXd& P) {
      const MatrixXd PhFPh = Ph * pr.F * Ph;
      const MatrixXd Phi2 = di * (Kron(Lil, P * pr.E_tilde * Ph) + Kron(Lli, Ph * pr.E_tilde * P)) +
                            Kron(Lll, di * Ph * pr.E_half * pr.E_half.transpose() * Ph) -
                            Kron(Lil + Lli, PhFPh);
      const MatrixXd X = Kron(SqLii, P * pr.E_half);
      MatrixXd M(Np * (n + me), Np * (n + me));
      M << internal::Symmetrize(Phi2), X, X.transpose(),
          -(1.0 / di) * MatrixXd::Identity(Np * me, Np * me);
      return MatrixXd(-M);  // "<= 0" as a ">= 0" block
    });
  }
  AddPGreaterThanEps(problem, basis, epsilon);
  problem.SetObjective(basis.TraceObjective());
  return problem.Solve(sdp);
}

}  // namespace fdir::supervisor_free
