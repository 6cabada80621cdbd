// The oracle FDI of the thesis' tables (docs/design/ch3.md §9): it reports the true fault
// Δ seconds after it began, with a prescribed relative severity error.
//
// It is the stand-in for a real estimator when reproducing Tables 3.1/3.2,
// which assume exactly this: the fault type and actuator known after a delay Δ,
// an LOE severity Γ̂ = Γ (1 + severity_error) with the bound
// ξ_M = |severity_error| Γ̂ (so |Γ - Γ̂| <= ξ_M), and the stuck value exact.
// Outputs of runs that use it are labelled `oracle`.
#pragma once

#include <optional>
#include <vector>

#include "fdi/fault_report.h"
#include "supervisor_free/faults.h"

namespace fdi {

/// A fault as the plant applied it (ground truth).
struct TrueFault {
  double t = 0.0;
  int actuator = 1;  // 1-based
  fdir::supervisor_free::FaultType type = fdir::supervisor_free::FaultType::kLoe;  // kNone: the channel was cleared
  double effectiveness = 1.0;  // kLoe
  double stuck_value = 0.0;    // kStuck: the frozen command
  std::optional<double> delay; // this fault's report delay, when it differs from the oracle's Δ
};

class OracleFdi {
 public:
  /// @param delay Δ >= 0 (s), @param severity_error relative error of Γ̂ (e.g. 0.1 for 10 %).
  OracleFdi(double delay, double severity_error);

  /// The plant applied `fault` (faults arrive in time order; per-fault delays may reorder the reports).
  void OnTrueFault(const TrueFault& fault);

  /// Call once per step with the current time: a report when a fault's delay
  /// has just elapsed (several due at once give one report), else nothing.
  std::optional<FaultReport> Update(double t);

 private:
  double delay_, severity_error_;
  std::vector<TrueFault> pending_;  // applied, not yet reported
  std::vector<fdir::supervisor_free::ActuatorFault> in_force_;  // reported, per channel
};

}  // namespace fdi
