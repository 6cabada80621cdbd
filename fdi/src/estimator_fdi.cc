#include "fdi/estimator_fdi.h"
#include "fdi/zero_order_hold.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>


namespace fdi {

using fdir::supervisor_free::ActuatorFault;
using fdir::supervisor_free::FaultType;

namespace {

// The classes an isolated channel is tested against, in the order of Classify's distances.
constexpr int kClasses = 4;
constexpr int kLoeClass = 1, kOutageClass = 2, kStuckClass = 3;
constexpr std::array<ChannelState, kClasses> kClassStates = {ChannelState::kHealthy, ChannelState::kLoe, ChannelState::kOutage,
                                                             ChannelState::kStuck};

double TwoSidedConfidence(double z) { return std::clamp(std::erf(std::max(0.0, z) / std::sqrt(2.0)), 0.0, 1.0); }

void Require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("EstimatorFdi: " + what);
}

std::string Size(const char* name, Eigen::Index got, Eigen::Index want) {
  return std::string(name) + " has size " + std::to_string(got) + ", expected " + std::to_string(want);
}

}  // namespace

void ValidateConfig(const EstimatorFdiConfig& c, double dt) {
  Require(std::isfinite(dt) && dt > 0, "dt = " + std::to_string(dt) + " must be finite and > 0");
  // Every field: finite and inside [lo, hi]; the consistency between fields after.
  auto field = [&](const char* name, double v, double lo, double hi, const std::string& why) {
    Require(std::isfinite(v) && v >= lo && v <= hi, "config." + std::string(name) + " = " + std::to_string(v) +
                                                        " is outside its valid range [" + std::to_string(lo) + ", " +
                                                        std::to_string(hi) + "]" + (why.empty() ? "" : ": " + why));
  };
  auto consistent = [&](bool ok, const char* name, double v, const std::string& why) {
    Require(ok, "config." + std::string(name) + " = " + std::to_string(v) + " is inconsistent: " + why);
  };
  const std::string one_sample = "at least one sample (dt = " + std::to_string(dt) + " s)";
  field("detection_window", c.detection_window, 2 * dt, 600, "two samples to 10 min");
  field("detection_post", c.detection_post, dt, 600, one_sample);
  consistent(c.detection_post < c.detection_window, "detection_post", c.detection_post, "must be < detection_window");
  field("detection_threshold", c.detection_threshold, 3, 100, "below 3 sigma the healthy false-alarm rate is several per minute");
  field("change_search", c.change_search, dt, 600, one_sample);
  field("change_search_max", c.change_search_max, dt, 600, one_sample);
  consistent(c.change_search_max >= c.change_search, "change_search_max", c.change_search_max, "must be >= change_search");
  field("pre_window", c.pre_window, dt, 600, one_sample);
  field("isolation_threshold", c.isolation_threshold, 9, 1e4, "a chi^2 (2 dof); below 9 a healthy channel is isolated 1 time in 90");
  field("class_chi2", c.class_chi2, 4, 1e4, "a chi^2 (2 dof); below 4 the true class is rejected 1 time in 7");
  field("class_inflation", c.class_inflation, 1, 10, "");
  field("class_z", c.class_z, 1, 20, "");
  field("loe_min", c.loe_min, 1e-3, 0.5, "");
  field("lost_max", c.lost_max, 0, 1, "");
  consistent(c.lost_max < 1 - c.loe_min, "lost_max", c.lost_max, "the LOE region [lost_max, 1 - loe_min] must not be empty");
  field("stuck_min", c.stuck_min, 0, 10, "rad");
  field("decision_persistence", c.decision_persistence, 0, 10, "");
  field("unflagged_persistence", c.unflagged_persistence, 0, 60, "");
  consistent(c.unflagged_persistence >= c.decision_persistence, "unflagged_persistence", c.unflagged_persistence,
             "must be >= decision_persistence");
  field("class_min_time", c.class_min_time, 0, 60, "");
  field("xi_z", c.xi_z, 0.5, 20, "");
  field("xi_inflation", c.xi_inflation, 1, 10, "");
  field("xi_floor", c.xi_floor, 0, 0.5, "");
  field("refine_window", c.refine_window, dt, 600, one_sample);
  consistent(c.refine_window > c.change_search, "refine_window", c.refine_window, "must be > change_search");
  field("current_intensity", c.current_intensity, 1e-12, 1e3, "must be > 0: a current that never moves would make every drift a fault");
  field("current_knot", c.current_knot, dt, 60, one_sample);
  consistent(c.current_knot <= c.detection_window, "current_knot", c.current_knot, "must be <= detection_window");
  field("probe_snr", c.probe_snr, 0, 100, "");
  field("probe_amplitude_max", c.probe_amplitude_max, 0, 1, "rad");
  field("probe_period", c.probe_period, 2 * dt, 600, "at least two samples");
  field("probe_max_time", c.probe_max_time, 0, 600, "");
  field("gain_window", c.gain_window, 0, 600, "0 switches the gain detector off");
  consistent(c.gain_window == 0 || c.gain_window >= c.detection_window, "gain_window", c.gain_window,
             "must be 0 or >= detection_window");
  field("isolation_time", c.isolation_time, dt, 600, one_sample);
  consistent(c.isolation_time < c.refine_window, "isolation_time", c.isolation_time, "must be < refine_window");
  field("max_sample_interval", c.max_sample_interval, 1, 100, "in dt");
  field("excitation_threshold", c.excitation_threshold, 0, 100, "0 switches the excitation on suspicion off");
  consistent(c.excitation_threshold == 0 || (c.excitation_threshold >= 2 && c.excitation_threshold < c.detection_threshold),
             "excitation_threshold", c.excitation_threshold, "must be 0 or in [2, detection_threshold)");
  field("excitation_time", c.excitation_time, dt, 600, one_sample);
  field("excitation_window", c.excitation_window, 2 * dt, 600, "at least two samples");
  field("excitation_patrol", c.excitation_patrol, 0, 3600, "0 switches the patrol off");
  consistent(c.excitation_patrol == 0 || c.excitation_patrol >= 2 * c.excitation_time, "excitation_patrol",
             c.excitation_patrol, "must be 0 or >= 2 excitation_time (a channel's next excitation waits excitation_time)");
  consistent(c.excitation_patrol == 0 || c.excitation_threshold > 0, "excitation_patrol", c.excitation_patrol,
             "needs excitation_threshold > 0 (the recent-gain test runs with the excitation on suspicion)");
  consistent(c.excitation_threshold == 0 || c.probe_snr > 0, "probe_snr", c.probe_snr,
             "must be > 0 when excitation_threshold is on (the excitation is the ProbingSignal)");
  for (size_t k = 0; k < c.stuck_gain.size(); ++k)
    field(("stuck_gain[" + std::to_string(k) + "]").c_str(), c.stuck_gain[k], 0, 1 - 1e-9, "the gain a stuck channel keeps, below 1");
}

Eigen::VectorXd DefaultNoiseStd() { return (Eigen::VectorXd(4) << 0.005, 0.0005, 0.01, 0.001).finished(); }
Eigen::VectorXd HighNoiseStd() { return 3.0 * DefaultNoiseStd(); }

const char* ToString(ChannelState state) {
  switch (state) {
    case ChannelState::kHealthy: return "healthy";
    case ChannelState::kSuspected: return "suspected";
    case ChannelState::kAmbiguous: return "ambiguous";
    case ChannelState::kLoe: return "loe";
    case ChannelState::kOutage: return "outage";
    case ChannelState::kStuck: return "stuck";
  }
  return "?";
}

const char* ToString(FdiEvent::Kind kind) {
  switch (kind) {
    case FdiEvent::Kind::kDetected: return "detected";
    case FdiEvent::Kind::kIsolated: return "isolated";
    case FdiEvent::Kind::kClassified: return "classified";
    case FdiEvent::Kind::kCleared: return "cleared";
  }
  return "?";
}

EstimatorFdi::EstimatorFdi(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Bw, double dt,
                           const Eigen::VectorXd& noise_std, const EstimatorFdiConfig& config)
    : n_(static_cast<int>(A.rows())), m_(static_cast<int>(B.cols())), q_(0), qw_(static_cast<int>(Bw.cols())), dt_(dt), noise_std_(noise_std), config_(config) {
  Require(A.rows() == A.cols() && A.rows() > 0, "A must be square, n x n with n > 0");
  Require(B.rows() == A.rows() && B.cols() > 0, "B must be n x m with m > 0");
  Require(Bw.size() == 0 || Bw.rows() == A.rows(), "Bw must be n x q (or empty)");
  Require(A.allFinite() && B.allFinite() && Bw.allFinite(), "A, B, Bw must be finite");
  Require(noise_std.size() == A.rows(), Size("noise_std", noise_std.size(), A.rows()));
  for (Eigen::Index i = 0; i < noise_std.size(); ++i)
    Require(std::isfinite(noise_std(i)) && noise_std(i) > 0,
            "noise_std(" + std::to_string(i) + ") = " + std::to_string(noise_std(i)) + " must be finite and > 0");
  ValidateConfig(config, dt);
  Require(config.stuck_gain.empty() || static_cast<int>(config.stuck_gain.size()) == m_,
          Size("config.stuck_gain", static_cast<Eigen::Index>(config.stuck_gain.size()), m_) + " (or empty)");
  const auto& c = config;

  // Exact ZOH of [B Bw] (commands and the current held over a period).
  const int q = static_cast<int>(Bw.cols());
  Eigen::MatrixXd inputs(n_, m_ + q);
  inputs << B, Bw;
  const ZeroOrderHold zoh = DiscretizeZeroOrderHold(A, inputs, dt);
  Ad_ = zoh.Ad;
  const Eigen::MatrixXd Bd = zoh.Bd.leftCols(m_);
  Require(Eigen::FullPivLU<Eigen::MatrixXd>(Bd).rank() == m_, "B must have full column rank (every channel observable)");
  Bd_ = Bd;
  G_ = Eigen::MatrixXd::Zero(m_, q);
  if (q) {
    // The current's part inside range(Bd) is an input bias along G; only the rest needs its own columns.
    const Eigen::MatrixXd Bwd = zoh.Bd.rightCols(q);
    G_ = Bd.completeOrthogonalDecomposition().solve(Bwd);
    const Eigen::MatrixXd outside = Bwd - Bd * G_;
    if (outside.norm() > 1e-6 * Bwd.norm()) {
      q_ = q;
      Bd_.conservativeResize(n_, m_ + q);
      Bd_.rightCols(q) = outside;
      G_.conservativeResize(m_ + q, q);
      G_.bottomRows(q).setIdentity();
    }
  }
  auto steps = [&](double s) { return std::max(1, static_cast<int>(std::lround(s / dt))); };
  det_len_ = steps(c.detection_window);
  det_post_ = steps(c.detection_post);
  search_len_ = steps(c.change_search);
  search_max_len_ = steps(c.change_search_max);
  pre_len_ = steps(c.pre_window);
  refine_len_ = steps(c.refine_window);
  gain_len_ = c.gain_window > 0 ? steps(c.gain_window) : 0;
  recent_len_ = steps(c.excitation_window);
  isolation_len_ = steps(c.isolation_time);
  persistence_len_ = steps(c.decision_persistence);
  steps_per_s_ = steps(1.0);
  unflagged_len_ = steps(c.unflagged_persistence);
  class_min_len_ = steps(c.class_min_time);
  buffer_len_ = std::max({det_len_, gain_len_, recent_len_, search_max_len_ + pre_len_ + steps(c.current_knot)}) + 2;
  knot_len_ = steps(c.current_knot);
  nominal_.assign(m_, Nominal{});
  status_.assign(m_, ChannelStatus{});
  in_force_.assign(m_, std::nullopt);
  in_force_confidence_.assign(m_, 0.0);
  probe_until_.assign(m_, -1.0);
  probe_origin_.assign(m_, 0.0);
  excite_until_.assign(m_, -1.0);
  excite_after_.assign(m_, -std::numeric_limits<double>::infinity());
  // The probe's amplitude per channel: probe_snr times the input resolution of one sample, the
  // standard deviation of a one-step input estimate from the stated noise, 1 / sqrt(Bd_k' W Bd_k).
  // The information on (a, c) per second then does not depend on the noise level, nor the time to
  // a decision; probe_amplitude_max bounds it.
  probe_amplitude_.resize(m_);
  for (int k = 0; k < m_; ++k) {
    const double info = Bd_.col(k).cwiseQuotient(noise_std_).squaredNorm();
    probe_amplitude_(k) = std::min(c.probe_amplitude_max, c.probe_snr / std::sqrt(info));
  }
  isolated_.assign(m_, false);
  imposed_.assign(m_, false);
  PrecomputeDetector();
  if (gain_len_ > 0) gain_ = PrecomputeGainTest(gain_len_);
  if (config_.excitation_threshold > 0) recent_gain_ = PrecomputeGainTest(recent_len_);
}

EstimatorFdi::GainTest EstimatorFdi::PrecomputeGainTest(int len) const {
  // theta = [dx0, beta, d, const current, knots]; all but d (F) have data-independent regressors.
  GainTest g;
  g.len = len;
  const Window w{Model::kGain, 0, 0, KnotsFor(len)};
  const int np = n_ + Params(w);
  const Eigen::VectorXd W = noise_std_.array().square().inverse().matrix();
  std::vector<int> F;
  for (int i = 0; i < np; ++i)
    if (i < n_ + m_ || i >= n_ + 2 * m_) F.push_back(i);
  const int pf = static_cast<int>(F.size());
  Eigen::MatrixXd N = Eigen::MatrixXd::Zero(pf, pf);
  for (const Eigen::MatrixXd& S : Sensitivities(w, len)) {
    Eigen::MatrixXd SF(n_, pf);
    for (int i = 0; i < pf; ++i) SF.col(i) = S.col(F[i]);
    N.noalias() += SF.transpose() * W.asDiagonal() * SF;
    g.SF.push_back(SF);
  }
  // The current's random-walk prior on the F columns (F index of theta index i: i - m for i >= n + 2m).
  ForEachKnotPrior(w, [&](int a, int b, double var) {
    a -= m_;
    N(a, a) += 1.0 / var;
    if (b >= 0) {
      b -= m_;
      N(b, b) += 1.0 / var, N(a, b) -= 1.0 / var, N(b, a) -= 1.0 / var;
    }
  });
  const Eigen::VectorXd d = N.diagonal().cwiseSqrt().cwiseInverse();
  Eigen::LDLT<Eigen::MatrixXd> ldlt(d.asDiagonal() * N * d.asDiagonal());
  Require(ldlt.info() == Eigen::Success && ldlt.rcond() > 1e-13,
          "the gain detector's regression over " + std::to_string(len) + " samples is singular (gain_window or excitation_window too short?)");
  g.FF_inv = d.asDiagonal() * ldlt.solve(Eigen::MatrixXd::Identity(pf, pf)) * d.asDiagonal();
  return g;
}

bool EstimatorFdi::GainDetect(const GainTest& g, std::vector<bool>& detected, Eigen::VectorXd* z, double t) const {
  const int last = Last();
  if (g.len <= 0 || last - first_ < g.len) return false;
  const int start = last - g.len, pf = static_cast<int>(g.FF_inv.rows());
  const Eigen::VectorXd W = noise_std_.array().square().inverse().matrix();
  Eigen::VectorXd xk = y_[Index(start)], next(n_), known = Eigen::VectorXd::Zero(m_ + q_), We(n_);
  Eigen::MatrixXd sd = Eigen::MatrixXd::Zero(n_, m_), Wsd(n_, m_), tmp(n_, m_);
  Eigen::VectorXd rF = Eigen::VectorXd::Zero(pf), rD = Eigen::VectorXd::Zero(m_);
  Eigen::MatrixXd NFD = Eigen::MatrixXd::Zero(pf, m_), NDD = Eigen::MatrixXd::Zero(m_, m_);
  for (int j = 0; j < g.len; ++j) {
    const Eigen::VectorXd& u = u_[Index(start + j)];
    for (int k = 0; k < m_; ++k) known(k) = nominal_[k].gain * u(k) + nominal_[k].offset;
    next.noalias() = Ad_ * xk;  // (into a preallocated vector: no allocation per sample)
    next.noalias() += Bd_ * known;
    xk.swap(next);
    tmp.noalias() = Ad_ * sd;
    for (int k = 0; k < m_; ++k) sd.col(k) = tmp.col(k) + Bd_.col(k) * u(k);
    We = W.cwiseProduct(y_[Index(start + j + 1)] - xk);
    Wsd = W.asDiagonal() * sd;
    const Eigen::MatrixXd& SF = g.SF[j + 1];
    rF.noalias() += SF.transpose() * We;
    rD.noalias() += sd.transpose() * We;
    NFD.noalias() += SF.transpose() * Wsd;
    NDD.noalias() += sd.transpose() * Wsd;
  }
  // Schur complement on d: cov(d) = (N_DD - N_DF N_FF^-1 N_FD)^-1.
  const Eigen::MatrixXd FinvNFD = g.FF_inv * NFD;
  const Eigen::MatrixXd M = NDD - NFD.transpose() * FinvNFD;
  Eigen::LDLT<Eigen::MatrixXd> ldlt(M);
  if (ldlt.info() != Eigen::Success || !(ldlt.rcond() > 1e-12)) return false;
  const Eigen::MatrixXd cov = ldlt.solve(Eigen::MatrixXd::Identity(m_, m_));
  const Eigen::VectorXd dhat = cov * (rD - FinvNFD.transpose() * rF);
  bool any = false;
  for (int k = 0; k < m_; ++k) {
    if (z) (*z)(k) = std::fabs(dhat(k)) / std::sqrt(cov(k, k));
    // The recent-gain test (t given) flags only an excited channel whose response to its dither fell
    // (every fault lowers the gain: gamma - 1, -1): a step on another channel inside its short window
    // leaks into d of an excited one, with either sign.
    const bool flag = t < 0 ? std::fabs(dhat(k)) > config_.detection_threshold * std::sqrt(cov(k, k))
                            : Excited(k, t) && -dhat(k) > config_.detection_threshold * std::sqrt(cov(k, k));
    if (flag) detected[k] = any = true;
  }
  return any;
}

std::vector<Eigen::MatrixXd> EstimatorFdi::Sensitivities(const Window& w, int len) const {
  const int p = Params(w);
  Eigen::MatrixXd S = Eigen::MatrixXd::Zero(n_, n_ + p);
  S.leftCols(n_).setIdentity();
  std::vector<Eigen::MatrixXd> out = {S};
  Eigen::VectorXd known;
  Eigen::MatrixXd P;
  const std::vector<Nominal> healthy(m_);
  for (int j = 0; j < len; ++j) {
    InputModel(w, j, Eigen::VectorXd::Zero(m_), healthy, known, P);
    S = Ad_ * S;
    S.rightCols(p) += Bd_ * P;
    out.push_back(S);
  }
  return out;
}

void EstimatorFdi::PrecomputeDetector() {
  const Window w{Model::kDetector, 0, det_len_ - det_post_, KnotsFor(det_len_)};
  const int p = Params(w);
  det_S_ = Sensitivities(w, det_len_);
  // Normal matrix: the same regression on zero data (only its covariance is used).
  OutputErrorRegression zero(Ad_, Bd_, noise_std_, p);
  zero.Start(Eigen::VectorXd::Zero(n_));
  ForEachKnotPrior(w, [&](int a, int b, double var) { zero.AddPrior(a, b, var); });
  Eigen::VectorXd known;
  Eigen::MatrixXd P;
  const std::vector<Nominal> healthy(m_);
  for (int j = 0; j < det_len_; ++j) {
    InputModel(w, j, Eigen::VectorXd::Zero(m_), healthy, known, P);
    zero.Add(known, P, Eigen::VectorXd::Zero(n_));
  }
  const auto s = zero.Solve();
  Require(s.ok, "the detector's regression is singular (is every channel observable within detection_window?)");
  det_c_rows_ = s.covariance.middleRows(n_ + m_, m_);
  det_c_sigma_ = s.covariance.diagonal().segment(n_ + m_, m_).cwiseSqrt();
}

void EstimatorFdi::Observe(double t_k, const Eigen::VectorXd& x_measured_k, const Eigen::VectorXd& u_commanded_prev) {
  Require(std::isfinite(t_k), "Observe: t_k = " + std::to_string(t_k) + " must be finite");
  Require(!last_t_ || t_k > *last_t_, "Observe: t_k = " + std::to_string(t_k) + " must increase (last " +
                                          std::to_string(last_t_.value_or(0.0)) + ")");
  Require(x_measured_k.size() == n_, "Observe: " + Size("x_measured_k", x_measured_k.size(), n_));
  const bool have_previous = !t_.empty();
  if (have_previous && !gap_)
    Require(u_commanded_prev.size() == m_, "Observe: " + Size("u_commanded_prev", u_commanded_prev.size(), m_));
  last_t_ = t_k;
  // A sample that cannot be used (a non-finite measurement or command) or a missing stretch of
  // samples is a data gap: it is reported, and the windows restart after it, so that no window ever
  // spans it and nothing is concluded from it.
  const char* reason = nullptr;
  if (!x_measured_k.allFinite()) {
    reason = "x_measured_k not finite";
  } else if (have_previous && !gap_ && !u_commanded_prev.allFinite()) {
    reason = "u_commanded_prev not finite";
  } else if (have_previous && !gap_ && t_k - t_.back() > config_.max_sample_interval * dt_) {
    reason = "samples missing";
  }
  if (reason) {
    if (!gap_) {
      gap_ = DataGap{have_previous ? t_.back() : t_k, t_k, reason};
      Restart(t_k);
    }
    gap_->t_end = t_k;
    CheckReport();
    return;
  }
  if (gap_) {  // the first good sample after a gap: the gap is over, the windows start here
    gap_->t_end = t_k;
    gaps_.push_back(*gap_);
    gap_.reset();
  } else if (have_previous) {
    // The dither the agent was told to add over [t_{k-1}, t_k) (the status it depends on only changes here).
    probe_.Add(ProbingSignal(t_.back()), t_k - t_.back());
    u_.back() = u_commanded_prev;
  }
  ++accepted_;
  t_.push_back(t_k);
  y_.push_back(x_measured_k);
  u_.push_back(Eigen::VectorXd::Zero(m_));
  const int keep = episode_ ? std::max(buffer_len_, Last() - episode_->start + 2) : buffer_len_;
  while (static_cast<int>(t_.size()) > keep) {
    t_.pop_front();
    y_.pop_front();
    u_.pop_front();
    ++first_;
  }
  // A suspicion's excitation is over (no detection came of it): the hypothesis set closes as healthy.
  for (int k = 0; k < m_; ++k)
    if (status_[k].t_excited >= 0 && t_k > excite_until_[k]) status_[k].t_excited = -1.0;
  if (episode_) {
    StepEpisode(t_k);
  } else {
    Detect(t_k);
  }
  CheckReport();
}

void EstimatorFdi::Restart(double t) {
  // An open episode ends as if its refine window had run out: decided channels keep their class,
  // undecided ones the model in force. Then the sample buffer is emptied.
  if (episode_) CloseEpisode(t);
  for (int k = 0; k < m_; ++k) status_[k].t_excited = -1.0;  // an open suspicion ends with the data
  first_ += static_cast<int>(t_.size());
  t_.clear();
  y_.clear();
  u_.clear();
}

std::vector<DataGap> EstimatorFdi::TakeDataGaps() {
  std::vector<DataGap> out;
  out.swap(gaps_);
  return out;
}

void EstimatorFdi::InputModel(const Window& w, int j, const Eigen::VectorXd& u, const std::vector<Nominal>& pre,
                              Eigen::VectorXd& known, Eigen::MatrixXd& P) const {
  const bool post = j >= w.tau;
  known = Eigen::VectorXd::Zero(m_ + q_);
  P = Eigen::MatrixXd::Zero(m_ + q_, Params(w));
  P.topLeftCorner(m_, m_).setIdentity();  // beta: constant input bias
  const int after = m_ + InputBlock(w.model);
  if (q_) P.block(m_, after, q_, q_).setIdentity();  // constant current outside range(Bd)
  // The current's random walk: w(t_j) interpolated between its knots (w = 0 at the window's start).
  const int rel = j - w.start, knot = rel / knot_len_;
  const double f = static_cast<double>(rel - knot * knot_len_) / knot_len_;
  const int w0 = after + q_;
  for (int i = 0; i < qw_; ++i) {
    if (knot >= 1 && knot <= w.knots) P.col(w0 + (knot - 1) * qw_ + i) += (1.0 - f) * G_.col(i);
    if (knot + 1 <= w.knots) P.col(w0 + knot * qw_ + i) += f * G_.col(i);
  }
  for (int k = 0; k < m_; ++k) {
    const Nominal& nom = pre[k];
    if (w.model == Model::kDetector) {
      known(k) = nom.gain * u(k) + nom.offset;
      if (post) P(k, m_ + k) = 1.0;  // c_k: a step in the applied input
    } else if (w.model == Model::kGain) {
      known(k) = nom.gain * u(k) + nom.offset;
      P(k, m_ + k) = u(k);           // d_k: the gain differs from the model in force
    } else {
      // The episode: the model in force, and from tau on a change of it (a_k - gain, c_k - offset).
      // The residuals are taken against the model in force, not against no input: the sums of
      // squares then stay the size of the misfit, and rss = yy - theta' rhs keeps its precision
      // for a tau far back (against no input, yy grows with the drift over the whole post part,
      // and on exact measurements the cancellation made rss negative by 1e4 for such a tau).
      known(k) = nom.gain * u(k) + nom.offset;
      if (post) {
        P(k, m_ + k) = u(k);         // a_k - gain
        P(k, 2 * m_ + k) = 1.0;      // c_k - offset
      }
    }
  }
}

void EstimatorFdi::AddStep(OutputErrorRegression& r, const Window& w, int j, const std::vector<Nominal>& pre) const {
  Eigen::VectorXd known;
  Eigen::MatrixXd P;
  InputModel(w, j, u_[Index(j)], pre, known, P);
  r.Add(known, P, y_[Index(j + 1)]);
}

OutputErrorRegression EstimatorFdi::Build(const Window& w, int end, const std::vector<Nominal>& pre) const {
  OutputErrorRegression r(Ad_, Bd_, noise_std_, Params(w));
  r.Start(y_[Index(w.start)]);
  ForEachKnotPrior(w, [&](int a, int b, double var) { r.AddPrior(a, b, var); });
  if (w.model == Model::kEpisode) {
    // A weak prior on every (a, c) (sigma 10, i.e. uninformative for any real fault): an exactly
    // constant command makes a and c collinear; the prior keeps the normal matrix regular, so the
    // well-determined combination a u + c is still tested and the covariance shows the rest is open.
    // (The parameters are the change from the model in force: the prior stays centred on (a, c) = 0.)
    for (int k = 0; k < m_; ++k) {
      r.AddPrior(n_ + m_ + k, -1, 100.0, -pre[k].gain);
      r.AddPrior(n_ + 2 * m_ + k, -1, 100.0, -pre[k].offset);
    }
  }
  for (int j = w.start; j < end; ++j) AddStep(r, w, j, pre);
  return r;
}

void EstimatorFdi::Detect(double t) {
  const int last = Last();
  if (last - first_ < det_len_) return;
  // theta = N^-1 sum S_j' W (y_j - xk_j), xk the nominal-input prediction from y at the window's start.
  const int start = last - det_len_;
  const Eigen::VectorXd w = noise_std_.array().square().inverse().matrix();
  Eigen::VectorXd xk = y_[Index(start)], next(n_);
  Eigen::VectorXd rhs = det_S_[0].transpose() * (w.asDiagonal() * (y_[Index(start)] - xk));
  Eigen::VectorXd known(m_ + q_);
  known.setZero();
  for (int j = 0; j < det_len_; ++j) {
    const Eigen::VectorXd& u = u_[Index(start + j)];
    for (int k = 0; k < m_; ++k) known(k) = nominal_[k].gain * u(k) + nominal_[k].offset;
    next.noalias() = Ad_ * xk;  // (into a preallocated vector: no allocation per sample)
    next.noalias() += Bd_ * known;
    xk.swap(next);
    rhs.noalias() += det_S_[j + 1].transpose() * (w.asDiagonal() * (y_[Index(start + j + 1)] - xk));
  }
  const Eigen::VectorXd c = det_c_rows_ * rhs;
  std::vector<bool> detected(m_, false);
  bool any = false;
  Eigen::VectorXd z(m_);
  for (int k = 0; k < m_; ++k) {
    z(k) = std::fabs(c(k) / det_c_sigma_(k));
    if (z(k) > config_.detection_threshold) detected[k] = any = true;
  }
  // The gain detector: a change proportional to the command (an LOE, or the clear of one, at a
  // command that moves but never steps) is fitted as d_k u_k over the last gain_window seconds.
  if (!any) {
    Eigen::VectorXd zg = Eigen::VectorXd::Zero(m_);
    any = GainDetect(gain_, detected, &zg);
    z = z.cwiseMax(zg);
  }
  // The recent-gain test, while a channel is excited: the same fit over excitation_window, where the
  // known dither determines d_k even at a constant command (an outage, an LOE, a value frozen where
  // the command rests: d = -1, gamma - 1, -1). Same threshold, hence the same false-alarm rate per look.
  if (!any && config_.excitation_threshold > 0) {
    bool excited = false;
    for (int k = 0; k < m_; ++k) excited = excited || Excited(k, t);
    if (excited) any = GainDetect(recent_gain_, detected, nullptr, t);
  }
  if (any) {
    StartEpisode(t, detected);
    return;
  }
  if (config_.excitation_threshold > 0) UpdateSuspicions(t, z);
}

void EstimatorFdi::UpdateSuspicions(double t, const Eigen::VectorXd& z) {
  for (int k = 0; k < m_; ++k) {
    if (status_[k].state != ChannelState::kHealthy && status_[k].state != ChannelState::kLoe) continue;
    // The patrol: excitation_patrol after the last excitation began (excite_after_ - 2 excitation_time).
    const bool patrol = config_.excitation_patrol > 0 &&
                        t >= excite_after_[k] - 2 * config_.excitation_time + config_.excitation_patrol;
    if (Excited(k, t) || t < excite_after_[k] || !(z(k) > config_.excitation_threshold || patrol)) continue;
    // The hypothesis set {healthy, faulty} is open on k: excite it (ProbingSignal) for excitation_time.
    status_[k].t_excited = t;
    excite_until_[k] = t + config_.excitation_time;
    excite_after_[k] = excite_until_[k] + config_.excitation_time;
    probe_origin_[k] = t;
    ++excitations_;
  }
}

int EstimatorFdi::EstimateChangeTime(int oldest, int detected_at) const {
  // A best tau within a coarse step of the search's far end is not an estimate but the edge of the
  // search: the change may be older (an LOE at a small command is detected tens of seconds after it
  // began). Then the search is repeated over change_search_max, on the longer window (the rss of
  // two windows are not comparable). A change older than the search, taken for a recent one, leaves
  // the channel's changed stretch before tau fitted by its old model, and that misfit leaks into
  // the estimates: the true class was rejected and, in the next episode, a healthy channel given one.
  // `oldest` (a tau found before) is always inside the search, so a later search cannot make tau
  // younger only because the old one fell off its far end.
  const int step = std::max(1, knot_len_ / 2);
  const int len = std::clamp(Last() - oldest + step, search_len_, std::max(search_len_, search_max_len_));
  int lo = 0;
  const int tau = SearchChangeTime(len, &lo, detected_at);
  if (search_max_len_ <= len || tau - lo >= step) return tau;
  if (std::max(first_ + 1, Last() - search_max_len_) >= lo) return tau;  // no older data
  return SearchChangeTime(search_max_len_, &lo, detected_at);
}

int EstimatorFdi::SearchChangeTime(int len, int* lowest, int detected_at) const {
  // Least-squares change point: the tau whose episode model fits the recent data best.
  const int last = Last();
  const int start = std::max(first_, last - len - knot_len_);
  const int knots = KnotsFor(last - start);
  int best = last - det_post_;
  double best_rss = INFINITY;
  // The candidates of one pass, in the order they are considered (the first of equal rss wins).
  auto consider = [&](const std::vector<int>& taus) {
    const std::vector<std::optional<double>> rss = CandidateRss(start, knots, last, taus);
    for (size_t i = 0; i < taus.size(); ++i)
      if (rss[i] && *rss[i] < best_rss) {
        best_rss = *rss[i];
        best = taus[i];
      }
  };
  // Every sample of the detector's recent part first: an abrupt change is detected within it, and
  // there the rss is not smooth in tau (a sample off on a large step is a large misfit, and with
  // little or no sensor noise nothing else is), so a grid would step over the minimum and settle on
  // a wrong tau far back. Then a coarse grid (every half knot) over the rest of the search and every
  // sample around its best: a slow onset (stuck at the held value, an LOE at a small command) is
  // detected late, its tau is far back, and its rss is smooth.
  const int lo = std::max(start + 1, last - len), step = std::max(1, knot_len_ / 2);
  *lowest = lo;
  const int dense_lo = std::max(lo, last - det_post_ - 1);
  std::vector<int> taus;
  for (int tau = last - 1; tau >= dense_lo; --tau) taus.push_back(tau);
  // A search after a detection raised under a dither (detected_at >= 0): the abrupt change lies in
  // the detector's recent part at the detection, which the last second no longer covers.
  if (detected_at >= 0)
    for (int tau = std::min(detected_at, dense_lo - 1); tau >= std::max(lo, detected_at - det_post_ - 1); --tau) taus.push_back(tau);
  consider(taus);
  const int dense_best = best;
  taus.clear();
  for (int tau = dense_lo - 1; tau >= lo; tau -= step) taus.push_back(tau);
  consider(taus);
  const int coarse = best;
  if (coarse != dense_best) {
    taus.clear();
    for (int tau = std::max(lo, coarse - step + 1); tau < std::min(dense_lo, coarse + step); ++tau)
      if (tau != coarse) taus.push_back(tau);
    consider(taus);
  }
  return best;
}

std::vector<std::optional<double>> EstimatorFdi::CandidateRss(int start, int knots, int end,
                                                              const std::vector<int>& taus) const {
  std::vector<std::optional<double>> out(taus.size());
  if (taus.empty()) return out;
  std::vector<size_t> order(taus.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return taus[a] < taus[b]; });
  // Build's priors and its samples before the earliest tau; before any tau InputModel does not
  // depend on tau, so this one regression is every candidate's up to its tau.
  OutputErrorRegression prefix = Build({Model::kEpisode, start, taus[order.front()], knots}, start, nominal_);
  int next = start;  // first sample not yet in `prefix`
  for (size_t i : order) {
    const Window w{Model::kEpisode, start, taus[i], knots};
    for (; next < w.tau; ++next) AddStep(prefix, w, next, nominal_);
    OutputErrorRegression r = prefix;
    for (int j = w.tau; j < end; ++j) AddStep(r, w, j, nominal_);
    const auto s = r.Solve();
    if (s.ok) out[i] = s.rss;
  }
  return out;
}

void EstimatorFdi::RefineChangeTime(bool full) {
  Episode& e = *episode_;
  if (full) {
    // The whole change-time search again, now with the post-change samples up to the isolation.
    // A detection one to three samples after the change, after a constant command, leaves every
    // tau of the constant stretch explaining those few samples (with exact data, to the rounding
    // of the normal equations): the data could not tell them apart yet, and tau +- a few samples
    // of an arbitrary one need not reach the true change.
    const int tau = EstimateChangeTime(e.tau, e.gated ? e.opened : -1);
    if (tau != e.tau) {
      const int start = std::max(first_, tau - pre_len_);
      const Window w{Model::kEpisode, start, tau, KnotsFor(EpisodeEnd(tau, e.opened) - start + 1)};
      e.tau = tau;
      e.start = start;
      e.knots = w.knots;
      e.regression = Build(w, Last(), e.pre);
      for (int k = 0; k < m_; ++k)
        if (isolated_[k] || status_[k].state == ChannelState::kSuspected) status_[k].t_fault_start = t_[Index(tau)];
    }
    return;
  }
  const int radius = 3;  // samples either side
  int best = e.tau;
  double best_rss = INFINITY;
  std::optional<OutputErrorRegression> best_r;
  for (int tau = std::max(e.start + 1, e.tau - radius); tau <= std::min(Last() - 1, e.tau + radius); ++tau) {
    OutputErrorRegression r = Build({Model::kEpisode, e.start, tau, e.knots}, Last(), e.pre);
    const auto s = r.Solve();
    if (s.ok && s.rss < best_rss) {
      best_rss = s.rss;
      best = tau;
      best_r = std::move(r);
    }
  }
  if (best == e.tau || !best_r) return;
  e.tau = best;
  e.regression = std::move(*best_r);
  for (int k = 0; k < m_; ++k)
    if (isolated_[k] || status_[k].state == ChannelState::kSuspected) status_[k].t_fault_start = t_[Index(best)];
}

void EstimatorFdi::StartEpisode(double t, const std::vector<bool>& detected) {
  for (int k = 0; k < m_; ++k) {
    if (!detected[k]) continue;
    status_[k].state = ChannelState::kSuspected;
    status_[k].confidence = 0.5;
    status_[k].t_detected = t;
    status_[k].t_isolated = -1.0;
    if (!Excited(k, t)) probe_origin_[k] = t;  // an excited channel's square wave runs on
    probe_until_[k] = t + config_.probe_max_time;
    Emit(FdiEvent::Kind::kDetected, k, t);
  }
  const int tau = EstimateChangeTime();
  const int start = std::max(first_, tau - pre_len_);
  const Window w{Model::kEpisode, start, tau, KnotsFor(EpisodeEnd(tau, Last()) - start + 1)};
  bool gated = false;  // raised while a dither was on (excitation on suspicion)
  for (int k = 0; k < m_; ++k) gated = gated || Excited(k, t);
  episode_ = Episode{tau, start, Last(), Last(), w.knots, -1, nominal_, Build(w, Last(), nominal_), gated, -1, std::nullopt};
  PlaceAlternative();
  isolated_.assign(m_, false);
  imposed_.assign(m_, false);
  isolation_run_.assign(m_, 0);
  class_run_.assign(m_, 0);
  class_candidate_.assign(m_, -1);
  for (int k = 0; k < m_; ++k)
    if (detected[k]) status_[k].t_fault_start = t_[Index(tau)];
  StepEpisode(t);
}

void EstimatorFdi::PlaceAlternative() {
  Episode& e = *episode_;
  e.alt.reset();
  e.alt_tau = -1;
  if (!e.gated) return;
  // The best change time within the detector's recent part at the detection (where a change the
  // dither exposed lies), on the episode's window (same start and knots: the rss are comparable).
  std::vector<int> taus;
  for (int tau = std::min(e.opened, Last() - 1); tau >= std::max(e.start + 1, e.opened - det_post_ - 1); --tau) taus.push_back(tau);
  const std::vector<std::optional<double>> rss = CandidateRss(e.start, e.knots, Last(), taus);
  double best_rss = INFINITY;
  for (size_t i = 0; i < taus.size(); ++i)
    if (rss[i] && *rss[i] < best_rss) best_rss = *rss[i], e.alt_tau = taus[i];
  if (e.alt_tau < 0 || e.alt_tau == e.tau) {
    e.alt_tau = -1;
    return;
  }
  e.alt = Build({Model::kEpisode, e.start, e.alt_tau, e.knots}, Last(), e.pre);
}

void EstimatorFdi::StepEpisode(double t) {
  Episode& e = *episode_;
  for (; e.added < Last(); ++e.added) {
    AddStep(e.regression, {Model::kEpisode, e.start, e.tau, e.knots}, e.added, e.pre);
    if (e.alt) AddStep(*e.alt, {Model::kEpisode, e.start, e.alt_tau, e.knots}, e.added, e.pre);
  }
  // Under a dither the detection came a few samples after the change, and the tau found then may be
  // an earlier excursion (often the one that raised the suspicion): until a channel is isolated, the
  // change time is searched again in full (with the detection's recent part) every decision_persistence.
  if (e.gated && e.refine_at < 0 && Last() > e.opened && (Last() - e.opened) % std::max(1, persistence_len_) == 0) {
    RefineChangeTime(true);
    PlaceAlternative();
  }
  const int post = Last() - e.tau;
  const bool final_call = Last() >= EpisodeEnd(e.tau, e.opened);
  const auto s = e.regression.Solve();
  // Under a dither (gated episode) the alternative change time's fit: isolation and class tests are
  // then joint GLRs over both taus (each statistic with its tau's excess rss over the better one).
  std::optional<OutputErrorRegression::Solution> sa;
  if (e.alt && s.ok) {
    sa = e.alt->Solve();
    if (!sa->ok) sa.reset();
  }
  const double rss_min = sa ? std::min(s.rss, sa->rss) : s.rss;
  if (s.ok && post >= 2) {
    for (int k = 0; k < m_; ++k) {
      if (imposed_[k]) continue;  // decided from outside (Impose): the episode leaves it alone
      const int ia = n_ + m_ + k, ic = n_ + 2 * m_ + k;
      auto fit = [&](const OutputErrorRegression::Solution& so, Eigen::Vector2d& change, Eigen::Matrix2d& cov) {
        change << so.theta(ia), so.theta(ic);  // from the model in force
        cov << so.covariance(ia, ia), so.covariance(ia, ic), so.covariance(ic, ia), so.covariance(ic, ic);
        return change.dot(cov.ldlt().solve(change));
      };
      Eigen::Vector2d change;
      Eigen::Matrix2d cov;
      double wald = fit(s, change, cov);
      std::optional<AlternativeFit> alt;
      if (sa) {
        Eigen::Vector2d change_a;
        Eigen::Matrix2d cov_a;
        const double wald_a = fit(*sa, change_a, cov_a);
        wald = std::min(s.rss - rss_min + wald, sa->rss - rss_min + wald_a);
        // Classify gets the better fit's (a, c) and the other one as the alternative.
        AlternativeFit other{e.pre[k].gain + change_a(0), e.pre[k].offset + change_a(1), cov_a, sa->rss - rss_min};
        if (sa->rss < s.rss) {
          other = {e.pre[k].gain + change(0), e.pre[k].offset + change(1), cov, s.rss - rss_min};
          change = change_a, cov = cov_a;
        }
        alt = other;
      }
      const double a = e.pre[k].gain + change(0), c = e.pre[k].offset + change(1);
      // Isolation and class decisions must hold for decision_persistence: right after tau the
      // few post samples and a slightly misplaced tau make transient excursions of the estimates.
      isolation_run_[k] = wald > config_.isolation_threshold ? isolation_run_[k] + 1 : 0;
      // A channel the detector did not flag is isolated only on longer evidence: right after tau the
      // misfit of a slightly misplaced tau on the faulty channel leaks into the others' parameters.
      // Under a dither (gated) the detector's flag is no attribution: the recent-gain test of an excited
      // channel also falls when another channel steps inside its short window, and the square wave
      // of a dithered channel that stops responding leaks into the other's step. Every channel then
      // needs the episode's own evidence for unflagged_persistence, on a tau searched again meanwhile.
      const bool flagged = status_[k].state == ChannelState::kSuspected && !e.gated;
      if (!isolated_[k] && isolation_run_[k] >= (flagged ? persistence_len_ : unflagged_len_)) {
        isolated_[k] = true;
        if (status_[k].state != ChannelState::kSuspected) {  // isolated without having been detected
          status_[k].t_detected = t;
          if (!Excited(k, t)) probe_origin_[k] = t;
          probe_until_[k] = t + config_.probe_max_time;
          Emit(FdiEvent::Kind::kDetected, k, t);
        }
        status_[k].t_fault_start = t_[Index(e.tau)];
        status_[k].t_isolated = t;
        status_[k].state = ChannelState::kAmbiguous;
        status_[k].confidence = TwoSidedConfidence(std::sqrt(wald) - std::sqrt(config_.isolation_threshold) + 2.0);
        Emit(FdiEvent::Kind::kIsolated, k, t);
      }
      if (isolated_[k]) {
        Classify(k, t, a, c, cov, final_call, alt ? &*alt : nullptr);
      } else if (status_[k].state == ChannelState::kSuspected && post >= isolation_len_ &&
                 Last() - e.opened >= unflagged_len_ + steps_per_s_) {
        // Flagged by the detector, never isolated: not this channel. Back to its model in force (and no more probing).
        RestoreInForce(k, t);
      }
    }
  }
  // tau was estimated from the data up to the detection; a sample off leaks a large fault's misfit
  // into the other channels and biases (a, c). It is searched again in full on the first isolation
  // (RefineChangeTime) and refined by +-3 samples 1 s later.
  const bool any_isolated = std::any_of(isolated_.begin(), isolated_.end(), [](bool b) { return b; });
  if (any_isolated && (e.refine_at < 0 || Last() == e.refine_at)) {
    const bool first = e.refine_at < 0;
    if (first) e.refine_at = Last() + steps_per_s_;
    // Under a dither (gated) the detection comes a few samples after the change, too early to tell
    // tau from an earlier excursion (often the one that raised the suspicion): the second search is full too.
    RefineChangeTime(first || e.gated);
    if (e.gated) PlaceAlternative();  // on the (possibly moved) window
  }
  // A detection that nothing explains within the isolation time is a false alarm: back to the model in force.
  const bool none_isolated = std::none_of(isolated_.begin(), isolated_.end(), [](bool b) { return b; });
  // (A slow onset has its tau far back: an isolation still gets its persistence and a second after the detection.)
  const bool unexplained = none_isolated && post >= isolation_len_ && Last() - e.opened >= persistence_len_ + steps_per_s_;
  if (final_call || unexplained) CloseEpisode(t);
}

void EstimatorFdi::RestoreInForce(int k, double t) {
  ChannelStatus& st = status_[k];
  const auto& f = in_force_[k];
  st.state = !f ? ChannelState::kHealthy
                : f->type == FaultType::kLoe ? ChannelState::kLoe
                : f->type == FaultType::kOutage ? ChannelState::kOutage : ChannelState::kStuck;
  st.confidence = f ? in_force_confidence_[k] : 0.5;
  st.open.clear();
  Emit(FdiEvent::Kind::kCleared, k, t);
}

EstimatorFdi::Nominal EstimatorFdi::InForceNominal(int k) const {
  const auto& f = in_force_[k];
  return !f ? Nominal{}
            : f->type == FaultType::kLoe ? Nominal{f->effectiveness, 0.0}
            : f->type == FaultType::kOutage ? Nominal{0.0, 0.0}
            : Nominal{config_.stuck_gain.empty() ? 0.0 : config_.stuck_gain[static_cast<size_t>(k)], f->stuck_value};
}

void EstimatorFdi::CloseEpisode(double t) {
  for (int k = 0; k < m_; ++k) {
    ChannelStatus& st = status_[k];
    // Still undecided (no excitation in refine_window): keep the model in force.
    if (st.state == ChannelState::kSuspected || st.state == ChannelState::kAmbiguous) RestoreInForce(k, t);
    nominal_[k] = InForceNominal(k);
  }
  episode_.reset();
  isolated_.assign(m_, false);
  imposed_.assign(m_, false);
}

void EstimatorFdi::Classify(int k, double t, double a, double c, const Eigen::Matrix2d& cov, bool final_call,
                            const AlternativeFit* alt) {
  const auto& cf = config_;
  // The class decision is a set of GLR tests on (a, c): the regression is linear and Gaussian, so
  // the profile likelihood of a hypothesis region R is the Mahalanobis distance D_R of (a, c) to
  // R under cov (inflated for the unmodelled). R is rejected when D_R > class_chi2; the channel is
  // classified when exactly one region is left, and stays ambiguous (with the regions still open)
  // otherwise. Regions: healthy (1, 0); LOE {(g, 0): lost_max <= g <= 1 - loe_min}; outage
  // {(0, u): |u| < stuck_min} (nothing useful, at most a small frozen value); stuck {(0, u): |u| >=
  // stuck_min}. The gaps between LOE, healthy and outage are indifference zones.
  const Eigen::Matrix2d S = cf.class_inflation * cf.class_inflation * cov;
  const Eigen::Matrix2d Si = S.inverse();
  auto dist = [&](double ha, double hc) {
    const Eigen::Vector2d e(a - ha, c - hc);
    return e.dot(Si * e);
  };
  // Nearest point of a segment on the line a = 0 (stuck) or c = 0 (LOE): the conditional estimate, clipped.
  const double c0 = c - S(1, 0) / S(0, 0) * a;
  const double a0 = a - S(0, 1) / S(1, 1) * c, sa0 = std::sqrt(std::max(1e-30, cov(0, 0) - cov(0, 1) * cov(0, 1) / cov(1, 1)));
  // The stuck class sits at a = stuck_gain (0 unless the channel stands for a set of actuators).
  const double s0 = cf.stuck_gain.empty() ? 0.0 : cf.stuck_gain[static_cast<size_t>(k)];
  const double cs = c - S(1, 0) / S(0, 0) * (a - s0);
  const double stuck_c = std::fabs(cs) >= cf.stuck_min ? cs : (cs >= 0 ? cf.stuck_min : -cf.stuck_min);
  const double outage_c = std::clamp(c0, -cf.stuck_min, cf.stuck_min);
  const double loe_a = std::clamp(a0, cf.lost_max, 1.0 - cf.loe_min);
  std::array<double, kClasses> d2 = {dist(1.0, 0.0), dist(loe_a, 0.0), dist(0.0, outage_c), dist(s0, stuck_c)};
  double d2_zero = dist(0.0, 0.0);
  if (alt) {
    // The joint GLR over the two change times (AlternativeFit): a class is rejected only when it is
    // rejected at both, each distance counted with its change time's excess rss. (a, c) and cov are
    // those of the better-fitting tau; `alt` carries the other one.
    const Eigen::Matrix2d Sa = cf.class_inflation * cf.class_inflation * alt->cov;
    const Eigen::Matrix2d Sai = Sa.inverse();
    auto dist_alt = [&](double ha, double hc) {
      const Eigen::Vector2d e(alt->a - ha, alt->c - hc);
      return e.dot(Sai * e);
    };
    const double ac0 = alt->c - Sa(1, 0) / Sa(0, 0) * alt->a, aa0 = alt->a - Sa(0, 1) / Sa(1, 1) * alt->c;
    const double acs = alt->c - Sa(1, 0) / Sa(0, 0) * (alt->a - s0);
    const double astuck_c = std::fabs(acs) >= cf.stuck_min ? acs : (acs >= 0 ? cf.stuck_min : -cf.stuck_min);
    const std::array<double, kClasses> d2a = {dist_alt(1.0, 0.0), dist_alt(std::clamp(aa0, cf.lost_max, 1.0 - cf.loe_min), 0.0),
                                              dist_alt(0.0, std::clamp(ac0, -cf.stuck_min, cf.stuck_min)), dist_alt(s0, astuck_c)};
    for (int i = 0; i < kClasses; ++i) d2[i] = std::min(d2[i], alt->excess_rss + d2a[i]);
    d2_zero = std::min(d2_zero, alt->excess_rss + dist_alt(0.0, 0.0));
  }
  int open = 0, last_open = -1;
  ChannelStatus& st = status_[k];
  st.open.clear();
  st.a_estimate = a, st.c_estimate = c, st.a_std = std::sqrt(cov(0, 0)), st.c_std = std::sqrt(cov(1, 1));
  for (int i = 0; i < kClasses; ++i)
    if (d2[i] <= cf.class_chi2) ++open, last_open = i, st.open.push_back(kClassStates[i]);
  // Confidence of the decided class: the weakest rejection of the others, as a two-sided z.
  auto confidence = [&](int chosen) {
    double zmin = INFINITY;
    for (int i = 0; i < kClasses; ++i)
      if (i != chosen) zmin = std::min(zmin, std::sqrt(d2[i]));
    return TwoSidedConfidence(zmin);
  };
  const bool undecided = st.state == ChannelState::kSuspected || st.state == ChannelState::kAmbiguous;
  int candidate = open == 1 ? last_open : -1;
  // A channel known to be lost (healthy and LOE rejected) whose frozen value sits near stuck_min
  // (outage and stuck both open): the outage proper is the point (0, 0), "nothing applied". When
  // the data reject that point too, by the same GLR test (P = exp(-class_chi2 / 2) for an outage),
  // the channel is frozen at a value that is not 0: stuck at its estimate cs, whose own error (sigma) the
  // designer gets as it is. So a value frozen just above or below stuck_min is decided as soon as
  // it is a few sigma from 0, not at the episode's end.
  const bool lost_only = open == 2 && d2[kOutageClass] <= cf.class_chi2 && d2[kStuckClass] <= cf.class_chi2;
  if (lost_only && d2_zero > cf.class_chi2) candidate = kStuckClass;
  class_run_[k] = candidate == class_candidate_[k] ? class_run_[k] + 1 : 1;
  class_candidate_[k] = candidate;
  // At the episode's end a lost channel with both lost classes still open is not left undecided:
  // it is stuck at its estimate when the data reject the outage point (0, 0) by the same test as
  // during the episode (D > class_chi2, without the persistence), else an outage (its frozen value,
  // if any, is not told from 0 at that level). A weaker test here (3 sigma of the conditional c)
  // turned a true outage whose offset the current had pulled to -0.024 +- 0.008 rad into "stuck".
  if (final_call && lost_only && undecided) {
    const bool stuck = d2_zero > cf.class_chi2;
    Decide(k, t, stuck ? ChannelState::kStuck : ChannelState::kOutage,
           TwoSidedConfidence(std::sqrt(stuck ? std::min({d2[0], d2[kLoeClass], d2_zero}) : std::min(d2[0], d2[kLoeClass]))), 0.0,
           0.0, stuck ? cs : 0.0);
    return;
  }
  if (candidate < 0 || class_run_[k] < persistence_len_ || Last() - episode_->tau < class_min_len_) {
    // Nothing, or more than one class, explains the data: no decision (a class already decided stands).
    if (undecided) st.state = ChannelState::kAmbiguous;
    return;
  }
  // The one class left; a decided class is revised when the data leave only another one.
  const ChannelState state = kClassStates[candidate];
  switch (state) {
    case ChannelState::kHealthy:
      Decide(k, t, state, confidence(candidate), 1.0, 0.0, 0.0);
      break;
    case ChannelState::kOutage:
      Decide(k, t, state, confidence(candidate), 0.0, 0.0, 0.0);
      break;
    case ChannelState::kStuck:
      // (With the outage region still open, the weakest of the rejections of healthy, LOE and the point 0.)
      Decide(k, t, state,
             open == 1 ? confidence(candidate) : TwoSidedConfidence(std::sqrt(std::min({d2[0], d2[kLoeClass], d2_zero}))), 0.0,
             0.0, cs);
      break;
    default: {  // LOE: Gamma_hat = a given c = 0, bound from its standard deviation
      const double gamma = std::clamp(a0, 1e-3, 1.0);
      const double xi = cf.xi_inflation * cf.xi_z * sa0 + cf.xi_floor;
      const double bound = std::min(xi, 0.5 * gamma);
      Decide(k, t, ChannelState::kLoe, confidence(last_open) * (bound / xi), gamma, bound, 0.0);
    }
  }
}

void EstimatorFdi::Decide(int k, double t, ChannelState state, double confidence, double gamma, double bound, double stuck) {
  ChannelStatus& st = status_[k];
  const bool first = st.state == ChannelState::kSuspected || st.state == ChannelState::kAmbiguous;
  st.state = state;
  st.confidence = confidence;
  st.effectiveness = gamma;
  st.bound = bound;
  st.stuck_value = stuck;
  std::optional<ActuatorFault> f;
  if (state != ChannelState::kHealthy) {
    f = ActuatorFault{};
    f->actuator = k + 1;
    f->type = state == ChannelState::kLoe ? FaultType::kLoe : state == ChannelState::kOutage ? FaultType::kOutage : FaultType::kStuck;
    if (state == ChannelState::kLoe) {
      f->effectiveness = gamma;
      f->bound = bound;
    }
    if (state == ChannelState::kStuck) f->stuck_value = stuck;
  }
  const bool was_faulty = in_force_[k].has_value();
  in_force_[k] = f;
  in_force_confidence_[k] = confidence;
  if (first) Emit(f || !was_faulty ? FdiEvent::Kind::kClassified : FdiEvent::Kind::kCleared, k, t);
}

void EstimatorFdi::Impose(int actuator, double t, const ActuatorFault& f, double confidence) {
  Require(actuator >= 1 && actuator <= m_, "Impose: actuator = " + std::to_string(actuator) + " is outside 1.." + std::to_string(m_));
  Require(f.type == FaultType::kLoe || f.type == FaultType::kOutage || f.type == FaultType::kStuck,
          std::string("Impose: fault type ") + fdir::supervisor_free::ToString(f.type) + " is not loe, outage or stuck");
  Require(std::isfinite(f.effectiveness) && std::isfinite(f.stuck_value) && std::isfinite(f.bound) && std::isfinite(t),
          "Impose: a value of the fault (or t) is not finite");
  Require(f.type != FaultType::kLoe || (f.effectiveness > 0.0 && f.effectiveness < 1.0),
          "Impose: effectiveness = " + std::to_string(f.effectiveness) + " must be in (0, 1) for loe");
  Require(confidence >= 0.0 && confidence <= 1.0, "Impose: confidence = " + std::to_string(confidence) + " must be in [0, 1]");
  const int k = actuator - 1;
  const ChannelState state = f.type == FaultType::kLoe ? ChannelState::kLoe : f.type == FaultType::kOutage ? ChannelState::kOutage
                                                                                                          : ChannelState::kStuck;
  Decide(k, t, state, confidence, f.type == FaultType::kLoe ? f.effectiveness : 0.0, f.type == FaultType::kLoe ? f.bound : 0.0,
         f.type == FaultType::kStuck ? f.stuck_value : 0.0);
  status_[k].open.clear();
  if (episode_) {
    imposed_[k] = true;
  } else {  // no episode: the detector assumes the new model in force at once (as CloseEpisode would)
    nominal_[k] = InForceNominal(k);
  }
  CheckReport();
}

void EstimatorFdi::Emit(FdiEvent::Kind kind, int k, double t) { events_.push_back({kind, k + 1, t, status_[k], {}}); }

FaultReport EstimatorFdi::CurrentEstimate() const {
  FaultReport r;
  r.t_reported = last_t_.value_or(0.0);
  for (int k = 0; k < m_; ++k) {
    if (!in_force_[k]) continue;
    r.faults.push_back(*in_force_[k]);
    r.confidence.push_back(in_force_confidence_[k]);
    r.t_fault = std::max(r.t_fault, status_[k].t_fault_start);
  }
  r.probe_energy = probe_.energy;
  r.probe_time = probe_.seconds;
  r.probe_peak = probe_.peak;
  r.probes = probe_.probes;
  return r;
}

void EstimatorFdi::CheckReport() {
  const FaultReport now = CurrentEstimate();
  auto find = [](const FaultReport& r, int actuator) -> const ActuatorFault* {
    for (const auto& f : r.faults)
      if (f.actuator == actuator) return &f;
    return nullptr;
  };
  bool changed = false;
  for (int k = 1; k <= m_ && !changed; ++k) {
    const ActuatorFault *a = find(reported_, k), *b = find(now, k);
    if (!a != !b) {
      changed = true;
    } else if (a) {
      changed = a->type != b->type ||
                (b->type == FaultType::kLoe &&
                 (std::fabs(a->effectiveness - b->effectiveness) > 0.5 * a->bound || b->bound < 0.5 * a->bound)) ||
                (b->type == FaultType::kStuck && std::fabs(a->stuck_value - b->stuck_value) > config_.stuck_min);
    }
  }
  if (!changed) return;
  pending_report_ = now;
  if (episode_) pending_report_->t_fault = t_[Index(episode_->tau)];
  reported_ = now;
}

std::optional<FaultReport> EstimatorFdi::Update() {
  auto r = pending_report_;
  pending_report_.reset();
  return r;
}

std::vector<FdiEvent> EstimatorFdi::TakeEvents() {
  std::vector<FdiEvent> out;
  out.swap(events_);
  return out;
}

Eigen::VectorXd EstimatorFdi::ProbingSignal(double t) const {
  Eigen::VectorXd d = Eigen::VectorXd::Zero(m_);
  for (int k = 0; k < m_; ++k) {
    const auto s = status_[k].state;
    const bool episode = (s == ChannelState::kSuspected || s == ChannelState::kAmbiguous) && t <= probe_until_[k];
    if (!episode && !Excited(k, t)) continue;
    const double period = config_.probe_period * (1.0 + 0.5 * k);  // distinct periods: channels separable
    const double phase = std::fmod(t - probe_origin_[k], period);
    d(k) = phase < 0.5 * period ? probe_amplitude_(k) : -probe_amplitude_(k);
  }
  return d;
}

}  // namespace fdi
