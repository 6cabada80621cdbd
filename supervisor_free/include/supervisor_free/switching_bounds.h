// Chapter 5 cost upper bounds that need only design data (docs/design/ch5.md §4). Pure functions.
//
//   b_m = max_k ||L21^k (x) B^a||_2 = max_k ||L21^k||_2 ||B^a||_2,   u_0M >= sup ||u_0||
// Quadratic (Lemma 5.3), horizon T - t_s:
//   J1^{ub-quad} = V_q(ebar^a(t_s)) + Delta^quad,  V_q = ebar^a' (I_N (x) P^a) ebar^a
//   Delta^quad <= (T - t_s) lambda_min(Q^a) G_q e_max,   G_q = 2 lambda_max(P^a) b_m u_0M / lambda_min(Q^a)
//   e_max = max{G_q, (lambda_max(P^a) / lambda_min(P^a))^{1/2} ||ebar^a(t_s)||}
// Convex hull (Lemma 5.4):
//   J1^{ub-con} = gamma^-1 (V_c(ebar^a(t_s)) + Delta^con),  V_c = min_theta x' P(theta)^-1 x
//   Delta^con <= (T - t_s) gamma lambda_min(Qbar) G_c e_max,  G_c = 2 u_0M b_m p~ / (gamma lambda_min(Qbar)),
//   p~ = (min_l lambda_min P^l)^-1,  e_max = max{G_c, (max_l lambda_max P^l / min_l lambda_min P^l)^{1/2} ||x||}
//   (ratio printed inverted in the thesis -- [I]).
// Local part (Lemma 5.6): V_i^f = eta^f' P_i^r eta^f (faulty), eta^h' P^h eta^h (healthy).
// These bounds ignore the B_w disturbance and the interval [t_f, t_r) (docs/design/ch5.md §6.6).
#pragma once

#include <Eigen/Dense>

#include "supervisor_free/convex_hull.h"
#include "supervisor_free/quadratic_switching.h"
#include "supervisor_free/switching.h"

namespace fdir::supervisor_free {

/// b_m over the graphs of the topology.
double LeaderInputCouplingNorm(const AugmentedModel& model, const SwitchingTopology& topology);

/// V_q = sum_i x_i' P^a x_i. @param Pa n_a x n_a, @param x N n_a.
double QuadraticLyapunovValue(const Eigen::Ref<const Eigen::MatrixXd>& Pa, const Eigen::Ref<const Eigen::VectorXd>& x);

struct QuadraticCostBound {
  double V = 0.0;            ///< V_q(ebar^a(t_s))
  double G = 0.0;            ///< G_q (ultimate bound radius of ||ebar^a||)
  double e_max = 0.0;
  double delta_bound = 0.0;  ///< a-priori bound of Delta^quad
  double J1 = 0.0;           ///< V + delta_bound
};

/// @param x ebar^a(t_s) (N n_a), @param u0M >= 0, @param horizon T - t_s >= 0.
QuadraticCostBound QuadraticSwitchingCostBound(const AugmentedModel& model, const SwitchingTopology& topology,
                                               const QuadraticSwitchingDesign& design,
                                               const Eigen::Ref<const Eigen::VectorXd>& x, double u0M, double horizon);

struct HullCostBound {
  double V = 0.0;            ///< V_c(ebar^a(t_s))
  Eigen::VectorXd theta;     ///< minimiser
  double p_tilde = 0.0;
  double G = 0.0;            ///< G_c
  double e_max = 0.0;
  double delta_bound = 0.0;  ///< a-priori bound of Delta^con
  double J1 = 0.0;           ///< (V + delta_bound) / gamma
};

HullCostBound ConvexHullCostBound(const AugmentedModel& model, const SwitchingTopology& topology,
                                  const ConvexHullDesign& design, const Eigen::Ref<const Eigen::VectorXd>& x,
                                  double u0M, double horizon);

/// eta' P eta (V_i^f with P_i^r and eta^f, or the healthy term with P^h and eta^h).
double LocalLyapunovValue(const Eigen::Ref<const Eigen::MatrixXd>& P, const Eigen::Ref<const Eigen::VectorXd>& eta);

}  // namespace fdir::supervisor_free
