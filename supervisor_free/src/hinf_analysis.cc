#include "supervisor_free/hinf_analysis.h"

#include <algorithm>
#include <cmath>
#include <exception>

#include "linalg.h"
#include "supervisor_free/riccati.h"
#include "supervisor_free/zero_order_hold.h"

namespace fdir::supervisor_free {

using Eigen::MatrixXd;
using Eigen::VectorXd;

std::string TrueFaultInputs(const HinfModel& model, const HinfReconfiguration& design,
                            const std::vector<ActuatorFault>& truth, MatrixXd* B_r_true, VectorXd* u_s_true) {
  ChannelSets ch;
  try {
    ch = AnalyseFaults(static_cast<int>(model.B.cols()), truth, 1.0);
  } catch (const std::exception& e) {
    return std::string("true fault: ") + e.what();
  }
  if (ch.usable != design.working || ch.stuck != design.stuck)
    return "true fault: its outage/stuck actuators differ from the design's (location and type must be right, "
           "Assumption 4.2(b))";
  const Eigen::Index n = model.A.rows();
  B_r_true->resize(n, static_cast<Eigen::Index>(design.working.size()));
  for (size_t j = 0; j < design.working.size(); ++j)
    B_r_true->col(static_cast<Eigen::Index>(j)) = model.B.col(design.working[j]) * ch.gamma_hat(design.working[j]);
  u_s_true->resize(static_cast<Eigen::Index>(design.stuck.size()));
  for (size_t j = 0; j < design.stuck.size(); ++j) (*u_s_true)(static_cast<Eigen::Index>(j)) = ch.stuck_value(design.stuck[j]);
  return "";
}

RecoveryRate AnalyseRecoveryRate(const HinfModel& model, const HinfReconfiguration& design,
                                 const std::vector<ActuatorFault>& truth) {
  RecoveryRate out;
  if (!design.ok()) {
    out.reason = "the reconfiguration is not usable: " + design.reason;
    return out;
  }
  MatrixXd Br;
  VectorXd us;
  if (out.reason = TrueFaultInputs(model, design, truth, &Br, &us); !out.reason.empty()) return out;
  out.max_real = internal::MaxRealEig(MatrixXd(model.A + Br * design.K1r));
  out.time_constant = out.max_real < 0.0 ? -1.0 / out.max_real : std::numeric_limits<double>::infinity();
  out.exact_matching = design.exact_matching;
  out.matching_residual = design.matching_residual;
  out.status = out.max_real < 0.0 ? HinfStatus::kOk : HinfStatus::kCertificateFailed;
  if (out.max_real >= 0.0) out.reason = "A + B_r,true K1r is not Hurwitz: xi^f(t_r) does not decay";
  return out;
}

SteadyOffset AnalyseSteadyOffset(const HinfModel& model, const HinfReconfiguration& design,
                                 const std::vector<ActuatorFault>& truth, const Eigen::Ref<const VectorXd>& u_a_ss) {
  SteadyOffset out;
  if (!design.ok()) {
    out.reason = "the reconfiguration is not usable: " + design.reason;
    return out;
  }
  if (u_a_ss.size() != model.B.cols()) {
    out.reason = "u_a_ss has " + std::to_string(u_a_ss.size()) + " entries, expected m = " + std::to_string(model.B.cols());
    return out;
  }
  MatrixXd Br;
  VectorXd us;
  if (out.reason = TrueFaultInputs(model, design, truth, &Br, &us); !out.reason.empty()) return out;
  const MatrixXd Ac = model.A + Br * design.K1r;
  out.max_real = internal::MaxRealEig(Ac);
  out.eta = Br * design.uC + design.B_s * us;
  if (!(out.max_real < 0.0)) {
    out.status = HinfStatus::kCertificateFailed;
    out.reason = "A + B_r,true K1r is not Hurwitz (max Re " + std::to_string(out.max_real) + "): no steady state";
    return out;
  }
  out.xi_ss = -Ac.partialPivLu().solve(out.eta + (Br * design.K2r - model.B) * u_a_ss);
  out.z_ss = model.C * out.xi_ss;
  out.status = HinfStatus::kOk;
  return out;
}

LoeTolerance AnalyseLoeTolerance(const HinfModel& model, const HinfReconfiguration& design) {
  LoeTolerance out;
  if (!design.ok()) {
    out.reason = "the reconfiguration is not usable: " + design.reason;
    return out;
  }
  const MatrixXd Ac = design.T.transpose() * (model.A + design.B_r_hat * design.K1r) * design.T;
  MatrixXd P;
  try {
    P = internal::Symmetrize(SolveContinuousLyapunov(Ac, 2.0 * MatrixXd::Identity(Ac.rows(), Ac.rows())));
  } catch (const std::exception& e) {
    out.status = HinfStatus::kCertificateFailed;
    out.reason = std::string("Lyapunov equation: ") + e.what();
    return out;
  }
  const Eigen::JacobiSVD<MatrixXd> svd(P);
  out.sigma_max = svd.singularValues()(0);
  out.sigma_min = svd.singularValues()(svd.singularValues().size() - 1);
  std::vector<double> beta;
  for (size_t j = 0; j < design.working.size(); ++j) {
    const int k = design.working[j];
    if (design.channels.loe(k) == 0.0) continue;
    out.actuators.push_back(k + 1);
    beta.push_back((design.T.transpose() * model.B.col(k)).norm() * design.K_bar.row(static_cast<Eigen::Index>(j)).norm());
  }
  out.beta = Eigen::Map<const VectorXd>(beta.data(), static_cast<Eigen::Index>(beta.size()));
  if (beta.empty()) {
    out.reason = "the design has no LOE actuator";
    return out;
  }
  const double sum = out.beta.sum();
  out.epsilon_bar = 1.0 / (out.sigma_max * sum);
  out.epsilon_bar_sigma_min = 1.0 / (out.sigma_min * sum);
  out.status = HinfStatus::kOk;
  return out;
}

RecoveryDelay AnalyseRecoveryDelay(const HinfModel& model, const Eigen::Ref<const MatrixXd>& K1,
                                   const std::vector<ActuatorFault>& truth, const Eigen::Ref<const VectorXd>& x_f,
                                   const Eigen::Ref<const VectorXd>& x_a, const Eigen::Ref<const VectorXd>& u_a,
                                   const Eigen::Ref<const VectorXd>& x_max, double dt, double horizon) {
  RecoveryDelay out;
  const Eigen::Index n = model.A.rows(), m = model.B.cols();
  if (K1.rows() != m || K1.cols() != n || x_f.size() != n || x_a.size() != n || u_a.size() != m || x_max.size() != n) {
    out.reason = "dimensions: K1 must be m x n, x_f, x_a, x_max n, u_a m";
    return out;
  }
  if (!(dt > 0.0) || !(horizon > 0.0) || !(x_max.minCoeff() > 0.0)) {
    out.reason = "dt, horizon and x_max must be > 0";
    return out;
  }
  ChannelSets ch;
  try {
    ch = AnalyseFaults(static_cast<int>(m), truth, 1.0);
  } catch (const std::exception& e) {
    out.reason = std::string("true fault: ") + e.what();
    return out;
  }
  const MatrixXd Bf = EffectiveInputMatrix(model.B, ch);  // O, S zero; LOE scaled by the true Gamma
  VectorXd stuck = VectorXd::Zero(n);
  for (int k : ch.stuck) stuck += model.B.col(k) * ch.stuck_value(k);
  const MatrixXd Ah = model.A + Bf * K1;
  out.max_real = internal::MaxRealEig(Ah);
  // xi' = Ah xi + w, w constant: exact ZOH of (Ah, w).
  const VectorXd w = (Bf - model.B) * u_a + stuck;
  const ZeroOrderHold zoh = DiscretizeZeroOrderHold(Ah, w, dt);
  VectorXd xi = x_f - x_a;
  const long steps = static_cast<long>(std::ceil(horizon / dt));
  for (long k = 0; k <= steps; ++k) {
    const VectorXd x = x_a + xi;
    for (Eigen::Index i = 0; i < n; ++i)
      if (std::abs(x(i)) >= x_max(i)) {
        out.reached = true;
        out.delay = static_cast<double>(k) * dt;
        out.state = static_cast<int>(i);
        out.x_end = x;
        out.status = HinfStatus::kOk;
        return out;
      }
    if (!x.allFinite()) break;
    xi = zoh.Ad * xi + zoh.Bd.col(0);
  }
  out.x_end = x_a + xi;
  out.status = HinfStatus::kOk;
  return out;
}

GammaSweep SweepLoeEstimate(const HinfModel& model, const std::vector<ActuatorFault>& estimate,
                            const std::vector<ActuatorFault>& truth, int actuator, const std::vector<double>& grid,
                            const HinfReconfigurationOptions& options) {
  GammaSweep out;
  out.actuator = actuator;
  auto find = [&](const std::vector<ActuatorFault>& list) -> const ActuatorFault* {
    for (const auto& f : list)
      if (f.actuator == actuator && f.type == FaultType::kLoe) return &f;
    return nullptr;
  };
  const ActuatorFault* est = find(estimate);
  const ActuatorFault* tru = find(truth);
  if (!est || !tru) {
    out.reason = "actuator " + std::to_string(actuator) + " is not an LOE fault in both the estimate and the truth";
    return out;
  }
  out.gamma_true = tru->effectiveness;
  for (double g : grid) {
    GammaSweepPoint p;
    p.gamma_hat = g;
    std::vector<ActuatorFault> faults = estimate;
    for (auto& f : faults)
      if (f.actuator == actuator && f.type == FaultType::kLoe) f.effectiveness = g;
    const HinfReconfiguration design = DesignHinfReconfiguration(model, faults, options);
    p.status = design.status;
    if (design.ok()) {
      MatrixXd Br;
      VectorXd us;
      if (TrueFaultInputs(model, design, truth, &Br, &us).empty())
        p.true_max_real = internal::MaxRealEig(MatrixXd(model.A + Br * design.K1r));
      const LoeTolerance tol = AnalyseLoeTolerance(model, design);
      if (tol.status == HinfStatus::kOk) p.epsilon_bar = tol.epsilon_bar;
    }
    out.points.push_back(p);
  }
  int first = -1, last = -1, count = 0;
  for (int k = 0; k < static_cast<int>(out.points.size()); ++k) {
    const auto& p = out.points[static_cast<size_t>(k)];
    if (p.stable()) {
      if (first < 0) first = k;
      last = k;
      ++count;
      out.stable_low = std::isnan(out.stable_low) ? p.gamma_hat : std::min(out.stable_low, p.gamma_hat);
      out.stable_high = std::isnan(out.stable_high) ? p.gamma_hat : std::max(out.stable_high, p.gamma_hat);
    }
    if (p.status == HinfStatus::kOk && std::abs(out.gamma_true - p.gamma_hat) <= p.epsilon_bar) {
      out.consistent_low = std::isnan(out.consistent_low) ? p.gamma_hat : std::min(out.consistent_low, p.gamma_hat);
      out.consistent_high = std::isnan(out.consistent_high) ? p.gamma_hat : std::max(out.consistent_high, p.gamma_hat);
    }
  }
  out.contiguous = count == 0 || count == last - first + 1;
  out.status = HinfStatus::kOk;
  return out;
}

}  // namespace fdir::supervisor_free
