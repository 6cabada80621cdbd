// A chapter-4 scenario (design.method ch4_hinf) in the form supervisor_free's chapter-4 library
// takes: the team model, the design options, the healthy design with u0M from the mission, and a
// vehicle's faults as the plant applies them and as its FDI reports them (design.ch4.estimates).
// One conversion for every user (fdir_design, the agents' law).
#pragma once

#include <limits>
#include <vector>

#include "fdir/scenario/scenario.h"
#include "supervisor_free/faults.h"
#include "supervisor_free/hinf_consensus.h"
#include "supervisor_free/hinf_reconfiguration.h"

namespace fdir::scenario {

/// {A, B, C, Bw} of the team's model. @pre s.design.ch4.
supervisor_free::HinfModel Ch4Model(const Scenario& s);

/// H1-H8 options of design.ch4; u0_bound is design.ch4.u0_bound (0 when it comes from the mission).
supervisor_free::HinfHealthyOptions Ch4HealthyOptions(const Scenario& s);

/// R7 options of design.ch4.lmi.
supervisor_free::HinfReconfigurationOptions Ch4ReconfigurationOptions(const Scenario& s);

/// The healthy design of the scenario. Without design.ch4.u0_bound, u0M = u0_margin * max ||u_0||_inf
/// over the disturbance-free leader run (leader law K0 = K1, F0 from the regulator equations,
/// exact ZOH at the control period, the scenario's reference and leader x0): K does not depend on
/// u0M, so the design is made once with u0M = 1 for K1 and then with the bound.
supervisor_free::HinfHealthyDesign Ch4HealthyDesign(const Scenario& s);

/// The faults of `vehicle` in force at time t as the plant applies them (clear removes; a later
/// fault on the same actuator replaces). A stuck fault without a value has none to design with:
/// its stuck_value is NaN.
std::vector<supervisor_free::ActuatorFault> Ch4TrueFaults(const Scenario& s, int vehicle,
                                                          double t = std::numeric_limits<double>::infinity());

/// The same faults as the FDI reports them: design.ch4.estimates replace the severities.
std::vector<supervisor_free::ActuatorFault> Ch4ReportedFaults(const Scenario& s, int vehicle,
                                                              double t = std::numeric_limits<double>::infinity());

}  // namespace fdir::scenario
