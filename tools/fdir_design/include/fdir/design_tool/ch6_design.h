// fdir_design for design.method ch6_output_regulation (docs/design/ch6.md): the healthy team design
// (P1, P2, mu, the team eigenvalue certificate and the sampled loop at the scenario's control
// period) or the on-line re-design of one faulty vehicle (ReconfigureRegulationVehicle: its
// neighbourhood certified in continuous time and sampled), as one JSON object. Keys always present:
//
//   scenario, method ("ch6_output_regulation"), mode ("healthy" | "reconfigured"),
//   status ("certified" | "uncertified" | "no solution" | "bad input"), reason ("" when certified),
//   kappa, control_period, certificate {abar1, abar3, margin, stiffness}, sampled {h,
//   spectral_radius, certified, reason}, solve_ms, vehicles (one object per designed vehicle:
//   id, channels, Br, ur, stuck_residual, exact_stuck_compensation, Cc1, Cc2, Bc1, Bc2, X2, eta2,
//   P, degree, mu).
// Healthy: also mu, kappa_min (kappa: auto), gershgorin (the literal Theorem 6.1 test, per vehicle),
//   bound: the bound (6.38), corrected, of the scenario's mission (supervisor_free::MissionBound: the
//   scenario's faults, each reported after its oracle delay, from x0 and w0): status, reason, t_fault,
//   t_reconfigured, reconfigured (ids), thesis_point and reached_point {t, bound (corrected),
//   thesis_bound (the printed matrix), exact (J^f of the final linear loop from that point)}.
// Re-design: also vehicle, faults, members (the vehicles certified together), healthy_status.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "fdir/design_tool/design_report.h"
#include "fdir/design_tool/design_request.h"
#include "fdir/scenario/ch6_problem.h"
#include "fdir/scenario/scenario.h"
#include "supervisor_free/output_regulation.h"

namespace fdir::design_tool {

/// The fdir_design report of a chapter-6 scenario. exit_code: exit_code::kOk (certified), exit_code::kUncertified
/// (designed, not certified: the current gain stays), exit_code::kFailed (no solution / bad input).
DesignReport RunCh6Design(const DesignRequest& request, const scenario::Scenario& s);

/// A few human-readable lines of a RunCh6Design report.
std::string Ch6HumanSummary(const nlohmann::json& report);

}  // namespace fdir::design_tool
