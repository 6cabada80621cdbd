// What fdir_design computes and prints: the healthy team design (Theorem 3.1, healthy_design.h) or
// the reconfiguration of one faulty vehicle (ReconfigureAgent, reconfiguration.h), as one JSON
// object. The keys below are the tool's interface and are always present:
//
//   P                   n x n (list of rows): P^h (healthy) or P_i (reconfigured)
//   K                   m x n: u_i = K e_i (zero rows on outage/stuck channels)
//   feedforward         m x m: k_i0 = 1 -> identity (healthy LF), FF_i (reconfigured); 0 in LL
//   stuck_compensation  m: u_bar (zero unless a channel is stuck)
//   stuck_residual      n: Pi = B_S Gamma_hat_S u_bar_S + sum_k b^k u_hat^k
//   certificate         max Re of the certified closed-loop eigenvalues: healthy, over
//                       eig(A + lambda_k B K); faulty, the local certificate of the vehicle and its
//                       neighbours (CertifyReconfiguration, worst LOE uncertainty vertex)
//   mode                "healthy", or the reconfiguration mode used ("thesis" | "local");
//                       "healthy" also when no mode was certified (the healthy gain is kept)
//   status              "certified" | "uncertified"
//   solve_ms            wall time of the design (healthy) or of ReconfigureAgent (faulty)
// Extra keys: scenario, architecture, lambdas, method and note (healthy: "theorem_3_1" or
// "riccati_consensus_fallback" and why), vehicle, faults, requested_mode, attempts, message,
// channels, stuck_method, B_eff, team_certificate (whole-team spectrum with this vehicle's new loop
// and every other vehicle healthy), healthy (the design the reconfiguration started from).
// Numbers are printed with round-trip precision (NaN as null).
#pragma once

#include <ostream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "fdir/design_tool/design_request.h"
#include "fdir/scenario/scenario.h"

namespace fdir::design_tool {

struct DesignReport {
  nlohmann::json json;
  int exit_code = exit_code::kOk;  ///< exit_code::kOk or exit_code::kUncertified
};

/// Runs the request on the scenario. The request must have passed ValidateRequest.
/// @throws supervisor_free::DesignError (healthy design failed, vehicles not identical, every
/// actuator lost, ...).
DesignReport RunDesign(const DesignRequest& request, const scenario::Scenario& scenario);

/// A few human-readable lines of a RunDesign report (the output without --json).
std::string HumanSummary(const nlohmann::json& report);

/// The whole tool: parse, load, validate, design, print the report to `out` and errors to `err`.
/// @return the exit status (exit_codes.h: kOk, kFailed, kBadInput, kUncertified).
int RunDesignTool(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

}  // namespace fdir::design_tool
