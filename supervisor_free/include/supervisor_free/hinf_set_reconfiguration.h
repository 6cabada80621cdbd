// Chapter 4: the re-design R1-R10 for an FDI report that names sets of indistinguishable actuators
// (actuator_sets.h) instead of single ones (docs/design/ch4.md §11).
//
// A set G (g members, identical columns b of B) reported with (a, c) produces b (sum_k h_k); the
// report leaves open several member-wise hypotheses H (SetHypotheses), and a law designed for one of
// them may be wrong for another: a law for "2 stuck, 4 healthy" commands thruster 4 and not 2, and
// when in truth 4 is the stuck one, the set delivers c instead of c + u_4. The procedure:
//   S1  the representative H* = the first hypothesis of every set, plus the separable faults;
//       R1-R10 (ReconfigureHinfAgent) for H*; refused: the law in force is kept.
//   S2  every member of a set with a > 0 gets the same command
//         w_G = (sum_{k in G, working under H*} Gamma*_k u*_k) / (g a),
//       so the set delivers b (g a w_G + c) = b (sum_k Gamma*_k u*_k + c), the effect of H*'s law,
//       under every hypothesis with the same (a, c). Separable actuators keep H*'s rows.
//   S3  certificate for every hypothesis H (the product over the sets): with B_eff(H) = B diag(Gamma_H)
//       and the stuck term B u_bar_H, the applied loop must be the designed one:
//         max Re eig(A + B_eff(H) K1) < -min_decay and within 1e-9 (relative) of H*'s,
//         ||B_eff(H) K2 - Bhat_r* K2r*|| and ||B_eff(H) u^C + B u_bar_H - (Bhat_r* u^C* + B_s* u_s*)||
//         at most 1e-9 relative (so the matching (4.44) and the compensation (4.36) hold too).
//       Any failure refuses the law, naming the hypothesis, and keeps the law in force.
// Never throws.
#pragma once

#include <string>
#include <vector>

#include "supervisor_free/actuator_sets.h"
#include "supervisor_free/hinf_reconfiguration.h"

namespace fdir::supervisor_free {

/// S3 for one hypothesis.
struct HinfSetHypothesisCheck {
  std::vector<ActuatorFault> faults;  ///< the hypothesis (separable faults included)
  std::string name;                   ///< e.g. "2 stuck 1, 1 loe 0.7"
  double closed_loop_max_real = 0.0;  ///< max Re eig(A + B_eff(H) K1)
  double matching_error = 0.0;        ///< relative
  double offset_error = 0.0;          ///< relative
  bool ok = false;
};

struct HinfSetReconfigureResult {
  HinfStatus status = HinfStatus::kInvalidInput;
  std::string reason;                       ///< the refusal's reason (or the law's summary when applied)
  bool applied = false;                     ///< true: `law` is valid for every hypothesis; false: the law in force
  HinfAgentLaw law;                         ///< what to apply from now on
  std::vector<ActuatorFault> representative;  ///< H*
  HinfReconfiguration design;               ///< R1-R9 for H*
  std::vector<HinfSetHypothesisCheck> checks;  ///< S3, one per hypothesis
  Eigen::MatrixXd B_eff;                    ///< n x m: B times each actuator's effectiveness under H* after S2
                                            ///< (set members: a), so B_eff K1 is the loop of every hypothesis
};

/// S1-S3 for the separable `faults` (single actuators, none in a set) and the `sets`.
HinfSetReconfigureResult ReconfigureHinfAgentForSets(const HinfModel& model, const HinfAgentLaw& current,
                                                     const std::vector<ActuatorFault>& faults,
                                                     const std::vector<ActuatorSetFault>& sets,
                                                     const HinfReconfigurationOptions& options = {});

}  // namespace fdir::supervisor_free
