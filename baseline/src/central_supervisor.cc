// The supervisor's design side: team error model, centralized LQR gains, certificate.
#include "fdir/baseline/central_supervisor.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "fdir/scenario/graph_checks.h"
#include "supervisor_free/design_error.h"
#include "supervisor_free/graph.h"
#include "supervisor_free/riccati.h"
#include "supervisor_free/stuck_compensation.h"

namespace fdir::baseline {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

/// M (x) I_n.
MatrixXd KronIdentity(const MatrixXd& M, int n) {
  MatrixXd out = MatrixXd::Zero(M.rows() * n, M.cols() * n);
  for (Eigen::Index i = 0; i < M.rows(); ++i)
    for (Eigen::Index j = 0; j < M.cols(); ++j)
      if (M(i, j) != 0.0) out.block(i * n, j * n, n, n).diagonal().setConstant(M(i, j));
  return out;
}

/// blkdiag(blocks).
MatrixXd BlockDiagonal(const std::vector<MatrixXd>& blocks) {
  Eigen::Index rows = 0, cols = 0;
  for (const auto& b : blocks) rows += b.rows(), cols += b.cols();
  MatrixXd out = MatrixXd::Zero(rows, cols);
  rows = cols = 0;
  for (const auto& b : blocks) {
    out.block(rows, cols, b.rows(), b.cols()) = b;
    rows += b.rows();
    cols += b.cols();
  }
  return out;
}

MatrixXd Repeat(const MatrixXd& X, int N) { return BlockDiagonal(std::vector<MatrixXd>(static_cast<size_t>(N), X)); }

/// Orthonormal basis of range(L) (N x rank): the disagreement subspace of a leaderless team.
MatrixXd RangeBasis(const MatrixXd& L) {
  const Eigen::JacobiSVD<MatrixXd> svd(L, Eigen::ComputeFullU);
  const VectorXd& s = svd.singularValues();
  const double tol = 1e-9 * std::max(1.0, s.size() ? s(0) : 0.0);
  Eigen::Index rank = 0;
  while (rank < s.size() && s(rank) > tol) ++rank;
  return svd.matrixU().leftCols(rank);
}

}  // namespace

TeamErrorModel TeamErrorModelOf(const scenario::Scenario& s) {
  TeamErrorModel model;
  model.leader = s.LeaderId();
  const scenario::Model& first = s.ModelOf(s.vehicles.front().id);
  model.n = first.n();
  model.m = first.m();
  model.A = first.A;
  for (const auto& v : s.vehicles) {
    const scenario::Model& mv = s.ModelOf(v.id);
    if (mv.n() != model.n || mv.m() != model.m || (mv.A - model.A).norm() > 1e-12 * (1.0 + model.A.norm()))
      throw scenario::ScenarioError("models", "the centralized baseline needs one A (and the same n, m) for every vehicle; vehicle " +
                                                  std::to_string(v.id) + " uses '" + mv.name + "'");
  }
  model.Q = s.design.Q;
  model.R = s.design.R;
  const supervisor_free::Graph graph = scenario::GraphOf(s);
  supervisor_free::ConsensusEigenvalues(graph);  // throws DesignError without the required spanning tree
  if (model.leader) {
    const auto lap = supervisor_free::FollowerLaplacianOf(graph);
    model.ids = lap.ids;
    model.L = lap.L22;
    model.L21 = lap.L21;
    model.basis = MatrixXd::Identity(model.N(), model.N());
    model.B_leader = s.ModelOf(*model.leader).B;
  } else {
    model.ids = supervisor_free::FollowerIds(graph);
    model.L = supervisor_free::LaplacianOf(graph);
    model.basis = RangeBasis(model.L);
  }
  for (int id : model.ids) model.B.push_back(s.ModelOf(id).B);
  return model;
}

VectorXd TeamError(const TeamErrorModel& model, const std::vector<VectorXd>& x_followers, const VectorXd& x_leader) {
  const int n = model.n, N = model.N();
  MatrixXd X(n, N);
  for (int j = 0; j < N; ++j) X.col(j) = x_followers[static_cast<size_t>(j)];
  // Column i of E is e_i = sum_j L_ij x_j + L21_i x_0.
  MatrixXd E = X * model.L.transpose();
  if (model.leader_follower()) E += x_leader * model.L21.transpose();
  return Eigen::Map<const VectorXd>(E.data(), E.size());
}

TeamGains DesignCentralGains(const TeamErrorModel& model, const std::vector<supervisor_free::ChannelSets>& estimated) {
  const int n = model.n, m = model.m, N = model.N();
  if (static_cast<int>(estimated.size()) != N)
    throw supervisor_free::DesignError("DesignCentralGains: " + std::to_string(estimated.size()) + " channel sets for " +
                                       std::to_string(N) + " followers");
  const MatrixXd& U = model.basis;
  const int r = static_cast<int>(U.cols());
  std::vector<MatrixXd> B_est;
  TeamGains gains;
  for (int i = 0; i < N; ++i) {
    const auto& ch = estimated[static_cast<size_t>(i)];
    const MatrixXd& B = model.B[static_cast<size_t>(i)];
    B_est.push_back(supervisor_free::EffectiveInputMatrix(B, ch));
    MatrixXd FF = MatrixXd::Zero(m, m);
    if (model.leader_follower()) {
      // B_i^est FF_i = B_0 in the least-squares sense; minimum norm: zero rows on lost channels.
      FF = ch.healthy() ? MatrixXd::Identity(m, m) : MatrixXd(B_est.back().completeOrthogonalDecomposition().solve(model.B_leader));
    }
    gains.feedforward.push_back(FF);
    gains.bias.push_back(supervisor_free::DesignStuckCompensation(B, ch).ubar);
  }
  const MatrixXd Bcal = KronIdentity(U.transpose() * model.L, n) * BlockDiagonal(B_est);  // rn x mN
  const MatrixXd Rcal = Repeat(model.R, N);
  supervisor_free::CareSolution care;
  try {
    care = supervisor_free::SolveCare(Repeat(model.A, r), Bcal, Repeat(model.Q, r), Rcal);
  } catch (const supervisor_free::DesignError& e) {
    throw supervisor_free::DesignError(std::string("DesignCentralGains: team CARE: ") + e.what());
  }
  gains.P = care.P;
  gains.K = -Rcal.llt().solve(Bcal.transpose() * care.P) * KronIdentity(U.transpose(), n);
  return gains;
}

TeamGains BlockDiagonalGains(const TeamErrorModel& model, const MatrixXd& K) {
  TeamGains gains;
  gains.K = Repeat(K, model.N());
  MatrixXd FF = MatrixXd::Zero(model.m, model.m);
  if (model.leader_follower()) FF.setIdentity();
  gains.feedforward.assign(static_cast<size_t>(model.N()), FF);
  gains.bias.assign(static_cast<size_t>(model.N()), VectorXd::Zero(model.m));
  return gains;
}

MatrixXd TeamClosedLoop(const TeamErrorModel& model, const MatrixXd& K, const std::vector<MatrixXd>& B_actual) {
  const int n = model.n, N = model.N();
  if (static_cast<int>(B_actual.size()) != N || K.rows() != model.m * N || K.cols() != n * N)
    throw supervisor_free::DesignError("TeamClosedLoop: dimension mismatch");
  const MatrixXd M = Repeat(model.A, N) + KronIdentity(model.L, n) * BlockDiagonal(B_actual) * K;
  const MatrixXd Z = KronIdentity(model.basis, n);
  return Z.transpose() * M * Z;
}

supervisor_free::Certificate CertifyTeamGain(const TeamErrorModel& model, const MatrixXd& K,
                                             const std::vector<MatrixXd>& B_actual, double min_decay) {
  const MatrixXd M = TeamClosedLoop(model, K, B_actual);
  supervisor_free::Certificate c;
  c.min_decay = min_decay;
  c.dimension = M.rows();
  c.margin = M.rows() ? M.eigenvalues().real().maxCoeff() : -std::numeric_limits<double>::infinity();
  c.certified = std::isfinite(c.margin) && c.margin < -min_decay;
  return c;
}

double LqrValue(const TeamErrorModel& model, const TeamGains& gains, const VectorXd& e0) {
  if (gains.P.size() == 0) return std::nan("");
  const VectorXd z0 = KronIdentity(model.basis, model.n).transpose() * e0;
  return 0.5 * z0.dot(gains.P * z0);
}

}  // namespace fdir::baseline
