// Plain struct <-> Fast DDS generated type (fdir_idl_fast): FastTypeOf<Plain>
// names the generated TopicDataType, ToFast/FromFast copy the fields.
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

void ToFast(const Measurement& in, fdir_msgs::Measurement* out);
void ToFast(const VehicleState& in, fdir_msgs::VehicleState* out);
void ToFast(const Command& in, fdir_msgs::Command* out);
void ToFast(const PlantTruth& in, fdir_msgs::PlantTruth* out);
void ToFast(const Telemetry& in, fdir_msgs::Telemetry* out);
void ToFast(const ParticipantStatus& in, fdir_msgs::ParticipantStatus* out);
void ToFast(const RunStatus& in, fdir_msgs::RunStatus* out);
void ToFast(const FdirStatus& in, fdir_msgs::FdirStatus* out);
void ToFast(const FaultCommand& in, fdir_msgs::FaultCommand* out);
void ToFast(const FaultAck& in, fdir_msgs::FaultAck* out);
void ToFast(const FaultApplied& in, fdir_msgs::FaultApplied* out);
void ToFast(const GraphState& in, fdir_msgs::GraphState* out);
void ToFast(const NeighbourSet& in, fdir_msgs::NeighbourSet* out);
void ToFast(const GraphSwitchCommand& in, fdir_msgs::GraphSwitchCommand* out);
void ToFast(const GraphSwitchAck& in, fdir_msgs::GraphSwitchAck* out);

void FromFast(const fdir_msgs::Measurement& in, Measurement* out);
void FromFast(const fdir_msgs::VehicleState& in, VehicleState* out);
void FromFast(const fdir_msgs::Command& in, Command* out);
void FromFast(const fdir_msgs::PlantTruth& in, PlantTruth* out);
void FromFast(const fdir_msgs::Telemetry& in, Telemetry* out);
void FromFast(const fdir_msgs::ParticipantStatus& in, ParticipantStatus* out);
void FromFast(const fdir_msgs::RunStatus& in, RunStatus* out);
void FromFast(const fdir_msgs::FdirStatus& in, FdirStatus* out);
void FromFast(const fdir_msgs::FaultCommand& in, FaultCommand* out);
void FromFast(const fdir_msgs::FaultAck& in, FaultAck* out);
void FromFast(const fdir_msgs::FaultApplied& in, FaultApplied* out);
void FromFast(const fdir_msgs::GraphState& in, GraphState* out);
void FromFast(const fdir_msgs::NeighbourSet& in, NeighbourSet* out);
void FromFast(const fdir_msgs::GraphSwitchCommand& in, GraphSwitchCommand* out);
void FromFast(const fdir_msgs::GraphSwitchAck& in, GraphSwitchAck* out);

}  // namespace fdir::transport::internal
