#include "fdi/set_estimator_fdi.h"

#include <algorithm>
#include <stdexcept>
#include <cmath>
#include <complex>
#include <string>

#include <unsupported/Eigen/MatrixFunctions>

#include "supervisor_free/actuator_sets.h"

namespace fdi {

namespace sf = fdir::supervisor_free;

namespace {

std::vector<std::vector<int>> SetsOf(const Eigen::MatrixXd& B) {
  if (B.size() == 0 || !B.allFinite()) throw std::invalid_argument("SetEstimatorFdi: B must be non-empty and finite");
  try {
    return sf::IndistinguishableSets(B);
  } catch (const std::exception& e) {
    throw std::invalid_argument(std::string("SetEstimatorFdi: B: ") + e.what());
  }
}

Eigen::MatrixXd ReducedB(const Eigen::MatrixXd& B, const std::vector<std::vector<int>>& sets, double unit) {
  if (!(std::isfinite(unit) && unit > 0.0))
    throw std::invalid_argument("SetEstimatorFdi: input_unit = " + std::to_string(unit) + " must be finite and > 0");
  Eigen::MatrixXd Bv(B.rows(), static_cast<Eigen::Index>(sets.size()));
  for (size_t j = 0; j < sets.size(); ++j) Bv.col(static_cast<Eigen::Index>(j)) = unit * B.col(sets[j].front() - 1);
  return Bv;
}

EstimatorFdiConfig ReducedConfig(EstimatorFdiConfig config, const std::vector<std::vector<int>>& sets) {
  if (!config.stuck_gain.empty())
    throw std::invalid_argument("SetEstimatorFdi: config.stuck_gain must be empty (it is set from the actuator sets)");
  for (const auto& s : sets) config.stuck_gain.push_back(static_cast<double>(s.size() - 1) / static_cast<double>(s.size()));
  // The excitation on suspicion (EstimatorFdiConfig::excitation_threshold) is not used on sets: their
  // excitation is the member test, after a detection (a common dither would move a healthy set). The
  // common dither keeps the amplitude the member test was calibrated with (probe_snr at most 0.7).
  config.excitation_threshold = 0.0;
  config.probe_snr = std::min(config.probe_snr, 0.7);
  return config;
}

void RequireSquare(const Eigen::MatrixXd& A) {
  if (A.rows() != A.cols() || A.rows() == 0 || !A.allFinite())
    throw std::invalid_argument("SetEstimatorFdi: A must be square, n x n with n > 0, and finite");
}

}  // namespace

Eigen::MatrixXd StabilisingInjection(const Eigen::MatrixXd& A, double margin) {
  RequireSquare(A);
  if (!(std::isfinite(margin) && margin > 0.0))
    throw std::invalid_argument("StabilisingInjection: margin = " + std::to_string(margin) + " must be finite and > 0");
  const Eigen::Index n = A.rows();
  Eigen::EigenSolver<Eigen::MatrixXd> es(A);
  if (es.info() != Eigen::Success) throw std::invalid_argument("StabilisingInjection: the eigen-decomposition of A failed");
  const Eigen::VectorXcd lambda = es.eigenvalues();
  double alpha = 0.0;
  for (Eigen::Index i = 0; i < n; ++i)
    if (lambda(i).real() > 0.0) alpha = std::max(alpha, lambda(i).real() + margin);
  if (alpha == 0.0) return Eigen::MatrixXd::Zero(n, n);
  const Eigen::MatrixXcd V = es.eigenvectors();
  Eigen::FullPivLU<Eigen::MatrixXcd> lu(V);
  if (lu.rank() < n || lu.rcond() < 1e-10) return alpha * Eigen::MatrixXd::Identity(n, n);  // defective: shift everything
  const Eigen::MatrixXcd W = lu.inverse();  // rows: left eigenvectors, W V = I
  Eigen::MatrixXcd P = Eigen::MatrixXcd::Zero(n, n);
  for (Eigen::Index i = 0; i < n; ++i)
    if (lambda(i).real() > 0.0) P += V.col(i) * W.row(i);
  return alpha * P.real();  // the unstable set is closed under conjugation: P is real
}

SetEstimatorFdi::SetEstimatorFdi(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Bw, double dt,
                                 const Eigen::VectorXd& noise_std, const EstimatorFdiConfig& config, double input_unit,
                                 const MemberTestConfig& member)
    : sets_(SetsOf(B)),
      m_(static_cast<int>(B.cols())),
      L_((RequireSquare(A), StabilisingInjection(A))),
      inner_(A - L_, ReducedB(B, sets_, input_unit), Bw, dt, noise_std, ReducedConfig(config, sets_)),
      status_(static_cast<size_t>(B.cols())),
      max_interval_(config.max_sample_interval * dt),
      unit_(input_unit),
      mcfg_(member),
      cfg_(config),
      member_(sets_.size()),
      detected_seen_(sets_.size(), -1.0),
      member_candidate_(sets_.size(), -2),
      member_since_(sets_.size(), 0.0) {
  auto bad = [](const char* field, double v) {
    return std::invalid_argument(std::string("SetEstimatorFdi: member.") + field + " = " + std::to_string(v) + " must be finite and " +
                                 (std::string(field) == "amplitude" ? ">= 0" : "> 0"));
  };
  if (!(std::isfinite(member.amplitude) && member.amplitude >= 0.0)) throw bad("amplitude", member.amplitude);
  if (!(std::isfinite(member.period) && member.period > 0.0)) throw bad("period", member.period);
  if (!(std::isfinite(member.max_time) && member.max_time > 0.0)) throw bad("max_time", member.max_time);
  if (!(std::isfinite(member.min_time) && member.min_time > 0.0)) throw bad("min_time", member.min_time);
  if (!(std::isfinite(member.persistence) && member.persistence > 0.0)) throw bad("persistence", member.persistence);
  if (!(std::isfinite(member.tolerance) && member.tolerance > 0.0)) throw bad("tolerance", member.tolerance);
  if (member.min_time >= member.max_time)
    throw std::invalid_argument("SetEstimatorFdi: member.min_time = " + std::to_string(member.min_time) +
                                " must be below member.max_time = " + std::to_string(member.max_time));
  {
    // Exact ZOH of e' = (A - L) e + B h + Bw w for the member regression.
    const Eigen::Index n = A.rows(), m = B.cols(), q = Bw.cols();
    Eigen::MatrixXd M = Eigen::MatrixXd::Zero(n + m + q, n + m + q);
    M.topLeftCorner(n, n) = A - L_;
    M.block(0, n, n, m) = B;
    if (q > 0) M.block(0, n + m, n, q) = Bw;
    const Eigen::MatrixXd E = (M * dt).exp();
    Ad_m_ = E.topLeftCorner(n, n);
    Bd_m_ = E.block(0, n, n, m);
    Bwd_m_ = E.block(0, n + m, n, q);
    w_ = noise_std.array().square().inverse().matrix();
  }
  if (!L_.isZero(0.0)) {
    // First-order hold of z' = (A - L) z + L y between samples: exp of [[A - L, L, 0], [0, 0, I], [0, 0, 0]] dt.
    const Eigen::Index n = A.rows();
    Eigen::MatrixXd M = Eigen::MatrixXd::Zero(3 * n, 3 * n);
    M.topLeftCorner(n, n) = A - L_;
    M.block(0, n, n, n) = L_;
    M.block(n, 2 * n, n, n).setIdentity();
    const Eigen::MatrixXd E = (M * dt).exp();
    Phi_ = E.topLeftCorner(n, n);
    const Eigen::MatrixXd Ga = E.block(0, n, n, n), Gb = E.block(0, 2 * n, n, n) / dt;
    G0_ = Ga - Gb;
    G1_ = Gb;
  }
  RefreshStatus();
}

void SetEstimatorFdi::Observe(double t_k, const Eigen::VectorXd& x_measured_k, const Eigen::VectorXd& u_commanded_prev) {
  Eigen::VectorXd v;
  if (u_commanded_prev.size() != 0) {
    if (u_commanded_prev.size() != m_)
      throw std::invalid_argument("SetEstimatorFdi: u_commanded_prev has size " + std::to_string(u_commanded_prev.size()) +
                                  ", expected " + std::to_string(m_));
    v = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(sets_.size()));
    for (size_t j = 0; j < sets_.size(); ++j)
      for (int k : sets_[j]) v(static_cast<Eigen::Index>(j)) += u_commanded_prev(k - 1) / unit_;
  }
  // The dither the agent was told to add over [t_{k-1}, t_k) (it changes only here): its cost.
  if (last_t_ && u_commanded_prev.size() != 0 && std::isfinite(t_k)) {
    probe_.Add(ProbingSignal(*last_t_), t_k - *last_t_);
  }
  Eigen::VectorXd e;
  const bool usable = x_measured_k.allFinite() && (!last_t_ || t_k - *last_t_ <= max_interval_);
  if (L_.isZero(0.0)) {
    inner_.Observe(t_k, x_measured_k, v);
    e = x_measured_k;
    if (std::isfinite(t_k)) last_t_ = t_k;
  } else {
    // The inner estimator sees e = x - z (z driven by L y): e' = (A - L) e + B h + Bw w (- L v).
    if (x_measured_k.size() != L_.rows())
      throw std::invalid_argument("SetEstimatorFdi: x_measured_k has size " + std::to_string(x_measured_k.size()) + ", expected " +
                                  std::to_string(L_.rows()));
    if (!usable || !y_prev_) {
      z_ = Eigen::VectorXd::Zero(L_.rows());  // restart after a gap: the inner windows restart too (dx0 is free)
    } else {
      z_ = Phi_ * z_ + G0_ * *y_prev_ + G1_ * x_measured_k;
    }
    e = x_measured_k - z_;
    inner_.Observe(t_k, e, v);  // a non-finite measurement stays non-finite: the inner estimator reports the gap
    if (usable) y_prev_ = x_measured_k;
    else y_prev_.reset();
    if (std::isfinite(t_k)) last_t_ = t_k;
  }
  RefreshStatus();
  if (mcfg_.amplitude > 0.0)
    StepMemberTest(t_k, e, u_commanded_prev, usable && std::isfinite(t_k) && (u_commanded_prev.size() == 0 || u_commanded_prev.allFinite()));
}

void SetEstimatorFdi::RefreshStatus() {
  const auto& inner = inner_.status();
  for (size_t j = 0; j < sets_.size(); ++j) {
    const ChannelStatus& vs = inner[j];
    for (int k : sets_[j]) {
      ChannelStatus st = vs;
      if (sets_[j].size() > 1 && vs.state != ChannelState::kHealthy && vs.state != ChannelState::kSuspected &&
          vs.state != ChannelState::kAmbiguous) {
        // The set is classified; which member carries it cannot be told: healthy stays open for each.
        st.state = ChannelState::kAmbiguous;
        st.open = {ChannelState::kHealthy, vs.state};
      }
      st.stuck_value *= unit_;
      status_[static_cast<size_t>(k - 1)] = st;
    }
  }
}

FaultReport SetEstimatorFdi::Expand(const FaultReport& reduced) const {
  FaultReport out;
  out.t_fault = reduced.t_fault;
  out.t_reported = reduced.t_reported;
  for (size_t i = 0; i < reduced.faults.size(); ++i) {
    const sf::ActuatorFault& f = reduced.faults[i];
    const auto& set = sets_[static_cast<size_t>(f.actuator - 1)];
    const double confidence = i < reduced.confidence.size() ? reduced.confidence[i] : 1.0;
    if (set.size() == 1) {
      sf::ActuatorFault single = f;
      single.actuator = set.front();
      single.stuck_value *= unit_;
      out.faults.push_back(single);
      out.confidence.push_back(confidence);
      continue;
    }
    sf::ActuatorSetFault s;
    s.actuators = set;
    s.type = f.type;
    s.confidence = confidence;
    const double g = static_cast<double>(set.size());
    switch (f.type) {
      case sf::FaultType::kLoe:
        s.effectiveness = std::clamp(f.effectiveness, 1e-6, 1.0 - 1e-6);
        s.bound = f.bound;
        break;
      case sf::FaultType::kOutage: s.effectiveness = 0.0; break;
      default:  // stuck: one member stuck at c, the others healthy
        s.effectiveness = (g - 1.0) / g;
        s.stuck_value = f.stuck_value * unit_;
    }
    // A member the dither told: the set as the member test found it (the inner estimator holds the same
    // class, imposed, within its re-report tolerance).
    const MemberTestStatus& ms = member_[static_cast<size_t>(f.actuator - 1)];
    if (ms.outcome == MemberTestStatus::Outcome::kMember) {
      const double confidence_kept = s.confidence;
      s = ms.set_fault;
      s.confidence = confidence_kept;
    }
    out.sets.push_back(s);
  }
  out.probe_energy = probe_.energy;
  out.probe_time = probe_.seconds;
  out.probe_peak = probe_.peak;
  out.probes = probe_.probes;
  return out;
}

std::optional<FaultReport> SetEstimatorFdi::Update() {
  if (auto r = inner_.Update()) held_ = std::move(r);
  // While a member test runs, the inner estimator's view of that set carries the dither as misfit
  // (it sees the members' sum only): its reports wait until every test has decided or stopped; the
  // newest one is then released (with the members told).
  const bool testing = std::any_of(member_.begin(), member_.end(),
                                   [](const MemberTestStatus& ms) { return ms.outcome == MemberTestStatus::Outcome::kOpen; });
  if (!held_ || testing) return std::nullopt;
  FaultReport out = Expand(*held_);
  out.t_reported = last_t_.value_or(out.t_reported);  // when the agent gets it
  held_.reset();
  return out;
}

std::vector<FdiEvent> SetEstimatorFdi::TakeEvents() {
  std::vector<FdiEvent> out;
  for (const FdiEvent& e : inner_.TakeEvents()) {
    const auto& set = sets_[static_cast<size_t>(e.actuator - 1)];
    FdiEvent mapped = e;
    mapped.actuator = set.front();
    if (set.size() > 1) mapped.set = set;
    out.push_back(std::move(mapped));
  }
  for (FdiEvent& e : member_events_) out.push_back(std::move(e));  // the member test's decisions (FdiEvent::set: its set)
  member_events_.clear();
  return out;
}

Eigen::VectorXd SetEstimatorFdi::ProbingSignal(double t) const {
  const Eigen::VectorXd d = inner_.ProbingSignal(t);
  Eigen::VectorXd u = Eigen::VectorXd::Zero(m_);
  for (size_t j = 0; j < sets_.size(); ++j)
    for (int k : sets_[j]) u(k - 1) = unit_ * d(static_cast<Eigen::Index>(j)) / static_cast<double>(sets_[j].size());
  if (mcfg_.amplitude > 0.0) u += MemberDither(t);
  return u;
}

const char* ToString(MemberTestStatus::Outcome outcome) {
  switch (outcome) {
    case MemberTestStatus::Outcome::kIdle: return "idle";
    case MemberTestStatus::Outcome::kOpen: return "open";
    case MemberTestStatus::Outcome::kMember: return "member";
    case MemberTestStatus::Outcome::kAlike: return "alike";
    case MemberTestStatus::Outcome::kUndecided: return "undecided";
  }
  return "?";
}

Eigen::VectorXd SetEstimatorFdi::MemberDither(double t) const {
  // Zero sum over every set: member r >= 2 its own square wave, member 1 minus their sum. A set whose
  // members are equal sees nothing of it; a degraded member shows as a contrast.
  Eigen::VectorXd d = Eigen::VectorXd::Zero(m_);
  const double amp = mcfg_.amplitude * unit_;
  for (size_t j = 0; j < sets_.size(); ++j) {
    const MemberTestStatus& ms = member_[j];
    if (ms.outcome != MemberTestStatus::Outcome::kOpen) continue;
    const auto& set = sets_[j];
    for (size_t r = 1; r < set.size(); ++r) {
      const double period = mcfg_.period * (1.0 + 0.5 * static_cast<double>(r - 1));
      const double q = std::fmod(t - ms.t_started, period) < 0.5 * period ? amp : -amp;
      d(set[r] - 1) += q;
      d(set.front() - 1) -= q;
    }
  }
  return d;
}

void SetEstimatorFdi::StepMemberTest(double t, const Eigen::VectorXd& e, const Eigen::VectorXd& u_prev, bool usable) {
  using Outcome = MemberTestStatus::Outcome;
  bool any_open = false;
  for (size_t j = 0; j < sets_.size(); ++j) {
    if (sets_[j].size() < 2) continue;
    const ChannelStatus& vs = inner_.status()[j];
    MemberTestStatus& ms = member_[j];
    if (vs.t_detected >= 0.0 && vs.t_detected != detected_seen_[j]) {  // a new detection of the set: a new test
      detected_seen_[j] = vs.t_detected;
      ms = MemberTestStatus{};
      member_candidate_[j] = -2;
      if (vs.state != ChannelState::kHealthy) {
        ms.outcome = Outcome::kOpen;
        ms.t_started = t;
      }
    }
    if (ms.outcome == Outcome::kOpen && vs.state == ChannelState::kHealthy) ms.outcome = Outcome::kIdle;  // released: not this set
    if (ms.outcome == Outcome::kOpen && t > detected_seen_[j] + mcfg_.max_time) ms.outcome = Outcome::kUndecided;
    any_open = any_open || ms.outcome == Outcome::kOpen;
  }
  if (!any_open || !usable) {
    mreg_.reset();  // nothing to test, or a gap: the regression restarts at the next good sample
    return;
  }
  const Eigen::Index n = Ad_m_.rows(), G = static_cast<Eigen::Index>(sets_.size()), q = Bwd_m_.cols();
  const Eigen::Index p = n + m_ + G + 2 * q, ic = n + m_, iw = n + m_ + G;
  if (!mreg_ || u_prev.size() == 0) {
    MemberRegression reg;
    reg.t0 = t;
    reg.F = Eigen::MatrixXd::Zero(n, p);
    reg.F.leftCols(n).setIdentity();
    // Weak priors: Gamma_k ~ N(1, 10^2), c_j ~ N(0, (10 unit)^2), current ~ N(0, 1); the members of a set
    // N(0, 1) apart, so a set that is not dithered (members commanded alike) stays regular.
    reg.N = Eigen::MatrixXd::Zero(p, p);
    reg.r = Eigen::VectorXd::Zero(p);
    for (int k = 0; k < m_; ++k) reg.N(n + k, n + k) += 1e-2, reg.r(n + k) += 1e-2;
    for (Eigen::Index j = 0; j < G; ++j) reg.N(ic + j, ic + j) += 1.0 / (100.0 * unit_ * unit_);
    for (Eigen::Index i = 0; i < 2 * q; ++i) reg.N(iw + i, iw + i) += 1.0;
    for (const auto& set : sets_)
      for (size_t r = 1; r < set.size(); ++r) {
        Eigen::VectorXd v = Eigen::VectorXd::Zero(p);
        v(n + set[r] - 1) = 1.0;
        v(n + set.front() - 1) = -1.0;
        reg.N += v * v.transpose();
      }
    mreg_ = std::move(reg);
  } else {
    // F_k = Ad F_{k-1} + [0 | Bd diag(u_{k-1}) | Bd(:, set j) | Bwd | Bwd (t_{k-1} - t0)]
    MemberRegression& reg = *mreg_;
    Eigen::MatrixXd Gk = Eigen::MatrixXd::Zero(n, p);
    for (int k = 0; k < m_; ++k) Gk.col(n + k) = Bd_m_.col(k) * u_prev(k);
    for (Eigen::Index j = 0; j < G; ++j) Gk.col(ic + j) = Bd_m_.col(sets_[static_cast<size_t>(j)].front() - 1);
    if (q > 0) {
      Gk.middleCols(iw, q) = Bwd_m_;
      Gk.middleCols(iw + q, q) = Bwd_m_ * (*last_member_t_ - reg.t0);
    }
    reg.F = Ad_m_ * reg.F + Gk;
  }
  MemberRegression& reg = *mreg_;
  const Eigen::MatrixXd WF = w_.asDiagonal() * reg.F;
  reg.N += reg.F.transpose() * WF;
  reg.r += WF.transpose() * e;
  last_member_t_ = t;
  DecideMembers(t);
}

void SetEstimatorFdi::DecideMembers(double t) {
  using Outcome = MemberTestStatus::Outcome;
  namespace sfs = fdir::supervisor_free;
  const MemberRegression& reg = *mreg_;
  const Eigen::Index n = Ad_m_.rows(), p = reg.N.rows(), ic = n + m_;
  const Eigen::LDLT<Eigen::MatrixXd> ldlt(reg.N);
  const Eigen::VectorXd theta = ldlt.solve(reg.r);
  const Eigen::MatrixXd Sigma = ldlt.solve(Eigen::MatrixXd::Identity(p, p));
  const double tol2 = mcfg_.tolerance * mcfg_.tolerance, chi2 = cfg_.class_chi2, hi = 1.0 - cfg_.loe_min;
  auto row = [&](int actuator) {
    Eigen::RowVectorXd v = Eigen::RowVectorXd::Zero(p);
    v(n + actuator - 1) = 1.0;
    return v;
  };
  for (size_t j = 0; j < sets_.size(); ++j) {
    MemberTestStatus& ms = member_[j];
    if (ms.outcome != Outcome::kOpen) continue;
    const auto& set = sets_[j];
    const Eigen::Index g = static_cast<Eigen::Index>(set.size());
    // The contrasts Gamma_k - Gamma_1, and "all alike": C theta = 0.
    Eigen::MatrixXd C(g - 1, p);
    for (Eigen::Index r = 1; r < g; ++r) C.row(r - 1) = row(set[static_cast<size_t>(r)]) - row(set.front());
    const Eigen::VectorXd ct = C * theta;
    const Eigen::MatrixXd Sc = C * Sigma * C.transpose() + tol2 * Eigen::MatrixXd::Identity(g - 1, g - 1);
    ms.contrast.assign(static_cast<size_t>(g), 0.0);
    ms.contrast_std.assign(static_cast<size_t>(g), 0.0);
    for (Eigen::Index r = 1; r < g; ++r) {
      ms.contrast[static_cast<size_t>(r)] = ct(r - 1);
      ms.contrast_std[static_cast<size_t>(r)] = std::sqrt(Sc(r - 1, r - 1));
    }
    if (t - ms.t_started < mcfg_.min_time) continue;
    const double d_alike = ct.dot(Sc.ldlt().solve(ct));
    // "Member r faulty (Gamma_r in [0, hi]), the others healthy (Gamma = 1)": the others fixed at 1
    // (their GLR distance), then Gamma_r's distance to its box under that constraint.
    struct Hyp {
      double d, gamma, var, c0, var_c0;
    };
    std::vector<Hyp> hyp;
    for (Eigen::Index r = 0; r < g; ++r) {
      Eigen::MatrixXd Cr(g - 1, p);
      for (Eigen::Index l = 0, i = 0; l < g; ++l)
        if (l != r) Cr.row(i++) = row(set[static_cast<size_t>(l)]);
      const Eigen::VectorXd delta = Cr * theta - Eigen::VectorXd::Ones(g - 1);
      const Eigen::MatrixXd S0 = Cr * Sigma * Cr.transpose();
      const double d_fix = delta.dot((S0 + tol2 * Eigen::MatrixXd::Identity(g - 1, g - 1)).ldlt().solve(delta));
      const Eigen::MatrixXd K = Sigma * Cr.transpose() * S0.ldlt().solve(Eigen::MatrixXd::Identity(g - 1, g - 1));
      const Eigen::VectorXd th = theta - K * delta;             // conditional mean under the constraint
      const Eigen::MatrixXd Sh = Sigma - K * Cr * Sigma;        // conditional covariance
      const Eigen::Index ig = n + set[static_cast<size_t>(r)] - 1, icj = ic + static_cast<Eigen::Index>(j);
      const double gamma = th(ig), var = std::max(Sh(ig, ig), 0.0) + tol2;
      const double d_box = std::pow(gamma - std::clamp(gamma, 0.0, hi), 2) / var;
      // The frozen value if Gamma_r = 0 (lost): c conditional on it.
      const double sgg = std::max(Sh(ig, ig), 1e-300);
      const double c0 = th(icj) - Sh(icj, ig) / sgg * gamma, var_c0 = std::max(Sh(icj, icj) - Sh(icj, ig) * Sh(icj, ig) / sgg, 0.0);
      hyp.push_back({d_fix + d_box, gamma, var, c0, var_c0});
    }
    int open = d_alike <= chi2 ? 1 : 0, candidate = d_alike <= chi2 ? -1 : -2;
    for (Eigen::Index r = 0; r < g; ++r)
      if (hyp[static_cast<size_t>(r)].d <= chi2) ++open, candidate = static_cast<int>(r);
    if (open != 1) candidate = -2;
    if (candidate != member_candidate_[j]) {
      member_candidate_[j] = candidate;
      member_since_[j] = t;
    }
    if (candidate == -2 || t - member_since_[j] < mcfg_.persistence) continue;
    // The weakest rejection of the others, as a two-sided z.
    double dmin = candidate == -1 ? INFINITY : d_alike;
    for (Eigen::Index r = 0; r < g; ++r)
      if (r != candidate) dmin = std::min(dmin, hyp[static_cast<size_t>(r)].d);
    const double confidence = std::clamp(std::erf(std::sqrt(std::max(0.0, dmin)) / std::sqrt(2.0)), 0.0, 1.0);
    if (candidate == -1) {  // every member alike: which one cannot be asked; the set stays the report
      ms.outcome = Outcome::kAlike;
      ms.t_decided = t;
      continue;
    }
    // Member r's class from Gamma_r under its hypothesis: lost (0) or at a loss in [lost_max, hi].
    const Hyp& h = hyp[static_cast<size_t>(candidate)];
    const double d_lost = h.gamma * h.gamma / h.var;
    const double d_loe = std::pow(h.gamma - std::clamp(h.gamma, cfg_.lost_max, hi), 2) / h.var;
    if ((d_lost <= chi2) == (d_loe <= chi2)) continue;  // both or neither: not yet
    const int member = set[static_cast<size_t>(candidate)];
    const double gsz = static_cast<double>(g);
    sfs::ActuatorFault virt;  // the set's class for the inner estimator (virtual channel j + 1)
    virt.actuator = static_cast<int>(j) + 1;
    if (d_lost <= chi2) {
      // Lost and frozen at c0: an outage when it is below stuck_min or not told from 0, else stuck at c0.
      const bool stuck = std::fabs(h.c0) >= cfg_.stuck_min * unit_ && std::fabs(h.c0) > cfg_.class_z * std::sqrt(h.var_c0);
      ms.type = stuck ? sfs::FaultType::kStuck : sfs::FaultType::kOutage;
      ms.effectiveness = 0.0;
      ms.stuck_value = stuck ? h.c0 : 0.0;
      if (stuck) {
        virt.type = sfs::FaultType::kStuck;
        virt.stuck_value = h.c0 / unit_;
      } else {
        virt.type = sfs::FaultType::kLoe;  // one member out: the set at (g - 1) / g
        virt.effectiveness = (gsz - 1.0) / gsz;
      }
    } else {
      ms.type = sfs::FaultType::kLoe;
      ms.effectiveness = std::clamp(h.gamma, cfg_.lost_max, hi);
      virt.type = sfs::FaultType::kLoe;
      virt.effectiveness = (gsz - 1.0 + ms.effectiveness) / gsz;
    }
    if (virt.type == sfs::FaultType::kLoe) {
      const double xi = (cfg_.xi_inflation * cfg_.xi_z * std::sqrt(h.var) + cfg_.xi_floor) / gsz;
      virt.bound = std::min(xi, 0.5 * virt.effectiveness);
    }
    // A member at a loss: its level Gamma_r = 1 + contrast rests on the others being healthy and on the
    // ramp's current model; the inner estimator's a (piecewise-linear current, the whole episode) is
    // the better level when it has decided LOE, and is kept (the member test tells only who).
    const ChannelStatus& inner_j = inner_.status()[j];
    if (ms.type == sfs::FaultType::kLoe && inner_j.state == ChannelState::kLoe && inner_j.effectiveness > (gsz - 1.0) / gsz) {
      virt.effectiveness = inner_j.effectiveness;
      virt.bound = inner_j.bound;
      ms.effectiveness = gsz * virt.effectiveness - (gsz - 1.0);
    }
    ms.outcome = Outcome::kMember;
    ms.member = member;
    ms.t_decided = t;
    ms.set_fault.actuators = set;
    ms.set_fault.type = virt.type;
    ms.set_fault.effectiveness = virt.type == sfs::FaultType::kStuck ? (gsz - 1.0) / gsz : virt.effectiveness;
    ms.set_fault.bound = virt.bound;
    ms.set_fault.stuck_value = virt.type == sfs::FaultType::kStuck ? h.c0 : 0.0;
    ms.set_fault.confidence = confidence;
    ms.set_fault.member = member;
    // The set's class from the member test replaces the inner estimator's (undecided, or decided on
    // data the dither biased), and holds for the rest of its episode.
    inner_.Impose(static_cast<int>(j) + 1, t, virt, confidence);
    RefreshStatus();
    ChannelStatus st = status_[static_cast<size_t>(member - 1)];
    st.state = ms.type == sfs::FaultType::kLoe ? ChannelState::kLoe
               : ms.type == sfs::FaultType::kOutage ? ChannelState::kOutage : ChannelState::kStuck;
    st.confidence = confidence;
    st.effectiveness = ms.type == sfs::FaultType::kLoe ? ms.effectiveness : 0.0;
    st.stuck_value = ms.stuck_value;
    st.open.clear();
    member_events_.push_back({FdiEvent::Kind::kClassified, member, t, st, set});
  }
}

}  // namespace fdi
