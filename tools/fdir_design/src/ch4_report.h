// fdir_design for a chapter-4 scenario (design.method ch4_hinf): the healthy design H1-H8, one
// vehicle's re-design R1-R10 for its faults, and (--analyse) the Cases I-V of §4.2.2.
//
// JSON keys: scenario, method ("ch4_hinf"), status ("certified" | "uncertified" | "refused"),
// message, healthy {status, reason, L22, L21, d0_star, lambda_m, c2, c3, c1, c4_inv, gamma_min,
// gamma, P, K, K1, u0_bound, c0, layer_width, certificate {...}, sampled {h, xi_loop_radius,
// auxiliary_radius, layer_radius, ok}, max_control_period, solve_ms}; with --vehicle: vehicle,
// index, faults (as reported), truth (as applied), unreconfigured_max_real, reconfiguration
// {status, reason, working, stuck, outage, v_star_dimension, v_star_dimensions, T, K1r, K2r, uC,
// alpha, gamma_f, exact_matching, matching_residual, stuck_method, stuck_exact, stuck_residual,
// equality_residual, closed_loop_max_real, certified, sdp_status, sdp_variables, solve_ms};
// with --analyse: analysis {case_I, case_II, case_III, case_IV, case_V, gamma_sweep}.
#pragma once

#include "fdir/design_tool/design_report.h"
#include "fdir/design_tool/design_request.h"
#include "fdir/scenario/scenario.h"

namespace fdir::design_tool {

/// @pre ValidateRequest passed; s.design.ch4. Never throws for a design that fails (status, exit code).
DesignReport RunCh4Design(const DesignRequest& request, const scenario::Scenario& s);

/// Human-readable lines of a RunCh4Design report.
std::string Ch4HumanSummary(const nlohmann::json& report);

}  // namespace fdir::design_tool
