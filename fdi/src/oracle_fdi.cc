#include "fdi/oracle_fdi.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace fdi {

using fdir::supervisor_free::ActuatorFault;
using fdir::supervisor_free::FaultType;

OracleFdi::OracleFdi(double delay, double severity_error) : delay_(delay), severity_error_(severity_error) {
  if (!(delay >= 0) || !std::isfinite(delay)) throw std::invalid_argument("OracleFdi: delay must be finite and >= 0");
  if (!std::isfinite(severity_error) || std::fabs(severity_error) >= 1)
    throw std::invalid_argument("OracleFdi: severity_error must be finite with |severity_error| < 1");
}

void OracleFdi::OnTrueFault(const TrueFault& fault) { pending_.push_back(fault); }

std::optional<FaultReport> OracleFdi::Update(double t) {
  std::optional<FaultReport> report;
  // The tolerance absorbs t = k dt round-off, as the plant's fault schedule does.
  auto due = [&](const TrueFault& f) { return f.t + f.delay.value_or(delay_) <= t + 1e-9; };
  for (auto it = pending_.begin(); it != pending_.end();) {
    if (!due(*it)) {
      ++it;
      continue;
    }
    const TrueFault f = *it;
    it = pending_.erase(it);
    in_force_.erase(std::remove_if(in_force_.begin(), in_force_.end(),
                                   [&](const ActuatorFault& a) { return a.actuator == f.actuator; }),
                    in_force_.end());
    ActuatorFault estimate;
    estimate.actuator = f.actuator;
    estimate.type = f.type;
    switch (f.type) {
      case FaultType::kLoe:
        estimate.effectiveness = std::min(1.0, f.effectiveness * (1.0 + severity_error_));
        estimate.bound = std::fabs(severity_error_) * estimate.effectiveness;
        break;
      case FaultType::kStuck: estimate.stuck_value = f.stuck_value; break;
      case FaultType::kOutage:
      case FaultType::kNone: break;
    }
    if (f.type != FaultType::kNone) in_force_.push_back(estimate);
    if (!report) report = FaultReport{};
    report->t_fault = f.t;
    report->t_reported = t;
  }
  if (report) {
    std::sort(in_force_.begin(), in_force_.end(), [](const ActuatorFault& a, const ActuatorFault& b) { return a.actuator < b.actuator; });
    report->faults = in_force_;
  }
  return report;
}

}  // namespace fdi
