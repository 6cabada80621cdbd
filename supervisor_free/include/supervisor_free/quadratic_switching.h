// Chapter 5 off-line designs with a quadratic Lyapunov function (docs/design/ch5.md §2): procedures H1 and Q1.
//
// H1 (Lemma 5.6, healthy part):  P^h = Ric(A, B, 1/2 I_m, lambda_bar Q), i.e.
//   A'P + PA - 2 P B B' P + lambda_bar Q = 0,   K_1^h = -B' P^h  (m x n, the same for every agent)
// so that Sym(P^h (A + B K_1^h)) = -lambda_bar Q; the real-vs-virtual error obeys
// eta' = (A + B K_1^h) eta (5.14).
//
// Q1 (Lemma 5.3), normalisation c_bar = 1 [I]:
//   1. SDP in c (N scalars):  min trace C  s.t.  L22^k C + C L22^k' - 2 c_bar I_N >= 0  (every k),
//      c_i >= c_min (5.28). Feasible iff a common diagonal D = C^-1 with D L22^k + L22^k' D > 0 exists.
//   2. Q^a = diag(Q, eps_2 Q_2);  P^a = Ric(A^a, B^a, (2 c_bar)^-1 I_m, Q^a)  (n_a x n_a)
//   3. K_2i = -c_i B^a' P^a  (m x n_a),  i in follower order.
// Certificate (checked, not assumed): for every graph k
//   Lambda^k = Sym((I_N (x) P^a)(I_N (x) A^a + (L22^k (x) B^a) K_2)),  max eig(Lambda^k + I_N (x) Q^a) <= tol
// (common quadratic Lyapunov function V_q = ebar^a' (I_N (x) P^a) ebar^a: stable under arbitrary
// switching), and max Re eig of the virtual closed loop < 0.
#pragma once

#include <vector>

#include <Eigen/Dense>

#include "supervisor_free/riccati.h"
#include "supervisor_free/sdp.h"
#include "supervisor_free/switching.h"

namespace fdir::supervisor_free {

struct HealthyLocalGain {
  Eigen::MatrixXd P;  ///< n x n, P^h
  Eigen::MatrixXd K;  ///< m x n, K_1^h = -B' P^h
  double lambda_bar = 1.0;
  Eigen::VectorXcd closed_loop_eigenvalues;  ///< eig(A + B K_1^h), n
  CareSolution care;
};

/// Procedure H1. @param A n x n, @param B n x m, @param Q n x n SPD, @param lambda_bar >= 1.
/// @throws DesignError on invalid input or no stabilising CARE solution.
HealthyLocalGain DesignHealthyLocalGain(const Eigen::Ref<const Eigen::MatrixXd>& A,
                                        const Eigen::Ref<const Eigen::MatrixXd>& B,
                                        const Eigen::Ref<const Eigen::MatrixXd>& Q, double lambda_bar);

/// Common certificate of a set of consensus gains over all graphs.
struct SwitchingCertificate {
  std::vector<double> lyapunov_max_eig;      ///< q: max eig(Lambda^k + I (x) Q^a) (Q1), or the V_c
                                             ///< condition residual per graph (C1)
  std::vector<double> closed_loop_max_real;  ///< q: max Re eig(I (x) A^a + (L22^k (x) B^a) K_2)
  double tolerance = 1e-5;                   ///< accepted Lyapunov residual
  bool certified = false;                    ///< every residual <= tolerance, every loop Hurwitz
};

struct QuadraticSwitchingOptions {
  double c_bar = 1.0;       ///< normalisation of (5.28)
  double c_min = 1e-3;      ///< c_i >= c_min
  double epsilon2 = 0.01;   ///< eps_2 of Q^a
  Eigen::MatrixXd Q2;       ///< p x p SPD; empty = I_p
  double certificate_tolerance = 1e-5;
  SdpOptions sdp;
};

struct QuadraticSwitchingDesign {
  std::vector<int> follower_ids;    ///< N, order of K2 and c
  std::vector<Eigen::MatrixXd> K2;  ///< N gains K_2i, m x n_a ([K_21i K_22i])
  Eigen::VectorXd c;                ///< N, diag of C
  double c_bar = 1.0;
  Eigen::MatrixXd Pa;               ///< n_a x n_a
  Eigen::MatrixXd Qa;               ///< n_a x n_a, diag(Q, eps_2 Q_2)
  SwitchingCertificate certificate;
  SdpSolution sdp;                  ///< the (5.28) solve
  CareSolution care;                ///< Ric(A^a, B^a, (2 c_bar)^-1 I, Q^a)
  double solve_ms = 0.0;
};

/// Procedure Q1. @param Q n x n SPD. @throws DesignError if (5.28) is infeasible (no common
/// diagonal Lyapunov scaling of the L22^k), on a CARE failure, or on invalid input. An uncertified
/// result (certificate.certified == false) is returned, not thrown; callers must check it.
QuadraticSwitchingDesign DesignQuadraticSwitching(const AugmentedModel& model, const SwitchingTopology& topology,
                                                  const Eigen::Ref<const Eigen::MatrixXd>& Q,
                                                  const QuadraticSwitchingOptions& options = {});

/// The Q1 certificate of given gains for a given P^a (n_a x n_a) and Q^a.
SwitchingCertificate CertifyQuadraticSwitching(const AugmentedModel& model, const SwitchingTopology& topology,
                                               const std::vector<Eigen::MatrixXd>& K2,
                                               const Eigen::Ref<const Eigen::MatrixXd>& Pa,
                                               const Eigen::Ref<const Eigen::MatrixXd>& Qa,
                                               double tolerance = 1e-5);

}  // namespace fdir::supervisor_free
