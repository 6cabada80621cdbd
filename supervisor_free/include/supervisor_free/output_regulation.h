// Chapter 6: cooperative output regulation of a heterogeneous team with local internal-model
// controllers, and its reconfiguration after actuator faults (docs/design/ch6.md).
//
// Team. N vehicles, vehicle i: x_i' = A_i x_i + B_i u_i (+ faults), y_i = C_i x_i, with
//   A_i n_i x n_i, B_i n_i x p_i, C_i m x n_i (n_i, p_i may differ per vehicle; m is common).
// Exo-system: w' = S w, v = R w, S r x r, R m x r. Graph: g_ij = 1 iff i receives y_j (and
// yhat_j) from j, g_i0 = 1 iff i measures v ("pinned"). With the in-degree Laplacian L,
//   LL = L + diag(g_i0)    (N x N; FollowerLaplacianOf(graph).L22 with the exo node as leader),
//   d_i = LL_ii = |N_i| + g_i0,
//   e_i = sum_j LL_ij y_j - g_i0 v                       (regulation error (2.23), local).
//
// Faults (faults.h, 1-based channels): V_i = usable channels (healthy + LOE), stuck channels s with
// value ubar^s, outage channels. Design matrices:
//   B_i^r = B_i(:, V_i) diag(Gamma_i on V_i)     n_i x p_i^r,     B_i^s ubar^s  (n_i, constant).
// Stuck command (6.5): u_i^r = -(B_i^r)^+ B_i^s ubar^s (least squares); the residual
// d_i = B_i^s ubar^s + B_i^r u_i^r is zero iff (6.6) holds; otherwise it is a constant disturbance,
// rejected by the internal model when 0 is in sigma(S) (ramp exo-system).
//
// Controller (6.3)-(6.4) with the gains of Theorem 6.3, x_ci = [x_ci^1 (n_i); x_ci^2 (r)]:
//   x_ci' = A_ci x_ci + B_ci e_i + Bn_i s_i,   s_i = sum_{j in N_i} yhat_j,  yhat_j = C_j x_cj^1,
//   u_i   = C_ci x_ci + u_i^r  (on V_i; zero on the lost channels),
//   A_ci = [[A_i + B_i^r C_ci^1 - d_i B_ci^1 C_i, B_i^r C_ci^2], [0, S]],
//   B_ci = [B_ci^1; B_ci^2],  Bn_i = [B_ci^1; 0],  B_ci^2 (r x m) with (S, B_ci^2) controllable.
// Vehicles exchange y_i and yhat_i only (two m-vectors); states never leave a vehicle.
//
// P1 (Theorem 6.1, local gain): A_i^a = [[A_i, 0], [d_i B_ci^2 C_i, S]], B_i^a = [B_i^r; 0],
//   Q_i^a = blkdiag(C_i' Q_i C_i, 0_r) + q_i I,  P_i = stabilising Ric(A_i^a, B_i^a, Q_i^a, R_i^r)
//   (= the max-trace solution of (6.26), Lemma 2.1),  C_ci = -(R_i^r)^-1 B_i^a' P_i,
//   R_i^r = R_i(V_i, V_i). The Gershgorin condition of Thm 6.1 is reported, never relied on: it
//   cannot hold for an unpinned vehicle (docs/design/ch6.md); stability is certified by eigenvalues.
// P2 (Theorem 6.2, observer gain, sign-corrected): X_2i = X' > 0 maximising trace X subject to
//   [[A_i'X + X A_i - kappa C_i'C_i + eta_2i I, X], [X, -eta_1^-1 I]] <= 0
//   (the thesis prints -(C'C + eta_2 I): with that sign (6.33) does not follow), with
//   eta_2i = s * 2 ||C_ci^1' R_i^r C_ci^1|| (cost scale s in (0, 1]; s = 1 is infeasible in the case
//   study), B_ci^1 = mu_i X_2i^-1 C_i', mu = diag(mu_i) the min-trace solution of
//   LL' mu + mu LL >= kappa I (6.31; one offline SDP, fault-independent).
//   The maximal-trace X is the maximal solution of the associated Riccati equation (LMI active):
//   it is unique and gives the smallest observer gain, i.e. the least stiff controller.
// Certificate: with matching plant and controller the team closed loop is block triangular,
//   sigma = sigma(Abar_1) u sigma(Abar_3),
//   Abar_1 = [[A + B^r C_c^1, B^r C_c^2], [B_c^2 Ctilde, I (x) S]],  Abar_3 = A - B_c^1 Ctilde,
//   Ctilde = (LL (x) I_m) blkdiag(C_i); block stacks over the members checked. Checked over a
//   vehicle and its in-neighbours (LL's principal sub-matrix, outsiders exogenous) or the team.
// Bound (6.38), corrected: with Abar_1' P_1 + P_1 Abar_1 = -(blkdiag(C'QC, 0) + 2 C_c' R C_c),
//   P_3 = blkdiag(X_2i / s_i), deviations a = dx, b = dx_c^1, c = dx_c^2 from the steady state
//   (a = x(t_f) + Pi w(t_f), b = Theta_1 w(t_f), c = Theta_2 w(t_f) when X_c(t_f) = 0):
//   J^ub = [a;b;c]' [[P_1^11 + 2P_3, -2P_3, P_1^12], [-2P_3, 2P_3, 0], [P_1^12', 0, P_1^22]] [a;b;c]
//   (printed: P_1^11 - P_3 and -P_3, which is not the expansion of x_2T = b - a).
// Sampled controller: over a control period h the agent holds e_i and s_i and integrates its
//   controller exactly (matrix exponential, zero_order_hold.h); the plant holds u_i. The sampled
//   team loop is certified by its spectral radius; a period it cannot take is refused with why.
//
// Every function is pure (no I/O, no global state). The design, certificate and check functions
// return a result with status and reason and do not throw for bad input or an infeasible design;
// the per-step StepRegulationController throws std::invalid_argument on a size mismatch.
#pragma once

#include <complex>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "supervisor_free/faults.h"
#include "supervisor_free/graph.h"
#include "supervisor_free/sdp.h"

namespace fdir::supervisor_free {

enum class RegulationStatus {
  kOk,               ///< solved / certified
  kBadInput,         ///< dimensions, values or graph invalid (reason names the argument)
  kNoSolution,       ///< regulator equations or an LMI/Riccati equation have no solution
  kUncertified,      ///< designed, but the eigenvalue / sampled-loop certificate failed
};
/// "ok", "bad input", "no solution", "uncertified".
const char* ToString(RegulationStatus status);

/// Plant of one vehicle.
struct RegulatedVehicle {
  Eigen::MatrixXd A;  ///< n_i x n_i
  Eigen::MatrixXd B;  ///< n_i x p_i
  Eigen::MatrixXd C;  ///< m x n_i
};

struct ExoSystem {
  Eigen::MatrixXd S;  ///< r x r, no eigenvalue with Re < 0 (Assumption 6.1)
  Eigen::MatrixXd R;  ///< m x r, (S, R) observable
};

/// The team: vehicles in Laplacian order (ascending ids of the graph), exo-system, LL.
struct RegulationTeam {
  std::vector<int> ids;                    ///< vehicle ids, Laplacian order
  std::vector<RegulatedVehicle> vehicles;  ///< N, same order
  ExoSystem exo;
  Eigen::MatrixXd LL;                      ///< N x N, L + diag(g_i0)
  Eigen::VectorXd pinning;                 ///< N, g_i0
  int m() const { return static_cast<int>(exo.R.rows()); }
  int r() const { return static_cast<int>(exo.S.rows()); }
  int size() const { return static_cast<int>(vehicles.size()); }
};

struct RegulationTeamResult {
  RegulationStatus status = RegulationStatus::kBadInput;
  std::string reason;
  RegulationTeam team;
  std::vector<std::complex<double>> LL_eigenvalues;  ///< all Re > 0 under Assumption 6.4
};

/// Validates and assembles the team. `graph.leader` is the exo node (its out-edges are the
/// pinnings); `vehicles` follow FollowerIds(graph). Refused with the reason: no leader/exo node,
/// an exo-system heard by no vehicle, LL with an eigenvalue Re <= 0 (a vehicle not reached from
/// the exo node), vehicle count or any dimension mismatch (C_i rows != rows of R), non-finite
/// entries, S with an eigenvalue in the open left half plane, (S, R) unobservable.
RegulationTeamResult MakeRegulationTeam(const Graph& graph, const std::vector<RegulatedVehicle>& vehicles,
                                        const ExoSystem& exo);

// ---------------------------------------------------------------------------------------------
// Faults seen by the design.

/// B^r, B^s ubar^s and the stuck command of one vehicle under `faults`.
struct FaultedInput {
  RegulationStatus status = RegulationStatus::kBadInput;
  std::string reason;
  ChannelSets channels;          ///< AnalyseFaults(p, faults, 1): V_i = channels.usable
  Eigen::MatrixXd Br;            ///< n x p^r, B(:, V) diag(Gamma on V)
  Eigen::VectorXd stuck_input;   ///< n, B^s ubar^s
  Eigen::VectorXd ur;            ///< p^r, least-squares solution of (6.5) (0 without stuck)
  Eigen::VectorXd residual;      ///< n, d = B^s ubar^s + B^r u^r
  double residual_norm = 0.0;    ///< ||d||_2
  bool exact = true;             ///< (6.6) holds: ||d|| <= 1e-10 max(1, ||B^s ubar^s||)
};
FaultedInput AnalyseFaultedInput(const RegulatedVehicle& vehicle, const std::vector<ActuatorFault>& faults);

// ---------------------------------------------------------------------------------------------
// Regulator equations.

/// Plant-level regulator (Francis) equations of one vehicle with the augmented exo state
/// w_a = [w; 1] (only when `disturbance` is non-zero; S_a = blkdiag(S, 0), R_a = [R, 0]):
///   X S_a = A X + B^r U + [0, disturbance],   C X = R_a,
/// steady state x = X w_a, u = U w_a (X n x r_a, U p^r x r_a): the vehicle's output equals v.
/// The minimum-norm solution is returned (unique only when p^r = m). No solution -> kNoSolution,
/// naming the eigenvalue of S_a where rank [[A - lambda I, B^r], [C, 0]] < n + m (Assumption 6.3).
struct VehicleRegulatorSolution {
  RegulationStatus status = RegulationStatus::kBadInput;
  std::string reason;
  Eigen::MatrixXd X;       ///< n x r_a
  Eigen::MatrixXd U;       ///< p^r x r_a
  double residual = 0.0;   ///< ||equations||_F at (X, U)
  bool augmented = false;  ///< r_a = r + 1
  int rank_deficient_count = 0;  ///< eigenvalues of S_a failing Assumption 6.3
};
VehicleRegulatorSolution SolveVehicleRegulatorEquations(const Eigen::Ref<const Eigen::MatrixXd>& A,
                                                        const Eigen::Ref<const Eigen::MatrixXd>& Br,
                                                        const Eigen::Ref<const Eigen::MatrixXd>& C,
                                                        const ExoSystem& exo,
                                                        const Eigen::Ref<const Eigen::VectorXd>& disturbance);

// ---------------------------------------------------------------------------------------------
// Design options and per-vehicle design.

struct RegulationWeights {
  Eigen::MatrixXd Q;  ///< m x m SPD (output weight)
  Eigen::MatrixXd R;  ///< p_i x p_i SPD diagonal (input weight, restricted to V_i)
  double q = 0.01;    ///< q_i > 0 in Q_i^a
};

/// Observer LMI form: the corrected one, or the thesis' literal (6.30) (kappa C'C with -eta_2 I).
enum class ObserverLmiForm { kCorrected, kThesis };

struct RegulationOptions {
  Eigen::MatrixXd Bc2;       ///< r x m; empty = e_r (x) 1_m' (last row ones), controllable for S in
                             ///< companion / Jordan form such as the ramp
  double eta1 = 1.01;        ///< eta_1i > 0 (thesis: > 1)
  double cost_scale = 1e-4;  ///< s in (0, 1]
  double kappa = 0.0;        ///< > 0, the (6.31) scale
  ObserverLmiForm observer_form = ObserverLmiForm::kCorrected;
  double min_decay = 1e-6;   ///< certified iff max Re eig < -min_decay
  double lmi_epsilon = 1e-8; ///< X - eps I >= 0 in P2
  SdpOptions sdp;
};

/// Local gains of one vehicle (P1 + P2 + stuck command), before the certificate.
struct VehicleRegulatorDesign {
  RegulationStatus status = RegulationStatus::kBadInput;
  std::string reason;
  FaultedInput input;             ///< B^r, u^r, residual
  VehicleRegulatorSolution regulator;  ///< plant-level regulator equations with B^s ubar^s
  double degree = 0.0;            ///< d_i
  double mu = 0.0;                ///< mu_i
  Eigen::MatrixXd Aa, Ba;         ///< (n + r) x (n + r), (n + r) x p^r
  Eigen::MatrixXd P;              ///< (n + r) x (n + r), P1
  Eigen::MatrixXd Cc1, Cc2;       ///< p^r x n, p^r x r
  double eta2 = 0.0;              ///< s 2 ||Cc1' R^r Cc1||
  Eigen::MatrixXd X2;             ///< n x n, P2
  double observer_lmi_max_eig = 0.0;  ///< lambda_max of the P2 LMI at X2 (<= ~0)
  Eigen::MatrixXd Bc1;            ///< n x m
  Eigen::MatrixXd Bc2;            ///< r x m
  SdpSolution observer_sdp;
  double cost_scale = 1.0;        ///< s used for P_3
  double solve_us = 0.0;
  bool ok() const { return status == RegulationStatus::kOk; }
};

/// P1 alone: C_ci from the augmented ARE. Fills Aa, Ba, P, Cc1, Cc2 of a design whose `input`
/// and `degree` are set; status kNoSolution if no stabilising ARE solution exists.
/// (Exposed for tests; DesignVehicleRegulator calls it.)
void DesignLocalGain(const RegulatedVehicle& vehicle, const ExoSystem& exo, const RegulationWeights& weights,
                     const RegulationOptions& options, VehicleRegulatorDesign& design);

/// P2 alone: X_2i and B_ci^1 for the given C_ci^1 (eta_2 from it). kNoSolution when the LMI is
/// infeasible at this kappa (the reason says: raise kappa or lower the cost scale).
void DesignObserverGain(const RegulatedVehicle& vehicle, const RegulationWeights& weights,
                        const RegulationOptions& options, VehicleRegulatorDesign& design);

/// The smallest kappa at which the P2 LMI is feasible for this C_ci^1 (one SDP in (X, kappa)).
struct ObserverScaleResult {
  RegulationStatus status = RegulationStatus::kBadInput;
  std::string reason;
  double kappa_min = 0.0;
};
ObserverScaleResult MinimumObserverScale(const RegulatedVehicle& vehicle, const Eigen::Ref<const Eigen::MatrixXd>& Cc1,
                                         const Eigen::Ref<const Eigen::MatrixXd>& Rr, const RegulationOptions& options);

/// mu of (6.31): min trace mu s.t. LL' mu + mu LL >= kappa I, mu diagonal.
struct PinningScaleResult {
  RegulationStatus status = RegulationStatus::kBadInput;
  std::string reason;
  Eigen::VectorXd mu;       ///< N
  double min_eig = 0.0;     ///< lambda_min(LL' mu + mu LL) (>= kappa (1 - 1e-6))
};
PinningScaleResult SolvePinningScale(const Eigen::Ref<const Eigen::MatrixXd>& LL, double kappa);

/// Vehicle i's design (P1, stuck command, regulator equations, P2) under `faults`.
VehicleRegulatorDesign DesignVehicleRegulator(const RegulationTeam& team, int index,
                                              const std::vector<ActuatorFault>& faults,
                                              const RegulationWeights& weights, double mu,
                                              const RegulationOptions& options);

// ---------------------------------------------------------------------------------------------
// Controller (6.3)-(6.4).

struct RegulationController {
  Eigen::MatrixXd Ac;     ///< rho x rho, rho = n_i + r
  Eigen::MatrixXd Be;     ///< rho x m, multiplies e_i
  Eigen::MatrixXd Bn;     ///< rho x m, multiplies s_i = sum_{j in N_i} yhat_j
  Eigen::MatrixXd Cc;     ///< p_i x rho, zero rows on lost channels
  Eigen::VectorXd ur;     ///< p_i, u^r on V_i, zero elsewhere
  Eigen::MatrixXd Chat;   ///< m x rho, [C_i 0]: yhat_i = Chat x_ci
  int n = 0, r = 0;
};
/// Controller of a design (status must be kOk; otherwise an empty controller).
RegulationController MakeRegulationController(const RegulatedVehicle& vehicle, const VehicleRegulatorDesign& design);

/// The controller integrated exactly over the period h with e_i and s_i held:
///   x_c(k+1) = Phi x_c(k) + Ge e_i(k) + Gn s_i(k),  u_i(k) = Cc x_c(k) + ur.
struct SampledRegulationController {
  RegulationStatus status = RegulationStatus::kBadInput;
  std::string reason;
  Eigen::MatrixXd Phi, Ge, Gn;  ///< rho x rho, rho x m, rho x m
  Eigen::MatrixXd Cc;           ///< p_i x rho
  Eigen::VectorXd ur;           ///< p_i
  Eigen::MatrixXd Chat;         ///< m x rho
  double h = 0.0;
  double stiffness = 0.0;       ///< max |eig(Ac)| (h * stiffness is what explicit methods face)
};
SampledRegulationController DiscretizeRegulationController(const RegulationController& controller, double h);

/// One period of the sampled controller. @param xc rho (updated), returns u_i (p_i).
Eigen::VectorXd StepRegulationController(const SampledRegulationController& c, Eigen::VectorXd& xc,
                                         const Eigen::Ref<const Eigen::VectorXd>& e,
                                         const Eigen::Ref<const Eigen::VectorXd>& s);

// ---------------------------------------------------------------------------------------------
// Closed loop, certificate, bound.

/// What the plant of a vehicle really does (may differ from its controller's design before a
/// reconfiguration): effectiveness per channel (0 on outage/stuck) and the stuck values.
struct TruePlantInput {
  Eigen::MatrixXd B_eff;       ///< n_i x p_i, B diag(gamma) (EffectiveInputMatrix)
  Eigen::VectorXd stuck_input; ///< n_i, B(:, stuck) ubar
};
/// From a fault list (AnalyseFaults(p, faults, 1)); *reason is empty if valid, else says why
/// (then the result is the healthy plant).
TruePlantInput MakeTruePlantInput(const RegulatedVehicle& vehicle, const std::vector<ActuatorFault>& faults,
                                  std::string* reason);
/// The plant a design assumes (its own fault estimate): what neighbours' checks use for it.
TruePlantInput PlantAssumedBy(const RegulatedVehicle& vehicle, const VehicleRegulatorDesign& design);

/// Continuous team closed loop over `members` (Laplacian indices; LL restricted to them, the
/// others exogenous and dropped): state z = col over members of [x_i; x_ci],
///   z' = M z + Nw w + c.
struct RegulationClosedLoop {
  RegulationStatus status = RegulationStatus::kBadInput;
  std::string reason;
  std::vector<int> members;
  std::vector<Eigen::Index> offset;  ///< start of member k's block in z
  Eigen::MatrixXd M;                 ///< dim z x dim z
  Eigen::MatrixXd Nw;                ///< dim z x r
  Eigen::VectorXd c;                 ///< dim z
  Eigen::MatrixXd Cy;                ///< |members| m x dim z: stacked y_i
  Eigen::MatrixXd E;                 ///< |members| m x dim z: stacked e_i (w part in Ew)
  Eigen::MatrixXd Ew;                ///< |members| m x r
  Eigen::MatrixXd Cu;                ///< sum p_i x dim z: stacked commanded u_i (ur in uc)
  Eigen::VectorXd uc;                ///< sum p_i
};
RegulationClosedLoop BuildRegulationClosedLoop(const RegulationTeam& team,
                                               const std::vector<RegulationController>& controllers,
                                               const std::vector<TruePlantInput>& plants,
                                               const std::vector<int>& members);

/// Eigenvalue certificate of the designs over `members` (a vehicle and its neighbours, or all).
struct RegulationCertificate {
  RegulationStatus status = RegulationStatus::kBadInput;
  std::string reason;
  double abar1_margin = 0.0;  ///< max Re eig(Abar_1)
  double abar3_margin = 0.0;  ///< max Re eig(Abar_3)
  double margin = 0.0;        ///< max of both
  double stiffness = 0.0;     ///< max |eig| of Abar_1 and Abar_3
  bool certified() const { return status == RegulationStatus::kOk; }
};
RegulationCertificate CertifyRegulation(const RegulationTeam& team, const std::vector<VehicleRegulatorDesign>& designs,
                                        const std::vector<int>& members, double min_decay = 1e-6);

/// members = {index} u N_index (in-neighbours), ascending.
std::vector<int> LocalMembers(const RegulationTeam& team, int index);

/// Sampled team loop at period h (plant ZOH, controllers exact over h with held e_i, s_i):
///   z(k+1) = Md z(k) + Nd w(k) + cd; certified iff rho(Md) < 1 - margin.
struct SampledLoopCheck {
  RegulationStatus status = RegulationStatus::kBadInput;
  std::string reason;
  double h = 0.0;
  double spectral_radius = 0.0;
  double continuous_margin = 0.0;  ///< max Re eig(M) of the same loop
  bool certified() const { return status == RegulationStatus::kOk; }
};
SampledLoopCheck CheckControlPeriod(const RegulationTeam& team, const std::vector<RegulationController>& controllers,
                                    const std::vector<TruePlantInput>& plants, const std::vector<int>& members,
                                    double h, double margin = 1e-9);

/// Steady state z_ss = Z w_a of a Hurwitz closed loop (Z S_a = M Z + [Nw, c], w_a = [w; 1] when
/// c != 0): the network regulator equations (6.17)-(6.18) in the sign x_ss = +Z w (thesis: -Pi).
/// Also reports max |e_ss| per unit w (must be ~0: output regulation).
struct TeamRegulatorSolution {
  RegulationStatus status = RegulationStatus::kBadInput;
  std::string reason;
  Eigen::MatrixXd Z;             ///< dim z x r_a
  bool augmented = false;
  double regulation_residual = 0.0;  ///< ||E Z + [Ew, 0]||_max: e_ss per unit w_a
};
TeamRegulatorSolution SolveTeamRegulatorEquations(const RegulationClosedLoop& loop, const ExoSystem& exo);

/// Cost bound of Theorem 6.3 for the designs (all members = whole team).
struct RegulationBound {
  RegulationStatus status = RegulationStatus::kBadInput;
  std::string reason;
  Eigen::MatrixXd P1;      ///< Abar_1 Lyapunov solution, (sum n_i + N r) square
  Eigen::MatrixXd P3;      ///< blkdiag(X_2i / s_i)
  double bound = 0.0;      ///< corrected (6.38) at the given deviation
  double thesis_bound = 0.0;  ///< the printed (6.38) matrix at the same deviation
};
/// @param deviation z - z_ss at t_f (layout of BuildRegulationClosedLoop over all vehicles).
RegulationBound ComputeRegulationBound(const RegulationTeam& team, const std::vector<VehicleRegulatorDesign>& designs,
                                       const std::vector<RegulationWeights>& weights,
                                       const Eigen::Ref<const Eigen::VectorXd>& deviation);

/// The exact cost J = int_0^inf (dy'Q dy + du'R du) of the loop from deviation dz (Lyapunov
/// equation of M); Q_i, R_i of `weights` (R restricted by the commanded channels, lost rows 0).
struct RegulationCost {
  RegulationStatus status = RegulationStatus::kBadInput;
  std::string reason;
  double J = 0.0;
};
RegulationCost ExactRegulationCost(const RegulationClosedLoop& loop, const std::vector<RegulationWeights>& weights,
                                   const Eigen::Ref<const Eigen::VectorXd>& deviation);

// ---------------------------------------------------------------------------------------------
// Team design and on-line reconfiguration.

/// Literal Gershgorin test of Theorem 6.1 (informative): lhs_i = (lambda_min(Q_2i) + q_i) / alpha_i,
/// rhs_i = gamma_i^-1 / beta sum_{j in N_i} ||B_ci^2a C_j^a||^2 with the most favourable admissible
/// gamma_i = ||B_i^a R^-1 B_i^a'|| / d_i, alpha_i = lambda_max(P_i), beta = min_i lambda_min(P_i).
struct GershgorinRow {
  double lhs = 0.0, rhs = 0.0;
  bool holds = false;
};

struct TeamRegulationDesign {
  RegulationStatus status = RegulationStatus::kBadInput;
  std::string reason;
  double kappa = 0.0;
  PinningScaleResult mu;
  std::vector<VehicleRegulatorDesign> designs;
  std::vector<RegulationController> controllers;
  RegulationCertificate certificate;   ///< whole team (the central check of the network)
  std::vector<GershgorinRow> gershgorin;
  double solve_ms = 0.0;
  bool ok() const { return status == RegulationStatus::kOk; }
};
/// Designs every vehicle under its fault list (empty = healthy) and certifies the team.
/// options.kappa must be > 0.
TeamRegulationDesign DesignTeamRegulation(const RegulationTeam& team,
                                          const std::vector<std::vector<ActuatorFault>>& faults,
                                          const std::vector<RegulationWeights>& weights,
                                          const RegulationOptions& options);

/// kappa = factor * max over vehicles and fault configurations of MinimumObserverScale (each
/// configuration's C_ci^1 from P1). configurations[k][i] = faults of vehicle i in configuration k.
struct KappaChoice {
  RegulationStatus status = RegulationStatus::kBadInput;
  std::string reason;
  double kappa = 0.0;
  double kappa_min = 0.0;
};
KappaChoice ChooseObserverScale(const RegulationTeam& team,
                                const std::vector<std::vector<std::vector<ActuatorFault>>>& configurations,
                                const std::vector<RegulationWeights>& weights, const RegulationOptions& options,
                                double factor = 2.0);

/// On-line reconfiguration of vehicle `index` from its FDI report (faults), neighbours unchanged:
/// P1, stuck command, regulator equations, P2 with the team's fixed kappa and mu_index, then the
/// certificate over the vehicle and its neighbours and, when h > 0, the sampled loop at h over the
/// same members. status kOk = apply `design`; otherwise keep the current gains (reason says why).
struct RegulationReconfiguration {
  RegulationStatus status = RegulationStatus::kBadInput;
  std::string reason;
  VehicleRegulatorDesign design;
  RegulationController controller;
  RegulationCertificate certificate;
  SampledLoopCheck sampled;
  double solve_us = 0.0;
  bool ok() const { return status == RegulationStatus::kOk; }
};
RegulationReconfiguration ReconfigureRegulationVehicle(const RegulationTeam& team, const TeamRegulationDesign& current,
                                                       int index, const std::vector<ActuatorFault>& faults,
                                                       const RegulationWeights& weights,
                                                       const RegulationOptions& options, double h);

// ---------------------------------------------------------------------------------------------
// The bound (6.38) along a mission (what fdir_design prints for a chapter-6 scenario).

/// One fault of a mission: vehicle `index` (Laplacian order) gets `fault` at t; the FDI reports it
/// at t_report >= t, and the vehicle then re-designs with every fault reported to it so far.
struct RegulationFaultEvent {
  int index = 0;
  ActuatorFault fault;
  double t = 0.0;
  double t_report = 0.0;
};

/// The corrected bound (6.38), the printed one and the exact cost J^f of the continuous loop in
/// force after the last report, from one deviation point.
struct RegulationBoundPoint {
  double t = 0.0;             ///< where the deviation is taken
  double bound = 0.0;         ///< corrected (6.38)
  double thesis_bound = 0.0;  ///< printed (6.38)
  double exact = 0.0;         ///< J^f = int_t^inf (dy'Q dy + du'R du) of the linear loop
};

/// The mission of the continuous model: healthy team from (x0, X_c = 0, w0) at t = 0; each fault
/// acts on the plant at its t; at each report the vehicle re-designs (ReconfigureRegulationVehicle at
/// period h, keeping its controller state); the loop is propagated exactly (one matrix exponential
/// per segment, w' = S w alongside). The bound is taken for the loop in force after the last report,
/// at two points:
///   thesis_point:  t = t_f (the first fault; 0 without faults), x(t_f) of the model, X_c(t_f) = 0
///                  (the thesis' choice, which ignores the report delay);
///   reached_point: t = t_r (the last report), the model's z(t_r) with its controller states: the
///                  cost-to-go of the reconfigured loop from where the delay left it.
/// Deviations are from the steady state of the final loop (SolveTeamRegulatorEquations).
/// status: kOk; kBadInput (sizes, a report before its fault); kUncertified (a re-design refused, or
/// the final Abar_1 not Hurwitz: no bound); kNoSolution (a Lyapunov/Sylvester equation failed).
struct MissionRegulationBound {
  RegulationStatus status = RegulationStatus::kBadInput;
  std::string reason;
  double t_fault = 0.0;
  double t_reconfigured = 0.0;
  std::vector<int> reconfigured;  ///< Laplacian indices that re-designed, in report order
  RegulationBoundPoint thesis_point, reached_point;
};
/// @param x0 per vehicle (Laplacian order) the initial plant state, n_i; w0 the exo state, r.
MissionRegulationBound MissionBound(const RegulationTeam& team, const TeamRegulationDesign& healthy,
                                    const std::vector<RegulationFaultEvent>& events,
                                    const std::vector<RegulationWeights>& weights, const RegulationOptions& options,
                                    const std::vector<Eigen::VectorXd>& x0, const Eigen::Ref<const Eigen::VectorXd>& w0,
                                    double h);

}  // namespace fdir::supervisor_free
