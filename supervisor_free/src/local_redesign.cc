#include "supervisor_free/local_redesign.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

#include "linalg.h"
#include "supervisor_free/design_error.h"
#include "supervisor_free/riccati.h"

namespace fdir::supervisor_free {

using Eigen::MatrixXd;
using Eigen::VectorXd;

LocalRedesign RedesignFaultyAgent(const AugmentedModel& model, const Eigen::Ref<const MatrixXd>& Q, double lambda_bar,
                                  const std::vector<ActuatorFault>& faults, const LocalRedesignOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  const char* where = "RedesignFaultyAgent";
  if (!(lambda_bar >= 1.0) || !std::isfinite(lambda_bar))
    throw DesignError(std::string(where) + ": lambda_bar must be finite and >= 1");
  LocalRedesign out;
  auto finish = [&](std::string reason) {
    out.reason = std::move(reason);
    out.status = out.reason.empty() ? DesignStatus::kCertified : DesignStatus::kUncertified;
    out.solve_us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
    return out;
  };
  // Every actuator lost is a property of the fault, not an invalid input.
  {
    std::vector<bool> lost(static_cast<size_t>(model.m), false);
    for (const ActuatorFault& f : faults)
      if ((f.type == FaultType::kOutage || f.type == FaultType::kStuck) && f.actuator >= 1 && f.actuator <= model.m) lost[static_cast<size_t>(f.actuator - 1)] = true;
    if (std::all_of(lost.begin(), lost.end(), [](bool b) { return b; }))
      return finish("every actuator is lost (outage/stuck): nothing to reconfigure with");
  }
  const ChannelSets ch = AnalyseFaults(model.m, faults, 1.0);
  const MatrixXd Q2 = options.Q2.size() ? options.Q2 : MatrixXd::Identity(model.p, model.p);
  const MatrixXd Qf = AugmentedWeight(Q, Q2, options.epsilon1);
  out.working = ch.usable;
  const int mr = static_cast<int>(ch.usable.size());
  MatrixXd Br(model.n, mr);
  out.gamma_hat.resize(mr);
  out.xi_bound.resize(mr);
  VectorXd f(mr);
  for (int c = 0; c < mr; ++c) {
    const int k = ch.usable[static_cast<size_t>(c)];
    Br.col(c) = model.B.col(k);
    out.gamma_hat(c) = ch.gamma_hat(k);
    out.xi_bound(c) = ch.xi_bound(k);
    f(c) = ch.loe(k);
  }
  const int rank = IntegralRank(model.A, Br, model.F);
  if (rank < model.na()) {
    std::ostringstream os;
    os << "rank [[A, B^r], [F, 0]] = " << rank << " < n + p = " << model.na()
       << " with the working columns: the integral state cannot be regulated";
    return finish(os.str());
  }
  MatrixXd Bar = MatrixXd::Zero(model.na(), mr);
  Bar.topRows(model.n) = Br;
  const VectorXd reduced = (out.gamma_hat.array() - f.array() * out.xi_bound.array()).matrix();
  out.Rf = (0.5 / (out.gamma_hat.array() * reduced.array())).matrix().asDiagonal();
  try {
    out.P = SolveCare(model.Aa, Bar, lambda_bar * Qf, out.Rf).P;
  } catch (const DesignError& e) {
    return finish(std::string("Ric(A^a, Bbar^ar, R^f, lambda_bar Q^f) failed: ") + e.what());
  }
  out.K = -(out.gamma_hat.asDiagonal() * Bar.transpose() * out.P);
  const MatrixXd Bhat = Br * out.gamma_hat.asDiagonal();
  out.G = Bhat.completeOrthogonalDecomposition().pseudoInverse() * model.B;

  // Nominal loop and every corner of the LOE box.
  std::vector<int> loe;
  for (int c = 0; c < mr; ++c)
    if (f(c) != 0.0 && out.xi_bound(c) > 0.0) loe.push_back(c);
  out.nominal_max_real = internal::MaxRealEig(MatrixXd(model.Aa + Bar * out.gamma_hat.asDiagonal() * out.K));
  out.worst_max_real = out.nominal_max_real;
  const int corners = loe.empty() ? 0 : (1 << loe.size());
  for (int mask = 0; mask < corners; ++mask) {
    VectorXd g = out.gamma_hat;
    for (size_t b = 0; b < loe.size(); ++b)
      g(loe[b]) += ((mask >> b) & 1 ? 1.0 : -1.0) * out.xi_bound(loe[b]);
    out.worst_max_real = std::max(out.worst_max_real,
                                  internal::MaxRealEig(MatrixXd(model.Aa + Bar * g.asDiagonal() * out.K)));
    ++out.corners_checked;
  }
  if (!(out.worst_max_real < -options.min_decay)) {
    std::ostringstream os;
    os << "reconfigured loop not certified: max Re eig(A^a + B^ar K_1^f) = " << out.worst_max_real
       << " >= -" << options.min_decay << " (nominal or an LOE corner)";
    return finish(os.str());
  }
  return finish("");
}

VectorXd LocalRedesignCommand(const LocalRedesign& design, const Eigen::Ref<const VectorXd>& eta_f,
                              const Eigen::Ref<const VectorXd>& u_g) {
  if (eta_f.size() != design.K.cols() || u_g.size() != design.G.cols())
    throw DesignError("LocalRedesignCommand: eta_f must have n_a and u_g m entries");
  const VectorXd ur = design.K * eta_f + design.G * u_g;
  VectorXd u = VectorXd::Zero(u_g.size());
  for (size_t c = 0; c < design.working.size(); ++c) u(design.working[c]) = ur(static_cast<Eigen::Index>(c));
  return u;
}

double HealthyLawUnderFaultMaxReal(const Eigen::Ref<const MatrixXd>& A, const Eigen::Ref<const MatrixXd>& B,
                                   const Eigen::Ref<const MatrixXd>& K1h, const std::vector<ActuatorFault>& faults) {
  internal::RequireSize(K1h, B.cols(), A.rows(), "HealthyLawUnderFaultMaxReal", "K_1^h");
  const ChannelSets ch = AnalyseFaults(static_cast<int>(B.cols()), faults, 1.0);
  return internal::MaxRealEig(MatrixXd(A + EffectiveInputMatrix(B, ch) * K1h));
}

}  // namespace fdir::supervisor_free
