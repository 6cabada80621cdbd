// Actuators that no measurement can tell apart, and the fault report of such a set.
//
// Two actuators k, l with identical columns of B (b_k = b_l) act on the state only through their
// sum h_k + h_l: while they are commanded alike (u_k = u_l, which every law of this project does
// for identical columns, K = -B'P having identical rows), a fault on k and the same fault on l give
// the same measurements. The section-4.3 Sentry thrusters are such pairs: 1 = 3 and 2 = 4
// (docs/design/ch4.md §11).
//
// A set G of g identical columns b, all members commanded w, produces b (a w + c) with
//   a = (1/g) sum_k Gamma_k   (the set's effectiveness: 1 healthy, 0 nothing left),
//   c = sum_k u_bar_k          (the frozen part: stuck members),
// so the data determine (a, c) and nothing else. The FDI reports the set with (a, c) as one of
//   kLoe     c = 0, a in (0, 1): e.g. "one of {2, 4} is out" (a = 1/2) or "1 or 3 at 70 %" (a = 0.85);
//   kOutage  a = 0, c = 0: every member out;
//   kStuck   one member stuck at c, the others healthy: a = (g - 1) / g;
// together with the member-wise explanations still open (SetHypotheses), never one member by guess.
// The re-design that accepts it (hinf_set_reconfiguration.h) commands every member alike, so the
// closed loop is the same under every open hypothesis.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Dense>

#include "supervisor_free/faults.h"

namespace fdir::supervisor_free {

/// The partition of the m actuators into sets of identical columns of B (1-based, ascending; each
/// set ascending, singletons included). Columns are identical when ||b_k - b_l|| <= rel_tol max_j ||b_j||.
/// @throws DesignError when B is empty or not finite, rel_tol is not in [0, 1), or two columns are
/// parallel without being identical (b_l = s b_k, s != 1: commanding them alike would not keep the
/// set's effect a function of (a, c) alone; no set vocabulary is offered for that case).
std::vector<std::vector<int>> IndistinguishableSets(const Eigen::Ref<const Eigen::MatrixXd>& B, double rel_tol = 1e-9);

/// True when some set has two or more members.
bool HasIndistinguishableActuators(const std::vector<std::vector<int>>& sets);

/// The estimated fault of a set of two or more indistinguishable actuators (see the file comment).
struct ActuatorSetFault {
  std::vector<int> actuators;   ///< the set, 1-based, ascending, size >= 2
  FaultType type = FaultType::kLoe;  ///< kLoe, kOutage or kStuck (one member stuck, the others healthy)
  double effectiveness = 1.0;   ///< a, the set's effectiveness (kLoe: in (0, 1); kStuck: (g - 1) / g; kOutage: 0)
  double bound = 0.0;           ///< bound on the error of a (kLoe)
  double stuck_value = 0.0;     ///< c, the stuck member's value (kStuck)
  double confidence = 1.0;      ///< in [0, 1]
  /// The member that carries the fault when a differential dither told it (fdi/set_estimator_fdi.h,
  /// the member test: "one member faulty, the others healthy"); 0: not told, every member stays open.
  int member = 0;
};

/// "" when `f` is a valid set fault on m actuators, else the reason naming the field and value
/// (f.member must be 0 or one of f.actuators).
std::string SetFaultProblem(int m, const ActuatorSetFault& f);

/// The member-wise explanations of `f` still open, each a list of single-actuator faults on the
/// members (healthy members omitted): kLoe: "member k alone at Gamma = g a - (g - 1)" for every k
/// when that is >= 0 (an outage when it is below lost_max), and "every member at a"; kOutage: every
/// member out; kStuck: "member k stuck at c" for every k. With f.member != 0 only the hypotheses
/// of that member are open (kLoe: "member alone at g a - (g - 1)"; kStuck: "member stuck at c").
/// @throws DesignError on an invalid fault.
std::vector<std::vector<ActuatorFault>> SetHypotheses(int m, const ActuatorSetFault& f, double lost_max = 0.05);

/// "1 or 3", "2, 4 or 5": the set as the operator reads it.
std::string SetName(const std::vector<int>& actuators);

}  // namespace fdir::supervisor_free
