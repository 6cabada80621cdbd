#include "supervisor_free/reconfiguration.h"

#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>

#include "linalg.h"
#include "supervisor_free/design_error.h"
#include "supervisor_free/reconfiguration_lmi.h"

namespace fdir::supervisor_free {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

double MsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

void CheckContext(const AgentDesignContext& c) {
  const char* where = "AgentDesignContext";
  internal::RequireSquare(c.A, where, "A");
  const Eigen::Index n = c.A.rows();
  if (c.B.rows() != n || c.B.cols() < 1)
    throw DesignError("AgentDesignContext: B must be n x m with n = " + std::to_string(n));
  const Eigen::Index m = c.B.cols();
  internal::RequireFinite(c.A, where, "A");
  internal::RequireFinite(c.B, where, "B");
  internal::RequireSize(c.Q, n, n, where, "Q");
  internal::RequireSpd(c.Q, where, "Q");
  internal::RequireSize(c.R, m, m, where, "R");
  internal::RequireSpd(c.R, where, "R");
  if ((c.R - MatrixXd(c.R.diagonal().asDiagonal())).cwiseAbs().maxCoeff() != 0.0)
    throw DesignError("AgentDesignContext: R must be diagonal (the fault formulas are channel-wise)");
  internal::RequireSize(c.P_healthy, n, n, where, "P_healthy");
  internal::RequireSize(c.P_current, n, n, where, "P_current");
  internal::RequireSize(c.K_current, m, n, where, "K_current");
  internal::RequireSize(c.FF_current, m, m, where, "FF_current");
  if (c.ubar_current.size() != m) throw DesignError("AgentDesignContext: ubar_current must have m entries");
  const Eigen::Index p = static_cast<Eigen::Index>(c.rows.neighbours.size());
  if (c.rows.rows.rows() != p + 1 || c.rows.rows.cols() != static_cast<Eigen::Index>(c.rows.columns.size()))
    throw DesignError("AgentDesignContext: Rows_i is inconsistent with its neighbour/column lists");
  if (!(c.rows.degree > 0.0))
    throw DesignError("AgentDesignContext: d_i = " + std::to_string(c.rows.degree) +
                      " <= 0 (agent receives from nobody)");
  if (c.neighbours.size() != c.rows.neighbours.size())
    throw DesignError("AgentDesignContext: " + std::to_string(c.neighbours.size()) +
                      " neighbour states for " + std::to_string(p) + " neighbours in Rows_i");
  for (size_t j = 0; j < c.neighbours.size(); ++j) {
    const NeighbourState& s = c.neighbours[j];
    if (s.id != c.rows.neighbours[j])
      throw DesignError("AgentDesignContext: neighbour state " + std::to_string(j) + " has id " +
                        std::to_string(s.id) + ", Rows_i lists " + std::to_string(c.rows.neighbours[j]));
    if (s.loop.B_eff.rows() != n || s.loop.K.cols() != n || s.loop.B_eff.cols() != s.loop.K.rows())
      throw DesignError("AgentDesignContext: neighbour " + std::to_string(s.id) +
                        " has an inconsistent loop (B_eff n x m_j, K m_j x n required)");
  }
}

MatrixXd Columns(const MatrixXd& X, const std::vector<int>& cols) {
  MatrixXd out(X.rows(), static_cast<Eigen::Index>(cols.size()));
  for (size_t j = 0; j < cols.size(); ++j) out.col(static_cast<Eigen::Index>(j)) = X.col(cols[j]);
  return out;
}

}  // namespace

const char* ToString(ReconfigurationMode mode) {
  return mode == ReconfigurationMode::kThesis ? "thesis" : "local";
}

const char* ToString(DesignStatus status) {
  return status == DesignStatus::kCertified ? "certified" : "uncertified";
}

AgentDesignContext MakeHealthyContext(const Eigen::Ref<const Eigen::MatrixXd>& A,
                                      const Eigen::Ref<const Eigen::MatrixXd>& B,
                                      const Eigen::Ref<const Eigen::MatrixXd>& Q,
                                      const Eigen::Ref<const Eigen::MatrixXd>& R, const Graph& graph,
                                      int id, const HealthyDesign& healthy) {
  AgentDesignContext c;
  c.A = A;
  c.B = B;
  c.Q = Q;
  c.R = R;
  c.rows = LocalRowsOf(graph, id);
  c.P_healthy = healthy.P;
  for (int j : c.rows.neighbours) c.neighbours.push_back(NeighbourState{j, AgentLoop{c.B, healthy.K}, {}});
  const Eigen::Index m = B.cols();
  c.P_current = healthy.P;
  c.K_current = healthy.K;
  c.FF_current = c.rows.leader_follower ? MatrixXd(MatrixXd::Identity(m, m)) : MatrixXd(MatrixXd::Zero(m, m));
  c.ubar_current = VectorXd::Zero(m);
  CheckContext(c);
  return c;
}

ReconfigurationDesign DesignReconfiguration(const AgentDesignContext& ctx,
                                            const std::vector<ActuatorFault>& faults,
                                            ReconfigurationMode mode,
                                            const ReconfigurationOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  CheckContext(ctx);
  const std::string where = std::string("DesignReconfiguration (mode ") + ToString(mode) + ")";
  const Eigen::Index n = ctx.A.rows(), m = ctx.B.cols();
  ReconfigurationDesign out;
  out.mode = mode;
  out.channels = AnalyseFaults(static_cast<int>(m), faults);
  const ChannelSets& ch = out.channels;
  const std::vector<int>& S = ch.usable;
  const Eigen::Index s = static_cast<Eigen::Index>(S.size());
  const double di = ctx.rows.degree;

  // Channel-wise data on S.
  const MatrixXd BS = Columns(ctx.B, S);
  VectorXd gS(s), fxS(s), rS(s);
  for (Eigen::Index k = 0; k < s; ++k) {
    const int c = S[static_cast<size_t>(k)];
    gS(k) = ch.gamma_hat(c);
    fxS(k) = ch.loe(c) * ch.xi_bound(c);
    rS(k) = ctx.R(c, c);
  }
  out.F_half = BS * ((gS - 2.0 * fxS).cwiseProduct(gS).cwiseQuotient(rS)).cwiseSqrt().asDiagonal();

  ReconfigurationLmiData lmi;
  lmi.A = ctx.A;
  lmi.Q = internal::Symmetrize(ctx.Q);
  lmi.degree = di;
  lmi.F_half = out.F_half;
  if (mode == ReconfigurationMode::kThesis) {
    lmi.rows = ctx.rows.rows;
    for (const NeighbourState& nb : ctx.neighbours) {
      lmi.H.push_back(-nb.loop.B_eff * nb.loop.K);
      lmi.W.push_back(internal::Symmetrize(nb.loop.K.transpose() * ctx.R * nb.loop.K));
    }
  } else {
    lmi.rows = ctx.rows.rows.topRows(1);
  }

  const bool full_rank = internal::RangeBasis(lmi.rows).cols() == lmi.rows.rows();
  bool use_sdp = options.solver == LmiSolver::kSdp || (options.solver == LmiSolver::kAuto && !full_rank);
  if (options.solver == LmiSolver::kAre && !full_rank)
    throw DesignError(where + ": Rows_i is rank deficient ({i} u N_i is the whole leaderless team), "
                      "LMI (a) is not an ARE here; use the SDP solver");
  if (use_sdp) {
    out.used_sdp = true;
    out.sdp = SolveLocalLmi(lmi, options.epsilon, options.sdp);
    if (!out.sdp.ok())
      throw DesignError(where + ": LMI (a) not solved: " + out.sdp.message);
    out.P = SymmetricBasis(static_cast<int>(n)).Assemble(out.sdp.y);
  } else {
    out.G = RiccatiWeight(lmi);
    try {
      out.care = SolveCareWithG(ctx.A, out.G, lmi.Q);
    } catch (const DesignError& e) {
      throw DesignError(where + ": no stabilising P_i for G_i (is (A, B_S) stabilisable with the "
                        "usable channels?): " + e.what());
    }
    out.P = out.care.P;
  }

  // K_i^r = -d_i R_S^-1 Gamma_hat_S B_S' P_i on rows S.
  out.K = MatrixXd::Zero(m, n);
  const MatrixXd KS = -di * (gS.cwiseQuotient(rS)).asDiagonal() * BS.transpose() * out.P;
  for (Eigen::Index k = 0; k < s; ++k) out.K.row(S[static_cast<size_t>(k)]) = KS.row(k);

  // Leader feed-forward: B_S Gamma_hat_S FF_S = B in the least-squares sense (LF only).
  out.FF = MatrixXd::Zero(m, m);
  if (ctx.rows.leader_follower) {
    const MatrixXd FFS = (BS * gS.asDiagonal()).completeOrthogonalDecomposition().solve(ctx.B);
    for (Eigen::Index k = 0; k < s; ++k) out.FF.row(S[static_cast<size_t>(k)]) = FFS.row(k);
  }

  out.stuck = DesignStuckCompensation(ctx.B, ch);
  out.ubar = out.stuck.ubar;
  out.Pi = out.stuck.Pi;
  out.B_eff = EffectiveInputMatrix(ctx.B, ch);
  out.solve_ms = MsSince(t0);
  return out;
}

Certificate CertifyReconfiguration(const AgentDesignContext& ctx, const ChannelSets& ch,
                                   const Eigen::Ref<const Eigen::MatrixXd>& K,
                                   bool uncertainty_vertices) {
  std::vector<AgentLoop> nbrs;
  for (const NeighbourState& nb : ctx.neighbours) nbrs.push_back(nb.loop);
  std::vector<int> uncertain;
  if (uncertainty_vertices)
    for (int k = 0; k < ch.m; ++k)
      if (ch.loe(k) > 0.0 && ch.xi_bound(k) > 0.0) uncertain.push_back(k);
  if (uncertain.size() > 10) uncertain.resize(10);  // 1024 vertices is plenty for m <= 10
  Certificate worst = CertifyLocal(ctx.A, ctx.rows, AgentLoop{EffectiveInputMatrix(ctx.B, ch), MatrixXd(K)},
                                   nbrs, ctx.min_decay);
  const size_t vertices = size_t{1} << uncertain.size();
  for (size_t v = 0; uncertain.size() && v < vertices; ++v) {
    ChannelSets at = ch;
    for (size_t b = 0; b < uncertain.size(); ++b) {
      const int k = uncertain[b];
      const double g = ch.gamma_hat(k) + (((v >> b) & 1u) ? ch.xi_bound(k) : -ch.xi_bound(k));
      at.gamma_hat(k) = std::max(0.0, g);
    }
    const Certificate c =
        CertifyLocal(ctx.A, ctx.rows, AgentLoop{EffectiveInputMatrix(ctx.B, at), MatrixXd(K)}, nbrs, ctx.min_decay);
    if (!(c.margin <= worst.margin)) worst = c;  // also propagates NaN
  }
  return worst;
}

ReconfigurationResult ReconfigureAgent(const AgentDesignContext& ctx,
                                       const std::vector<ActuatorFault>& faults,
                                       ReconfigurationMode preferred,
                                       const ReconfigurationOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  CheckContext(ctx);
  const ChannelSets ch = AnalyseFaults(static_cast<int>(ctx.B.cols()), faults);
  ReconfigurationResult out;
  const ReconfigurationMode other =
      preferred == ReconfigurationMode::kThesis ? ReconfigurationMode::kLocal : ReconfigurationMode::kThesis;
  std::ostringstream msg;
  for (ReconfigurationMode mode : {preferred, other}) {
    const auto ta = std::chrono::steady_clock::now();
    ReconfigurationAttempt at;
    at.mode = mode;
    try {
      const ReconfigurationDesign d = DesignReconfiguration(ctx, faults, mode, options);
      at.designed = true;
      at.certificate = CertifyReconfiguration(ctx, ch, d.K, options.certify_uncertainty_vertices);
      std::ostringstream am;
      am << ToString(mode) << ": local margin " << at.certificate.margin
         << (at.certificate.certified ? " (certified)" : " (not certified)");
      at.message = am.str();
      at.solve_ms = MsSince(ta);
      out.attempts.push_back(at);
      if (at.certificate.certified) {
        out.status = DesignStatus::kCertified;
        out.mode_used = mode;
        out.P = d.P;
        out.K = d.K;
        out.FF = d.FF;
        out.ubar = d.ubar;
        out.Pi = d.Pi;
        out.B_eff = d.B_eff;
        out.stuck_method = d.stuck.method;
        out.certificate = at.certificate;
        msg << (msg.tellp() > 0 ? "; " : "") << at.message;
        break;
      }
    } catch (const DesignError& e) {
      at.designed = false;
      at.message = std::string(ToString(mode)) + ": design failed: " + e.what();
      at.solve_ms = MsSince(ta);
      out.attempts.push_back(at);
    }
    msg << (msg.tellp() > 0 ? "; " : "") << at.message;
  }

  if (out.status == DesignStatus::kUncertified) {
    // Keep the current gain; report what it does under the new faults.
    out.P = ctx.P_current;
    out.K = ctx.K_current;
    out.FF = ctx.FF_current;
    out.ubar = ctx.ubar_current;
    out.B_eff = EffectiveInputMatrix(ctx.B, ch);
    out.Pi = out.B_eff * ctx.ubar_current;
    for (int k : ch.stuck) out.Pi += ctx.B.col(k) * ch.stuck_value(k);
    out.certificate = CertifyReconfiguration(ctx, ch, ctx.K_current, options.certify_uncertainty_vertices);
    msg << "; no mode certified: keeping the current gain (its local margin under the faults: "
        << out.certificate.margin << ")";
    out.stuck_method = StuckMethod::kNone;  // no compensation designed; Pi is the raw disturbance
  }
  out.message = msg.str();
  out.solve_ms = MsSince(t0);
  return out;
}

}  // namespace fdir::supervisor_free
