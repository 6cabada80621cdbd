// The command line of fdir_design: what to design, parsed and checked before any solver runs.
//
//   fdir_design SCENARIO.yaml [--vehicle ID] [--fault SPEC]... [--mode thesis|local] [--json]
//   fdir_design SCENARIO.yaml --ch5-offline [--out FILE] [--if-stale] [--json]
//   fdir_design SCENARIO.yaml --vehicle ID [--fault SPEC]... --analyse [--json]    (ch4_hinf)
//
// SPEC is a comma-separated list of key=value (one actuator fault, docs/design/ch3.md §5-§7):
//   actuator       channel k, 1-based (thesis numbering), in 1..m            (required)
//   type           loe | outage | stuck                                      (required)
//   effectiveness  loe only: Gamma_hat^k in (0, 1]                            (required for loe)
//   bound          loe only: xi_M^k >= 0, Gamma_hat^k - 2 xi_M^k >= 0         (default 0)
//   value          stuck only: the stuck command u_hat^k (rad), finite       (required for stuck)
// Several --fault flags are concurrent faults of the same vehicle (on different actuators); they
// need --vehicle, a follower (LF) or agent (LL) id. Without --fault the healthy team design is
// reported. Every problem is a runtime::UsageError (a RequestError for the fault specs and the
// scenario checks) naming the field and the offending value; the tool exits with
// exit_code::kBadInput for them. The flags are read with CLI11 (runtime/cli.h): --help, --version,
// strict numbers, unknown flags refused.
//
// Exit status (exit_codes.h): kOk designed and certified; kFailed the design failed (DesignError:
// infeasible, every actuator lost, ...); kBadInput bad command line, fault spec or scenario;
// kUncertified no mode certified (the JSON is printed, the current gain kept).
#pragma once

#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "fdir/runtime/cli.h"
#include "fdir/runtime/exit_codes.h"
#include "fdir/scenario/scenario.h"
#include "supervisor_free/faults.h"
#include "supervisor_free/reconfiguration.h"

namespace fdir::design_tool {

/// A command-line problem with the field it is about; what() reads "<field>: <problem>".
class RequestError : public runtime::UsageError {
 public:
  RequestError(const std::string& field, const std::string& problem)
      : runtime::UsageError(field + ": " + problem), field_(field) {}
  const std::string& field() const { return field_; }

 private:
  std::string field_;
};

struct DesignRequest {
  std::string scenario_path;
  std::optional<int> vehicle;
  std::vector<supervisor_free::ActuatorFault> faults;  ///< concurrent faults of `vehicle`
  std::vector<std::string> fault_specs;                ///< the --fault texts, same order
  supervisor_free::ReconfigurationMode mode = supervisor_free::ReconfigurationMode::kLocal;
  bool mode_given = false;  ///< false: the scenario's design.reconfiguration decides (as in the agents)
  bool json = false;
  bool help = false;
  bool version = false;
  // Chapter 5: compute the off-line switching design (Q1 or C1) and store it (design_store).
  bool ch5_offline = false;
  std::string out_path;  ///< "" = the scenario's design file (design_store::Ch5DesignPath)
  bool if_stale = false; ///< only when the file is missing or stale
  std::optional<double> u0_max;  ///< with --ch5-offline: also print the a-priori J1 bound for sup |u_0| <= u0_max
  // Chapter 4 (design.method ch4_hinf): also the Cases I-V of §4.2.2 for --vehicle.
  bool analyse = false;
};

/// One SPEC (see above) -> fault. Checks everything that does not need the scenario (syntax, keys,
/// finite numbers, effectiveness in (0, 1], bound >= 0, Gamma_hat - 2 xi_M >= 0, keys that do not
/// apply to the type). @throws RequestError with field "--fault '<spec>': <key>".
supervisor_free::ActuatorFault ParseFaultSpec(const std::string& spec);

/// Arguments after argv[0] -> request. @throws runtime::UsageError (unknown option, missing value,
/// a malformed number, no or two scenario files, --fault without --vehicle, a bad SPEC).
DesignRequest ParseDesignArgs(const std::vector<std::string>& args);

/// Checks the request against the scenario: the vehicle exists and is not the leader, every
/// actuator is in 1..m of its model, no two faults share an actuator. @throws RequestError.
void ValidateRequest(const DesignRequest& request, const scenario::Scenario& scenario);

/// The usage text (--help).
std::string Usage();

}  // namespace fdir::design_tool
