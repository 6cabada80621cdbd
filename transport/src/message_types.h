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
// The vehicle state topics are transient-local and keep only the newest sample. A reader created
// at a graph switch is matched on its own side at once (its participant already knows the writer),
// but the writer matches it only when that reader's discovery reaches the writer's process; a
// volatile writer sends what it writes before then to nobody, and the listener waited
// lost_timeout / 2 for that state and dropped its neighbour (under load, or with slow discovery:
// tests/integration/test_slow_discovery.py). Transient-local, the writer hands its newest state
// to a reader as soon as it matches it. The newest is all that lockstep needs: a writer writes the
// state of step k + 1 only after the plant has every Command(k), which a listener that waits for it
// sends only once it holds the state of step k; in realtime only the newest state is used. Four, so
// that a live reader a few samples behind still loses none (as on the other stream topics), while
// a new reader gets at most four old states (the inbox keys states by step and ignores them).
inline constexpr int32_t kStateHistoryDepth = 4;
// The operators' requests (FaultCommand, GraphSwitchCommand) are transient-local too, for the same
// reason: a reader can be matched on the writer's side (the request goes out) before the reader's
// side has matched the writer, and drops the sample; volatile, the plant, the switcher or the
// monitor then never had it. Transient-local, the reader asks the writer for its history once it
// matches it. Eight: an operator resends an unanswered request every second (operator_request.h),
// and every copy is the same request.
inline constexpr int32_t kRequestHistoryDepth = 8;
template <typename Plain>
inline constexpr int32_t kHistoryDepth = 0;  // 0: keep all
template <>
inline constexpr int32_t kHistoryDepth<Measurement> = kStreamHistoryDepth;
template <>
inline constexpr int32_t kHistoryDepth<VehicleState> = kStateHistoryDepth;
template <>
inline constexpr int32_t kHistoryDepth<Command> = kStreamHistoryDepth;
template <>
inline constexpr int32_t kHistoryDepth<FaultCommand> = kRequestHistoryDepth;
template <>
inline constexpr int32_t kHistoryDepth<GraphSwitchCommand> = kRequestHistoryDepth;
// The team-certificate chunks (issue 12): keep-last, so that a dead link's reader (matched until its
// DDS lease expires, seconds after a kill) cannot make the writer buffer every chunk of the sessions
// that follow and block, then fail (Fast DDS and Cyclone keep-last writers drop the oldest sample for
// it instead). A session is lock-step across its members: a writer cannot be more than one Arnoldi
// step (a few chunks per link) ahead of a live member's reader, and a whole session is about 140
// messages per vehicle for N = 7 (820 for N = 32), so a live reader never loses one. 256 chunks of
// about 600 bytes stay below Cyclone's writer-history watermark (500 kB).
inline constexpr int32_t kTeamCertHistoryDepth = 256;
template <>
inline constexpr int32_t kHistoryDepth<TeamCertChunk> = kTeamCertHistoryDepth;
// Transient-local topics (their writers keep kHistoryDepth samples for readers matched later);
// every other topic is volatile.
template <typename Plain>
inline constexpr bool kTransientLocal = false;
template <>
inline constexpr bool kTransientLocal<VehicleState> = true;
template <>
inline constexpr bool kTransientLocal<FaultCommand> = true;
template <>
inline constexpr bool kTransientLocal<GraphSwitchCommand> = true;
// Neighbour sets (keep all): a restarted agent's new reader gets every set the graph_switcher sent
// its vehicle, in order, those sent while the agent was out included (docs/design/restart.md).
template <>
inline constexpr bool kTransientLocal<NeighbourSet> = true;
// FDIR reports (keep all, a few per vehicle and fault): a restarted agent's new reader gets the
// reports its neighbours wrote while it was out (it ignores those its previous process applied),
// and so does a restarted monitor (it ignores those it had logged).
template <>
inline constexpr bool kTransientLocal<FdirStatus> = true;
// The plant's fault log (what an oracle FDI reads): a restarted agent's new reader gets the records
// published while it was out (it skips the ones its previous process took), and a restarted monitor
// those it missed (it skips the ones in its events.jsonl). Bounded: one record per fault applied,
// at most kFaultLogHistoryDepth kept (a scenario or an operator applies a few).
inline constexpr int32_t kFaultLogHistoryDepth = 1024;
template <>
inline constexpr int32_t kHistoryDepth<FaultApplied> = kFaultLogHistoryDepth;
template <>
inline constexpr bool kTransientLocal<FaultApplied> = true;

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
