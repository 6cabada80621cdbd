#include "supervisor_free/hinf_set_reconfiguration.h"

#include <algorithm>
#include <cmath>
#include <exception>
#include <sstream>

#include "linalg.h"

namespace fdir::supervisor_free {

using Eigen::MatrixXd;
using Eigen::VectorXd;

namespace {

std::string HypothesisName(const std::vector<ActuatorFault>& faults) {
  if (faults.empty()) return "healthy";
  std::ostringstream out;
  for (size_t i = 0; i < faults.size(); ++i) {
    const ActuatorFault& f = faults[i];
    out << (i ? ", " : "") << f.actuator << ' ' << ToString(f.type);
    if (f.type == FaultType::kLoe) out << ' ' << f.effectiveness;
    if (f.type == FaultType::kStuck) out << ' ' << f.stuck_value;
  }
  return out.str();
}

// The law on all m actuators: rows of K1 (m x n), K2 (m x m), u^C (m); zero rows get nothing.
struct FullLaw {
  MatrixXd K1, K2;
  VectorXd uC;
  std::vector<bool> commanded;
};

}  // namespace

HinfSetReconfigureResult ReconfigureHinfAgentForSets(const HinfModel& model, const HinfAgentLaw& current,
                                                     const std::vector<ActuatorFault>& faults,
                                                     const std::vector<ActuatorSetFault>& sets,
                                                     const HinfReconfigurationOptions& options) {
  HinfSetReconfigureResult out;
  out.law = current;
  auto refuse = [&](HinfStatus status, const std::string& reason) {
    out.status = status;
    out.reason = reason + "; the law in force is kept";
    out.applied = false;
    out.law = current;
    return out;
  };
  try {
    if (const std::string problem = HinfModelProblem(model); !problem.empty())
      return refuse(HinfStatus::kInvalidInput, "model: " + problem);
    const MatrixXd& A = model.A;
    const MatrixXd& B = model.B;
    const Eigen::Index n = A.rows(), m = B.cols();
    const int mi = static_cast<int>(m);
    // The sets: valid, disjoint, identical columns of B, none of their members among `faults`.
    std::vector<int> owner(static_cast<size_t>(m), -1);  // set index of each actuator
    const double bscale = B.colwise().norm().maxCoeff();
    for (size_t s = 0; s < sets.size(); ++s) {
      const ActuatorSetFault& f = sets[s];
      if (const std::string problem = SetFaultProblem(mi, f); !problem.empty()) return refuse(HinfStatus::kInvalidInput, problem);
      for (int k : f.actuators) {
        if (owner[static_cast<size_t>(k - 1)] >= 0)
          return refuse(HinfStatus::kInvalidInput, "actuator " + std::to_string(k) + " is in two reported sets");
        owner[static_cast<size_t>(k - 1)] = static_cast<int>(s);
        if ((B.col(k - 1) - B.col(f.actuators[0] - 1)).norm() > 1e-9 * bscale)
          return refuse(HinfStatus::kInvalidInput, "set {" + SetName(f.actuators) + "}: columns " + std::to_string(f.actuators[0]) +
                                                       " and " + std::to_string(k) + " of B differ, the set is separable");
      }
    }
    for (const ActuatorFault& f : faults)
      if (f.actuator >= 1 && f.actuator <= mi && owner[static_cast<size_t>(f.actuator - 1)] >= 0)
        return refuse(HinfStatus::kInvalidInput, "actuator " + std::to_string(f.actuator) + " is reported alone and in a set");

    // The hypotheses: the product over the sets.
    std::vector<std::vector<ActuatorFault>> hypotheses{faults};
    for (const ActuatorSetFault& f : sets) {
      std::vector<std::vector<ActuatorFault>> next;
      for (const auto& h : hypotheses)
        for (const auto& member : SetHypotheses(mi, f)) {
          auto combined = h;
          combined.insert(combined.end(), member.begin(), member.end());
          next.push_back(std::move(combined));
        }
      hypotheses = std::move(next);
    }
    out.representative = hypotheses.front();

    // S1
    const HinfReconfigureResult r = ReconfigureHinfAgent(model, current, out.representative, options);
    out.design = r.design;
    if (!r.applied) return refuse(r.status, "R1-R10 for the representative hypothesis (" + HypothesisName(out.representative) + "): " + r.design.reason);

    // S2: full-size rows of H*'s law, then one command per set.
    FullLaw law{MatrixXd::Zero(m, n), MatrixXd::Zero(m, m), VectorXd::Zero(m), std::vector<bool>(static_cast<size_t>(m), false)};
    const VectorXd& gamma = r.design.channels.gamma_hat;
    for (size_t j = 0; j < r.law.working.size(); ++j) {
      const int k = r.law.working[j];
      if (owner[static_cast<size_t>(k)] >= 0) continue;
      const auto row = static_cast<Eigen::Index>(j);
      law.K1.row(k) = r.law.K1r.row(row);
      law.K2.row(k) = r.law.K2r.row(row);
      law.uC(k) = r.law.uC(row);
      law.commanded[static_cast<size_t>(k)] = true;
    }
    out.B_eff = EffectiveInputMatrix(B, r.design.channels);
    for (size_t s = 0; s < sets.size(); ++s) {
      const ActuatorSetFault& f = sets[s];
      const double ga = static_cast<double>(f.actuators.size()) * f.effectiveness;
      for (int k : f.actuators) out.B_eff.col(k - 1) = f.effectiveness * B.col(k - 1);
      if (!(ga > 0.0)) continue;  // nothing left in the set: its members get nothing (all lost under every hypothesis)
      Eigen::RowVectorXd w1 = Eigen::RowVectorXd::Zero(n), w2 = Eigen::RowVectorXd::Zero(m);
      double wc = 0.0;
      for (size_t j = 0; j < r.law.working.size(); ++j) {
        const int k = r.law.working[j];
        if (owner[static_cast<size_t>(k)] != static_cast<int>(s)) continue;
        const auto row = static_cast<Eigen::Index>(j);
        w1 += gamma(k) * r.law.K1r.row(row);
        w2 += gamma(k) * r.law.K2r.row(row);
        wc += gamma(k) * r.law.uC(row);
      }
      for (int k : f.actuators) {
        law.K1.row(k - 1) = w1 / ga;
        law.K2.row(k - 1) = w2 / ga;
        law.uC(k - 1) = wc / ga;
        law.commanded[static_cast<size_t>(k - 1)] = true;
      }
    }

    // S3: the loop H*'s design certified, and the same under every hypothesis.
    const MatrixXd loop2 = r.design.B_r_hat * r.design.K2r;
    const VectorXd stuck_star = B * r.design.channels.stuck_value;  // B_s u_s (zero off the stuck channels)
    const VectorXd offset_star = r.design.B_r_hat * r.design.uC + stuck_star;
    const double lambda_star = r.design.closed_loop_max_real;
    std::ostringstream why;
    for (const auto& h : hypotheses) {
      HinfSetHypothesisCheck c;
      c.faults = h;
      c.name = HypothesisName(h);
      const ChannelSets ch = AnalyseFaults(mi, h, 1.0);
      const MatrixXd Beff = EffectiveInputMatrix(B, ch);
      c.closed_loop_max_real = internal::MaxRealEig(MatrixXd(A + Beff * law.K1));
      c.matching_error = (Beff * law.K2 - loop2).norm() / std::max(1.0, loop2.norm());
      c.offset_error = (Beff * law.uC + B * ch.stuck_value - offset_star).norm() / std::max(1.0, offset_star.norm());
      c.ok = c.closed_loop_max_real < -options.min_decay &&
             std::fabs(c.closed_loop_max_real - lambda_star) <= 1e-9 * std::max(1.0, std::fabs(lambda_star)) &&
             c.matching_error <= 1e-9 && c.offset_error <= 1e-9;
      if (!c.ok)
        why << "hypothesis (" << c.name << "): max Re " << c.closed_loop_max_real << " (designed " << lambda_star << "), matching error "
            << c.matching_error << ", offset error " << c.offset_error << "; ";
      out.checks.push_back(std::move(c));
    }
    if (!why.str().empty()) return refuse(HinfStatus::kCertificateFailed, "S3: the law is not valid for every open hypothesis: " + why.str());

    out.status = HinfStatus::kOk;
    out.applied = true;
    out.law = current;
    out.law.reconfigured = true;
    out.law.working.clear();
    for (Eigen::Index k = 0; k < m; ++k)
      if (law.commanded[static_cast<size_t>(k)]) out.law.working.push_back(static_cast<int>(k));
    const auto mr = static_cast<Eigen::Index>(out.law.working.size());
    out.law.K1r.resize(mr, n);
    out.law.K2r.resize(mr, m);
    out.law.uC.resize(mr);
    for (Eigen::Index j = 0; j < mr; ++j) {
      const int k = out.law.working[static_cast<size_t>(j)];
      out.law.K1r.row(j) = law.K1.row(k);
      out.law.K2r.row(j) = law.K2.row(k);
      out.law.uC(j) = law.uC(k);
    }
    std::ostringstream ok;
    ok << "valid for every open hypothesis (" << hypotheses.size() << "), designed for " << HypothesisName(out.representative);
    out.reason = ok.str();
    return out;
  } catch (const std::exception& e) {
    return refuse(HinfStatus::kInvalidInput, std::string("set re-design failed: ") + e.what());
  }
}

}  // namespace fdir::supervisor_free
