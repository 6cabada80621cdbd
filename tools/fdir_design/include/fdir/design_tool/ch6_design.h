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
// Healthy: also mu, kappa_min (kappa: auto), gershgorin (the literal Theorem 6.1 test, per vehicle).
// Re-design: also vehicle, faults, members (the vehicles certified together), healthy_status.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "fdir/design_tool/design_report.h"
#include "fdir/design_tool/design_request.h"
#include "fdir/scenario/scenario.h"
#include "supervisor_free/output_regulation.h"

namespace fdir::design_tool {

/// What the chapter-6 design needs from a scenario.
struct Ch6Problem {
  supervisor_free::RegulationTeam team;
  std::vector<supervisor_free::RegulationWeights> weights;  ///< per vehicle, Laplacian order
  supervisor_free::RegulationOptions options;               ///< kappa resolved
  std::optional<double> kappa_min;                          ///< when design.ch6.kappa is auto
  /// Every fault of the scenario (clear excluded) per vehicle, Laplacian order: the configuration
  /// kappa: auto covers besides the healthy team.
  std::vector<std::vector<supervisor_free::ActuatorFault>> scenario_faults;
  double control_period = 0.0;
};

/// @throws supervisor_free::DesignError with the reason: the scenario is not a chapter-6 one, the
/// team is refused (MakeRegulationTeam), a stuck fault has no value, kappa: auto failed.
Ch6Problem Ch6ProblemOf(const scenario::Scenario& s);

/// The fdir_design report of a chapter-6 scenario. exit_code: kExitOk (certified), kExitUncertified
/// (designed, not certified: the current gain stays), kExitDesignError (no solution / bad input).
DesignReport RunCh6Design(const DesignRequest& request, const scenario::Scenario& s);

/// A few human-readable lines of a RunCh6Design report.
std::string Ch6HumanSummary(const nlohmann::json& report);

}  // namespace fdir::design_tool
