// On-line reconfiguration of one faulty agent i (Theorems 3.2, 3.3; docs/design/ch3.md §5-§7) and the single
// entry point an agent calls, ReconfigureAgent.
//
// Given the FDI output (faults.h) the agent forms S, Gamma_hat_S, f, xi_M and
//   F_half = B_S diag(sqrt((Gamma_hat_S - 2 f xi_M) Gamma_hat_S / r_S))          n x |S|
//   P_i    = max-trace solution of LMI (a) (reconfiguration_lmi.h)                n x n
//            mode kThesis: all neighbours j in N_i with H_j = -B_j^eff K_j, W_j = K_j' R K_j (a
//              healthy neighbour gives F P^h, P^h F P^h; a reconfigured one its own K_j^r: §7
//              subsequent faults), solved as Ric(A, G_i, Q) when Rows_i has full row rank, else by
//              the reduced SDP (CSDP);
//            mode kLocal (docs/design/ch3.md, INTERP-I2): no neighbour terms, P_i = Ric(A, d_i F_half, Q, I).
//   K_i^r  = -d_i R_S^-1 Gamma_hat_S B_S' P_i on rows S, 0 on lost rows           m x n
//   FF_i   = (B_S Gamma_hat_S)^+ B on rows S (LF; 0 in LL)                         m x m
//   u_bar, Pi: stuck compensation B-1 / B-2 (stuck_compensation.h)                m, n
//   applied: u_i = K_i^r e_i + FF_i u_0 + u_bar.
// LOE (Thm 3.2), outage (3.3 A), stuck (3.3 B), concurrent faults (§7) are all this one formula
// with different channel sets. R must be diagonal (channel-wise formulas).
//
// Certification (required, docs/design/ch3.md FLAW-1..4): before a gain is returned as applicable, the agent computes
// the closed-loop spectrum of its local model (itself with B_eff = B diag(Gamma) and K_i^r, and its
// neighbours with their known loops; certification.h CertifyLocal) at Gamma = Gamma_hat and at every
// vertex Gamma_hat +- xi_M of the LOE uncertainty box; the certificate is the worst margin.
// ReconfigureAgent tries the preferred mode, then the other; if neither is certified it keeps the
// caller's current gain and reports kUncertified.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Dense>

#include "supervisor_free/certification.h"
#include "supervisor_free/faults.h"
#include "supervisor_free/graph.h"
#include "supervisor_free/healthy_design.h"
#include "supervisor_free/riccati.h"
#include "supervisor_free/sdp.h"
#include "supervisor_free/stuck_compensation.h"

namespace fdir::supervisor_free {

enum class ReconfigurationMode {
  kThesis,  ///< literal first LMI of (3.41)/(3.56) with the neighbour terms
  kLocal,   ///< working variant (docs/design/ch3.md, INTERP-I2): own loop only
};
const char* ToString(ReconfigurationMode mode);

/// How LMI (a) is solved. kAuto: ARE where it is exactly equivalent (full-rank Rows_i, always in
/// mode local), SDP otherwise. kSdp forces CSDP (verification), kAre fails on rank-deficient Rows_i.
enum class LmiSolver { kAuto, kAre, kSdp };

/// A neighbour j as agent i knows it: u_j = K e_j (+ feed-forward) through B_eff.
struct NeighbourState {
  int id = 0;
  AgentLoop loop;                 ///< B_eff (n x m: B, or B diag(Gamma_hat_j)), K (m x n, current)
  Eigen::VectorXd stuck_residual; ///< Pi_j (n) of a stuck neighbour, empty otherwise (not in the LMI)
};

/// What agent i knows locally (docs/design/ch3.md §2).
struct AgentDesignContext {
  Eigen::MatrixXd A;  ///< n x n
  Eigen::MatrixXd B;  ///< n x m
  Eigen::MatrixXd Q;  ///< n x n SPD
  Eigen::MatrixXd R;  ///< m x m SPD diagonal
  LocalRows rows;     ///< Rows_i, d_i, g_i0, LF/LL
  Eigen::MatrixXd P_healthy;               ///< n x n, P^h of the healthy design
  std::vector<NeighbourState> neighbours;  ///< one per rows.neighbours, same order
  // What the agent runs now; kept when no new gain can be certified.
  Eigen::MatrixXd P_current;    ///< n x n
  Eigen::MatrixXd K_current;    ///< m x n
  Eigen::MatrixXd FF_current;   ///< m x m
  Eigen::VectorXd ubar_current; ///< m
  double min_decay = kDefaultMinDecay;
};

/// Context of a healthy agent `id` of `graph` whose neighbours are all healthy (loop (B, K^h)),
/// currently running K^h, FF = I (LF) / 0 (LL), u_bar = 0.
AgentDesignContext MakeHealthyContext(const Eigen::Ref<const Eigen::MatrixXd>& A,
                                      const Eigen::Ref<const Eigen::MatrixXd>& B,
                                      const Eigen::Ref<const Eigen::MatrixXd>& Q,
                                      const Eigen::Ref<const Eigen::MatrixXd>& R, const Graph& graph,
                                      int id, const HealthyDesign& healthy);

struct ReconfigurationOptions {
  LmiSolver solver = LmiSolver::kAuto;
  double epsilon = 1e-7;            ///< P - eps I >= 0 in the SDP
  bool certify_uncertainty_vertices = true;
  SdpOptions sdp;
};

/// One mode's design before certification.
struct ReconfigurationDesign {
  ReconfigurationMode mode = ReconfigurationMode::kLocal;
  ChannelSets channels;
  Eigen::MatrixXd P;      ///< n x n, P_i
  Eigen::MatrixXd K;      ///< m x n, K_i^r (zero rows on outage/stuck channels)
  Eigen::MatrixXd FF;     ///< m x m, leader feed-forward (0 in LL)
  Eigen::VectorXd ubar;   ///< m, stuck compensation
  Eigen::VectorXd Pi;     ///< n, stuck residual
  Eigen::MatrixXd B_eff;  ///< n x m, B diag(Gamma_hat): what neighbours use for this agent
  Eigen::MatrixXd F_half; ///< n x |S|
  Eigen::MatrixXd G;      ///< n x n, Riccati weight G_i (when the ARE was used)
  StuckCompensation stuck;
  bool used_sdp = false;
  SdpSolution sdp;        ///< when used_sdp
  CareSolution care;      ///< when !used_sdp
  double solve_ms = 0.0;
};

/// Designs P_i, K_i^r, FF_i, u_bar, Pi in one mode (no certification).
/// @throws DesignError naming the failed condition: invalid faults (AnalyseFaults), R not diagonal,
/// inconsistent context, (A, G_i) not stabilisable (e.g. (A, B_S) uncontrollable), LMI (a)
/// infeasible / numerical trouble (SDP status in the message), stuck LP failure.
ReconfigurationDesign DesignReconfiguration(const AgentDesignContext& context,
                                            const std::vector<ActuatorFault>& faults,
                                            ReconfigurationMode mode,
                                            const ReconfigurationOptions& options = {});

/// Local certificate of applying (B_eff = B diag(Gamma), K) in agent i (worst over Gamma_hat and the
/// LOE uncertainty vertices when requested).
Certificate CertifyReconfiguration(const AgentDesignContext& context, const ChannelSets& channels,
                                   const Eigen::Ref<const Eigen::MatrixXd>& K,
                                   bool uncertainty_vertices = true);

enum class DesignStatus { kCertified, kUncertified };
const char* ToString(DesignStatus status);

struct ReconfigurationAttempt {
  ReconfigurationMode mode = ReconfigurationMode::kLocal;
  bool designed = false;    ///< false: DesignReconfiguration threw (see message)
  Certificate certificate;  ///< when designed
  std::string message;
  double solve_ms = 0.0;
};

/// What ReconfigureAgent returns: the gain to apply (new if certified, current otherwise).
struct ReconfigurationResult {
  DesignStatus status = DesignStatus::kUncertified;
  ReconfigurationMode mode_used = ReconfigurationMode::kLocal;  ///< meaningful when certified
  Eigen::MatrixXd P;      ///< n x n
  Eigen::MatrixXd K;      ///< m x n, acts on all m channels, zero rows on outage/stuck channels
  Eigen::MatrixXd FF;     ///< m x m
  Eigen::VectorXd ubar;   ///< m
  Eigen::VectorXd Pi;     ///< n, stuck residual of what is applied
  Eigen::MatrixXd B_eff;  ///< n x m, B diag(Gamma_hat) (broadcast to neighbours with K)
  StuckMethod stuck_method = StuckMethod::kNone;
  Certificate certificate;  ///< local certificate of what is applied (also when uncertified)
  std::vector<ReconfigurationAttempt> attempts;
  std::string message;
  double solve_ms = 0.0;  ///< whole call
};

/// Tries `preferred`, certifies, falls back to the other mode, and if neither is certified returns
/// the caller's current gain with status kUncertified. Never throws for an infeasible design (that
/// is reported in attempts/message); throws DesignError only for an invalid context or invalid
/// fault description (AnalyseFaults).
ReconfigurationResult ReconfigureAgent(const AgentDesignContext& context,
                                       const std::vector<ActuatorFault>& faults,
                                       ReconfigurationMode preferred,
                                       const ReconfigurationOptions& options = {});

}  // namespace fdir::supervisor_free
