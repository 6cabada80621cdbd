// Plain struct <-> Cyclone DDS generated C type (fdir_idl_cyclone):
// CycloneTypeOf<Plain> names the C struct and its topic descriptor,
// ToCyclone/FromCyclone convert (a byte copy: the layouts are one). Internal to the Cyclone backend.
#pragma once

#include <cstring>
#include <type_traits>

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
FDIR_CYCLONE_TYPE(TeamCertChunk)
#undef FDIR_CYCLONE_TYPE

// messages.h and idl/fdir_msgs.idl list the same fields, in the same order, with the same widths
// (fixed arrays, no strings or sequences), so idlc's C struct and the plain struct have one and the
// same layout and copying the bytes is the conversion. A field added on one side only changes the
// size and fails the static_assert; the transport round-trip tests compare every field bit for bit.
template <typename Plain>
constexpr bool kSameLayout = sizeof(typename CycloneTypeOf<Plain>::Type) == sizeof(Plain) &&
                             alignof(typename CycloneTypeOf<Plain>::Type) == alignof(Plain) &&
                             std::is_trivially_copyable_v<typename CycloneTypeOf<Plain>::Type> &&
                             std::is_trivially_copyable_v<Plain>;

template <typename Plain>
void ToCyclone(const Plain& in, typename CycloneTypeOf<Plain>::Type* out) {
  static_assert(kSameLayout<Plain>, "a type in messages.h and idl/fdir_msgs.idl differ");
  std::memcpy(static_cast<void*>(out), &in, sizeof in);
}

template <typename Plain>
void FromCyclone(const typename CycloneTypeOf<Plain>::Type& in, Plain* out) {
  static_assert(kSameLayout<Plain>, "a type in messages.h and idl/fdir_msgs.idl differ");
  std::memcpy(static_cast<void*>(out), &in, sizeof *out);
}

}  // namespace fdir::transport::internal
