// Chapter 4: H-infinity consensus through virtual auxiliary systems (Theorem 4.1), the healthy
// design H1-H8 and the per-agent law (docs/design/ch4.md §2-§4).
//
// Model of every agent (identical agents), dimensions n states, m inputs, q outputs, p disturbances:
//   x_i' = A x_i + B h_i + B_w w_i,  y_i = C x_i        A n x n, B n x m, C q x n, B_w n x p (p >= 1)
// Each follower i runs a disturbance-free copy of the nominal model (its virtual auxiliary system)
//   x_i^a' = A x_i^a + B u_i^a,   e_i^a = sum_{j in N_i} (x_i^a - x_j^a) + g_i0 (x_i^a - x_0)
// and applies
//   s_i = K e_i^a,  u_i^a = c2i K e_i^a + c_i0 sat(s_i / phi),  u_i = c1 K xi_i + u_i^a,  xi_i = x_i - x_i^a.
// sat is the componentwise clip to [-1, 1]: a boundary layer of width phi = eps_L ||K||_2 replaces
// the thesis' sgn (which makes u^a jump by +-c_i0 every sample in discrete time); eps_L = 0 gives the
// literal sgn (sgn(0) = 0).
//
// Healthy design (all offline, O(N^3 + n^3) plus a bisection of ARE solves):
//   H1  L21 = -col(g_i0), L22 = diag(d_i) - [g_ij] (d_i = L22(i,i), leader link included); all
//       eig(L22) in Re > 0 (spanning tree rooted at the leader), d0* = sum g_i0, lambda_m = lambda_min(L22'L22).
//   H2  C2 = diag(c2i) > 0, c3 > 0 with C2 L22' + L22 C2 > c3 I (4.22):
//       closed form y = L22^-1 1, x = L22^-T 1, c2i = y_i / x_i (always feasible for an M-matrix),
//       or the SDP max c3 s.t. C2 L22' + L22 C2 - c3 I >= 0, 0 <= c2i <= 1;
//       c3 <- (1 - shrink) lambda_min(C2 L22' + L22 C2); then (C2, c3) <- s (C2, c3), s = c3*/c3
//       ((4.22) is homogeneous; c3* is the bandwidth knob).
//   H3  c1 = c3 / 2, c4^-1 = max{1, 1/(N lambda_m)} (the theorem's form).
//   H4  P > 0 from the H-infinity-type ARE  A'P + PA - P S P + (d0* + eps_Q) I = 0,
//       S = c3 B B' - 2 gamma^-2 c4^-1 B_w B_w' (indefinite); then (4.24)
//       A'P + PA - c3 P B B' P + 2 gamma^-2 c4^-1 P B_w B_w' P + d0* I = -eps_Q I < 0.
//       gamma_min = smallest gamma with a stabilising P > 0 (geometric bisection); gamma = factor * gamma_min
//       or the caller's gamma (refused below gamma_min).
//   H5  K = -B'P (m x n), K1 = c1 K, K2i = c2i K.
//   H6  u0M >= sup ||u_0||_inf (given by the caller, e.g. LeaderInputBound).
//   H7  c0 = L22^-1 (d0* u0M + delta0) 1: the componentwise-minimal solution of L22 c0 > d0* u0M 1
//       (4.25); positive because L22^-1 >= 0 entrywise.
//   H8  certificate: P > 0, the (4.24) residual < 0, A + B K1 Hurwitz (xi loop, 4.29),
//       I (x) A + (L22 C2) (x) (B K) Hurwitz (linear part of 4.13), c0 > 0, L22 c0 - d0* u0M 1 > 0.
// Guarantee claimed by Theorem 4.1: sum_i int ||x_i - x_0||^2 <= gamma^2 sum_i int (||w_i||^2 + ||w_0||^2).
//
// Bad input (no spanning tree, B_w in Im B, gamma < gamma_min, ...) gives a status with the reason;
// nothing here throws for a property of the data.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Dense>

#include "supervisor_free/certification.h"
#include "supervisor_free/graph.h"
#include "supervisor_free/sdp.h"

namespace fdir::supervisor_free {

/// Outcome of a chapter-4 design step.
enum class HinfStatus {
  kOk,                   ///< designed and certified
  kInvalidInput,         ///< dimensions, non-finite data, a parameter out of range
  kNoSpanningTree,       ///< some eigenvalue of L22 has Re <= 0
  kMatchedDisturbance,   ///< B_w has a column in Im B (refused, see docs/design/ch4.md §6.10)
  kGammaBelowMinimum,    ///< the requested gamma < gamma_min: the ARE has no stabilising P > 0
  kRiccatiFailed,        ///< no gamma gives a stabilising P > 0 ((A, B) not stabilisable)
  kLmiInfeasible,        ///< the SDP reported no solution / numerical trouble
  kCertificateFailed,    ///< designed, but a check of H8 / R9 failed: not to be used
};
/// "ok", "invalid input", "no spanning tree", "matched disturbance", "gamma below minimum",
/// "riccati failed", "lmi infeasible", "certificate failed".
const char* ToString(HinfStatus status);

/// The agent model of chapter 4.
struct HinfModel {
  Eigen::MatrixXd A;   ///< n x n
  Eigen::MatrixXd B;   ///< n x m
  Eigen::MatrixXd C;   ///< q x n (the output z = C xi is matched after a fault)
  Eigen::MatrixXd Bw;  ///< n x p, p >= 1
};

/// "" when the model is usable, else the reason (dimensions, non-finite, p = 0, B_w in Im B).
std::string HinfModelProblem(const HinfModel& model);

enum class CouplingMethod { kClosedForm, kSdp };  ///< H2

struct HinfHealthyOptions {
  CouplingMethod coupling = CouplingMethod::kClosedForm;
  double c3_target = 1e6;     ///< c3* (bandwidth scaling); <= 0 keeps the unscaled (C2, c3)
  double c3_shrink = 1e-3;    ///< c3 <- (1 - shrink) lambda_min, keeps (4.22) strict
  double epsilon_Q = 0.05;    ///< ARE constant (d0* + eps_Q) I: (4.24) residual -eps_Q I
  double gamma = 0.0;         ///< > 0: this gamma (must be >= gamma_min); 0: gamma_factor * gamma_min
  double gamma_factor = 1.5;  ///< > 1
  double gamma_rel_tol = 1e-3;  ///< bisection stops at gamma_hi / gamma_lo < 1 + tol
  double u0_bound = 0.0;      ///< u0M > 0 (H6), required
  double delta0 = 0.05;       ///< H7 margin, > 0
  double layer_epsilon = 0.01;  ///< eps_L >= 0 (0: exact sgn)
  double min_decay = kDefaultMinDecay;
  SdpOptions sdp;
};

/// gamma_min of H4 for given c3, c4^-1, d0*, eps_Q: the smallest gamma at which SolveHinfRiccati
/// succeeds (stabilising, P > 0, (4.24) negative), by a geometric bisection to rel_tol.
struct GammaMinimum {
  HinfStatus status = HinfStatus::kRiccatiFailed;
  std::string reason;
  double gamma_min = 0.0;  ///< smallest gamma found feasible (upper end of the final bracket)
  double gamma_infeasible = 0.0;  ///< lower end of the final bracket (0 if none found)
  int solves = 0;
};
GammaMinimum HinfGammaMinimum(const HinfModel& model, double c3, double c4_inv, double d0_star, double epsilon_Q,
                              double rel_tol = 1e-3);

/// The H4 ARE at one gamma: P (n x n), or a status with the reason.
struct HinfRiccati {
  HinfStatus status = HinfStatus::kRiccatiFailed;
  std::string reason;
  Eigen::MatrixXd P;
  double P_min_eig = 0.0;
  double inequality_max_eig = 0.0;  ///< lambda_max of the (4.24) left side (< 0 required)
  double closed_loop_max_real = 0.0;  ///< max Re eig(A - S P)
};
HinfRiccati SolveHinfRiccati(const HinfModel& model, double c3, double c4_inv, double d0_star, double epsilon_Q,
                             double gamma);

/// What one follower needs at run time (i = its Laplacian index).
struct HinfAgentGains {
  Eigen::MatrixXd K;        ///< m x n, -B'P
  Eigen::MatrixXd K1;       ///< m x n, c1 K
  double c2 = 0.0;          ///< c2i
  double c0 = 0.0;          ///< c_i0
  double layer_width = 0.0; ///< phi (0: exact sgn)
};

struct HinfHealthyCertificate {
  double P_min_eig = 0.0;
  double riccati_inequality_max_eig = 0.0;  ///< (4.24), < 0
  double xi_loop_max_real = 0.0;            ///< A + B K1
  Certificate auxiliary_loop;               ///< I (x) A + (L22 C2) (x) (B K)
  double c0_min = 0.0;                      ///< > 0
  double l22_margin = 0.0;                  ///< min_i (L22 c0 - d0* u0M 1)_i, > 0
  double coupling_margin = 0.0;             ///< lambda_min(C2 L22' + L22 C2) - c3, > 0
  bool certified = false;
};

struct HinfHealthyDesign {
  HinfStatus status = HinfStatus::kInvalidInput;
  std::string reason;  ///< empty when kOk
  // H1
  std::vector<int> ids;  ///< follower ids; Laplacian index k is ids[k]
  Eigen::VectorXd L21;   ///< N
  Eigen::MatrixXd L22;   ///< N x N
  double d0_star = 0.0;
  double lambda_m = 0.0;
  // H2, H3
  Eigen::VectorXd c2;    ///< N
  double c3 = 0.0, c1 = 0.0, c4_inv = 0.0;
  // H4, H5
  GammaMinimum gamma_search;
  double gamma = 0.0;
  Eigen::MatrixXd P;     ///< n x n
  Eigen::MatrixXd K;     ///< m x n
  Eigen::MatrixXd K1;    ///< m x n
  // H6, H7
  double u0_bound = 0.0;
  Eigen::VectorXd c0;    ///< N
  double layer_width = 0.0;
  // H8
  HinfHealthyCertificate certificate;
  double solve_ms = 0.0;
  bool ok() const { return status == HinfStatus::kOk; }
  /// Gains of follower `index` (0-based Laplacian index). @pre ok().
  HinfAgentGains AgentGains(int index) const;
};

/// H1-H8 for `graph` (leader-follower, directed or not). Never throws for a property of the data.
HinfHealthyDesign DesignHinfHealthy(const HinfModel& model, const Graph& graph, const HinfHealthyOptions& options);

/// sat(s / phi) componentwise (phi > 0), sgn(s) for phi = 0 (sgn(0) = 0).
Eigen::VectorXd BoundaryLayerSign(const Eigen::Ref<const Eigen::VectorXd>& s, double phi);

/// u_i^a = c2i K e + c_i0 sat(K e / phi) (m) for the auxiliary consensus error e (n).
Eigen::VectorXd AuxiliaryInput(const HinfAgentGains& gains, const Eigen::Ref<const Eigen::VectorXd>& e_a);

/// e_i^a = sum_j (x_i^a - x_j^a) + g_i0 (x_i^a - x_0) (n). @param neighbours auxiliary states of N_i,
/// @param leader x_0 when pinned (nullptr otherwise).
Eigen::VectorXd AuxiliaryConsensusError(const Eigen::Ref<const Eigen::VectorXd>& x_a,
                                        const std::vector<Eigen::VectorXd>& neighbours, const Eigen::VectorXd* leader);

/// Leader law u_0 = K0 x_0 + F0 r with K0 = K1 and F0 = Gamma - K0 Pi, (Pi, Gamma) the minimum-norm
/// solution of A Pi + B Gamma = 0, C Pi = I (x_0 = Pi r is then an equilibrium for constant r).
struct LeaderLaw {
  Eigen::MatrixXd K0;  ///< m x n
  Eigen::MatrixXd F0;  ///< m x q
  Eigen::MatrixXd Pi;  ///< n x q
  double regulator_residual = 0.0;  ///< ||[A Pi + B Gamma; C Pi - I]||
};
LeaderLaw MakeLeaderLaw(const HinfModel& model, const Eigen::Ref<const Eigen::MatrixXd>& K0);

/// H6: margin * max_t ||u_0(t)||_inf over the disturbance-free leader run from x0 tracking the
/// piecewise-linear reference (times t_k, outputs y_k, q each), exact ZOH at dt up to `duration`.
double LeaderInputBound(const HinfModel& model, const LeaderLaw& law, const Eigen::Ref<const Eigen::VectorXd>& x0,
                        const std::vector<double>& t, const std::vector<Eigen::VectorXd>& y, double dt,
                        double duration, double margin = 1.2);

/// Sampled-data check (docs/design/ch4.md §5): the agent runs its law once per period h with the
/// command held and the auxiliary systems advanced by the exact ZOH. Inside the boundary layer the
/// auxiliary error obeys e_{k+1} = (I (x) Ad + (L22 C_eff) (x) (Bd K)) e_k, C_eff = C2 + C0/phi;
/// the xi loop is Ad + Bd K1. Spectral radii < 1 are required for all three.
struct SampledDataCheck {
  double h = 0.0;
  double xi_loop_radius = 0.0;
  double auxiliary_radius = 0.0;  ///< outside the layer (C_eff = C2)
  double layer_radius = 0.0;      ///< inside the layer (C_eff = C2 + C0/phi); 0 when phi = 0
  bool ok() const { return xi_loop_radius < 1.0 && auxiliary_radius < 1.0 && layer_radius < 1.0; }
};
SampledDataCheck CheckSampledData(const HinfModel& model, const HinfHealthyDesign& design, double h);

/// Largest h in [h_min, h_max] with CheckSampledData ok (bisection; stable for small h assumed),
/// 0 if h_min already fails.
double MaxControlPeriod(const HinfModel& model, const HinfHealthyDesign& design, double h_min = 1e-5,
                        double h_max = 1.0);

}  // namespace fdir::supervisor_free
