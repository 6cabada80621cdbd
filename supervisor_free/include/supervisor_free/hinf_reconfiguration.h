// Chapter 4: on-line reconfiguration of a faulty follower by the geometric approach (Theorem 4.2,
// the Algorithm of §4.2.1), procedure R1-R10 of docs/design/ch4.md §4. Runs inside the faulty agent
// after its FDI report; the auxiliary system and the neighbours are untouched.
//
// Fault sets (faults.h, 1-based actuators): O outage (h = 0), S stuck (h = u_s), R the rest with
// estimated effectiveness Gamma_hat (1 = healthy). n states, m inputs, m_r = |R|, nu = dim V*.
//   R1  Bhat_r = B(:, R) diag(Gamma_hat_R) (n x m_r),  B_s = B(:, S) (n x m_s).
//   R2  V* = largest (A, Im Bhat_r)-controlled-invariant subspace in Ker C (subspace.h).
//   R3  T = [T1 T2] orthogonal, T1 a basis of V* (n x nu), T2 of V*⊥; C T1 = 0 checked.
//   R4  Abar = T'AT = [A11 A12; A21 A22], Bbar_r = T'Bhat_r = [B1r; B2r], Bbar = T'B = [B1; B2],
//       T'B_w = [W1; W2].
//   R5  K2r (m_r x m): B2r K2r = B2 (4.44) with the remaining freedom spent on min ||Bhat_r K2r - B||_F:
//       K2r = K_p + N (Bhat_r N)^+ (B - Bhat_r K_p), K_p = B2r^+ B2, N = Ker B2r. When (4.44) has no
//       solution (Case II) K_p is its least-squares solution and exact_matching = false.
//   R6  u^C (m_r): Bhat_r u^C = -B_s u_s_hat (4.36) by the stuck compensation of chapter 3
//       (stuck_compensation.h: exact least squares when Assumption 4.3 holds, else the l1-optimal
//       residual; stuck_exact says which).
//   R7  the SDP (4.45) = (4.54) + (4.47) in X1 (nu x nu), X2, Y1 (m_r x nu), Y2, alpha:
//         max alpha  s.t.  [Theta X; X -I] <= -strict I,  A21 X1 + B2r_s Y1 = 0,
//         Theta1 = A11 X1 + X1 A11' + B1r_s Y1 + Y1'B1r_s' + alpha W1 W1'
//         Theta2 = A12 X2 + B1r_s Y2 + alpha W1 W2'
//         Theta3 = A22 X2 + X2 A22' + B2r_s Y2 + Y2'B2r_s' + alpha W2 W2'
//       regularised (the working variant; the literal supremum is not attained, gains grow without
//       bound): B_r_s = sigma_u Bbar_r, Y'Y <= y_b I, X1, X2 >= x_lo I. Literal: sigma_u = 1, no gain
//       bound, X >= strict I. The equality is eliminated (x = Ker(E) z) before CSDP.
//   R8  Kbar = sigma_u [Y1 X1^-1, Y2 X2^-1], K1r = Kbar T' (m_r x n), gamma_f^2 = lambda_max(T T')/alpha.
//   R9  certificate: ||A21 + B2r Kbar(:, 1:nu)|| ~ 0 (4.47), A + Bhat_r K1r Hurwitz, SDP solved.
//   R10 apply u_R = K1r xi^f + K2r u^a + u^C (O and S get nothing: the plant holds them) only if
//       certified, otherwise keep the law in force (ReconfigureHinfAgent).
// With exact FDI, no disturbance, xi^f(t_r) in V* and exact matching: z = C xi^f = 0 for t >= t_r.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Dense>

#include "supervisor_free/faults.h"
#include "supervisor_free/hinf_consensus.h"
#include "supervisor_free/sdp.h"
#include "supervisor_free/stuck_compensation.h"
#include "supervisor_free/subspace.h"

namespace fdir::supervisor_free {

struct HinfReconfigurationOptions {
  bool regularise = true;     ///< false: the literal (4.45) (no gain cap, no scaling)
  double sigma_u = 1e3;       ///< input scaling (regularised), > 0
  double gain_bound = 1.0;    ///< y_b (regularised), > 0
  double x_lower = 0.1;       ///< x_lo (regularised), > 0
  double strict = 1e-7;       ///< strict inequalities as <= -strict I
  double min_decay = kDefaultMinDecay;
  SdpOptions sdp;
};

struct HinfReconfiguration {
  HinfStatus status = HinfStatus::kInvalidInput;
  std::string reason;              ///< empty when kOk
  ChannelSets channels;            ///< AnalyseFaults of the report
  std::vector<int> working;        ///< R, 0-based, ascending
  std::vector<int> stuck;          ///< S, 0-based
  std::vector<int> outage;         ///< O, 0-based
  Eigen::MatrixXd B_r_hat;         ///< n x m_r
  Eigen::MatrixXd B_s;             ///< n x m_s
  ControlledInvariantSubspace v_star;
  Eigen::MatrixXd T;               ///< n x n orthogonal, [T1 T2]
  Eigen::MatrixXd K1r;             ///< m_r x n
  Eigen::MatrixXd K2r;             ///< m_r x m
  Eigen::VectorXd uC;              ///< m_r
  Eigen::MatrixXd K_bar;           ///< m_r x n (= K1r T)
  double alpha = 0.0;
  double gamma_f = 0.0;            ///< sqrt(lambda_max(TT') / alpha)
  bool exact_matching = false;     ///< (4.44) solved exactly (else Case II)
  double matching_residual = 0.0;  ///< ||B2r K2r - B2||_F
  StuckMethod stuck_method = StuckMethod::kNone;
  bool stuck_exact = true;         ///< Assumption 4.3: B_s u_s + Bhat_r u^C = 0
  double stuck_residual = 0.0;     ///< ||B_s u_s + Bhat_r u^C||
  double equality_residual = 0.0;  ///< ||A21 + B2r Kbar(:, 1:nu)|| (4.47)
  double output_leak = 0.0;        ///< ||C T1||
  double closed_loop_max_real = 0.0;  ///< max Re eig(A + Bhat_r K1r)
  bool certified = false;
  SdpSolution sdp;
  int sdp_variables = 0;           ///< after eliminating the equality
  double solve_ms = 0.0;
  bool ok() const { return status == HinfStatus::kOk; }
};

/// R1-R9 for the FDI report `faults` (empty = healthy: R = all channels). Never throws.
HinfReconfiguration DesignHinfReconfiguration(const HinfModel& model, const std::vector<ActuatorFault>& faults,
                                              const HinfReconfigurationOptions& options = {});

/// The law a follower applies (the auxiliary gains never change).
struct HinfAgentLaw {
  HinfAgentGains gains;            ///< healthy design of this agent
  bool reconfigured = false;
  std::vector<int> working;        ///< R (reconfigured only)
  Eigen::MatrixXd K1r, K2r;        ///< m_r x n, m_r x m
  Eigen::VectorXd uC;              ///< m_r
  /// Command on all m actuators: healthy K1 xi + u^a; reconfigured u_R = K1r xi + K2r u^a + u^C, 0 elsewhere.
  Eigen::VectorXd Command(const Eigen::Ref<const Eigen::VectorXd>& xi, const Eigen::Ref<const Eigen::VectorXd>& u_a) const;
};

struct HinfReconfigureResult {
  HinfStatus status = HinfStatus::kInvalidInput;
  std::string reason;
  bool applied = false;        ///< true: `law` is the new certified law; false: the law in force
  HinfAgentLaw law;            ///< what to apply from now on
  HinfReconfiguration design;  ///< the attempt (also when refused)
};

/// R10: design, certify, and return the new law, or `current` with the reason. Never throws.
HinfReconfigureResult ReconfigureHinfAgent(const HinfModel& model, const HinfAgentLaw& current,
                                           const std::vector<ActuatorFault>& faults,
                                           const HinfReconfigurationOptions& options = {});

}  // namespace fdir::supervisor_free
