// Chapter 5 off-line design with a convex-hull (composite) Lyapunov function: procedure C1
// (Lemma 5.4, Algorithm 5.1 path-following; docs/design/ch5.md §2.4).
//
// V_c(x) = min_{theta in simplex} x' (sum_l theta_l P^l)^-1 x,  P^l > 0 (N n_a x N n_a), l = 1..M.
// Condition (5.37), every l = 1..M and graph k = 1..q, lambda_jl^k >= 0 (j != l):
//   BMI_lk = Sym{(Acal + Bcal^k K_2) P^l} + 2 gamma P^l Qbar P^l - sum_{j != l} lambda_jl^k (P^j - P^l) <= 0
//   Acal = I_N (x) A^a, Bcal^k = L22^k (x) B^a, Qbar = I_N (x) Q^a, K_2 = blkdiag(K_2i) (N m x N n_a).
// Restrictions [I]/[C]: P^l block diagonal (N blocks n_a x n_a), gamma fixed (the problem is invariant
// under (P, gamma) -> (a P, gamma / a)).
// Start: P^l = s_l (I_N (x) (P^a)^-1), s_l in (0, 1/2) (default 0.45, 0.40, 0.35), K_2 from Q1,
// lambda = 0: feasible since BMI_lk = s_l (I (x) P^a)^-1 [Lambda^k + 2 s_l Qbar] (I (x) P^a)^-1 <= 0.
// Iteration t (variables dP^l block diagonal, dK_2 block diagonal, dlambda, s):
//   min s  s.t.  [[s, x0'], [x0, P^1 + dP^1]] >= 0                     (s >= x0' (P^1)^-1 x0, exact)
//     Sym{Acal(P^l+dP^l) + Bcal^k(K_2(P^l+dP^l) + dK_2 P^l)} + 2 gamma (P^l Qbar P^l + Sym(dP^l Qbar P^l))
//       <= sum_{j != l} ((lambda_jl + dlambda_jl)(P^j - P^l) + lambda_jl (dP^j - dP^l))   (linearised 5.37)
//     P^l_i + dP^l_i >= mu I,  mu = 1/2 min_l lambda_min(P^l_start)
//     |dP| <= delta_1 ||P^l||_2,  |dK_2| <= delta_1 ||K_2||_2,  |K_2i + dK_2i| <= cap_i (entrywise),
//     cap_i = gain_cap_factor max|K_2i^Q1|,  lambda + dlambda >= 0,  |dlambda| <= a + b lambda.
// The step is accepted with backtracking (halving) only if the TRUE (nonlinear) BMI residual
// max_lk lambda_max(BMI_lk) <= -bmi_margin and the bound does not increase; SDP statuses other than
// optimal are accepted on the same check. Stops when the step is below delta_2, the relative bound
// decrease is below rel_tol, no step is accepted, or after t_max iterations.
// The SDP blocks are sparse (CSDP sparse constraint blocks): q M blocks N n_a, one N n_a + 1 block,
// N M blocks n_a, one LP block of the box constraints.
#pragma once

#include <vector>

#include <Eigen/Dense>

#include "supervisor_free/quadratic_switching.h"
#include "supervisor_free/sdp.h"
#include "supervisor_free/switching.h"

namespace fdir::supervisor_free {

struct ConvexHullOptions {
  int M = 2;                                          ///< number of P^l, 1..3
  double gamma = 1.0;
  std::vector<double> start_scales = {0.45, 0.40, 0.35};  ///< s_l < 1/2, at least M entries
  double delta1 = 0.1;
  double delta2 = 1e-4;
  double gain_cap_factor = 1.5;
  double lambda_box_abs = 10.0, lambda_box_rel = 10.0;  ///< |dlambda| <= abs + rel lambda
  int t_max = 0;                                      ///< 0: 30 for M <= 2, 20 for M = 3
  int max_halvings = 10;
  double bmi_margin = 1e-10;                          ///< accepted iff true residual <= -margin
  double rel_tol = 1e-6;
  SdpOptions sdp;
};

struct ConvexHullDesign {
  int M = 1;
  double gamma = 1.0;
  std::vector<int> follower_ids;
  std::vector<Eigen::MatrixXd> K2;      ///< N gains m x n_a
  std::vector<Eigen::MatrixXd> P;       ///< M matrices N n_a x N n_a, block diagonal
  std::vector<Eigen::MatrixXd> lambda;  ///< q matrices M x M, (j, l) = lambda_jl^k, zero diagonal
  Eigen::MatrixXd Qa;                   ///< n_a x n_a (from Q1)
  int iterations = 0;                   ///< SDP subproblems solved
  int accepted_steps = 0;
  double bmi_residual = 0.0;            ///< max_lk lambda_max(BMI_lk) (<= 0: certified)
  double start_bmi_residual = 0.0;
  double bound = 0.0;                   ///< s = x0' (P^1)^-1 x0 >= V_c(x0) (gamma = 1: J1 part)
  double start_bound = 0.0;
  double vc_x0 = 0.0;                   ///< V_c(x0) (theta minimised)
  Eigen::VectorXd theta_x0;             ///< minimiser of V_c(x0)
  SwitchingCertificate certificate;     ///< per graph: max_l BMI residual, closed-loop max Re eig
  std::vector<double> bound_history;    ///< bound after every accepted step (first = start)
  std::string stop_reason;
  double solve_ms = 0.0;                ///< wall clock
  double cpu_ms = 0.0;                  ///< process CPU time (std::clock) of the design
};

/// Procedure C1. @param start the Q1 design (K_2, P^a, Q^a, gain cap), @param x0 ebar^a(t_0), N n_a.
/// @throws DesignError on invalid options (M outside 1..3, s_l not in (0, 1/2)) or if the start is
/// not feasible. The result is certified iff certificate.certified (checked, never assumed).
ConvexHullDesign DesignConvexHull(const AugmentedModel& model, const SwitchingTopology& topology,
                                  const QuadraticSwitchingDesign& start,
                                  const Eigen::Ref<const Eigen::VectorXd>& x0,
                                  const ConvexHullOptions& options = {});

/// max_{l,k} lambda_max(BMI_lk) of (5.37) (+inf if some P^l is not positive definite); per_graph
/// (optional, q) receives max_l per graph k.
double ConvexHullBmiResidual(const AugmentedModel& model, const SwitchingTopology& topology,
                             const Eigen::Ref<const Eigen::MatrixXd>& Qa, const std::vector<Eigen::MatrixXd>& K2,
                             const std::vector<Eigen::MatrixXd>& P, const std::vector<Eigen::MatrixXd>& lambda,
                             double gamma, std::vector<double>* per_graph = nullptr);

/// Common certificate of a convex-hull design: (5.37) residual per graph <= 0 (tolerance 0), every
/// P^l > 0, lambda >= 0, virtual closed loop Hurwitz for every graph.
SwitchingCertificate CertifyConvexHull(const AugmentedModel& model, const SwitchingTopology& topology,
                                       const Eigen::Ref<const Eigen::MatrixXd>& Qa,
                                       const std::vector<Eigen::MatrixXd>& K2, const std::vector<Eigen::MatrixXd>& P,
                                       const std::vector<Eigen::MatrixXd>& lambda, double gamma);

struct HullValue {
  double value = 0.0;     ///< V_c(x) = min_theta x' P(theta)^-1 x
  Eigen::VectorXd theta;  ///< M, minimiser on the simplex
};

/// V_c(x) for M = 1..3 P^l (SPD, same size as x): exact for M = 1, golden-section (nested for M = 3;
/// the function is convex in theta) to ~1e-9 in theta. @throws DesignError for M outside 1..3.
HullValue ConvexHullValue(const std::vector<Eigen::MatrixXd>& P, const Eigen::Ref<const Eigen::VectorXd>& x);

}  // namespace fdir::supervisor_free
