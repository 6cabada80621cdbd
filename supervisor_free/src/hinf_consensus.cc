#include "supervisor_free/hinf_consensus.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <limits>
#include <sstream>

#include "linalg.h"
#include "supervisor_free/design_error.h"
#include "supervisor_free/riccati.h"
#include "supervisor_free/subspace.h"
#include "supervisor_free/zero_order_hold.h"

namespace fdir::supervisor_free {

using Eigen::MatrixXd;
using Eigen::VectorXd;

const char* ToString(HinfStatus status) {
  switch (status) {
    case HinfStatus::kOk: return "ok";
    case HinfStatus::kInvalidInput: return "invalid input";
    case HinfStatus::kNoSpanningTree: return "no spanning tree";
    case HinfStatus::kMatchedDisturbance: return "matched disturbance";
    case HinfStatus::kGammaBelowMinimum: return "gamma below minimum";
    case HinfStatus::kRiccatiFailed: return "riccati failed";
    case HinfStatus::kLmiInfeasible: return "lmi infeasible";
    case HinfStatus::kCertificateFailed: return "certificate failed";
  }
  return "unknown";
}

namespace {

std::string Dims(const MatrixXd& X) { return std::to_string(X.rows()) + " x " + std::to_string(X.cols()); }

double SpectralRadius(const MatrixXd& X) {
  Eigen::EigenSolver<MatrixXd> es(X, false);
  return es.eigenvalues().cwiseAbs().maxCoeff();
}

double Ms(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

std::string HinfModelProblem(const HinfModel& model) {
  const auto& [A, B, C, Bw] = model;
  if (A.rows() == 0 || A.rows() != A.cols()) return "A is " + Dims(A) + ", expected a non-empty square matrix";
  const Eigen::Index n = A.rows();
  if (B.rows() != n || B.cols() == 0) return "B is " + Dims(B) + ", expected " + std::to_string(n) + " x m, m >= 1";
  if (C.cols() != n || C.rows() == 0) return "C is " + Dims(C) + ", expected q x " + std::to_string(n) + ", q >= 1";
  if (Bw.rows() != n || Bw.cols() == 0)
    return "Bw is " + Dims(Bw) + ", expected " + std::to_string(n) + " x p, p >= 1 (chapter 4 attenuates a disturbance)";
  for (const auto* X : {&A, &B, &C, &Bw})
    if (!X->allFinite()) return "the model has non-finite entries";
  const MatrixXd imB = ImageBasis(B);
  for (Eigen::Index k = 0; k < Bw.cols(); ++k)
    if (SubspaceContains(imB, Bw.col(k), 1e-8))
      return "Bw column " + std::to_string(k + 1) +
             " lies in Im B (a matched disturbance): refused, the chapter-4 design assumes B_w not in Im B";
  return "";
}

HinfRiccati SolveHinfRiccati(const HinfModel& model, double c3, double c4_inv, double d0_star, double epsilon_Q,
                             double gamma) {
  HinfRiccati out;
  const auto& [A, B, C, Bw] = model;
  const Eigen::Index n = A.rows();
  if (!(gamma > 0.0) || !std::isfinite(gamma)) {
    out.status = HinfStatus::kInvalidInput;
    out.reason = "gamma must be finite and > 0";
    return out;
  }
  const double w = 2.0 * c4_inv / (gamma * gamma);
  const MatrixXd S = c3 * B * B.transpose() - w * Bw * Bw.transpose();
  const MatrixXd Q = (d0_star + epsilon_Q) * MatrixXd::Identity(n, n);
  try {
    const CareSolution care = SolveCareIndefinite(A, S, Q);
    out.P = care.P;
    out.closed_loop_max_real = care.closed_loop_max_real;
  } catch (const DesignError& e) {
    out.reason = std::string("gamma = ") + std::to_string(gamma) + ": " + e.what();
    return out;
  }
  out.P_min_eig = internal::MinEigSym(out.P);
  const MatrixXd& P = out.P;
  const MatrixXd lhs = A.transpose() * P + P * A - c3 * P * B * B.transpose() * P + w * P * Bw * Bw.transpose() * P +
                       d0_star * MatrixXd::Identity(n, n);
  out.inequality_max_eig = -internal::MinEigSym(-lhs);
  if (!(out.P_min_eig > 0.0)) {
    out.reason = "gamma = " + std::to_string(gamma) + ": the stabilising ARE solution is not positive definite "
                 "(min eig " + std::to_string(out.P_min_eig) + ")";
    return out;
  }
  if (!(out.inequality_max_eig < 0.0)) {
    out.reason = "gamma = " + std::to_string(gamma) + ": the Riccati inequality (4.24) is not negative (max eig " +
                 std::to_string(out.inequality_max_eig) + ")";
    return out;
  }
  out.status = HinfStatus::kOk;
  return out;
}

GammaMinimum HinfGammaMinimum(const HinfModel& model, double c3, double c4_inv, double d0_star, double epsilon_Q,
                              double rel_tol) {
  GammaMinimum out;
  auto feasible = [&](double g) {
    ++out.solves;
    return SolveHinfRiccati(model, c3, c4_inv, d0_star, epsilon_Q, g).status == HinfStatus::kOk;
  };
  double hi = 1.0;
  while (!feasible(hi)) {
    hi *= 10.0;
    if (hi > 1e12) {
      out.reason = "no gamma up to 1e12 gives a stabilising P > 0 ((A, B) not stabilisable, or c3 too small)";
      return out;
    }
  }
  double lo = hi;
  while (feasible(lo)) {
    lo /= 10.0;
    if (lo < 1e-12) {
      out.status = HinfStatus::kOk;
      out.gamma_min = lo;
      out.reason = "every gamma down to 1e-12 is feasible";
      return out;
    }
  }
  if (lo == hi) hi = lo * 10.0;  // the first probe was feasible only above
  while (hi / lo > 1.0 + rel_tol) {
    const double mid = std::sqrt(hi * lo);
    (feasible(mid) ? hi : lo) = mid;
  }
  out.status = HinfStatus::kOk;
  out.gamma_min = hi;
  out.gamma_infeasible = lo;
  return out;
}

HinfAgentGains HinfHealthyDesign::AgentGains(int index) const {
  HinfAgentGains g;
  g.K = K;
  g.K1 = K1;
  g.c2 = c2(index);
  g.c0 = c0(index);
  g.layer_width = layer_width;
  return g;
}

namespace {

// H2 by SDP: y = (c2_1..c2_N, c3), max c3 s.t. C2 L22' + L22 C2 - c3 I >= 0, 0 <= c2i <= 1.
bool CouplingBySdp(const MatrixXd& L22, const SdpOptions& sdp, VectorXd* c2, std::string* reason) {
  const int N = static_cast<int>(L22.rows());
  SdpProblem problem(N + 1);
  const int lmi = problem.AddMatrixBlock(N);
  const int box = problem.AddLinearBlock(2 * N);
  problem.SetConstant(lmi, MatrixXd::Zero(N, N));
  MatrixXd g0 = MatrixXd::Zero(2 * N, 1);
  g0.bottomRows(N).setOnes();  // 1 - c2i >= 0
  problem.SetConstant(box, g0);
  for (int i = 0; i < N; ++i) {
    MatrixXd Ei = MatrixXd::Zero(N, N);
    Ei(i, i) = 1.0;
    problem.SetCoefficient(lmi, i, Ei * L22.transpose() + L22 * Ei);
    MatrixXd gi = MatrixXd::Zero(2 * N, 1);
    gi(i, 0) = 1.0;
    gi(N + i, 0) = -1.0;
    problem.SetCoefficient(box, i, gi);
  }
  problem.SetCoefficient(lmi, N, -MatrixXd::Identity(N, N));
  VectorXd c = VectorXd::Zero(N + 1);
  c(N) = -1.0;
  problem.SetObjective(c);
  const SdpSolution sol = problem.Solve(sdp);
  if (!sol.ok()) {
    *reason = "H2 SDP: " + sol.message;
    return false;
  }
  *c2 = sol.y.head(N);
  return true;
}

}  // namespace

HinfHealthyDesign DesignHinfHealthy(const HinfModel& model, const Graph& graph, const HinfHealthyOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  HinfHealthyDesign d;
  auto fail = [&](HinfStatus status, const std::string& reason) {
    d.status = status;
    d.reason = reason;
    d.solve_ms = Ms(t0);
    return d;
  };
  if (const std::string problem = HinfModelProblem(model); !problem.empty())
    return fail(problem.find("Im B") != std::string::npos ? HinfStatus::kMatchedDisturbance : HinfStatus::kInvalidInput,
                "model: " + problem);
  if (!(options.u0_bound > 0.0) || !std::isfinite(options.u0_bound))
    return fail(HinfStatus::kInvalidInput, "u0_bound (u0M, H6) must be finite and > 0, got " + std::to_string(options.u0_bound));
  if (!(options.delta0 > 0.0)) return fail(HinfStatus::kInvalidInput, "delta0 must be > 0");
  if (!(options.epsilon_Q > 0.0)) return fail(HinfStatus::kInvalidInput, "epsilon_Q must be > 0");
  if (!(options.layer_epsilon >= 0.0)) return fail(HinfStatus::kInvalidInput, "layer_epsilon must be >= 0");
  if (!(options.c3_shrink >= 0.0 && options.c3_shrink < 1.0)) return fail(HinfStatus::kInvalidInput, "c3_shrink must be in [0, 1)");
  if (options.gamma == 0.0 && !(options.gamma_factor > 1.0))
    return fail(HinfStatus::kInvalidInput, "gamma_factor must be > 1, got " + std::to_string(options.gamma_factor));
  if (options.gamma < 0.0 || !std::isfinite(options.gamma))
    return fail(HinfStatus::kInvalidInput, "gamma must be 0 (automatic) or > 0, got " + std::to_string(options.gamma));

  // H1
  FollowerLaplacian lap;
  try {
    if (!graph.leader) return fail(HinfStatus::kInvalidInput, "graph: chapter 4 is a leader-follower design (no leader)");
    lap = FollowerLaplacianOf(graph);
  } catch (const std::exception& e) {
    return fail(HinfStatus::kInvalidInput, std::string("graph: ") + e.what());
  }
  d.ids = lap.ids;
  d.L21 = lap.L21;
  d.L22 = lap.L22;
  const int N = static_cast<int>(d.L22.rows());
  if (N == 0) return fail(HinfStatus::kInvalidInput, "graph: no follower");
  {
    Eigen::EigenSolver<MatrixXd> es(d.L22, false);
    const double min_re = es.eigenvalues().real().minCoeff();
    if (!(min_re > 1e-12)) {
      std::ostringstream os;
      os << "graph: L22 has an eigenvalue with Re = " << min_re
         << " <= 0: no directed spanning tree rooted at the leader (Assumption 4.1(a))";
      return fail(HinfStatus::kNoSpanningTree, os.str());
    }
  }
  d.d0_star = -d.L21.sum();
  d.lambda_m = internal::MinEigSym(d.L22.transpose() * d.L22);

  // H2
  if (options.coupling == CouplingMethod::kClosedForm) {
    const VectorXd ones = VectorXd::Ones(N);
    const VectorXd y = d.L22.partialPivLu().solve(ones);
    const VectorXd x = d.L22.transpose().partialPivLu().solve(ones);
    if (!(y.minCoeff() > 0.0 && x.minCoeff() > 0.0))
      return fail(HinfStatus::kNoSpanningTree, "H2: L22^-1 1 or L22^-T 1 is not positive (L22 is not a nonsingular M-matrix)");
    d.c2 = y.cwiseQuotient(x);
  } else {
    std::string reason;
    if (!CouplingBySdp(d.L22, options.sdp, &d.c2, &reason)) return fail(HinfStatus::kLmiInfeasible, reason);
  }
  const MatrixXd C2 = d.c2.asDiagonal();
  const double lam = internal::MinEigSym(C2 * d.L22.transpose() + d.L22 * C2);
  if (!(lam > 0.0 && d.c2.minCoeff() > 0.0))
    return fail(HinfStatus::kCertificateFailed, "H2: C2 L22' + L22 C2 is not positive definite (lambda_min " +
                                                    std::to_string(lam) + ")");
  d.c3 = (1.0 - options.c3_shrink) * lam;
  if (options.c3_target > 0.0) {
    const double s = options.c3_target / d.c3;
    d.c2 *= s;
    d.c3 = options.c3_target;
  }
  // H3
  d.c1 = d.c3 / 2.0;
  d.c4_inv = std::max(1.0, 1.0 / (N * d.lambda_m));

  // H4
  d.gamma_search = HinfGammaMinimum(model, d.c3, d.c4_inv, d.d0_star, options.epsilon_Q, options.gamma_rel_tol);
  if (d.gamma_search.status != HinfStatus::kOk) return fail(HinfStatus::kRiccatiFailed, "H4: " + d.gamma_search.reason);
  if (options.gamma > 0.0) {
    if (options.gamma < d.gamma_search.gamma_min)
      return fail(HinfStatus::kGammaBelowMinimum,
                  "H4: gamma = " + std::to_string(options.gamma) + " is below gamma_min = " +
                      std::to_string(d.gamma_search.gamma_min) + " (no stabilising P > 0 of the H-infinity ARE)");
    d.gamma = options.gamma;
  } else {
    d.gamma = options.gamma_factor * d.gamma_search.gamma_min;
  }
  const HinfRiccati ric = SolveHinfRiccati(model, d.c3, d.c4_inv, d.d0_star, options.epsilon_Q, d.gamma);
  if (ric.status != HinfStatus::kOk) return fail(HinfStatus::kRiccatiFailed, "H4: " + ric.reason);
  d.P = ric.P;
  // H5
  d.K = -model.B.transpose() * d.P;
  d.K1 = d.c1 * d.K;
  // H6, H7
  d.u0_bound = options.u0_bound;
  d.c0 = d.L22.partialPivLu().solve(VectorXd::Constant(N, d.d0_star * d.u0_bound + options.delta0));
  d.layer_width = options.layer_epsilon * Eigen::JacobiSVD<MatrixXd>(d.K).singularValues()(0);

  // H8
  HinfHealthyCertificate& cert = d.certificate;
  cert.P_min_eig = ric.P_min_eig;
  cert.riccati_inequality_max_eig = ric.inequality_max_eig;
  cert.xi_loop_max_real = internal::MaxRealEig(MatrixXd(model.A + model.B * d.K1));
  std::vector<AgentLoop> loops;
  for (int i = 0; i < N; ++i) loops.push_back({model.B, d.c2(i) * d.K});
  cert.auxiliary_loop = CertifyTeam(model.A, d.L22, loops, true, options.min_decay);
  cert.c0_min = d.c0.minCoeff();
  cert.l22_margin = (d.L22 * d.c0 - VectorXd::Constant(N, d.d0_star * d.u0_bound)).minCoeff();
  cert.coupling_margin = internal::MinEigSym(MatrixXd(d.c2.asDiagonal()) * d.L22.transpose() +
                                             d.L22 * MatrixXd(d.c2.asDiagonal())) - d.c3;
  std::ostringstream why;
  if (!(cert.P_min_eig > 0.0)) why << "P not positive definite; ";
  if (!(cert.riccati_inequality_max_eig < 0.0)) why << "(4.24) not negative (" << cert.riccati_inequality_max_eig << "); ";
  if (!(cert.xi_loop_max_real < -options.min_decay)) why << "A + B K1 not Hurwitz (" << cert.xi_loop_max_real << "); ";
  if (!cert.auxiliary_loop.certified)
    why << "I(x)A + (L22 C2)(x)(BK) not Hurwitz (" << cert.auxiliary_loop.margin << "); ";
  if (!(cert.c0_min > 0.0)) why << "c0 not positive; ";
  if (!(cert.l22_margin > 0.0)) why << "L22 c0 > d0* u0M 1 fails (" << cert.l22_margin << "); ";
  if (!(cert.coupling_margin > 0.0)) why << "(4.22) fails (" << cert.coupling_margin << "); ";
  cert.certified = why.str().empty();
  if (!cert.certified) return fail(HinfStatus::kCertificateFailed, "H8: " + why.str());
  d.status = HinfStatus::kOk;
  d.solve_ms = Ms(t0);
  return d;
}

VectorXd BoundaryLayerSign(const Eigen::Ref<const VectorXd>& s, double phi) {
  if (phi > 0.0) return (s / phi).cwiseMax(-1.0).cwiseMin(1.0);
  return s.unaryExpr([](double v) { return v > 0.0 ? 1.0 : (v < 0.0 ? -1.0 : 0.0); });
}

VectorXd AuxiliaryInput(const HinfAgentGains& gains, const Eigen::Ref<const VectorXd>& e_a) {
  const VectorXd s = gains.K * e_a;
  return gains.c2 * s + gains.c0 * BoundaryLayerSign(s, gains.layer_width);
}

VectorXd AuxiliaryConsensusError(const Eigen::Ref<const VectorXd>& x_a, const std::vector<VectorXd>& neighbours,
                                 const VectorXd* leader) {
  VectorXd e = VectorXd::Zero(x_a.size());
  for (const VectorXd& xj : neighbours) e += x_a - xj;
  if (leader) e += x_a - *leader;
  return e;
}

LeaderLaw MakeLeaderLaw(const HinfModel& model, const Eigen::Ref<const MatrixXd>& K0) {
  const Eigen::Index n = model.A.rows(), m = model.B.cols(), q = model.C.rows();
  MatrixXd M = MatrixXd::Zero(n + q, n + m);
  M << model.A, model.B, model.C, MatrixXd::Zero(q, m);
  MatrixXd rhs = MatrixXd::Zero(n + q, q);
  rhs.bottomRows(q) = MatrixXd::Identity(q, q);
  const MatrixXd sol = M.completeOrthogonalDecomposition().solve(rhs);
  LeaderLaw law;
  law.K0 = K0;
  law.Pi = sol.topRows(n);
  law.F0 = sol.bottomRows(m) - K0 * law.Pi;
  law.regulator_residual = (M * sol - rhs).norm();
  return law;
}

double LeaderInputBound(const HinfModel& model, const LeaderLaw& law, const Eigen::Ref<const VectorXd>& x0,
                        const std::vector<double>& t, const std::vector<VectorXd>& y, double dt, double duration,
                        double margin) {
  if (t.empty() || t.size() != y.size() || !(dt > 0.0) || !(duration > 0.0)) return 0.0;
  const ZeroOrderHold zoh = DiscretizeZeroOrderHold(model.A, model.B, dt);
  auto ref = [&](double time) -> VectorXd {
    if (time <= t.front()) return y.front();
    for (size_t k = 1; k < t.size(); ++k)
      if (time <= t[k]) return y[k - 1] + (y[k] - y[k - 1]) * ((time - t[k - 1]) / (t[k] - t[k - 1]));
    return y.back();
  };
  VectorXd x = x0;
  double peak = 0.0;
  const long steps = static_cast<long>(std::ceil(duration / dt));
  for (long k = 0; k <= steps; ++k) {
    const VectorXd u = law.K0 * x + law.F0 * ref(static_cast<double>(k) * dt);
    peak = std::max(peak, u.cwiseAbs().maxCoeff());
    x = zoh.Ad * x + zoh.Bd * u;
  }
  return margin * peak;
}

SampledDataCheck CheckSampledData(const HinfModel& model, const HinfHealthyDesign& design, double h) {
  SampledDataCheck out;
  out.h = h;
  const ZeroOrderHold zoh = DiscretizeZeroOrderHold(model.A, model.B, h);
  out.xi_loop_radius = SpectralRadius(zoh.Ad + zoh.Bd * design.K1);
  const int N = static_cast<int>(design.L22.rows());
  const MatrixXd I = MatrixXd::Identity(N, N);
  const MatrixXd BdK = zoh.Bd * design.K;
  auto radius = [&](const VectorXd& c_eff) {
    return SpectralRadius(internal::Kron(I, zoh.Ad) + internal::Kron(design.L22 * c_eff.asDiagonal(), BdK));
  };
  out.auxiliary_radius = radius(design.c2);
  out.layer_radius = design.layer_width > 0.0 ? radius(design.c2 + design.c0 / design.layer_width) : 0.0;
  return out;
}

double MaxControlPeriod(const HinfModel& model, const HinfHealthyDesign& design, double h_min, double h_max) {
  if (!CheckSampledData(model, design, h_min).ok()) return 0.0;
  if (CheckSampledData(model, design, h_max).ok()) return h_max;
  double lo = h_min, hi = h_max;
  while (hi / lo > 1.001) {
    const double mid = std::sqrt(lo * hi);
    (CheckSampledData(model, design, mid).ok() ? lo : hi) = mid;
  }
  return lo;
}

}  // namespace fdir::supervisor_free
