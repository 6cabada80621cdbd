// The reconfiguration LMIs of Theorems 3.2 / 3.3 for one faulty agent i (docs/design/ch3.md §5.2, §6.1, §7):
// the exact local reduction, the literal Kronecker form, the equivalent Riccati weight, and the
// (always infeasible, docs/design/ch3.md FLAW-3) neighbour-protection LMI (second LMI of 3.41 / 3.56).
//
// Data of agent i with p neighbours j_1..j_p (all matrices n x n unless stated):
//   F_half  n x m_a, F_tilde = F_half F_half', F_half = B_S diag(sqrt((Gamma_hat_S - 2 f xi_M) Gamma_hat_S / r_S))
//   H_j = -B_j^eff K_j, W_j = K_j' R K_j   (healthy neighbour: H_j = F P^h, W_j = P^h F P^h)
//   Rows_i  (p+1) x N', W = Rows_i (x) I_n, Z = U (x) I_n, U orthonormal basis of range(Rows_i)
//
//   M_lin(P) = [ A'P+PA+Q  P H_1 .. P H_p ;  H_j'P  Q+W_j (block-diagonal) ]      ((p+1)n square)
//   S(P)     = [ d_i P F_half ; 0 ; .. ; 0 ]                                     ((p+1)n x m_a)
//   local LMI (a):      [ Z'M_lin Z   Z'S ; S'Z   I_{m_a} ] >= 0,  P - eps I >= 0,  max tr P
//   Kronecker LMI (a):  [ Phi1(P)   d_i (L_ii^1/2 (x) P F_half) ; .'  I_{N' m_a} ] >= 0 with
//                       Phi1(P) = sum_{a,b} (l_a' l_b) (x) M_lin,ab(P)     (N'(n+m_a) square)
//   Riccati weight (Rows_i full row rank): LMI (a) <=> A'P+PA+Q - P G_i P >= 0,
//                       G_i = d_i^2 F_tilde + sum_j H_j (Q+W_j)^-1 H_j'; max-trace P = Ric(A, G_i, Q).
// Mode `local` (docs/design/ch3.md, INTERP-I2) is the same with p = 0 (G_i = d_i^2 F_tilde).
#pragma once

#include <vector>

#include <Eigen/Dense>

#include "supervisor_free/sdp.h"

namespace fdir::supervisor_free {

struct ReconfigurationLmiData {
  Eigen::MatrixXd A;               ///< n x n
  Eigen::MatrixXd Q;               ///< n x n SPD
  double degree = 1.0;             ///< d_i > 0
  Eigen::MatrixXd F_half;          ///< n x m_a
  Eigen::MatrixXd rows;            ///< Rows_i, (p+1) x N' (row 0 = l_i)
  std::vector<Eigen::MatrixXd> H;  ///< p entries, n x n
  std::vector<Eigen::MatrixXd> W;  ///< p entries, n x n PSD
};

/// G_i = d_i^2 F_half F_half' + sum_j H_j (Q + W_j)^-1 H_j' (n x n, PSD).
Eigen::MatrixXd RiccatiWeight(const ReconfigurationLmiData& data);

/// Reduced LMI (a) (size rank(Rows_i) n + m_a) + P >= eps I, max tr P.
/// @throws DesignError on inconsistent data (counts, sizes, d_i <= 0).
SdpSolution SolveLocalLmi(const ReconfigurationLmiData& data, double epsilon = 1e-7,
                          const SdpOptions& sdp = {});

/// Literal Kronecker LMI (a) (size N'(n + m_a)) + P >= eps I, max tr P. For verification.
SdpSolution SolveKroneckerLmi(const ReconfigurationLmiData& data, double epsilon = 1e-7,
                              const SdpOptions& sdp = {});

/// Data of the neighbour-protection LMI (b) of (3.41), healthy neighbours (P^h, F):
///   for each l in N_i:  [ Phi2_l(P)   L_ii^1/2 (x) P E_half ; .'   -d_i^-1 I ] <= 0,
///   Phi2_l = d_i (L_il (x) P E_tilde P^h + L_li (x) P^h E_tilde P)
///            + L_ll (x) d_i P^h E_bar P^h - (L_il + L_li) (x) P^h F P^h,
///   E_tilde = B_S Gamma_hat_S R_S^-1 Gamma_hat_S B_S',  E_bar = E_half E_half',
///   E_half = B_S diag(sqrt(f xi_M Gamma_hat_S / r_S))   (0 for outage).
struct NeighbourProtectionData {
  Eigen::MatrixXd P_healthy;  ///< n x n
  Eigen::MatrixXd F;          ///< n x n, B R^-1 B'
  Eigen::MatrixXd E_tilde;    ///< n x n
  Eigen::MatrixXd E_half;     ///< n x m_a
};

/// Solves LMI (b) for every neighbour row of data.rows (and LMI (a) too if include_a), with
/// P >= eps I, max tr P. docs/design/ch3.md, FLAW-3: reported infeasible (kInfeasible) for the case study.
SdpSolution SolveNeighbourProtectionLmi(const ReconfigurationLmiData& data,
                                        const NeighbourProtectionData& protection, bool include_a,
                                        double epsilon = 1e-7, const SdpOptions& sdp = {});

}  // namespace fdir::supervisor_free
