// What an FDI tells its agent: the estimated faults in force after a change.
#pragma once

#include <vector>

#include "supervisor_free/actuator_sets.h"
#include "supervisor_free/faults.h"

namespace fdi {

/// The faults in force as estimated, sent when that set changed (new fault, re-estimate, clear).
struct FaultReport {
  double t_fault = 0.0;     // when the newest reported change began (estimated by an estimator FDI)
  double t_reported = 0.0;  // when the FDI reported it
  std::vector<fdir::supervisor_free::ActuatorFault> faults;  // every channel's estimated fault now in force
  /// Per fault (same order as `faults`), in [0, 1]: how sure the FDI is of that entry. Empty from
  /// the oracle (which is always right).
  std::vector<double> confidence;
  /// Faults on sets of actuators no measurement can tell apart (identical columns of B,
  /// supervisor_free/actuator_sets.h): the set with its combined effect, never one member by guess.
  /// Their members appear in no entry of `faults`. Empty unless the model has such sets.
  std::vector<fdir::supervisor_free::ActuatorSetFault> sets;
  /// The probing the FDI added to the commands up to this report: integral of |dither|^2 dt (input
  /// units^2 s, its direct share of J with R = I) and the time it was non-zero (s). 0 when it adds none.
  double probe_energy = 0.0;
  double probe_time = 0.0;
  double probe_peak = 0.0;  ///< the largest |dither| entry added so far (input units)
  int probes = 0;           ///< dither onsets so far (ProbeAccount::probes)
};

}  // namespace fdi
