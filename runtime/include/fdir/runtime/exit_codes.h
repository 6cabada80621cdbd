// The exit statuses of every fdir-team binary and launch script, by name. The python launch
// scripts use the same names (launch_scripts/fdir_cli.py); keep the two in step.
//
// 2 is reserved for bad input (a command-line flag, a scenario or a request that is refused
// before anything is done): an internal failure (a solver that fails, an unexpected exception)
// is reported as kFailed, never as kBadInput. Several names share a value where the tools give
// the same number different meanings; each tool documents the ones it uses.
#pragma once

namespace fdir::exit_code {

inline constexpr int kOk = 0;        ///< done: the run ended, the request was accepted, the design certified
inline constexpr int kFailed = 1;    ///< the run or the tool failed (fdir_design: the design failed)
inline constexpr int kRejected = 1;  ///< fault_inject, graph_switch: the server refused the request (reason printed)
inline constexpr int kBadInput = 2;  ///< bad command line, scenario or request: nothing was started

inline constexpr int kVehicleLost = 3;  ///< run_scenario: the mission ended but a vehicle was lost
inline constexpr int kNoAnswer = 3;     ///< fault_inject, graph_switch: no server answered in time
inline constexpr int kUncertified = 3;  ///< fdir_design: no mode certified (the report is printed)

inline constexpr int kDeclaredLost = 4;  ///< auv_agent: the plant declared this vehicle lost

}  // namespace fdir::exit_code
