// Test samples with a distinct, non-default value in every field of every
// message type, and field-by-field gtest comparisons (so a failure names the
// field that did not survive the trip).
#pragma once

#include "fdir/transport/messages.h"
#include "fdir/transport/participant.h"

namespace fdir::transport::testing {

// The run every test participant belongs to (MakeParticipant, transport_echo): the writers stamp
// it, so a sample comes back with this run_id, which Make<T> also sets.
inline constexpr RunId kSampleRun = 0x8a5c'19e0'77d3'4b21ULL;

// `seed` varies every field; equal seeds give equal samples.
Measurement MakeMeasurement(int seed);
VehicleState MakeVehicleState(int seed);
Command MakeCommand(int seed);
PlantTruth MakePlantTruth(int seed);
Telemetry MakeTelemetry(int seed);
ParticipantStatus MakeParticipantStatus(int seed);
RunStatus MakeRunStatus(int seed);
FdirStatus MakeFdirStatus(int seed);  // t_reconfigured is NaN for even seeds
FaultCommand MakeFaultCommand(int seed);
// reason: odd seeds fill all 159 characters before the NUL, even seeds a short
// text; both carry non-ASCII (UTF-8) bytes, i.e. chars with the sign bit set.
FaultAck MakeFaultAck(int seed);
FaultApplied MakeFaultApplied(int seed);
GraphState MakeGraphState(int seed);
NeighbourSet MakeNeighbourSet(int seed);
GraphSwitchCommand MakeGraphSwitchCommand(int seed);
GraphSwitchAck MakeGraphSwitchAck(int seed);
TeamCertChunk MakeTeamCertChunk(int seed);

// Make<T>(seed) for templated tests.
template <typename T> T Make(int seed);

void ExpectSame(const Measurement& expected, const Measurement& actual);
void ExpectSame(const VehicleState& expected, const VehicleState& actual);
void ExpectSame(const Command& expected, const Command& actual);
void ExpectSame(const PlantTruth& expected, const PlantTruth& actual);
void ExpectSame(const Telemetry& expected, const Telemetry& actual);
void ExpectSame(const ParticipantStatus& expected, const ParticipantStatus& actual);
void ExpectSame(const RunStatus& expected, const RunStatus& actual);
void ExpectSame(const FdirStatus& expected, const FdirStatus& actual);  // doubles bit for bit
void ExpectSame(const FaultCommand& expected, const FaultCommand& actual);  // doubles bit for bit
void ExpectSame(const FaultAck& expected, const FaultAck& actual);  // all 160 reason bytes
void ExpectSame(const FaultApplied& expected, const FaultApplied& actual);
void ExpectSame(const GraphState& expected, const GraphState& actual);
void ExpectSame(const NeighbourSet& expected, const NeighbourSet& actual);
void ExpectSame(const GraphSwitchCommand& expected, const GraphSwitchCommand& actual);
void ExpectSame(const GraphSwitchAck& expected, const GraphSwitchAck& actual);
void ExpectSame(const TeamCertChunk& expected, const TeamCertChunk& actual);

}  // namespace fdir::transport::testing
