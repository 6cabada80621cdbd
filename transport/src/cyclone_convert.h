// Plain struct <-> Cyclone DDS generated C type (fdir_idl_cyclone):
// CycloneTypeOf<Plain> names the C struct and its topic descriptor,
// ToCyclone/FromCyclone copy the fields. Internal to the Cyclone backend.
#pragma once

#include "fdir/transport/messages.h"
#include "fdir_idl_cyclone/fdir_msgs.h"

namespace fdir::transport::internal {

template <typename Plain> struct CycloneTypeOf;
#define FDIR_CYCLONE_TYPE(Name)                                                   \
  template <> struct CycloneTypeOf<Name> {                                        \
    using Type = fdir_msgs_##Name;                                                \
    static const dds_topic_descriptor_t* Descriptor() { return &fdir_msgs_##Name##_desc; } \
  };
FDIR_CYCLONE_TYPE(Measurement)
FDIR_CYCLONE_TYPE(VehicleState)
FDIR_CYCLONE_TYPE(Command)
FDIR_CYCLONE_TYPE(PlantTruth)
FDIR_CYCLONE_TYPE(Telemetry)
FDIR_CYCLONE_TYPE(ParticipantStatus)
FDIR_CYCLONE_TYPE(RunStatus)
FDIR_CYCLONE_TYPE(FdirStatus)
FDIR_CYCLONE_TYPE(FaultCommand)
FDIR_CYCLONE_TYPE(FaultAck)
FDIR_CYCLONE_TYPE(FaultApplied)
FDIR_CYCLONE_TYPE(GraphState)
FDIR_CYCLONE_TYPE(NeighbourSet)
FDIR_CYCLONE_TYPE(GraphSwitchCommand)
FDIR_CYCLONE_TYPE(GraphSwitchAck)
#undef FDIR_CYCLONE_TYPE

void ToCyclone(const Measurement& in, fdir_msgs_Measurement* out);
void ToCyclone(const VehicleState& in, fdir_msgs_VehicleState* out);
void ToCyclone(const Command& in, fdir_msgs_Command* out);
void ToCyclone(const PlantTruth& in, fdir_msgs_PlantTruth* out);
void ToCyclone(const Telemetry& in, fdir_msgs_Telemetry* out);
void ToCyclone(const ParticipantStatus& in, fdir_msgs_ParticipantStatus* out);
void ToCyclone(const RunStatus& in, fdir_msgs_RunStatus* out);
void ToCyclone(const FdirStatus& in, fdir_msgs_FdirStatus* out);
void ToCyclone(const FaultCommand& in, fdir_msgs_FaultCommand* out);
void ToCyclone(const FaultAck& in, fdir_msgs_FaultAck* out);
void ToCyclone(const FaultApplied& in, fdir_msgs_FaultApplied* out);
void ToCyclone(const GraphState& in, fdir_msgs_GraphState* out);
void ToCyclone(const NeighbourSet& in, fdir_msgs_NeighbourSet* out);
void ToCyclone(const GraphSwitchCommand& in, fdir_msgs_GraphSwitchCommand* out);
void ToCyclone(const GraphSwitchAck& in, fdir_msgs_GraphSwitchAck* out);

void FromCyclone(const fdir_msgs_Measurement& in, Measurement* out);
void FromCyclone(const fdir_msgs_VehicleState& in, VehicleState* out);
void FromCyclone(const fdir_msgs_Command& in, Command* out);
void FromCyclone(const fdir_msgs_PlantTruth& in, PlantTruth* out);
void FromCyclone(const fdir_msgs_Telemetry& in, Telemetry* out);
void FromCyclone(const fdir_msgs_ParticipantStatus& in, ParticipantStatus* out);
void FromCyclone(const fdir_msgs_RunStatus& in, RunStatus* out);
void FromCyclone(const fdir_msgs_FdirStatus& in, FdirStatus* out);
void FromCyclone(const fdir_msgs_FaultCommand& in, FaultCommand* out);
void FromCyclone(const fdir_msgs_FaultAck& in, FaultAck* out);
void FromCyclone(const fdir_msgs_FaultApplied& in, FaultApplied* out);
void FromCyclone(const fdir_msgs_GraphState& in, GraphState* out);
void FromCyclone(const fdir_msgs_NeighbourSet& in, NeighbourSet* out);
void FromCyclone(const fdir_msgs_GraphSwitchCommand& in, GraphSwitchCommand* out);
void FromCyclone(const fdir_msgs_GraphSwitchAck& in, GraphSwitchAck* out);

}  // namespace fdir::transport::internal
