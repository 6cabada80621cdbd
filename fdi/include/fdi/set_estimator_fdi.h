// The estimator FDI on a model whose input matrix has identical columns (the section-4.3 Sentry:
// thrusters 1 = 3 and 2 = 4): it reports a fault on such a set as the set, with its combined effect,
// and never names one member by guess (docs/design/ch4.md §11).
//
// Reduction. supervisor_free::IndistinguishableSets partitions the m actuators into G sets of
// identical columns. Set j (g_j members, column b_j) is one virtual channel of the reduced model
// (A, B_v = [b_1 ... b_G], Bw): its command is v_j = sum_{k in set j} u_k and it delivers
// b_j sum_k h_k. While the members are commanded alike (u_k = v_j / g_j: the chapter-4 laws do, K
// having identical rows, and so does the set re-design, hinf_set_reconfiguration.h), member faults
// (Gamma_k, u_bar_k) give exactly h_v = a v + c with a = (1/g) sum_k Gamma_k, c = sum_k u_bar_k: the
// virtual channel is a channel of EstimatorFdi's fault model, and the data carry (a, c) and
// nothing more. An EstimatorFdi runs on the reduced model (B_v has full column rank when the sets
// are the only dependence), with one extra class per set: "one member stuck, the others healthy",
// the stuck class moved to a = (g - 1) / g (EstimatorFdiConfig::stuck_gain). One member out, or
// at Gamma, is an LOE of the set: a = (g - 1 + Gamma) / g.
//
// Report. A singleton set is an ordinary channel (FaultReport::faults). A set of two or more is a
// FaultReport::sets entry (supervisor_free::ActuatorSetFault): kLoe with a and its bound, kOutage
// (a = 0, every member out), or kStuck (one member stuck at c). SetHypotheses lists the member-wise
// explanations still open. Two members stuck (a = 0, c != 0) or one stuck with another at a loss is
// in no class: the set stays ambiguous and the model in force is kept (never a guess).
// Status and events are per actuator: members of a set share the set's status, as kAmbiguous once
// the set is classified (which member cannot be told), with FdiEvent::set naming the set.
// Probing: the virtual channel's dither d_j is split evenly, d_j / g_j on every member.
//
// The member test (docs/design/ch4.md §11.2). Commanded alike, the members' effect is
// b (sum_k Gamma_k) w + b c, and only (a, c) are in the data; with a nearly constant w even a and c
// are collinear ("LOE of the set" and "one member stuck near 0" look the same). A dither that
// differs between the members and sums to zero, u_k = w + d_k with sum_k d_k = 0, adds
// b sum_k Gamma_k d_k: nothing at all when the members are equal (healthy or equally degraded: the
// dither costs a healthy set no motion), and the contrasts Gamma_k - Gamma_l otherwise. So it
// tells which member is degraded and by how much, never the set's level alone: that still comes
// from the common command. The test runs only while a set is open (its virtual channel detected and
// not yet told apart), at most MemberTestConfig::max_time after the detection, with amplitude
// MemberTestConfig::amplitude per member (pairs: +d, -d; g members: member r >= 2 gets its own
// square wave, member 1 minus their sum). A regression over the dithered samples fits, on the
// same stabilised predictor e, every actuator's own gain Gamma_k (its own command as regressor), a
// constant per set and a constant plus a ramp of the current (N(0, 1) priors tie the members of
// an undithered set together). It tests, per dithered set, the hypotheses "member r faulty, the
// others healthy" (Gamma_r in [0, 1 - loe_min]) and "all members alike" by the same GLR distance as
// the classes (class_chi2), with MemberTestConfig::tolerance added in quadrature to every standard
// deviation for the current the ramp does not follow. When exactly one "member r" hypothesis is
// left for `persistence`, member r is classified from (Gamma_r, c) under it: lost (Gamma_r = 0)
// and frozen at c (an outage below stuck_min, else stuck at c), or at a loss Gamma_r. The set is
// then reported with ActuatorSetFault::member = r, and the set's class is imposed on the inner
// estimator (EstimatorFdi::Impose; a member at a loss keeps the inner estimator's level a when that
// has decided LOE). While any test runs the inner estimator's reports are held (the dither is misfit
// to its members' sum) and the newest is released when the tests have stopped. "All members alike"
// left, or nothing decided by max_time: the set stays the report (never one member by guess).
//
// Unstable plants. The output-error windows (up to pre_window + refine_window = 34 s) simulate the
// model from its initial state; the section-4.3 Sentry has eig(A) = +1.86 (heading), which makes
// them singular (e^63). With the full state measured, the inner estimator runs on the predictor
// e = x - z, z' = (A - L) z + L y (first-order hold between samples), which obeys
// e' = (A - L) e + B h + Bw w - L v: the same fault and current model with A - L stable. L moves
// only the unstable modes, to -margin (StabilisingInjection); the price is the process noise L v the
// inner estimator does not model (zero for noise-free measurements). A stable A gives L = 0: e = x.
//
// Deterministic, no I/O. Bad input: std::invalid_argument naming the argument (as EstimatorFdi), or
// the columns that are parallel without being identical.
#pragma once

#include <optional>
#include <vector>

#include <Eigen/Dense>

#include "fdi/estimator_fdi.h"
#include "fdi/fault_report.h"

namespace fdi {

/// L = alpha P_u (n x n): P_u the spectral projector of A on its eigenvalues with Re > 0, alpha =
/// their largest real part + margin, so A - L has those eigenvalues moved by -alpha and the others
/// unchanged; zero when A has none (a defective A gets alpha I). @throws std::invalid_argument.
Eigen::MatrixXd StabilisingInjection(const Eigen::MatrixXd& A, double margin = 1.0);

/// The member test's knobs (see the file comment). Amplitudes in input_unit.
struct MemberTestConfig {
  double amplitude = 0.5;    ///< dither per member (>= 0; 0: no member test)
  double period = 2.0;       ///< s, square-wave period of member 2 (member r: period (1 + 0.5 (r - 2)))
  double max_time = 20.0;    ///< s after the set's detection: the dither stops, decided or not
  double min_time = 4.0;     ///< s of dither before a decision
  double persistence = 1.0;  ///< s one hypothesis must be the only one left
  double tolerance = 0.05;   ///< added in quadrature to the std of every effectiveness tested
};

/// What the member test found for one set (SetEstimatorFdi::member_tests()).
struct MemberTestStatus {
  enum class Outcome { kIdle, kOpen, kMember, kAlike, kUndecided } outcome = Outcome::kIdle;
  int member = 0;                                         ///< kMember: the faulty member (1-based)
  fdir::supervisor_free::FaultType type = fdir::supervisor_free::FaultType::kNone;  ///< kMember: its fault
  double effectiveness = 1.0, stuck_value = 0.0;          ///< kMember: Gamma_r (loe), c (stuck)
  double t_started = -1.0, t_decided = -1.0;              ///< s (-1: not yet)
  fdir::supervisor_free::ActuatorSetFault set_fault;      ///< kMember: the set's fault as reported (member set)
  /// Per member, the newest estimate of Gamma_k - Gamma_1 (the contrasts the dither determines; 0 for
  /// member 1) and its standard deviation (tolerance included).
  std::vector<double> contrast, contrast_std;
};
const char* ToString(MemberTestStatus::Outcome outcome);

class SetEstimatorFdi {
 public:
  /// As EstimatorFdi; config.stuck_gain must be empty (it is set per set here). `input_unit` (> 0) is
  /// the unit of the virtual channels in input units: config.stuck_min and config.probe_amplitude_max
  /// (bounded by 1 for the chapter-3 planes, in rad) are in this unit, reports and dither are not.
  /// `member` configures the member test (MemberTestConfig, amplitude 0 turns it off). The excitation
  /// on suspicion is not used here (config.excitation_threshold is taken as 0: the member test is the
  /// sets' excitation) and config.probe_snr is capped at 0.7, the amplitude the member test was tuned with.
  SetEstimatorFdi(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Bw, double dt,
                  const Eigen::VectorXd& noise_std, const EstimatorFdiConfig& config = {}, double input_unit = 1.0,
                  const MemberTestConfig& member = {});

  /// The partition of the actuators (1-based), as IndistinguishableSets.
  const std::vector<std::vector<int>>& sets() const { return sets_; }

  /// One control step: the measurement and the command sent on all m actuators (empty on the first call).
  void Observe(double t_k, const Eigen::VectorXd& x_measured_k, const Eigen::VectorXd& u_commanded_prev);
  /// A report when the estimated faults in force changed, else nothing.
  std::optional<FaultReport> Update();
  /// Events since the last call, per actuator (a set's events name its first member and the set).
  std::vector<FdiEvent> TakeEvents();
  /// The data gaps of the reduced FDI (EstimatorFdi::TakeDataGaps).
  std::vector<DataGap> TakeDataGaps() { return inner_.TakeDataGaps(); }
  /// Per actuator (m).
  const std::vector<ChannelStatus>& status() const { return status_; }
  /// Dither on all m actuators: a set's common dither split evenly between its members, plus the
  /// member test's zero-sum dither on the sets it tests.
  Eigen::VectorXd ProbingSignal(double t) const;
  /// The member test of every set (same order as sets(); singletons stay kIdle).
  const std::vector<MemberTestStatus>& member_tests() const { return member_; }
  /// All the dither added so far (common and member test): integral of |d|^2 dt (input units^2 s), and
  /// the time it was non-zero (s).
  double probe_energy() const { return probe_.energy; }
  double probe_time() const { return probe_.seconds; }
  /// The faults in force now.
  FaultReport CurrentEstimate() const { return Expand(inner_.CurrentEstimate()); }
  /// The estimator on the reduced model (virtual channel j = set j, command sum_k u_k / input_unit).
  const EstimatorFdi& reduced() const { return inner_; }

 private:
  FaultReport Expand(const FaultReport& reduced) const;
  void RefreshStatus();
  Eigen::VectorXd MemberDither(double t) const;  // the member test's part of ProbingSignal
  void StepMemberTest(double t, const Eigen::VectorXd& e, const Eigen::VectorXd& u_prev, bool usable);
  void DecideMembers(double t);

  std::vector<std::vector<int>> sets_;
  int m_;
  Eigen::MatrixXd L_;  // output injection (zero: A stable)
  EstimatorFdi inner_;
  std::vector<ChannelStatus> status_;
  double max_interval_;
  double unit_;
  Eigen::MatrixXd Phi_, G0_, G1_;  // z_{k+1} = Phi z_k + G0 y_k + G1 y_{k+1}
  Eigen::VectorXd z_;
  std::optional<Eigen::VectorXd> y_prev_;
  std::optional<double> last_t_;

  // The member test: the regression on e over the dithered samples, theta = [dx0 (n), Gamma (m),
  // c per set (G), current constant (q), current ramp (q)]; e_k ~ F_k theta.
  MemberTestConfig mcfg_;
  EstimatorFdiConfig cfg_;
  Eigen::MatrixXd Ad_m_, Bd_m_, Bwd_m_;  // exact ZOH of (A - L, B, Bw)
  Eigen::VectorXd w_;                    // 1 / noise_std^2
  struct MemberRegression {
    double t0 = 0.0;
    Eigen::MatrixXd F;   // n x p, sensitivity of the newest prediction
    Eigen::MatrixXd N;   // p x p normal matrix (prior included)
    Eigen::VectorXd r;   // p
  };
  std::optional<MemberRegression> mreg_;
  std::vector<MemberTestStatus> member_;   // per set
  std::vector<double> detected_seen_;      // per set: the inner detection time the test belongs to
  std::vector<int> member_candidate_;      // per set: the one hypothesis left (-1 alike, r >= 0 member r, -2 none)
  std::vector<double> member_since_;       // per set: since when
  std::optional<double> last_member_t_;    // time of the regression's newest sample
  std::vector<FdiEvent> member_events_;
  std::optional<FaultReport> held_;        // the inner estimator's newest report, held while a member test runs
  ProbeAccount probe_;  // what the dither asked for cost
};

}  // namespace fdi
