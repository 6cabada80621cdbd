// Topic names, identical on both backends. Per-vehicle topics let an agent
// subscribe only to the vehicles it listens to.
#pragma once

#include <string>

namespace fdir::transport {

inline constexpr const char* kPlantTruthTopic = "fdir_plant_truth";
inline constexpr const char* kTelemetryTopic = "fdir_telemetry";
inline constexpr const char* kParticipantStatusTopic = "fdir_participant_status";
inline constexpr const char* kRunStatusTopic = "fdir_run_status";
inline constexpr const char* kFaultCommandTopic = "fdir_fault_command";
inline constexpr const char* kFaultAckTopic = "fdir_fault_ack";
inline constexpr const char* kFaultAppliedTopic = "fdir_fault_applied";
inline constexpr const char* kGraphStateTopic = "fdir_graph_state";
inline constexpr const char* kGraphSwitchCommandTopic = "fdir_graph_switch_command";
inline constexpr const char* kGraphSwitchAckTopic = "fdir_graph_switch_ack";

// One command topic per vehicle, so that DDS Security can grant vehicle i alone its commands.
inline std::string CommandTopic(int vehicle) { return "fdir_command_" + std::to_string(vehicle); }
inline std::string MeasurementTopic(int vehicle) { return "fdir_measurement_" + std::to_string(vehicle); }
inline std::string StateTopic(int vehicle) { return "fdir_state_" + std::to_string(vehicle); }
inline std::string NeighbourSetTopic(int vehicle) { return "fdir_neighbours_" + std::to_string(vehicle); }
inline std::string FdirStatusTopic(int vehicle) { return "fdir_fdir_status_" + std::to_string(vehicle); }
// Team-certificate protocol messages of vehicle i, read by its communication neighbours only.
inline std::string TeamCertTopic(int vehicle) { return "fdir_team_cert_" + std::to_string(vehicle); }

}  // namespace fdir::transport
