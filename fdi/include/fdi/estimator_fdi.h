// The estimator FDI: detects, isolates and identifies an agent's own actuator faults from its own
// measurements and the commands it sent, with no access to the plant's ground truth.
//
// Plant model (exact zero-order hold of the nominal continuous model, computed here):
//   x_{k+1} = Ad x_k + Bd u_applied_k + Bwd w_k,    y_k = x_k + v_k,  v_k ~ N(0, diag(noise_std^2)),
//   w random-walk ocean current (w_{k+1} = w_k + sqrt(intensity dt) N(0, 1)).
// Fault models of thesis section 2.4, per channel k (1-based):
//   LOE u_applied^k = gamma u^k (0 < gamma < 1), outage u_applied^k = 0, stuck u_applied^k = u_bar.
//
// Method (all windows are output-error least squares, fdi/output_error_regression.h):
// * The current. For the Sentry models Bw lies in range(B), so the current acts as an input bias
//   along the fixed direction g = Bd^+ Bwd. Every window carries a constant input bias beta (m,
//   the current at the window's start and any trim bias) plus g w(t), w a piecewise-linear
//   function (knots every current_knot s, w = 0 at the window's start) with the random-walk prior
//   w_{i+1} - w_i ~ N(0, current_intensity current_knot): the least-squares estimate is the MAP
//   estimate of a random-walk current, so a drifting current is not mistaken for a fault, and a
//   fault (an abrupt change, on one channel's direction e_k != g) is not absorbed by the current.
//   A component of Bw outside range(B) gets its own constant parameters and the same random walk.
// * Detection. Every step, over the last `detection_window` seconds, the applied input is fitted as
//   nominal_k(u^k) + beta_k + [t >= t_end - detection_post] c_k, where nominal_k is channel k's
//   model in force (u healthy, Gamma_hat u LOE, 0 outage, u_bar stuck). Channel k is detected
//   ("suspected") when |c_k| / sigma(c_k) > detection_threshold. sigma comes from the stated
//   measurement noise, so the threshold is a false-alarm rate: at the default 5.5 sigma (two-sided
//   P = 4e-8 per look) the largest healthy statistic in 2.2 h was 4.5 sigma at either noise level,
//   and bench/fdi_bench counts the alarms in 10 h per level.
//   A second, gain detector fits nominal_k(u^k) + beta_k + d_k u^k over the last `gain_window`
//   seconds (same threshold on |d_k| / sigma(d_k)): a change proportional to the command (an LOE at
//   a command that moves but never steps, the clear of an LOE or of an outage) is not a step and
//   would escape the step detector. Its data-independent regressors are precomputed (Schur
//   complement on d), so it costs O(gain_window / dt) per step.
// * Episode. On a detection the change time tau is estimated (least-squares change point over the
//   last `change_search` seconds: every sample of the detector's recent detection_post, where an
//   abrupt change lies and the rss is sharp in tau (with exact measurements a grid steps over its
//   minimum), then a coarse grid every half knot over the rest and every sample around its best: a
//   slow onset, e.g. stuck at the held value while the command drifts away from it, is detected
//   seconds after it began; when the best tau lies within a half knot of the search's far end, the
//   change may be older, and the search is repeated over `change_search_max`: an LOE at a small
//   command can be detected 20 s after it began, and a change taken for younger than it is leaves
//   the changed stretch before tau fitted by the old model, a misfit that biases the estimates),
//   and one growing regression starts `pre_window` seconds before tau:
//   before tau each channel follows its nominal model, from tau on u_applied^k = a_k u^k + c_k
//   (+ beta_k) with a_k, c_k free on every channel (with a weak N(0, 10^2) prior, so that an exactly
//   constant command leaves the normal matrix regular; a_k, c_k are parametrized as their change
//   from the model in force, whose residuals the regression fits, so its rss keeps its precision).
//   On the first isolation tau is searched again in full, with the post-change data then available
//   (a detection a sample or two after the change cannot yet tell the taus of a constant command
//   apart); 1 s later it is refined by +-3 samples (least squares). Each step:
//   - isolation: channel k changed <=> Wald chi^2 of (a_k, c_k) against its nominal >
//     isolation_threshold for decision_persistence seconds in a row (unflagged_persistence for a
//     channel the detector did not flag: a misplaced tau leaks a large fault's misfit into the
//     other channel's parameters for a moment);
//   - classification of an isolated channel: a bank of hypothesis tests (GLR) on (a, c). The
//     regression is linear and Gaussian, so the profile likelihood of a class region R is the
//     Mahalanobis distance D_R = min over (a', c') in R of |(a, c) - (a', c')|^2 in the metric
//     (class_inflation^2 cov)^-1 (the nearest point of a segment on a = 0 or c = 0 is the
//     conditional estimate, clipped). The regions:
//       healthy (1, 0); LOE {(g, 0): lost_max <= g <= 1 - loe_min};
//       outage {(0, u): |u| < stuck_min}; stuck {(0, u): |u| >= stuck_min}.
//     A region is rejected when D_R > class_chi2; the channel is classified when exactly one region
//     is left, for decision_persistence seconds and at least class_min_time after tau. Under the
//     model the true region's D is at most a chi^2 with 2 dof, so the chance to reject the truth at
//     one look is exp(-class_chi2 / 2) (3.4e-4 at 16); a wrong class needs that and the data inside
//     another region besides. Between LOE, healthy and outage lie indifference zones (gamma in
//     (0, lost_max) or (1 - loe_min, 1)): a truth there may stay ambiguous. The stuck / outage
//     border is shared: a value frozen near stuck_min can leave both open. Such a channel is lost
//     for sure; when the data also reject the outage proper, the point (0, 0), by the same test
//     (D > class_chi2), it is stuck at its estimate (decided with the same persistence); at the
//     episode's end one with only those two open is reported stuck at its estimate if the point
//     (0, 0) is rejected by that test (without the persistence), else outage.
//   - the estimates: Gamma_hat = a given c = 0, u_bar = c given a = 0 (conditional estimates).
//   - LOE bound: xi_M = xi_inflation * xi_z * sigma(Gamma_hat) + xi_floor; when that exceeds
//     Gamma_hat / 2 it is clipped to Gamma_hat / 2 (the designer needs Gamma_hat - 2 xi_M >= 0)
//     and the confidence is scaled by the clipped fraction.
//   A channel flagged by the detector but never isolated is released (back to its model in force)
//   after isolation_time. The episode ends `refine_window` seconds after tau (and at least
//   refine_window - change_search after the detection, for a tau from the longer search); until then estimates
//   are refined (a class is revised if the data leave only another one) and a new report is
//   issued when they moved by more than half their bound (or the stuck value by stuck_min).
//
// LOW EXCITATION (the decision). A constant command cannot tell LOE from stuck: a and c are then
// collinear and both regions stay open. The FDI never guesses: the channel stays `kAmbiguous`,
// with ChannelStatus::open listing the classes not yet rejected, until one class is left (or the
// episode ends: the model in force is kept). An outage with u ~ 0 is invisible and harmless; it is
// detected when the command moves. To separate the hypotheses the agent MAY add ProbingSignal(t)
// to its command: a deterministic zero-mean square wave (period probe_period on channel 1,
// 1.5 probe_period on channel 2, ...), non-zero only on channels that are suspected or ambiguous,
// and only for probe_max_time seconds after their detection; it stops as soon as the channel is
// classified. Its amplitude is designed from the noise: probe_snr times the channel's one-sample
// input resolution 1 / sqrt(Bd_k' W Bd_k), so that the information on (a, c) per second, and the
// time to a decision, do not depend on the noise level (ch3 model, channels 1 / 2: 0.056 / 0.045
// rad at the default noise, 0.15 (the bound probe_amplitude_max) / 0.135 rad at 3x). What it cost is reported:
// probe_energy() = integral of |d|^2 dt (its direct share of the LQR cost with R = I) and
// probe_time(). The agent must pass the command it actually sent (dither included) as
// u_commanded_prev. Without probing the FDI still classifies, from the closed loop's own
// reaction to the fault.
//
// EXCITATION ON SUSPICION (excitation_threshold > 0, docs/design/fdi.md section 5.1). A channel
// whose detector statistic exceeds excitation_threshold is dithered with ProbingSignal for
// excitation_time while a recent-gain test (GainTest over excitation_window, one-sided) runs on it.
// A FAULT DURING A DITHER: an episode opened while a channel was excited ("gated") comes a few
// samples after the change, and two things then differ from a passive episode:
// - attribution: the detector's flag is not taken as the faulty channel (the recent-gain test of a
//   dithered channel also falls when the other channel steps inside its short window, and a
//   dithered channel that stops responding leaves a square-wave misfit the step model projects onto
//   the other channel): every channel needs unflagged_persistence of the episode's own Wald evidence;
// - the change time: with so few post-change samples the search can place tau on an earlier
//   excursion (often the one that raised the suspicion, about detection_post before it), the misfit
//   of the real change then biases (a, c) (an LOE was reported stuck at 0.06 rad). Until a channel
//   is isolated tau is searched again in full every decision_persistence, every search (and the
//   second one, 1 s after the isolation, full too) also covers every sample of the detector's recent
//   part at the detection, and the episode keeps a second fit at the best tau of that part
//   (Episode::alt). Isolation and classes are then joint GLRs over both change times:
//   D_R = min over tau in {tau_best, tau_alt} of (rss(tau) - min rss + D_R(tau)), and the same for
//   the Wald statistic: a class is rejected only when both change times reject it, so a class that
//   depends on which of the two is true stays open (ambiguous) instead of being guessed.
// An episode opened with no dither on runs exactly as before (bit for bit).
//
// Confidence of a classification: 2 Phi(z) - 1 where z is the square root of the smallest D of
// the rejected classes, scaled down when xi_M was clipped.
//
// Data gaps. A non-finite measurement or command, or an interval between samples longer than
// max_sample_interval dt, is a data gap: no exception, the gap is reported (TakeDataGaps, in_gap,
// current_gap), an open episode ends as at its refine window (decided classes stand, undecided
// channels keep the model in force), and every window restarts at the first good sample after
// it, so nothing is concluded from the gap; detection resumes detection_window seconds later.
//
// Deterministic: no clock, no random numbers; the same inputs give bit-identical outputs.
// Bad input (wrong dimension, time not increasing, a configuration field out of range or
// inconsistent with another: ValidateConfig) throws std::invalid_argument naming the argument or
// field and its value; nothing is changed by a rejected call.
#pragma once

#include <deque>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "fdi/fault_report.h"
#include "fdi/output_error_regression.h"
#include "fdi/probe_account.h"

namespace fdi {

/// Default Sentry-like sensor noise (1 sigma, per sample) for x = [w heave (m/s), q pitch rate
/// (rad/s), z depth (m), theta pitch (rad)]: DVL heave velocity 0.005 m/s, fibre-optic gyro pitch
/// rate 0.0005 rad/s (0.03 deg/s), Paroscientific-class depth 0.01 m (1e-5 of a 1000 m range),
/// INS pitch 0.001 rad (0.06 deg). HighNoiseStd() is 3x these.
Eigen::VectorXd DefaultNoiseStd();
Eigen::VectorXd HighNoiseStd();

struct EstimatorFdiConfig {
  double detection_window = 5.0;      ///< s, sliding window of the detector
  double detection_post = 1.0;        ///< s, recent part of it tested for an input change
  double detection_threshold = 5.5;   ///< |c| / sigma(c) that raises a detection
  double change_search = 15.0;        ///< s before the detection scanned for the change time tau (coarse-to-fine)
  double change_search_max = 30.0;    ///< s: the search again over this when its best tau is at the far end of change_search
  double pre_window = 4.0;            ///< s of data before tau in the episode regression
  double isolation_threshold = 30.0;  ///< Wald chi^2 (2 dof) of a channel's change (P = 3e-7 healthy)
  double lost_max = 0.25;             ///< the LOE region starts here: gamma < lost_max is an indifference zone towards outage / stuck
  double class_z = 3.0;               ///< z of the member test's "frozen value told from 0" (fdi/set_estimator_fdi.h)
  double class_chi2 = 16.0;           ///< a class region is rejected when its GLR distance exceeds this (P = exp(-chi2 / 2) per look)
  double class_inflation = 1.0;       ///< the (a, c) covariance is inflated by this^2 for the class tests (unmodelled)
  double decision_persistence = 0.25; ///< s an isolation or a class must hold before it is declared
  double unflagged_persistence = 1.0; ///< s: the same for isolating a channel the detector did not flag
  double class_min_time = 0.5;        ///< s after tau before any class decision
  double loe_min = 0.05;              ///< LOE means gamma <= 1 - loe_min (the gap to healthy is an indifference zone)
  double stuck_min = 0.05;            ///< rad: a frozen value |u_bar| below this is reported as outage
  double xi_z = 3.0;                  ///< LOE bound xi_M = xi_inflation xi_z sigma + xi_floor
  double xi_inflation = 1.5;          ///< margin for the unmodelled (closed-loop correlation, current drift)
  double xi_floor = 0.02;
  double refine_window = 30.0;        ///< s after tau: the episode closes, estimates freeze
  double current_intensity = 4e-4;    ///< (units of w)^2 / s per Bw column: the random-walk prior (ch5 scenario value)
  double current_knot = 1.0;          ///< s between the knots of the piecewise-linear current estimate
  double probe_snr = 0.7;             ///< ProbingSignal amplitude per channel in units of its one-sample input resolution
  double probe_amplitude_max = 0.15;  ///< rad, bound on the ProbingSignal amplitude
  double probe_period = 2.0;          ///< s, square-wave period on channel 1 (channel k: k * period / 2 + period / 2)
  double probe_max_time = 20.0;       ///< s after a detection during which the channel is probed
  double gain_window = 20.0;          ///< s, sliding window of the gain-mismatch detector (0: off)
  double isolation_time = 6.0;        ///< s after tau: a detection nothing explains by then is a false alarm
  /// The suspicion (see EXCITATION ON SUSPICION): a detector statistic above this z (below
  /// detection_threshold) opens the hypothesis set {healthy, faulty} on the channel, which is then
  /// excited with ProbingSignal for excitation_time while the recent-gain test runs. 0: off (the
  /// default: measured with fdi_bench --excitation-threshold 2.5 --probe-snr 1.25, see docs/design/fdi.md).
  double excitation_threshold = 0.0;
  double excitation_time = 2.0;       ///< s a suspicion's excitation lasts; a channel's next one opens excitation_time after it ended at the earliest
  double excitation_window = 4.0;     ///< s, window of the recent-gain test (run only while a channel is excited)
  /// s; 0: off (the default). A healthy (or LOE) channel not excited for this long is excited
  /// anyway, without a suspicion (a patrol): at rest a loss at a small command raises no suspicion
  /// for tens of seconds, so the wait for the dither is bounded by this instead. Costs a dither of
  /// excitation_time every excitation_patrol seconds on every channel, healthy or not (reported
  /// like every dither). 0 or >= 2 excitation_time; needs excitation_threshold > 0 (the recent-gain
  /// test runs with it).
  double excitation_patrol = 0.0;
  double max_sample_interval = 1.5;   ///< in dt: a longer interval between samples is a data gap
  /// Per channel (empty: 0 on every channel): the gain a channel keeps when it is stuck, i.e. the stuck
  /// class is {(stuck_gain_k, u): |u| >= stuck_min}. A channel that stands for a set of g identical
  /// actuators (fdi/set_estimator_fdi.h) keeps (g - 1) / g when one member sticks. Each in [0, 1).
  std::vector<double> stuck_gain;
};

/// Refuses a configuration with a field out of its valid range or inconsistent with another (or a
/// bad dt): std::invalid_argument naming the field and its value. The constructor calls it.
void ValidateConfig(const EstimatorFdiConfig& config, double dt);

/// `c` with the excitation on suspicion at the setting measured with fdi_bench (docs/design/fdi.md
/// §5.1): excitation_threshold 2.5, excitation_time 2 s, probe_snr 1.25, i.e. a 0.08 / 0.1 rad dither
/// (stern / bow plane of the chapter-3 model) at the default noise, 0.15 rad (the bound) at 3x.
/// Scenario field `fdi.excitation`.
inline EstimatorFdiConfig WithExcitationOnSuspicion(EstimatorFdiConfig c) {
  c.excitation_threshold = 2.5;
  c.excitation_time = 2.0;
  c.probe_snr = 1.25;
  return c;
}

enum class ChannelState { kHealthy, kSuspected, kAmbiguous, kLoe, kOutage, kStuck };
const char* ToString(ChannelState state);

struct ChannelStatus {
  ChannelState state = ChannelState::kHealthy;
  double confidence = 1.0;     ///< in [0, 1], of `state`
  double t_detected = -1.0;    ///< s, newest detection on this channel (-1: never)
  double t_isolated = -1.0;    ///< s, when the newest episode isolated it (-1: not isolated)
  double t_fault_start = -1.0; ///< s, estimated start of the change (tau)
  double t_excited = -1.0;     ///< s, start of the open suspicion's excitation (-1: none open); no event, no report
  double effectiveness = 1.0;  ///< Gamma_hat (kLoe), a estimate otherwise while in an episode
  double bound = 0.0;          ///< xi_M (kLoe)
  double stuck_value = 0.0;    ///< u_bar estimate (kStuck)
  /// While isolated: the classes the data do not reject yet (kAmbiguous with two or more: undecidable
  /// so far; empty: none explains the data yet). Of kHealthy, kLoe, kOutage, kStuck.
  std::vector<ChannelState> open;
  /// While isolated: the episode's estimate of u_applied = a u + c on this channel (a, c) and their
  /// standard deviations, as the class tests see them.
  double a_estimate = 1.0, c_estimate = 0.0, a_std = 0.0, c_std = 0.0;
};

struct FdiEvent {
  enum class Kind { kDetected, kIsolated, kClassified, kCleared } kind;
  int actuator;   ///< 1-based
  double t;       ///< when it happened (the Observe time)
  ChannelStatus status;
  /// When the event is about a set of indistinguishable actuators (fdi/set_estimator_fdi.h): the set,
  /// ascending, `actuator` being its first member. Empty: `actuator` alone.
  std::vector<int> set;
};
const char* ToString(FdiEvent::Kind kind);

/// A stretch of the sensor stream the FDI could not use (a non-finite measurement or command, or
/// samples missing): from the last good sample before it to the newest sample of it (or, once it is
/// over, the first good sample after it). Nothing is concluded from it: the windows restart after it.
struct DataGap {
  double t_begin = 0.0;
  double t_end = 0.0;
  std::string reason;
};

class EstimatorFdi {
 public:
  /// @param A n x n, @param B n x m, @param Bw n x q (q = 0: no current input), @param dt > 0 control
  /// period, @param noise_std n, > 0, the sensors' specified standard deviations.
  /// @throws std::invalid_argument naming the bad argument.
  EstimatorFdi(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Bw, double dt,
               const Eigen::VectorXd& noise_std, const EstimatorFdiConfig& config = {});

  /// One control step: the measurement x_measured_k (n) at t_k and the command the agent sent for
  /// [t_{k-1}, t_k) (m; ignored on the first call, pass an empty vector). t_k must increase by ~dt.
  void Observe(double t_k, const Eigen::VectorXd& x_measured_k, const Eigen::VectorXd& u_commanded_prev);

  /// A report when the estimated set of faults in force changed since the last report, else nothing.
  std::optional<FaultReport> Update();

  /// Events since the last call (detected, isolated, classified, cleared), in time order.
  std::vector<FdiEvent> TakeEvents();

  /// Data gaps that ended since the last call, in time order.
  std::vector<DataGap> TakeDataGaps();
  /// True while the newest sample was unusable (inside a data gap); current_gap() is that gap so far.
  bool in_gap() const { return gap_.has_value(); }
  const std::optional<DataGap>& current_gap() const { return gap_; }

  /// Dither (m) to add to the command at time t: non-zero only on suspected / ambiguous channels.
  Eigen::VectorXd ProbingSignal(double t) const;

  const std::vector<ChannelStatus>& status() const { return status_; }
  /// The faults in force now (classified channels), by actuator.
  FaultReport CurrentEstimate() const;
  /// The ProbingSignal amplitude per channel (rad, m): designed from the noise, see probe_snr.
  const Eigen::VectorXd& probe_amplitude() const { return probe_amplitude_; }
  /// The largest |ProbingSignal| entry added so far (rad; 0 when none was added).
  double probe_peak() const { return probe_.peak; }
  /// Dither onsets so far (ProbeAccount::probes: a channel's dither going from off to on).
  int probes() const { return probe_.probes; }
  /// Suspicions (and patrols, excitation_patrol) opened so far (each excited its channel for at most excitation_time).
  int excitations() const { return excitations_; }
  /// What the probing cost so far: integral of |ProbingSignal|^2 dt (rad^2 s; with R = I this is its
  /// direct share of the LQR cost J) and the time during which it was non-zero (s).
  double probe_energy() const { return probe_.energy; }
  double probe_time() const { return probe_.seconds; }
  /// Samples used so far (Observe calls that were neither rejected nor inside a data gap).
  int steps() const { return accepted_; }

  /// Declares channel `actuator` (1-based) faulty with `f` (kLoe, kOutage or kStuck, as Decide would,
  /// f.actuator ignored) at t, from evidence this estimator does not have (the member test of a set of
  /// identical actuators, fdi/set_estimator_fdi.h): the fault is in force from now on (a report follows),
  /// and the open episode no longer isolates, classifies or clears that channel. Never called by the
  /// plain agent: without it nothing changes. @throws std::invalid_argument on a bad channel or fault.
  void Impose(int actuator, double t, const fdir::supervisor_free::ActuatorFault& f, double confidence);

 private:
  struct Nominal {  // a channel's model in force: u_applied = gain u + offset
    double gain = 1.0, offset = 0.0;
  };
  struct Episode {
    int tau = 0;                 // sample index (absolute) of the first affected command
    int start = 0;               // sample index of y0
    int opened = 0;              // absolute index of the sample that opened it (the detection)
    int added = 0;               // absolute index of the last sample added
    int knots = 0;
    int refine_at = -1;          // absolute index of the second tau refinement (-1: none isolated yet)
    std::vector<Nominal> pre;    // nominal models before tau
    OutputErrorRegression regression;
    /// Opened while a dither was on (excitation on suspicion): the detection came a few samples
    /// after the change, too soon for the change-time search to tell it from an earlier excursion
    /// (often the one that raised the suspicion). Such an episode keeps a second fit, `alt`, at the
    /// best tau within the detector's recent part at the detection (alt_tau, on the same window), and
    /// its isolation and class tests are joint over both taus.
    bool gated = false;
    int alt_tau = -1;
    std::optional<OutputErrorRegression> alt;
  };
  /// The other change time's estimate of a channel (a, c), its covariance and that tau's rss in
  /// excess of the better one: a class is rejected only if it is rejected at both taus (joint GLR).
  struct AlternativeFit {
    double a, c;
    Eigen::Matrix2d cov;
    double excess_rss;
  };
  /// The gated episode's alternative fit (Episode::alt), placed anew after every change-time search.
  void PlaceAlternative();
  enum class Model { kDetector, kEpisode, kGain };
  int Index(int absolute) const { return absolute - first_; }
  int Last() const { return first_ + static_cast<int>(t_.size()) - 1; }
  struct Window {  // a regression's layout: samples from `start`, input change at `tau`, `knots` current knots
    Model model;
    int start, tau, knots;
  };
  // theta = [dx0 (n, outside Params), beta (m), input-change block (2m episode: a, c; m otherwise), constant current (q), knots]
  int InputBlock(Model model) const { return (model == Model::kEpisode ? 2 : 1) * m_; }
  int Params(const Window& w) const { return m_ + InputBlock(w.model) + q_ + w.knots * qw_; }
  /// The current's random-walk prior on the knots (w_1 - 0, w_{i+1} - w_i ~ N(0, intensity knot)):
  /// add(a, b, var) for theta indices a and b (b = -1 for the first knot).
  template <typename AddPrior>
  void ForEachKnotPrior(const Window& w, AddPrior&& add) const {
    const int w0 = n_ + m_ + InputBlock(w.model) + q_;
    const double var = config_.current_intensity * knot_len_ * dt_;
    for (int knot = 0; knot < w.knots; ++knot)
      for (int i = 0; i < qw_; ++i) add(w0 + knot * qw_ + i, knot ? w0 + (knot - 1) * qw_ + i : -1, var);
  }
  /// Sensitivities S_0..S_len (n x (n + p)) of the prediction to theta under window w with zero
  /// commands: the data-independent regressors of the detectors.
  std::vector<Eigen::MatrixXd> Sensitivities(const Window& w, int len) const;
  int KnotsFor(int samples) const { return samples / knot_len_ + 2; }
  /// Applied input of step j (command u) as known + P theta_in under window w.
  void InputModel(const Window& w, int j, const Eigen::VectorXd& u, const std::vector<Nominal>& pre,
                  Eigen::VectorXd& known, Eigen::MatrixXd& P) const;
  /// Regression over samples [w.start, end] (absolute).
  OutputErrorRegression Build(const Window& w, int end, const std::vector<Nominal>& pre) const;
  void AddStep(OutputErrorRegression& r, const Window& w, int j, const std::vector<Nominal>& pre) const;
  void Restart(double t);
  void PrecomputeDetector();
  // A gain test over the last `len` samples: u_applied^k = nominal_k(u^k) + beta_k + d_k u^k, the
  // data-independent part (everything but d) precomputed: sensitivities and the inverse normal matrix.
  struct GainTest {
    int len = 0;
    std::vector<Eigen::MatrixXd> SF;  // len + 1 of n x pf
    Eigen::MatrixXd FF_inv;           // pf x pf
  };
  GainTest PrecomputeGainTest(int len) const;
  /// Flags the channels with |d_k| / sigma(d_k) > detection_threshold; *z (m, when given): those statistics.
  /// t >= 0 (the recent-gain test at time t): only channels excited at t, and only a fall, -d_k / sigma.
  bool GainDetect(const GainTest& g, std::vector<bool>& detected, Eigen::VectorXd* z = nullptr, double t = -1.0) const;
  bool Excited(int k, double t) const { return status_[k].t_excited >= 0 && t <= excite_until_[k]; }
  /// Opens suspicions on channels whose detector statistic z exceeds excitation_threshold, closes expired ones.
  void UpdateSuspicions(double t, const Eigen::VectorXd& z);
  void Detect(double t);
  /// The change time: the search over change_search (and at least back to `oldest`, an absolute
  /// index), repeated over change_search_max when its best lies at the far end.
  int EstimateChangeTime(int oldest = std::numeric_limits<int>::max(), int detected_at = -1) const;
  /// The change-point search over the last `len` samples; *lowest: the oldest tau it could return.
  int SearchChangeTime(int len, int* lowest, int detected_at = -1) const;
  /// The rss of the episode regression over samples [start, end] for each change time in `taus`
  /// (nullopt where the normal matrix is singular), equal to the bit to Build(...).Solve() per tau.
  /// Samples before tau follow the model in force whatever tau is, so that part is accumulated once
  /// (in increasing tau) and copied at every candidate: a search costs O(window + sum of the
  /// candidates' post-change lengths) sample updates instead of O(window x candidates).
  std::vector<std::optional<double>> CandidateRss(int start, int knots, int end, const std::vector<int>& taus) const;
  /// Absolute index at which an episode with change time tau, opened at `opened`, ends: refine_window
  /// after tau, and never sooner after the detection than a change found within change_search allows.
  int EpisodeEnd(int tau, int opened) const { return std::max(tau + refine_len_, opened + refine_len_ - search_len_); }
  /// tau again: the full search (EstimateChangeTime) when `full` (the first isolation), else +-3 samples.
  void RefineChangeTime(bool full);
  void StartEpisode(double t, const std::vector<bool>& detected);
  void StepEpisode(double t);
  void CloseEpisode(double t);
  Nominal InForceNominal(int k) const;  // channel k's model in force as the detector assumes it
  void RestoreInForce(int k, double t);  // an undecided channel back to its model in force ("cleared")
  void Classify(int k, double t, double a, double c, const Eigen::Matrix2d& cov, bool final_call,
                const AlternativeFit* alt = nullptr);
  void Decide(int k, double t, ChannelState state, double confidence, double gamma, double bound, double stuck);
  void Emit(FdiEvent::Kind kind, int k, double t);
  void CheckReport();

  Eigen::MatrixXd Ad_, Bd_;  // Bd: [Bd, Bwd outside range(Bd)]
  int n_, m_, q_;            // q_: current columns outside range(Bd)
  int qw_;                   // current columns (Bw), each estimated as a piecewise-linear random walk
  Eigen::MatrixXd G_;        // (m + q_) x qw_: the current in the regression's input space
  int knot_len_;
  // The detector's regressors do not depend on the data: sensitivities and covariance rows once.
  std::vector<Eigen::MatrixXd> det_S_;  // det_len + 1 of n x (n + p)
  Eigen::MatrixXd det_c_rows_;          // m x (n + p): rows of N^-1 giving c
  Eigen::VectorXd det_c_sigma_;         // m
  GainTest gain_;         // the gain detector (gain_window)
  GainTest recent_gain_;  // the recent-gain test (excitation_window), run while a channel is excited
  double dt_;
  Eigen::VectorXd noise_std_;
  EstimatorFdiConfig config_;
  int det_len_, det_post_, search_len_, search_max_len_, pre_len_, refine_len_, buffer_len_, gain_len_, recent_len_, isolation_len_, persistence_len_, class_min_len_, steps_per_s_, unflagged_len_;

  // Sample buffer: y[i] at t[i]; u[i] the command held over [t[i], t[i+1]) (u of the last sample unknown yet).
  std::deque<double> t_;
  std::deque<Eigen::VectorXd> y_, u_;
  int first_ = 0;  // absolute index of t_[0] (old samples are dropped)
  int accepted_ = 0;
  std::optional<double> last_t_;   // newest Observe time, usable or not
  std::optional<DataGap> gap_;     // the gap in progress
  std::vector<DataGap> gaps_;      // ended, not yet taken

  std::vector<Nominal> nominal_;                  // per channel, the model the detector assumes
  std::vector<ChannelStatus> status_;
  std::vector<std::optional<fdir::supervisor_free::ActuatorFault>> in_force_;  // classified, per channel
  std::vector<double> in_force_confidence_;
  std::vector<double> probe_until_;
  std::vector<double> probe_origin_;              // per channel: the square wave's phase origin (s)
  std::vector<double> excite_until_, excite_after_;  // per channel: the suspicion's end; the earliest next one
  int excitations_ = 0;
  Eigen::VectorXd probe_amplitude_;               // m, rad
  ProbeAccount probe_;                            // what the dither asked for cost (over [t_{k-1}, t_k) at step k)
  std::optional<Episode> episode_;
  std::vector<bool> isolated_;                    // in the open episode
  std::vector<bool> imposed_;                     // in the open episode: decided from outside (Impose)
  std::vector<int> isolation_run_;                // per channel: consecutive steps with the Wald statistic above threshold
  std::vector<int> class_run_, class_candidate_;  // per channel: consecutive steps with the same single class left (-1: none)
  std::vector<FdiEvent> events_;
  FaultReport reported_;                          // what the last report said
  std::optional<FaultReport> pending_report_;
};

}  // namespace fdi
