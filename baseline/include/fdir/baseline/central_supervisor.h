// The centralized high-level-supervisor (HLS) baseline of thesis §3.3.3 (the last column,
// "J/J_A HLS", of Table 3.1): the comparison the supervisor-free runtime is measured against.
//
// It is NOT part of the distributed runtime: no DDS, no agent processes, one simulator that sees
// everything. The supervisor receives every vehicle's FDI data (the oracle's: the true fault
// fdi.delay / faults[].delay after it acts, with fdi.severity_error on the LOE severity, exactly as
// fdi::OracleFdi reports it to an agent) and re-designs ALL gains at once by LQR on the whole
// team's error dynamics (docs/design/ch3.md §1, §3.1, §8):
//
//   LF:  e = (L22 (x) I_n) x + (L21 (x) I_n) x_0          (e_i as the agents compute it)
//        e' = (I_N (x) A) e + (L22 (x) I_n) blkdiag(B_i^est) u_fb   (the feed-forward cancels u_0)
//   LL:  e = (L (x) I_n) x, restricted to range(L (x) I_n) = range(U (x) I_n), U (N x r) an
//        orthonormal basis of range(L) (the consensus direction projected out), e = (U (x) I_n) z.
//
//   P    = CARE(I_r (x) A, Bcal, I_r (x) Q, I_N (x) R),  Bcal = (U'L (x) I_n) blkdiag(B_i^est)
//   u_fb = K_c e,  K_c = -(I_N (x) R)^-1 Bcal' P (U' (x) I_n)     (mN x nN: every vehicle's command
//          depends on every error, which only a supervisor can do)
//   u_i  = (K_c e)_i + FF_i u_0 + ubar_i,   FF_i = (B_i^est)^+ B_0 (= I healthy; 0 in LL),
//          ubar_i the stuck compensation B-1/B-2 of docs/design/ch3.md §6.2 (supervisor_free/stuck_compensation.h)
//
// B_i^est = B_i diag(Gamma_hat_i), zero columns on outage/stuck channels (EffectiveInputMatrix).
// At each fault's report time t_fault + Δ the team CARE is re-solved with the estimated input
// matrices. Every gain is certified before it is applied: the closed loop with the TRUE actuators,
// M = I (x) A + (L (x) I_n) blkdiag(B_i^true) K_c (LL: restricted to range(U (x) I_n)), must have
// max Re eig < -min_decay; an uncertified gain is never applied (the previous one is kept).
//
// The team cost is the runtime's (monitor/src/run_record.cc): J_i = 1/2 int (e_i'Q e_i +
// u_fb,i' R u_fb,i) dt, trapezoid at the control period over steps 0..Steps(), e_i from the
// measurements the controller used, u_fb the feedback part only (no feed-forward, no stuck bias).
// The leader runs the runtime's LeaderController with agent::DesignLeaderGain; the plant is
// sim_plant::TeamPlant (exact ZOH, fault schedule, noise, current). Pure: no I/O.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "fdir/scenario/scenario.h"
#include "supervisor_free/certification.h"
#include "supervisor_free/faults.h"

namespace fdir::baseline {

/// The team error dynamics the supervisor designs on (all vehicles share A).
struct TeamErrorModel {
  std::vector<int> ids;            ///< followers (LF) / agents (LL) in Laplacian order
  std::optional<int> leader;
  int n = 0, m = 0;
  Eigen::MatrixXd A;               ///< n x n, every vehicle's (identical) A
  std::vector<Eigen::MatrixXd> B;  ///< per follower, n x m (healthy)
  Eigen::MatrixXd B_leader;        ///< n x m (LF), empty in LL
  Eigen::MatrixXd Q, R;            ///< design weights (n x n, m x m)
  Eigen::MatrixXd L;               ///< L22 (LF) / L (LL), N x N
  Eigen::VectorXd L21;             ///< N (LF), empty in LL
  Eigen::MatrixXd basis;           ///< U, N x r: I_N (LF), orthonormal basis of range(L) (LL)
  bool leader_follower() const { return leader.has_value(); }
  int N() const { return static_cast<int>(ids.size()); }
};

/// @throws scenario::ScenarioError ("models") when the vehicles do not share A and the dimensions,
/// supervisor_free::DesignError for a graph without the required spanning tree.
TeamErrorModel TeamErrorModelOf(const scenario::Scenario& scenario);

/// Stacked team error e (nN) from the followers' states (Laplacian order) and the leader's (LF).
Eigen::VectorXd TeamError(const TeamErrorModel& model, const std::vector<Eigen::VectorXd>& x_followers,
                          const Eigen::VectorXd& x_leader);

/// What the supervisor applies: u_i = (K e)_i + feedforward[i] u_0 + bias[i].
struct TeamGains {
  Eigen::MatrixXd K;                         ///< mN x nN
  std::vector<Eigen::MatrixXd> feedforward;  ///< per follower m x m (zero in LL)
  std::vector<Eigen::VectorXd> bias;         ///< per follower m (stuck compensation)
  Eigen::MatrixXd P;                         ///< rn x rn team CARE solution (empty if not LQR)
};

/// The centralized LQR gains for the estimated channel sets (one per follower, Laplacian order;
/// AnalyseFaults(m, {}) for a healthy vehicle). @throws supervisor_free::DesignError when the team
/// CARE has no stabilising solution or the stuck LP fails.
TeamGains DesignCentralGains(const TeamErrorModel& model, const std::vector<supervisor_free::ChannelSets>& estimated);

/// The distributed law as a team gain: K_team = I_N (x) K (u_i = K e_i), FF = I (LF) / 0 (LL), no
/// bias. Runs the runtime's healthy law in this simulator (cross-check).
TeamGains BlockDiagonalGains(const TeamErrorModel& model, const Eigen::MatrixXd& K);

/// Closed loop of the error on the subspace it lives in, rn x rn:
/// (U' (x) I)(I (x) A + (L (x) I) blkdiag(B_actual) K)(U (x) I). @param B_actual per follower n x m.
Eigen::MatrixXd TeamClosedLoop(const TeamErrorModel& model, const Eigen::MatrixXd& K,
                               const std::vector<Eigen::MatrixXd>& B_actual);

/// margin = max Re eig(TeamClosedLoop), certified iff margin < -min_decay.
supervisor_free::Certificate CertifyTeamGain(const TeamErrorModel& model, const Eigen::MatrixXd& K,
                                             const std::vector<Eigen::MatrixXd>& B_actual,
                                             double min_decay = supervisor_free::kDefaultMinDecay);

/// The LQR value 1/2 e0'(U (x) I) P (U' (x) I) e0: the infinite-horizon cost of the LQR gains from e0.
double LqrValue(const TeamErrorModel& model, const TeamGains& gains, const Eigen::VectorXd& e0);

/// One FDI report the supervisor acted on (one entry per reporting vehicle).
struct CentralReconfiguration {
  int vehicle = 0;
  double t_fault = 0.0;     ///< when the newest reported fault of this vehicle began
  double t_reported = 0.0;  ///< t_fault + Δ (the step it was reported and re-designed at)
  double margin = 0.0;      ///< max Re eig of the new closed loop with the true actuators (NaN: no design)
  bool certified = false;   ///< applied; otherwise the previous gain was kept
  double solve_ms = 0.0;
  std::string note;         ///< why nothing was applied (design error / certificate)
};

/// One control step of one vehicle (optional trajectory).
struct TrajectoryRow {
  double t = 0.0;
  int id = 0;
  Eigen::VectorXd x, u, e;  ///< true state, full command, consensus error (leader: tracking error)
};

struct SimulationOptions {
  bool record_trajectory = false;
  double min_decay = supervisor_free::kDefaultMinDecay;
};

struct CentralResult {
  double J = 0.0;
  std::map<int, double> J_per_vehicle;  ///< followers
  double final_consensus_error = 0.0;   ///< max over followers of |e_i| at the last step
  double healthy_margin = 0.0;          ///< certificate of the initial gain
  double healthy_lqr_value = 0.0;       ///< LqrValue of the initial gain from e(0) (NaN if not LQR)
  std::vector<CentralReconfiguration> reconfigurations;
  long steps = 0;                       ///< control steps simulated (Steps() + 1)
  std::vector<TrajectoryRow> trajectory;
};

/// The HLS baseline: centralized LQR, re-designed at every (oracle) FDI report.
/// @throws scenario::ScenarioError (unsupported scenario), supervisor_free::DesignError (the
/// healthy centralized gain cannot be designed or certified).
CentralResult SimulateCentral(const scenario::Scenario& scenario, const SimulationOptions& options = {});

/// The same simulator with fixed gains (never re-designed, FDI ignored), e.g. BlockDiagonalGains.
CentralResult SimulateWithGains(const scenario::Scenario& scenario, const TeamGains& gains,
                                const SimulationOptions& options = {});

}  // namespace fdir::baseline
