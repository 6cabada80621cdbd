// The one place where the integers and arrays of the wire messages
// (fdir/transport/messages.h) meet the project's own types: fault types, FDI
// channel states, design and FDI modes, fault commands, the plant's fault log
// and the FDIR reports agents exchange. Every other file converts through
// here. An unknown code is an error that names it (WireError), never a
// silent default.
#pragma once

#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "fdi/estimator_fdi.h"
#include "fdi/fault_report.h"
#include "fdi/oracle_fdi.h"
#include "fdir/scenario/scenario.h"
#include "fdir/transport/messages.h"
#include "supervisor_free/faults.h"
#include "supervisor_free/reconfiguration.h"

namespace fdir::runtime {

/// A message field holds a code this build does not know; what() names field and value.
class WireError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// --- fault types ---------------------------------------------------------------
/// FaultCommand.type / FaultApplied.type: kFaultLoe, kFaultOutage, kFaultStuck, kFaultClear (kNone).
int32_t FaultCommandCode(supervisor_free::FaultType type);
/// @throws WireError for a code outside FaultCommandType.
supervisor_free::FaultType FaultTypeOfCommandCode(int32_t code);
/// FdirStatus.fault_type[k] of a reported fault (kNone: kChannelHealthy).
int32_t ChannelCode(supervisor_free::FaultType type);
/// FdirStatus.fault_type[k] of an estimator channel state (suspected and ambiguous: kChannelAmbiguous).
int32_t ChannelCode(fdi::ChannelState state);
/// "healthy" | "loe" | "outage" | "stuck" | "ambiguous" for an FdirStatus.fault_type code. @throws WireError otherwise.
const char* ChannelName(int32_t code);

// --- modes -------------------------------------------------------------------------
/// FdirStatus.fdi_mode of an FDI named "estimator" or "oracle". @throws WireError otherwise.
int32_t FdiModeCode(const std::string& name);
/// "estimator" | "oracle". @throws WireError for an unknown code.
const char* FdiModeName(int32_t code);
/// FdirStatus.design_mode of a certified reconfiguration.
int32_t DesignModeCode(supervisor_free::ReconfigurationMode mode);
/// "healthy" | "thesis" | "local". @throws WireError for an unknown code.
const char* DesignModeName(int32_t code);

// --- fault commands and the plant's fault log ----------------------------------------
/// The fault a FaultCommand asks for, acting from t_apply (or from `now` when apply_now).
/// Range checks are the plant's (sim_plant/fault_validation.h). @throws WireError on an unknown type.
scenario::Fault FaultOf(const transport::FaultCommand& command, double now);
/// The ground truth an oracle FDI learns from one fault-log record (its report delay, if the
/// record is a scenario fault with its own `delay`, from `scenario`). @throws WireError on an unknown type.
fdi::TrueFault TrueFaultOf(const transport::FaultApplied& record, const scenario::Scenario& scenario);

// --- FDIR reports ------------------------------------------------------------------------
/// The loop a vehicle has in force, as its FDIR reports carry it.
struct LoopInForce {
  Eigen::MatrixXd K;           ///< m x n_K, the gain applied (n_K = n, or n + p for an augmented law)
  Eigen::MatrixXd P;           ///< its Lyapunov matrix (zero when the law has none)
  double certificate = 0.0;    ///< max Re eig of the certified closed loop
};

/// An FdirStatus of vehicle `vehicle` at step `m`: who, when, what happened (`event`, FdirEvent),
/// the FDI mode, every channel healthy, the loop in force, t_reconfigured NaN and design_mode
/// healthy (a certified reconfiguration report sets both).
transport::FdirStatus FdirHeader(int vehicle, const transport::Measurement& m, int32_t event, int32_t fdi_mode,
                                 int inputs, const LoopInForce& loop);
/// Writes a fault report's channels into `status` (type, Γ̂ and ξ_M, stuck value, confidence); the members of a
/// reported set of indistinguishable actuators are written as kChannelAmbiguous with the set's effectiveness.
void PackFaults(const fdi::FaultReport& report, transport::FdirStatus* status);
/// Writes an estimator's channel states into `status`.
void PackChannels(const std::vector<fdi::ChannelStatus>& channels, transport::FdirStatus* status);

/// What a neighbour's reconfiguration report tells a vehicle that designs with it.
struct NeighbourLoop {
  Eigen::MatrixXd B_eff;  ///< n x m, the neighbour's B diag(Γ̂) (0 on lost channels)
  Eigen::MatrixXd K;      ///< m x n, its gain in force
};
/// Unpacks a kFdirReconfigured report of a neighbour with input matrix B (n x m).
NeighbourLoop NeighbourLoopOf(const transport::FdirStatus& status, const Eigen::MatrixXd& B);

}  // namespace fdir::runtime
