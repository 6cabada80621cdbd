// Plain struct <-> Fast DDS generated type (fdir_idl_fast): FastTypeOf<Plain>
// names the generated TopicDataType (FastType<Plain> its data type), ToFast/FromFast copy the fields.
// Internal to the Fast DDS backend.
#pragma once

#include "fdir/transport/messages.h"
#include "fdir_idl_fast/fdir_msgsPubSubTypes.h"

namespace fdir::transport::internal {

template <typename Plain> struct FastTypeOf;
template <> struct FastTypeOf<Measurement> { using PubSubType = fdir_msgs::MeasurementPubSubType; };
template <> struct FastTypeOf<VehicleState> { using PubSubType = fdir_msgs::VehicleStatePubSubType; };
template <> struct FastTypeOf<Command> { using PubSubType = fdir_msgs::CommandPubSubType; };
template <> struct FastTypeOf<PlantTruth> { using PubSubType = fdir_msgs::PlantTruthPubSubType; };
template <> struct FastTypeOf<Telemetry> { using PubSubType = fdir_msgs::TelemetryPubSubType; };
template <> struct FastTypeOf<ParticipantStatus> {
  using PubSubType = fdir_msgs::ParticipantStatusPubSubType;
};
template <> struct FastTypeOf<RunStatus> { using PubSubType = fdir_msgs::RunStatusPubSubType; };
template <> struct FastTypeOf<FdirStatus> { using PubSubType = fdir_msgs::FdirStatusPubSubType; };
template <> struct FastTypeOf<FaultCommand> { using PubSubType = fdir_msgs::FaultCommandPubSubType; };
template <> struct FastTypeOf<FaultAck> { using PubSubType = fdir_msgs::FaultAckPubSubType; };
template <> struct FastTypeOf<FaultApplied> { using PubSubType = fdir_msgs::FaultAppliedPubSubType; };
template <> struct FastTypeOf<GraphState> { using PubSubType = fdir_msgs::GraphStatePubSubType; };
template <> struct FastTypeOf<NeighbourSet> { using PubSubType = fdir_msgs::NeighbourSetPubSubType; };
template <> struct FastTypeOf<GraphSwitchCommand> { using PubSubType = fdir_msgs::GraphSwitchCommandPubSubType; };
template <> struct FastTypeOf<GraphSwitchAck> { using PubSubType = fdir_msgs::GraphSwitchAckPubSubType; };
template <> struct FastTypeOf<TeamCertChunk> { using PubSubType = fdir_msgs::TeamCertChunkPubSubType; };

template <typename Plain>
using FastType = typename FastTypeOf<Plain>::PubSubType::type;

/// Copy every field of a message into / out of its generated type. Defined,
/// and instantiated for every message of messages.h, in fast_convert.cc.
template <typename Plain>
void ToFast(const Plain& in, FastType<Plain>* out);
template <typename Plain>
void FromFast(const FastType<Plain>& in, Plain* out);

}  // namespace fdir::transport::internal
