// Run-time MessageType -> compile-time plain struct, for the backends'
// type-erased factories: VisitMessageType(type, f) calls
// f(std::type_identity<Plain>{}) with the struct that `type` names.
#pragma once

#include <stdexcept>
#include <string>
#include <type_traits>

#include "fdir/transport/participant.h"

namespace fdir::transport::internal {

// History of each topic's endpoints. The lockstep loop's stream topics keep
// the last kStreamHistoryDepth samples: a live reader is never more than a step
// or two behind, and a dead reader then cannot make its writers buffer or
// block until its lease expires. Record topics (what the monitor stores, FDIR
// reports, run control) keep every sample: none may be lost.
inline constexpr int32_t kStreamHistoryDepth = 64;
template <typename Plain>
inline constexpr int32_t kHistoryDepth = 0;  // 0: keep all
template <>
inline constexpr int32_t kHistoryDepth<Measurement> = kStreamHistoryDepth;
template <>
inline constexpr int32_t kHistoryDepth<VehicleState> = kStreamHistoryDepth;
template <>
inline constexpr int32_t kHistoryDepth<Command> = kStreamHistoryDepth;

template <typename F>
decltype(auto) VisitMessageType(MessageType type, F&& f) {
  switch (type) {
    case MessageType::kMeasurement: return f(std::type_identity<Measurement>{});
    case MessageType::kVehicleState: return f(std::type_identity<VehicleState>{});
    case MessageType::kCommand: return f(std::type_identity<Command>{});
    case MessageType::kPlantTruth: return f(std::type_identity<PlantTruth>{});
    case MessageType::kTelemetry: return f(std::type_identity<Telemetry>{});
    case MessageType::kParticipantStatus: return f(std::type_identity<ParticipantStatus>{});
    case MessageType::kRunStatus: return f(std::type_identity<RunStatus>{});
    case MessageType::kFdirStatus: return f(std::type_identity<FdirStatus>{});
    case MessageType::kFaultCommand: return f(std::type_identity<FaultCommand>{});
    case MessageType::kFaultAck: return f(std::type_identity<FaultAck>{});
    case MessageType::kFaultApplied: return f(std::type_identity<FaultApplied>{});
    case MessageType::kGraphState: return f(std::type_identity<GraphState>{});
    case MessageType::kNeighbourSet: return f(std::type_identity<NeighbourSet>{});
    case MessageType::kGraphSwitchCommand: return f(std::type_identity<GraphSwitchCommand>{});
    case MessageType::kGraphSwitchAck: return f(std::type_identity<GraphSwitchAck>{});
    case MessageType::kTeamCertChunk: return f(std::type_identity<TeamCertChunk>{});
  }
  throw std::invalid_argument("unknown MessageType " + std::to_string(static_cast<int>(type)));
}

}  // namespace fdir::transport::internal
