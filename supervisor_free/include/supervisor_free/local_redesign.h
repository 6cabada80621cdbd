// Chapter 5 on-line local redesign of a faulty agent i: procedure R1 (Lemma 5.6, docs/design/ch5.md §3).
// Computed on board from local data only (A^a, B^a, lambda_bar, Q, the FDI report), O(n_a^3).
//
// Working columns S = healthy + LOE (outage and stuck removed), m_r = |S|:
//   Bbar^r = B(:, S) (n x m_r),  Bbar^ar = [Bbar^r; 0_{p x m_r}],  Gamma_hat, f, xi_M on S
//   (Gamma_hat = 1, f = 0 on healthy columns),  Bhat^ar = Bbar^ar Gamma_hat.
//   R^f   = 1/2 Gamma_hat^-1 (Gamma_hat - f xi_M)^-1                (m_r x m_r, diagonal)
//   Q^f   = diag(Q, eps_1 Q_2)                                        (n_a x n_a)
//   P^r   = Ric(A^a, Bbar^ar, R^f, lambda_bar Q^f):
//           A^a'P + P A^a - 2 P Bbar^ar Gamma_hat (Gamma_hat - f xi_M) Bbar^ar' P + lambda_bar Q^f = 0
//   K_1^f = -Gamma_hat Bbar^ar' P^r                                  (m_r x n_a)
//   G     = (Bhat^r)^+ B = argmin_G ||Bhat^ar G - B^a||_F             (m_r x m)
// Applied on the working columns: u^r = K_1^f [x - xbar; eta_2] + G u^g, eta_2' = F (x - xbar),
// eta_2(t_r) = 0; stuck columns keep their frozen value, outage columns give 0.
// Certificate (required): max Re eig(A^a + Bbar^ar Gamma K_1^f) < -min_decay at Gamma = Gamma_hat and
// at every corner Gamma_hat +- xi_M of the LOE box (2^{#LOE} corners). Robustness (Lemma 5.6): for any
// Gamma >= Gamma_hat - xi_M, Sym(P^r (A^a + Bbar^ar Gamma K)) <= -lambda_bar Q^f.
// Failures that are properties of the fault (every actuator lost, the integral state not
// controllable with the working columns, no stabilising CARE solution, a corner not Hurwitz) give
// status kUncertified with the reason, never an exception; invalid input (channel outside 1..m,
// Gamma_hat - xi_M <= 0, two faults on one channel, dimensions) throws DesignError.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Dense>

#include "supervisor_free/faults.h"
#include "supervisor_free/reconfiguration.h"
#include "supervisor_free/switching.h"

namespace fdir::supervisor_free {

struct LocalRedesignOptions {
  double epsilon1 = 0.01;  ///< eps_1 of Q^f
  Eigen::MatrixXd Q2;      ///< p x p SPD; empty = I_p
  double min_decay = kDefaultMinDecay;
};

struct LocalRedesign {
  DesignStatus status = DesignStatus::kUncertified;
  std::string reason;             ///< why uncertified (empty when certified)
  std::vector<int> working;       ///< S, 0-based columns of B, ascending
  Eigen::MatrixXd K;              ///< m_r x n_a, K_1i^f (rows in the order of `working`)
  Eigen::MatrixXd G;              ///< m_r x m
  Eigen::MatrixXd P;              ///< n_a x n_a, P_i^r
  Eigen::MatrixXd Rf;             ///< m_r x m_r
  Eigen::VectorXd gamma_hat;      ///< m_r
  Eigen::VectorXd xi_bound;       ///< m_r (0 on healthy columns)
  double nominal_max_real = 0.0;  ///< max Re eig(A^a + Bhat^ar K)
  double worst_max_real = 0.0;    ///< max over nominal and the LOE box corners
  int corners_checked = 0;
  double solve_us = 0.0;
  bool certified() const { return status == DesignStatus::kCertified; }
};

/// Procedure R1 for `faults` (FDI report of agent i; empty = healthy, which yields the augmented
/// healthy redesign). @param Q n x n SPD, @param lambda_bar >= 1 (SwitchingTopology::lambda_bar).
LocalRedesign RedesignFaultyAgent(const AugmentedModel& model, const Eigen::Ref<const Eigen::MatrixXd>& Q,
                                  double lambda_bar, const std::vector<ActuatorFault>& faults,
                                  const LocalRedesignOptions& options = {});

/// The reconfigured command on all m columns: u^r = K_1^f eta^f + G u^g on `working`, 0 elsewhere
/// (the plant holds stuck columns). @param eta_f n_a ([x - xbar; eta_2]), @param u_g m.
Eigen::VectorXd LocalRedesignCommand(const LocalRedesign& design, const Eigen::Ref<const Eigen::VectorXd>& eta_f,
                                     const Eigen::Ref<const Eigen::VectorXd>& u_g);

/// max Re eig(A + B diag(Gamma_hat) K_1^h): the healthy law acting on the faulty actuators
/// (lost columns zero) -- the loop between t_f and t_r, or without reconfiguration.
double HealthyLawUnderFaultMaxReal(const Eigen::Ref<const Eigen::MatrixXd>& A, const Eigen::Ref<const Eigen::MatrixXd>& B,
                                   const Eigen::Ref<const Eigen::MatrixXd>& K1h, const std::vector<ActuatorFault>& faults);

}  // namespace fdir::supervisor_free
