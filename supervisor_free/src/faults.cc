#include "supervisor_free/faults.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "supervisor_free/design_error.h"

namespace fdir::supervisor_free {

const char* ToString(FaultType type) {
  switch (type) {
    case FaultType::kNone: return "clear";
    case FaultType::kLoe: return "loe";
    case FaultType::kOutage: return "outage";
    case FaultType::kStuck: return "stuck";
  }
  return "unknown";
}

std::optional<FaultType> FaultTypeFromString(std::string_view text) {
  for (FaultType t : {FaultType::kNone, FaultType::kLoe, FaultType::kOutage, FaultType::kStuck})
    if (text == ToString(t)) return t;
  return std::nullopt;
}

ChannelSets AnalyseFaults(int m, const std::vector<ActuatorFault>& faults) {
  return AnalyseFaults(m, faults, 2.0);
}

ChannelSets AnalyseFaults(int m, const std::vector<ActuatorFault>& faults, double xi_factor) {
  if (m < 1) throw DesignError("AnalyseFaults: m must be >= 1");
  ChannelSets ch;
  ch.m = m;
  ch.gamma_hat = Eigen::VectorXd::Ones(m);
  ch.xi_bound = Eigen::VectorXd::Zero(m);
  ch.loe = Eigen::VectorXd::Zero(m);
  ch.stuck_value = Eigen::VectorXd::Zero(m);
  std::vector<bool> seen(static_cast<size_t>(m), false), lost(static_cast<size_t>(m), false);
  for (const ActuatorFault& f : faults) {
    const std::string tag = "AnalyseFaults: actuator " + std::to_string(f.actuator) + " (" + ToString(f.type) + ")";
    if (f.actuator < 1 || f.actuator > m)
      throw DesignError(tag + ": channel outside 1.." + std::to_string(m));
    const int k = f.actuator - 1;
    if (seen[static_cast<size_t>(k)]) throw DesignError(tag + ": two faults on the same channel");
    seen[static_cast<size_t>(k)] = true;
    switch (f.type) {
      case FaultType::kNone:
        throw DesignError(tag + ": 'clear' is not a fault (leave the channel out)");
      case FaultType::kLoe:
        if (!std::isfinite(f.effectiveness) || !std::isfinite(f.bound))
          throw DesignError(tag + ": non-finite effectiveness or bound");
        if (!(f.effectiveness > 0.0))
          throw DesignError(tag + ": effectiveness estimate " + std::to_string(f.effectiveness) +
                            " <= 0 (report an outage instead)");
        if (!(f.bound >= 0.0)) throw DesignError(tag + ": negative uncertainty bound xi_M");
        if (xi_factor == 2.0 && f.effectiveness - 2.0 * f.bound < 0.0)
          throw DesignError(tag + ": Gamma_hat - 2 xi_M = " +
                            std::to_string(f.effectiveness - 2.0 * f.bound) +
                            " < 0, F_tilde would be indefinite (uncertainty too large for Thm 3.2)");
        else if (xi_factor != 2.0 && !(f.effectiveness - xi_factor * f.bound > 0.0))
          throw DesignError(tag + ": Gamma_hat - " + std::to_string(xi_factor) + " xi_M = " +
                            std::to_string(f.effectiveness - xi_factor * f.bound) +
                            " <= 0 (the uncertainty admits zero effectiveness)");
        ch.gamma_hat(k) = f.effectiveness;
        ch.xi_bound(k) = f.bound;
        ch.loe(k) = 1.0;
        break;
      case FaultType::kOutage:
        ch.gamma_hat(k) = 0.0;
        lost[static_cast<size_t>(k)] = true;
        break;
      case FaultType::kStuck:
        if (!std::isfinite(f.stuck_value)) throw DesignError(tag + ": non-finite stuck value");
        ch.gamma_hat(k) = 0.0;
        ch.stuck_value(k) = f.stuck_value;
        ch.stuck.push_back(k);
        lost[static_cast<size_t>(k)] = true;
        break;
    }
  }
  for (int k = 0; k < m; ++k) (lost[static_cast<size_t>(k)] ? ch.lost : ch.usable).push_back(k);
  std::sort(ch.stuck.begin(), ch.stuck.end());
  if (ch.usable.empty())
    throw DesignError("AnalyseFaults: every actuator is lost (outage/stuck): nothing to reconfigure with");
  return ch;
}

Eigen::MatrixXd EffectiveInputMatrix(const Eigen::Ref<const Eigen::MatrixXd>& B, const ChannelSets& ch) {
  if (B.cols() != ch.m)
    throw DesignError("EffectiveInputMatrix: B has " + std::to_string(B.cols()) +
                      " columns, the channel sets " + std::to_string(ch.m));
  return B * ch.gamma_hat.asDiagonal();
}

}  // namespace fdir::supervisor_free
