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
                                 const Eigen::VectorXd& noise_std, const EstimatorFdiConfig& config, double input_unit)
    : sets_(SetsOf(B)),
      m_(static_cast<int>(B.cols())),
      L_((RequireSquare(A), StabilisingInjection(A))),
      inner_(A - L_, ReducedB(B, sets_, input_unit), Bw, dt, noise_std, ReducedConfig(config, sets_)),
      status_(static_cast<size_t>(B.cols())),
      max_interval_(config.max_sample_interval * dt),
      unit_(input_unit) {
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
  if (L_.isZero(0.0)) {
    inner_.Observe(t_k, x_measured_k, v);
  } else {
    // The inner estimator sees e = x - z (z driven by L y): e' = (A - L) e + B h + Bw w (- L v).
    if (x_measured_k.size() != L_.rows())
      throw std::invalid_argument("SetEstimatorFdi: x_measured_k has size " + std::to_string(x_measured_k.size()) + ", expected " +
                                  std::to_string(L_.rows()));
    const bool usable = x_measured_k.allFinite() && (!last_t_ || t_k - *last_t_ <= max_interval_);
    if (!usable || !y_prev_) {
      z_ = Eigen::VectorXd::Zero(L_.rows());  // restart after a gap: the inner windows restart too (dx0 is free)
    } else {
      z_ = Phi_ * z_ + G0_ * *y_prev_ + G1_ * x_measured_k;
    }
    const Eigen::VectorXd e = x_measured_k - z_;
    inner_.Observe(t_k, e, v);  // a non-finite measurement stays non-finite: the inner estimator reports the gap
    if (usable) y_prev_ = x_measured_k;
    else y_prev_.reset();
    if (std::isfinite(t_k)) last_t_ = t_k;
  }
  RefreshStatus();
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
    out.sets.push_back(s);
  }
  return out;
}

std::optional<FaultReport> SetEstimatorFdi::Update() {
  const auto r = inner_.Update();
  if (!r) return std::nullopt;
  return Expand(*r);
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
  return out;
}

Eigen::VectorXd SetEstimatorFdi::ProbingSignal(double t) const {
  const Eigen::VectorXd d = inner_.ProbingSignal(t);
  Eigen::VectorXd u = Eigen::VectorXd::Zero(m_);
  for (size_t j = 0; j < sets_.size(); ++j)
    for (int k : sets_[j]) u(k - 1) = unit_ * d(static_cast<Eigen::Index>(j)) / static_cast<double>(sets_[j].size());
  return u;
}

}  // namespace fdi
