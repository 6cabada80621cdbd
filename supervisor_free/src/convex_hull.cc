#include "supervisor_free/convex_hull.h"

#include <algorithm>
#include <chrono>
#include <ctime>
#include <cmath>
#include <functional>
#include <limits>
#include <sstream>

#include "linalg.h"
#include "supervisor_free/design_error.h"

namespace fdir::supervisor_free {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;
using internal::Kron;

constexpr double kInf = std::numeric_limits<double>::infinity();

// Variable layout of one linearised subproblem.
struct Layout {
  int N = 0, na = 0, m = 0, M = 0, q = 0, nsym = 0;
  int P(int l, int i) const { return (l * N + i) * nsym; }
  int K(int i) const { return M * N * nsym + i * m * na; }
  int Lam(int k, int j, int l) const {
    return M * N * nsym + N * m * na + k * M * (M - 1) + j * (M - 1) + (l < j ? l : l - 1);
  }
  int s() const { return M * N * nsym + N * m * na + q * M * (M - 1); }
  int total() const { return s() + 1; }
};

// Entries (r, c) where the symmetric basis matrix of local entry (a, b) of block i is 1.
std::vector<std::pair<int, int>> BasisEntries(int offset, int a, int b) {
  if (a == b) return {{offset + a, offset + a}};
  return {{offset + a, offset + b}, {offset + b, offset + a}};
}

MatrixXd BmiMatrix(const MatrixXd& W, const std::vector<MatrixXd>& P, const MatrixXd& Qbar,
                   const MatrixXd& lam, int l, double gamma) {
  const MatrixXd& Pl = P[static_cast<size_t>(l)];
  const MatrixXd WP = W * Pl;
  MatrixXd X = WP + WP.transpose() + 2.0 * gamma * Pl * Qbar * Pl;
  for (int j = 0; j < static_cast<int>(P.size()); ++j)
    if (j != l && lam(j, l) != 0.0) X -= lam(j, l) * (P[static_cast<size_t>(j)] - Pl);
  return internal::Symmetrize(X);
}

double MaxEigSym(const MatrixXd& X) { return -internal::MinEigSym(-X); }

bool AllPositiveDefinite(const std::vector<MatrixXd>& P) {
  for (const MatrixXd& X : P)
    if (Eigen::LLT<MatrixXd>(X).info() != Eigen::Success) return false;
  return true;
}

double InverseQuadratic(const MatrixXd& P, const VectorXd& x) {
  const Eigen::LLT<MatrixXd> llt(P);
  if (llt.info() != Eigen::Success) return kInf;
  return x.dot(llt.solve(x));
}

double SpectralNorm(const MatrixXd& X) {
  if (X.size() == 0) return 0.0;
  return Eigen::JacobiSVD<MatrixXd>(X).singularValues()(0);
}

// Golden-section minimum of a convex f on [lo, hi] (endpoints included).
std::pair<double, double> GoldenMin(const std::function<double(double)>& f, double lo, double hi) {
  constexpr double g = 0.6180339887498949;
  double a = lo, b = hi, c = b - g * (b - a), d = a + g * (b - a);
  double fc = f(c), fd = f(d);
  while (b - a > 1e-10) {
    if (fc < fd) {
      b = d, d = c, fd = fc, c = b - g * (b - a), fc = f(c);
    } else {
      a = c, c = d, fc = fd, d = a + g * (b - a), fd = f(d);
    }
  }
  std::pair<double, double> best = {0.5 * (a + b), f(0.5 * (a + b))};
  for (double t : {lo, hi}) {
    const double ft = f(t);
    if (ft < best.second) best = {t, ft};
  }
  return best;
}

struct Iterate {
  std::vector<MatrixXd> P, K, lam;
};

}  // namespace

double ConvexHullBmiResidual(const AugmentedModel& model, const SwitchingTopology& topology,
                             const Eigen::Ref<const MatrixXd>& Qa, const std::vector<MatrixXd>& K2,
                             const std::vector<MatrixXd>& P, const std::vector<MatrixXd>& lambda, double gamma,
                             std::vector<double>* per_graph) {
  const int N = topology.num_followers(), q = topology.num_graphs(), M = static_cast<int>(P.size());
  if (M < 1 || static_cast<int>(lambda.size()) != q)
    throw DesignError("ConvexHullBmiResidual: need M >= 1 matrices P^l and q lambda matrices");
  for (const MatrixXd& Pl : P) internal::RequireSize(Pl, N * model.na(), N * model.na(), "ConvexHullBmiResidual", "P^l");
  for (const MatrixXd& L : lambda) internal::RequireSize(L, M, M, "ConvexHullBmiResidual", "lambda^k");
  if (per_graph) per_graph->assign(static_cast<size_t>(q), -kInf);
  if (!AllPositiveDefinite(P)) {
    if (per_graph) per_graph->assign(static_cast<size_t>(q), kInf);
    return kInf;
  }
  const MatrixXd Qbar = Kron(MatrixXd::Identity(N, N), Qa);
  double worst = -kInf;
  for (int k = 0; k < q; ++k) {
    const MatrixXd W = VirtualClosedLoop(model, topology.L22[static_cast<size_t>(k)], K2);
    for (int l = 0; l < M; ++l) {
      const double r = MaxEigSym(BmiMatrix(W, P, Qbar, lambda[static_cast<size_t>(k)], l, gamma));
      worst = std::max(worst, r);
      if (per_graph) (*per_graph)[static_cast<size_t>(k)] = std::max((*per_graph)[static_cast<size_t>(k)], r);
    }
  }
  return worst;
}

SwitchingCertificate CertifyConvexHull(const AugmentedModel& model, const SwitchingTopology& topology,
                                       const Eigen::Ref<const MatrixXd>& Qa, const std::vector<MatrixXd>& K2,
                                       const std::vector<MatrixXd>& P, const std::vector<MatrixXd>& lambda,
                                       double gamma) {
  SwitchingCertificate cert;
  cert.tolerance = 0.0;
  ConvexHullBmiResidual(model, topology, Qa, K2, P, lambda, gamma, &cert.lyapunov_max_eig);
  cert.closed_loop_max_real = VirtualClosedLoopMaxReal(model, topology, K2);
  cert.certified = true;
  for (size_t k = 0; k < cert.lyapunov_max_eig.size(); ++k)
    cert.certified &= cert.lyapunov_max_eig[k] <= 0.0 && cert.closed_loop_max_real[k] < 0.0;
  for (const MatrixXd& L : lambda) cert.certified &= L.minCoeff() >= 0.0;
  return cert;
}

HullValue ConvexHullValue(const std::vector<MatrixXd>& P, const Eigen::Ref<const VectorXd>& x) {
  const int M = static_cast<int>(P.size());
  if (M < 1 || M > 3) throw DesignError("ConvexHullValue: M = " + std::to_string(M) + " outside 1..3");
  for (const MatrixXd& Pl : P) internal::RequireSize(Pl, x.size(), x.size(), "ConvexHullValue", "P^l");
  const VectorXd xv = x;
  auto f = [&](double t1, double t2) {
    MatrixXd S = t1 * P[0];
    if (M > 1) S += t2 * P[1];
    if (M > 2) S += (1.0 - t1 - t2) * P[2];
    return InverseQuadratic(S, xv);
  };
  HullValue out;
  out.theta = VectorXd::Zero(M);
  if (M == 1) {
    out.theta(0) = 1.0;
    out.value = f(1.0, 0.0);
  } else if (M == 2) {
    const auto [t, v] = GoldenMin([&](double t1) { return f(t1, 1.0 - t1); }, 0.0, 1.0);
    out.theta << t, 1.0 - t;
    out.value = v;
  } else {
    auto inner = [&](double t1) { return GoldenMin([&](double t2) { return f(t1, t2); }, 0.0, 1.0 - t1); };
    const auto [t1, v] = GoldenMin([&](double a) { return inner(a).second; }, 0.0, 1.0);
    const double t2 = inner(t1).first;
    out.theta << t1, t2, std::max(0.0, 1.0 - t1 - t2);
    out.value = v;
  }
  return out;
}

ConvexHullDesign DesignConvexHull(const AugmentedModel& model, const SwitchingTopology& topology,
                                  const QuadraticSwitchingDesign& start, const Eigen::Ref<const VectorXd>& x0_,
                                  const ConvexHullOptions& opt) {
  const auto t_start = std::chrono::steady_clock::now();
  const std::clock_t cpu_start = std::clock();
  const char* where = "DesignConvexHull";
  Layout L;
  L.N = topology.num_followers();
  L.na = model.na();
  L.m = model.m;
  L.M = opt.M;
  L.q = topology.num_graphs();
  L.nsym = L.na * (L.na + 1) / 2;
  if (L.M < 1 || L.M > 3) throw DesignError(std::string(where) + ": M = " + std::to_string(L.M) + " outside 1..3");
  if (static_cast<int>(opt.start_scales.size()) < L.M)
    throw DesignError(std::string(where) + ": need M start scales s_l");
  for (int l = 0; l < L.M; ++l)
    if (!(opt.start_scales[static_cast<size_t>(l)] > 0.0 && opt.start_scales[static_cast<size_t>(l)] < 0.5))
      throw DesignError(std::string(where) + ": start scale s_l must be in (0, 1/2) (feasible Lemma 5.3 start)");
  if (!(opt.gamma > 0.0) || !(opt.delta1 > 0.0) || !(opt.gain_cap_factor >= 1.0))
    throw DesignError(std::string(where) + ": gamma, delta_1 must be > 0 and gain_cap_factor >= 1");
  if (static_cast<int>(start.K2.size()) != L.N)
    throw DesignError(std::string(where) + ": the start design has " + std::to_string(start.K2.size()) +
                      " gains for " + std::to_string(L.N) + " followers");
  const int S = L.N * L.na;
  if (x0_.size() != S)
    throw DesignError(std::string(where) + ": x0 has " + std::to_string(x0_.size()) + " entries, expected N n_a = " +
                      std::to_string(S));
  const VectorXd x0 = x0_;
  const int t_max = opt.t_max > 0 ? opt.t_max : (L.M <= 2 ? 30 : 20);
  const double gamma = opt.gamma;

  const MatrixXd IN = MatrixXd::Identity(L.N, L.N);
  const MatrixXd Acal = Kron(IN, model.Aa), Qbar = Kron(IN, start.Qa);
  std::vector<MatrixXd> Bcal;
  for (const MatrixXd& L22 : topology.L22) Bcal.push_back(Kron(L22, model.Ba));

  Iterate cur;
  const MatrixXd PaInv = start.Pa.inverse();
  for (int l = 0; l < L.M; ++l) cur.P.push_back(opt.start_scales[static_cast<size_t>(l)] * Kron(IN, PaInv));
  cur.K = start.K2;
  cur.lam.assign(static_cast<size_t>(L.q), MatrixXd::Zero(L.M, L.M));
  std::vector<double> cap;
  for (const MatrixXd& K : start.K2) cap.push_back(opt.gain_cap_factor * K.cwiseAbs().maxCoeff());
  double mu = kInf;
  for (const MatrixXd& Pl : cur.P) mu = std::min(mu, internal::MinEigSym(Pl));
  mu *= 0.5;

  auto residual = [&](const Iterate& it) {
    return ConvexHullBmiResidual(model, topology, start.Qa, it.K, it.P, it.lam, gamma);
  };
  ConvexHullDesign out;
  out.M = L.M;
  out.gamma = gamma;
  out.follower_ids = topology.follower_ids;
  out.Qa = start.Qa;
  out.start_bmi_residual = residual(cur);
  if (!(out.start_bmi_residual <= -opt.bmi_margin))
    throw DesignError(std::string(where) + ": the Lemma 5.3 start is not feasible for (5.37): residual " +
                      std::to_string(out.start_bmi_residual));
  double f_cur = InverseQuadratic(cur.P[0], x0);
  out.start_bound = f_cur;
  out.bound_history.push_back(f_cur);
  double res_cur = out.start_bmi_residual;
  const SymmetricBasis sb(L.na);  // (a, b) per local entry
  out.stop_reason = "t_max reached";

  for (int t = 1; t <= t_max; ++t) {
    SdpProblem sdp(L.total());
    double K_norm = 0.0;
    for (const MatrixXd& K : cur.K) K_norm = std::max(K_norm, SpectralNorm(K));
    // Linearised (5.37) blocks.
    for (int k = 0; k < L.q; ++k) {
      const MatrixXd W = Acal + Bcal[static_cast<size_t>(k)] * StackedGain(cur.K);
      const MatrixXd& lam = cur.lam[static_cast<size_t>(k)];
      for (int l = 0; l < L.M; ++l) {
        const MatrixXd& Pl = cur.P[static_cast<size_t>(l)];
        const MatrixXd H = Qbar * Pl;
        double lam_sum = 0.0;
        for (int j = 0; j < L.M; ++j)
          if (j != l) lam_sum += lam(j, l);
        const int b = sdp.AddMatrixBlock(S);
        sdp.SetConstant(b, -BmiMatrix(W, cur.P, Qbar, lam, l, gamma));
        for (int i = 0; i < L.N; ++i)
          for (int e = 0; e < L.nsym; ++e) {
            const auto [a, c] = sb.index[static_cast<size_t>(e)];
            MatrixXd C = MatrixXd::Zero(S, S);
            for (const auto& [r, col] : BasisEntries(i * L.na, a, c)) {
              C.col(col) -= W.col(r);
              C.row(col) -= W.col(r).transpose();
              C.row(r) -= 2.0 * gamma * H.row(col);
              C.col(r) -= 2.0 * gamma * H.row(col).transpose();
              C(r, col) -= lam_sum;
            }
            sdp.SetCoefficient(b, L.P(l, i) + e, C);
            for (int j = 0; j < L.M; ++j) {
              if (j == l || lam(j, l) == 0.0) continue;
              MatrixXd Cj = MatrixXd::Zero(S, S);
              for (const auto& [r, col] : BasisEntries(i * L.na, a, c)) Cj(r, col) = lam(j, l);
              sdp.SetCoefficient(b, L.P(j, i) + e, Cj);
            }
          }
        const MatrixXd& Bk = Bcal[static_cast<size_t>(k)];
        for (int i = 0; i < L.N; ++i)
          for (int r = 0; r < L.m; ++r)
            for (int c = 0; c < L.na; ++c) {
              const MatrixXd X = Bk.col(i * L.m + r) * Pl.row(i * L.na + c);
              sdp.SetCoefficient(b, L.K(i) + r * L.na + c, MatrixXd(-(X + X.transpose())));
            }
        for (int j = 0; j < L.M; ++j)
          if (j != l) sdp.SetCoefficient(b, L.Lam(k, j, l), cur.P[static_cast<size_t>(j)] - Pl);
      }
    }
    // Objective: [[s', xt'], [xt, P^1 + dP^1]] >= 0 with xt = x0 / sqrt(f_cur), s' = s / f_cur.
    {
      const int b = sdp.AddMatrixBlock(S + 1);
      MatrixXd F0 = MatrixXd::Zero(S + 1, S + 1);
      const VectorXd xt = x0 / std::sqrt(f_cur);
      F0.block(1, 0, S, 1) = xt;
      F0.block(0, 1, 1, S) = xt.transpose();
      F0.bottomRightCorner(S, S) = cur.P[0];
      sdp.SetConstant(b, F0);
      MatrixXd Fs = MatrixXd::Zero(S + 1, S + 1);
      Fs(0, 0) = 1.0;
      sdp.SetCoefficient(b, L.s(), Fs);
      for (int i = 0; i < L.N; ++i)
        for (int e = 0; e < L.nsym; ++e) {
          MatrixXd C = MatrixXd::Zero(S + 1, S + 1);
          const auto [a, c] = sb.index[static_cast<size_t>(e)];
          for (const auto& [r, col] : BasisEntries(1 + i * L.na, a, c)) C(r, col) = 1.0;
          sdp.SetCoefficient(b, L.P(0, i) + e, C);
        }
    }
    // Positivity of every block of P^l + dP^l.
    for (int l = 0; l < L.M; ++l)
      for (int i = 0; i < L.N; ++i) {
        const int b = sdp.AddMatrixBlock(L.na);
        sdp.SetConstant(b, cur.P[static_cast<size_t>(l)].block(i * L.na, i * L.na, L.na, L.na) -
                               mu * MatrixXd::Identity(L.na, L.na));
        for (int e = 0; e < L.nsym; ++e) {
          MatrixXd C = MatrixXd::Zero(L.na, L.na);
          const auto [a, c] = sb.index[static_cast<size_t>(e)];
          for (const auto& [r, col] : BasisEntries(0, a, c)) C(r, col) = 1.0;
          sdp.SetCoefficient(b, L.P(l, i) + e, C);
        }
      }
    // Boxes: lower <= y_v <= upper for every variable but s (two LP rows each).
    {
      const int nv = L.total() - 1;
      VectorXd lower(nv), upper(nv);
      for (int l = 0; l < L.M; ++l) {
        const double beta = opt.delta1 * SpectralNorm(cur.P[static_cast<size_t>(l)]);
        lower.segment(L.P(l, 0), L.N * L.nsym).setConstant(-beta);
        upper.segment(L.P(l, 0), L.N * L.nsym).setConstant(beta);
      }
      for (int i = 0; i < L.N; ++i)
        for (int r = 0; r < L.m; ++r)
          for (int c = 0; c < L.na; ++c) {
            const double Kv = cur.K[static_cast<size_t>(i)](r, c), ci = cap[static_cast<size_t>(i)];
            lower(L.K(i) + r * L.na + c) = std::min(0.0, std::max(-opt.delta1 * K_norm, -ci - Kv));
            upper(L.K(i) + r * L.na + c) = std::max(0.0, std::min(opt.delta1 * K_norm, ci - Kv));
          }
      for (int k = 0; k < L.q; ++k)
        for (int j = 0; j < L.M; ++j)
          for (int l = 0; l < L.M; ++l)
            if (j != l) {
              const double lv = cur.lam[static_cast<size_t>(k)](j, l);
              lower(L.Lam(k, j, l)) = -lv;
              upper(L.Lam(k, j, l)) = opt.lambda_box_abs + opt.lambda_box_rel * lv;
            }
      const int b = sdp.AddLinearBlock(2 * nv);
      MatrixXd g0(2 * nv, 1);
      g0 << upper, -lower;
      sdp.SetConstant(b, g0);
      for (int v = 0; v < nv; ++v) {
        MatrixXd g = MatrixXd::Zero(2 * nv, 1);
        g(v) = -1.0;       // upper - y >= 0
        g(nv + v) = 1.0;   // y - lower >= 0
        sdp.SetCoefficient(b, v, g);
      }
    }
    VectorXd obj = VectorXd::Zero(L.total());
    obj(L.s()) = 1.0;
    sdp.SetObjective(obj);
    const SdpSolution sol = sdp.Solve(opt.sdp);
    ++out.iterations;
    if (!sol.y.allFinite()) {
      out.stop_reason = "SDP subproblem failed: " + sol.message;
      break;
    }
    // Step direction.
    Iterate d;
    for (int l = 0; l < L.M; ++l) {
      MatrixXd dP = MatrixXd::Zero(S, S);
      for (int i = 0; i < L.N; ++i)
        for (int e = 0; e < L.nsym; ++e) {
          const auto [a, c] = sb.index[static_cast<size_t>(e)];
          dP(i * L.na + a, i * L.na + c) = dP(i * L.na + c, i * L.na + a) = sol.y(L.P(l, i) + e);
        }
      d.P.push_back(dP);
    }
    for (int i = 0; i < L.N; ++i)
      d.K.push_back(Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
          sol.y.data() + L.K(i), L.m, L.na));
    for (int k = 0; k < L.q; ++k) {
      MatrixXd dl = MatrixXd::Zero(L.M, L.M);
      for (int j = 0; j < L.M; ++j)
        for (int l = 0; l < L.M; ++l)
          if (j != l) dl(j, l) = sol.y(L.Lam(k, j, l));
      d.lam.push_back(dl);
    }
    double step_max = 0.0;
    for (const MatrixXd& X : d.P) step_max = std::max(step_max, X.cwiseAbs().maxCoeff());
    for (const MatrixXd& X : d.K) step_max = std::max(step_max, X.cwiseAbs().maxCoeff());

    bool accepted = false;
    double alpha = 1.0;
    for (int h = 0; h <= opt.max_halvings; ++h, alpha *= 0.5) {
      Iterate c = cur;
      for (int l = 0; l < L.M; ++l) c.P[static_cast<size_t>(l)] += alpha * d.P[static_cast<size_t>(l)];
      for (int i = 0; i < L.N; ++i) c.K[static_cast<size_t>(i)] += alpha * d.K[static_cast<size_t>(i)];
      for (int k = 0; k < L.q; ++k)
        c.lam[static_cast<size_t>(k)] = (c.lam[static_cast<size_t>(k)] + alpha * d.lam[static_cast<size_t>(k)]).cwiseMax(0.0);
      const double f = InverseQuadratic(c.P[0], x0);
      if (!(f <= f_cur)) continue;
      const double r = residual(c);
      if (!(r <= -opt.bmi_margin)) continue;
      const double rel = (f_cur - f) / f_cur;
      cur = std::move(c);
      f_cur = f;
      res_cur = r;
      accepted = true;
      ++out.accepted_steps;
      out.bound_history.push_back(f);
      if (alpha * step_max <= opt.delta2) out.stop_reason = "converged (step <= delta_2)";
      else if (rel < opt.rel_tol) out.stop_reason = "converged (relative bound decrease < rel_tol)";
      break;
    }
    if (!accepted) {
      out.stop_reason = "no step accepted by the true BMI check (" + sol.message + ")";
      break;
    }
    if (out.stop_reason.rfind("converged", 0) == 0) break;
  }

  out.K2 = cur.K;
  out.P = cur.P;
  out.lambda = cur.lam;
  out.bmi_residual = res_cur;
  out.bound = f_cur;
  const HullValue hv = ConvexHullValue(cur.P, x0);
  out.vc_x0 = hv.value;
  out.theta_x0 = hv.theta;
  out.certificate = CertifyConvexHull(model, topology, start.Qa, cur.K, cur.P, cur.lam, gamma);
  out.solve_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t_start).count();
  out.cpu_ms = 1000.0 * static_cast<double>(std::clock() - cpu_start) / CLOCKS_PER_SEC;
  return out;
}

}  // namespace fdir::supervisor_free
