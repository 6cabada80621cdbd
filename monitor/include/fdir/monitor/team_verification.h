// The a-posteriori team check of docs/design/ch3.md §8 step V, on the running team.
//
// Each agent certifies its reconfigured gain locally (over itself and its
// neighbours), which is all a supervisor-free agent can do; the thesis gives
// no team guarantee (docs/design/ch3.md, FLAW-4). The monitor, which hears every
// report and knows every fault the plant applies (the scenario's faults and the
// fault commands the plant acknowledged, AllFaults), checks the whole team after every
// fault and every gain change: the spectrum of
//   I (x) A + (L (x) I) blkdiag(B diag(gamma_j) K_j)
// with gamma_j the true actuator effectiveness (0 on outage and stuck
// channels) and K_j the gain vehicle j reports in force. Chapter-3 teams of
// identical vehicles on a fixed topology only (elsewhere: not applicable).
#pragma once

#include <string>
#include <vector>

#include "fdir/monitor/run_record.h"

namespace fdir::monitor {

struct TeamCheck {
  long step = 0;           // control step from which this team acts
  double t = 0.0;          // its simulated time
  std::string event;       // "healthy" | "fault" | "gain"
  int vehicle = -1;        // whose fault or gain (-1 for "healthy")
  double margin = 0.0;     // max Re eig of the true team closed loop (LL: on the disagreement subspace)
  bool stable = false;     // margin < -min_decay (supervisor_free::kDefaultMinDecay)
};

/// Every fault applied to the plant, scenario faults first, then accepted
/// commands, as summary.json lists them (`source`: scenario | fault_inject).
struct AppliedFault {
  scenario::Fault fault;
  std::string source;
};
std::vector<AppliedFault> AllFaults(const RunRecord& record);

/// True when VerifyTeam applies: design.method ch3_cost, one fixed graph, identical vehicle models.
bool TeamVerificationApplies(const scenario::Scenario& s);

/// The checks in time order (empty when it does not apply). Events at the same
/// step are applied together: faults first, then gains, one check each.
std::vector<TeamCheck> VerifyTeam(const RunRecord& record);

}  // namespace fdir::monitor
