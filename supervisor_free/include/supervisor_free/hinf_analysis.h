// Chapter 4 analysis §4.2.2, Cases I-V (docs/design/ch4.md §4.3): what happens when the assumptions
// of Theorem 4.2 do not hold. Inputs are a reconfiguration designed from the FDI estimate
// (hinf_reconfiguration.h) and the TRUE fault (same actuators and types, true effectiveness and
// stuck values). n states, m inputs, m_r = |R|.
//
//   Case I   xi^f(t_r) != 0 (fault in a transient, or a recovery delay): decays with
//            A_c = A + B_r,true K1r; reported as its slowest rate max Re eig(A_c).
//   Case II  (4.44) unsolvable: K2r by least squares; matching_residual of the design.
//   Case III wrong stuck value / LOE estimate, u^a constant: xi' = A_c xi + (B_r,true K2r - B) u^a + eta,
//            eta = B_r,true u^C + B_s u_s,true, so z_ss = -C A_c^-1 (eta + (B_r,true K2r - B) u^a_ss).
//   Case IV  largest tolerable LOE estimation error (4.55) with sigma_max [correction]:
//            Abar_c = T'(A + Bhat_r K1r)T, P Abar_c + Abar_c' P = -2 I,
//            beta_l = ||(T' b_l) kbar_l||_2 = ||T' b_l|| ||kbar_l|| for each LOE actuator l
//            (b_l the unscaled column of B, kbar_l its row of Kbar), and
//            sum_l epsbar_l beta_l <= 1/sigma_max(P); equal budgets: epsbar = 1/(sigma_max(P) sum_l beta_l).
//            (The thesis prints sigma_min(P), which the cited Lyapunov argument does not support:
//            epsilon_bar_sigma_min is reported beside it for comparison only.)
//   Case V   largest recovery delay: between t_f and t_r the healthy law acts through the faulty
//            actuators, xi' = (A + c1 B^f K) xi + (B^f - B) u^a + B_s u_s (B^f: B with O, S columns
//            zeroed and LOE columns scaled by the true Gamma); Delta = first time a state leaves the
//            envelope |x_k| < x^M_k (exact ZOH simulation, constant u^a, x^a).
//   Gamma-hat sweep: the stable range of the estimate of one LOE actuator: re-design at each Gamma_hat
//            on a grid and check max Re eig(A + B_r,true K1r(Gamma_hat)) < 0.
// Never throws for a property of the data (status + reason).
#pragma once

#include <limits>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "supervisor_free/faults.h"
#include "supervisor_free/hinf_consensus.h"
#include "supervisor_free/hinf_reconfiguration.h"

namespace fdir::supervisor_free {

/// B_r,true = B(:, R) diag(Gamma_true_R) (n x m_r) for the design's R, and the true stuck values
/// on S (m_s). @return "" or why `truth` does not match the design's fault sets.
std::string TrueFaultInputs(const HinfModel& model, const HinfReconfiguration& design,
                            const std::vector<ActuatorFault>& truth, Eigen::MatrixXd* B_r_true,
                            Eigen::VectorXd* u_s_true);

struct RecoveryRate {  ///< Case I (and the Case II flag)
  HinfStatus status = HinfStatus::kInvalidInput;
  std::string reason;
  double max_real = 0.0;      ///< max Re eig(A + B_r,true K1r)
  double time_constant = 0.0; ///< -1/max_real when stable, inf otherwise
  bool exact_matching = false;
  double matching_residual = 0.0;
};
RecoveryRate AnalyseRecoveryRate(const HinfModel& model, const HinfReconfiguration& design,
                                 const std::vector<ActuatorFault>& truth);

struct SteadyOffset {  ///< Case III
  HinfStatus status = HinfStatus::kInvalidInput;
  std::string reason;
  Eigen::VectorXd eta;   ///< n
  Eigen::VectorXd xi_ss; ///< n
  Eigen::VectorXd z_ss;  ///< q
  double max_real = 0.0;
};
/// @param u_a_ss the auxiliary input in steady state (m), e.g. the leader's cruise input.
SteadyOffset AnalyseSteadyOffset(const HinfModel& model, const HinfReconfiguration& design,
                                 const std::vector<ActuatorFault>& truth, const Eigen::Ref<const Eigen::VectorXd>& u_a_ss);

struct LoeTolerance {  ///< Case IV
  HinfStatus status = HinfStatus::kInvalidInput;
  std::string reason;
  std::vector<int> actuators;   ///< LOE actuators (1-based) of the design
  Eigen::VectorXd beta;         ///< one per actuator
  double sigma_max = 0.0, sigma_min = 0.0;  ///< of the Lyapunov P
  double epsilon_bar = 0.0;     ///< 1 / (sigma_max sum beta): the valid bound
  double epsilon_bar_sigma_min = 0.0;  ///< 1 / (sigma_min sum beta): the thesis' printed form
};
LoeTolerance AnalyseLoeTolerance(const HinfModel& model, const HinfReconfiguration& design);

struct RecoveryDelay {  ///< Case V
  HinfStatus status = HinfStatus::kInvalidInput;
  std::string reason;
  double max_real = 0.0;   ///< max Re eig(A + c1 B^f K)
  bool reached = false;    ///< the envelope was left within the horizon
  double delay = std::numeric_limits<double>::infinity();  ///< Delta (s), inf if not reached
  int state = -1;          ///< 0-based state that left its envelope first
  Eigen::VectorXd x_end;   ///< n, the state at min(Delta, horizon)
};
/// @param K1 healthy c1 K (m x n), @param x_f state at t_f (n), @param x_a, u_a the auxiliary state
/// and input held constant (n, m), @param x_max envelope (n, > 0; inf = no limit), dt > 0, horizon > 0.
RecoveryDelay AnalyseRecoveryDelay(const HinfModel& model, const Eigen::Ref<const Eigen::MatrixXd>& K1,
                                   const std::vector<ActuatorFault>& truth, const Eigen::Ref<const Eigen::VectorXd>& x_f,
                                   const Eigen::Ref<const Eigen::VectorXd>& x_a, const Eigen::Ref<const Eigen::VectorXd>& u_a,
                                   const Eigen::Ref<const Eigen::VectorXd>& x_max, double dt, double horizon);

struct GammaSweepPoint {
  double gamma_hat = 0.0;
  HinfStatus status = HinfStatus::kInvalidInput;  ///< of the re-design at gamma_hat
  double true_max_real = std::numeric_limits<double>::quiet_NaN();  ///< max Re eig(A + B_r,true K1r)
  double epsilon_bar = std::numeric_limits<double>::quiet_NaN();    ///< Case IV at gamma_hat
  bool stable() const { return status == HinfStatus::kOk && true_max_real < 0.0; }
};
struct GammaSweep {
  HinfStatus status = HinfStatus::kInvalidInput;
  std::string reason;
  int actuator = 0;          ///< 1-based LOE actuator swept
  double gamma_true = 0.0;
  std::vector<GammaSweepPoint> points;
  double stable_low = std::numeric_limits<double>::quiet_NaN();   ///< smallest stable gamma_hat
  double stable_high = std::numeric_limits<double>::quiet_NaN();  ///< largest stable gamma_hat
  bool contiguous = true;    ///< the stable points form one interval of the grid
  /// Self-consistent set {Gamma_hat : |Gamma_true - Gamma_hat| <= epsbar(Gamma_hat)} (bounds on the grid).
  double consistent_low = std::numeric_limits<double>::quiet_NaN();
  double consistent_high = std::numeric_limits<double>::quiet_NaN();
};
/// @param estimate the FDI report (the swept actuator must be LOE in it; its effectiveness is replaced),
/// @param truth the true fault, @param grid Gamma_hat values in (0, 1].
GammaSweep SweepLoeEstimate(const HinfModel& model, const std::vector<ActuatorFault>& estimate,
                            const std::vector<ActuatorFault>& truth, int actuator, const std::vector<double>& grid,
                            const HinfReconfigurationOptions& options = {});

}  // namespace fdir::supervisor_free
