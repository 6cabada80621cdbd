#include "message_samples.h"

#include <array>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <string_view>

#include <gtest/gtest.h>

namespace fdir::transport::testing {
namespace {

// Integers beyond 32 bits and with the sign bit set catch width and
// signedness mistakes; doubles with long mantissas catch float truncation.
int32_t Int32(int seed, int field) { return -1'000'003 * (field + 1) - 17 * seed; }
int64_t Int64(int seed, int field) {
  return -(int64_t{0x1'2345'6789} * (field + 1)) - 1009LL * seed;
}
uint64_t Mask(int seed) { return 0x8000'0000'0000'0001ULL ^ (uint64_t{0xA5A5'A5A5} << (seed % 31)); }
double Real(int seed, int field) { return -0.1 * (field + 1) + 1.0 / (7.0 + seed) + 1e-300 * field; }

template <std::size_t N>
std::array<double, N> Array(int seed, int field) {
  std::array<double, N> a{};
  for (std::size_t i = 0; i < N; ++i) a[i] = Real(seed, field * 1000 + static_cast<int>(i)) * (i + 1);
  return a;
}

template <std::size_t N>
std::array<int32_t, N> IntArray(int seed, int field) {
  std::array<int32_t, N> a{};
  for (std::size_t i = 0; i < N; ++i) a[i] = Int32(seed, field * 1000 + static_cast<int>(i));
  return a;
}

// NaN != NaN, so compare doubles by their bits (also tells -0.0 from 0.0).
uint64_t Bits(double value) { return std::bit_cast<uint64_t>(value); }

// A NUL-terminated text in a fixed char array: odd seeds use every character
// but the terminating NUL, even seeds a short text (the rest stays NUL).
template <std::size_t N>
std::array<char, N> Text(int seed) {
  // "Γ̂ 5 ≠ ξ": UTF-8, so some chars are negative where char is signed.
  const std::string stem = "seed " + std::to_string(seed) + ": actuator \xCE\x93\xCC\x82 5 \xE2\x89\xA0 \xCE\xBE rejected; ";
  const std::size_t length = seed % 2 != 0 ? N - 1 : stem.size();
  std::array<char, N> a{};
  for (std::size_t i = 0; i < length; ++i) a[i] = stem[i % stem.size()];
  a[length] = '\0';
  return a;
}

}  // namespace

Measurement MakeMeasurement(int seed) {
  Measurement s;
  s.vehicle = Int32(seed, 0);
  s.step = Int64(seed, 1);
  s.t = Real(seed, 2);
  s.n = Int32(seed, 3);
  s.x = Array<kMaxStates>(seed, 4);
  s.lost_mask = Mask(seed);
  s.faults_applied = Int32(seed, 5);
  s.graph_seq = Int32(seed, 6);
  s.held_step = Int64(seed, 7);
  s.m = Int32(seed, 8);
  s.u_held = Array<kMaxInputs>(seed, 9);
  s.run_id = kSampleRun;
  return s;
}

VehicleState MakeVehicleState(int seed) {
  VehicleState s;
  s.vehicle = Int32(seed, 0);
  s.step = Int64(seed, 1);
  s.t = Real(seed, 2);
  s.n = Int32(seed, 3);
  s.x = Array<kMaxStates>(seed, 4);
  s.m = Int32(seed, 5);
  s.u0 = Array<kMaxInputs>(seed, 6);
  s.fdir_reports = Int32(seed, 7);
  s.run_id = kSampleRun;
  return s;
}

Command MakeCommand(int seed) {
  Command s;
  s.vehicle = Int32(seed, 0);
  s.step = Int64(seed, 1);
  s.m = Int32(seed, 2);
  s.u = Array<kMaxInputs>(seed, 3);
  s.run_id = kSampleRun;
  return s;
}

PlantTruth MakePlantTruth(int seed) {
  PlantTruth s;
  s.vehicle = Int32(seed, 0);
  s.step = Int64(seed, 1);
  s.t = Real(seed, 2);
  s.n = Int32(seed, 3);
  s.x = Array<kMaxStates>(seed, 4);
  s.m = Int32(seed, 5);
  s.u_commanded = Array<kMaxInputs>(seed, 6);
  s.u_applied = Array<kMaxInputs>(seed, 7);
  s.command_step = Int64(seed, 8);
  s.run_id = kSampleRun;
  return s;
}

Telemetry MakeTelemetry(int seed) {
  Telemetry s;
  s.vehicle = Int32(seed, 0);
  s.step = Int64(seed, 1);
  s.t = Real(seed, 2);
  s.n = Int32(seed, 3);
  s.e = Array<kMaxStates>(seed, 4);
  s.m = Int32(seed, 5);
  s.u = Array<kMaxInputs>(seed, 6);
  s.u_feedback = Array<kMaxInputs>(seed, 7);
  s.probe_energy = Real(seed, 8);
  s.probe_time = Real(seed, 9);
  s.probe_peak = Real(seed, 10);
  s.probes = Int32(seed, 11);
  s.run_id = kSampleRun;
  return s;
}

ParticipantStatus MakeParticipantStatus(int seed) {
  ParticipantStatus s;
  s.vehicle = Int32(seed, 0);
  s.state = Int32(seed, 1);
  s.certificate = Real(seed, 2);
  s.reason = Text<std::tuple_size_v<decltype(s.reason)>>(seed);
  s.graph_seq = Int32(seed, 3);
  s.run_id = kSampleRun;
  return s;
}

RunStatus MakeRunStatus(int seed) {
  RunStatus s;
  s.state = Int32(seed, 0);
  s.step = Int64(seed, 1);
  s.steps_total = Int64(seed, 2);
  s.t = Real(seed, 3);
  s.lost_mask = Mask(seed);
  s.deadline_misses = Int64(seed, 5);
  s.wall_seconds = Real(seed, 6);
  s.stalled_mask = Mask(seed + 7);
  s.run_id = kSampleRun;
  return s;
}

FdirStatus MakeFdirStatus(int seed) {
  FdirStatus s;
  s.vehicle = Int32(seed, 0);
  s.step = Int64(seed, 1);
  s.t = Real(seed, 2);
  s.event = Int32(seed, 3);
  s.fdi_mode = Int32(seed, 4);
  s.m = Int32(seed, 5);
  s.fault_type = IntArray<kMaxInputs>(seed, 6);
  s.effectiveness = Array<kMaxInputs>(seed, 7);
  s.bound = Array<kMaxInputs>(seed, 8);
  s.stuck_value = Array<kMaxInputs>(seed, 9);
  s.confidence = Array<kMaxInputs>(seed, 10);
  s.t_fault = Real(seed, 11);
  s.t_detected = Real(seed, 12);
  s.t_reconfigured = seed % 2 == 0 ? std::numeric_limits<double>::quiet_NaN() : Real(seed, 13);
  s.solve_ms = Real(seed, 14);
  s.n = Int32(seed, 15);
  s.P = Array<kMaxStates * kMaxStates>(seed, 16);
  s.K = Array<kMaxInputs * kMaxStates>(seed, 17);
  s.certificate = Real(seed, 18);
  s.design_mode = Int32(seed, 19);
  s.certified = Int32(seed, 20);
  s.team_margin = seed % 2 == 0 ? std::numeric_limits<double>::quiet_NaN() : Real(seed, 21);
  s.team_state = Int32(seed, 22);
  s.team_evaluations = Int32(seed, 23);
  s.team_reason = Text<std::tuple_size_v<decltype(s.team_reason)>>(seed + 2);
  s.stuck_choice = Int32(seed, 24);
  s.steady_rate_compensated = Real(seed, 25);
  s.steady_rate_uncompensated = seed % 2 == 0 ? std::numeric_limits<double>::quiet_NaN() : Real(seed, 26);
  s.probe_energy = Real(seed, 27);
  s.probe_time = Real(seed, 28);
  s.probe_peak = Real(seed, 29);
  s.probes = Int32(seed, 30);
  s.run_id = kSampleRun;
  return s;
}

FaultCommand MakeFaultCommand(int seed) {
  FaultCommand s;
  s.request_id = Int64(seed, 0);
  s.vehicle = Int32(seed, 1);
  s.actuator = Int32(seed, 2);
  s.type = Int32(seed, 3);
  s.effectiveness = Real(seed, 4);
  s.has_value = Int32(seed, 5);
  s.value = Real(seed, 6);
  s.apply_now = Int32(seed, 7);
  s.t_apply = Real(seed, 8);
  s.run_id = kSampleRun;
  return s;
}

FaultAck MakeFaultAck(int seed) {
  FaultAck s;
  s.request_id = Int64(seed, 0);
  s.accepted = Int32(seed, 1);
  s.t_apply = Real(seed, 2);
  s.reason = Text<std::tuple_size_v<decltype(s.reason)>>(seed);
  s.run_id = kSampleRun;
  return s;
}

FaultApplied MakeFaultApplied(int seed) {
  FaultApplied s;
  s.step = Int64(seed, 0);
  s.t = Real(seed, 1);
  s.vehicle = Int32(seed, 2);
  s.actuator = Int32(seed, 3);
  s.type = Int32(seed, 4);
  s.effectiveness = Real(seed, 5);
  s.stuck_value = Real(seed, 6);
  s.request_id = Int64(seed, 7);
  s.scenario_index = Int32(seed, 8);
  s.run_id = kSampleRun;
  return s;
}

GraphState MakeGraphState(int seed) {
  GraphState s;
  s.seq = Int32(seed, 0);
  s.graph_index = Int32(seed, 1);
  s.name = Text<kGraphNameLength>(seed);
  s.step_from = Int64(seed, 3);
  s.t_switch = Real(seed, 4);
  s.directed = Int32(seed, 5);
  s.edge_count = Int32(seed, 6);
  s.edge_from = IntArray<kMaxGraphEdges>(seed, 7);
  s.edge_to = IntArray<kMaxGraphEdges>(seed, 8);
  s.run_id = kSampleRun;
  return s;
}

NeighbourSet MakeNeighbourSet(int seed) {
  NeighbourSet s;
  s.vehicle = Int32(seed, 0);
  s.seq = Int32(seed, 1);
  s.step_from = Int64(seed, 2);
  s.t_switch = Real(seed, 3);
  s.pinned = Int32(seed, 4);
  s.count = Int32(seed, 5);
  s.in_neighbours = IntArray<kMaxVehicles>(seed, 6);
  s.run_id = kSampleRun;
  return s;
}

GraphSwitchCommand MakeGraphSwitchCommand(int seed) {
  GraphSwitchCommand s;
  s.request_id = Int64(seed, 0);
  s.graph = Text<kGraphNameLength>(seed + 1);
  s.apply_now = Int32(seed, 2);
  s.t_apply = Real(seed, 3);
  s.run_id = kSampleRun;
  return s;
}

GraphSwitchAck MakeGraphSwitchAck(int seed) {
  GraphSwitchAck s;
  s.request_id = Int64(seed, 0);
  s.accepted = Int32(seed, 1);
  s.t_apply = Real(seed, 2);
  s.seq = Int32(seed, 3);
  s.reason = Text<std::tuple_size_v<decltype(s.reason)>>(seed);
  s.run_id = kSampleRun;
  return s;
}

TeamCertChunk MakeTeamCertChunk(int seed) {
  TeamCertChunk s;
  s.vehicle = Int32(seed, 0);
  s.to = Int32(seed, 1);
  s.session = Int64(seed, 2);
  s.kind = Int32(seed, 3);
  s.phase = Int32(seed, 4);
  s.step = Int32(seed, 5);
  s.commit_step = Int64(seed, 6);
  s.proposer = Int32(seed, 7);
  s.seq = Int64(seed, 8);
  s.length = Int32(seed, 9);
  s.offset = Int32(seed, 10);
  s.count = Int32(seed, 11);
  s.data = Array<kTeamCertChunkDoubles>(seed, 12);
  s.run_id = kSampleRun;
  return s;
}

template <> Measurement Make<Measurement>(int seed) { return MakeMeasurement(seed); }
template <> VehicleState Make<VehicleState>(int seed) { return MakeVehicleState(seed); }
template <> Command Make<Command>(int seed) { return MakeCommand(seed); }
template <> PlantTruth Make<PlantTruth>(int seed) { return MakePlantTruth(seed); }
template <> Telemetry Make<Telemetry>(int seed) { return MakeTelemetry(seed); }
template <> ParticipantStatus Make<ParticipantStatus>(int seed) { return MakeParticipantStatus(seed); }
template <> RunStatus Make<RunStatus>(int seed) { return MakeRunStatus(seed); }
template <> FdirStatus Make<FdirStatus>(int seed) { return MakeFdirStatus(seed); }
template <> FaultCommand Make<FaultCommand>(int seed) { return MakeFaultCommand(seed); }
template <> FaultAck Make<FaultAck>(int seed) { return MakeFaultAck(seed); }
template <> FaultApplied Make<FaultApplied>(int seed) { return MakeFaultApplied(seed); }
template <> GraphState Make<GraphState>(int seed) { return MakeGraphState(seed); }
template <> NeighbourSet Make<NeighbourSet>(int seed) { return MakeNeighbourSet(seed); }
template <> GraphSwitchCommand Make<GraphSwitchCommand>(int seed) { return MakeGraphSwitchCommand(seed); }
template <> GraphSwitchAck Make<GraphSwitchAck>(int seed) { return MakeGraphSwitchAck(seed); }
template <> TeamCertChunk Make<TeamCertChunk>(int seed) { return MakeTeamCertChunk(seed); }

void ExpectSame(const Measurement& expected, const Measurement& actual) {
  EXPECT_EQ(expected.vehicle, actual.vehicle);
  EXPECT_EQ(expected.step, actual.step);
  EXPECT_EQ(expected.t, actual.t);
  EXPECT_EQ(expected.n, actual.n);
  EXPECT_EQ(expected.x, actual.x);
  EXPECT_EQ(expected.lost_mask, actual.lost_mask);
  EXPECT_EQ(expected.faults_applied, actual.faults_applied);
  EXPECT_EQ(expected.graph_seq, actual.graph_seq);
  EXPECT_EQ(expected.held_step, actual.held_step);
  EXPECT_EQ(expected.m, actual.m);
  EXPECT_EQ(expected.u_held, actual.u_held);
  EXPECT_EQ(expected.run_id, actual.run_id);
}

void ExpectSame(const VehicleState& expected, const VehicleState& actual) {
  EXPECT_EQ(expected.vehicle, actual.vehicle);
  EXPECT_EQ(expected.step, actual.step);
  EXPECT_EQ(expected.t, actual.t);
  EXPECT_EQ(expected.n, actual.n);
  EXPECT_EQ(expected.x, actual.x);
  EXPECT_EQ(expected.m, actual.m);
  EXPECT_EQ(expected.u0, actual.u0);
  EXPECT_EQ(expected.fdir_reports, actual.fdir_reports);
  EXPECT_EQ(expected.run_id, actual.run_id);
}

void ExpectSame(const Command& expected, const Command& actual) {
  EXPECT_EQ(expected.vehicle, actual.vehicle);
  EXPECT_EQ(expected.step, actual.step);
  EXPECT_EQ(expected.m, actual.m);
  EXPECT_EQ(expected.u, actual.u);
  EXPECT_EQ(expected.run_id, actual.run_id);
}

void ExpectSame(const PlantTruth& expected, const PlantTruth& actual) {
  EXPECT_EQ(expected.vehicle, actual.vehicle);
  EXPECT_EQ(expected.step, actual.step);
  EXPECT_EQ(expected.t, actual.t);
  EXPECT_EQ(expected.n, actual.n);
  EXPECT_EQ(expected.x, actual.x);
  EXPECT_EQ(expected.m, actual.m);
  EXPECT_EQ(expected.u_commanded, actual.u_commanded);
  EXPECT_EQ(expected.u_applied, actual.u_applied);
  EXPECT_EQ(expected.command_step, actual.command_step);
  EXPECT_EQ(expected.run_id, actual.run_id);
}

void ExpectSame(const Telemetry& expected, const Telemetry& actual) {
  EXPECT_EQ(expected.vehicle, actual.vehicle);
  EXPECT_EQ(expected.step, actual.step);
  EXPECT_EQ(expected.t, actual.t);
  EXPECT_EQ(expected.n, actual.n);
  EXPECT_EQ(expected.e, actual.e);
  EXPECT_EQ(expected.m, actual.m);
  EXPECT_EQ(expected.u, actual.u);
  EXPECT_EQ(expected.u_feedback, actual.u_feedback);
  EXPECT_EQ(Bits(expected.probe_energy), Bits(actual.probe_energy));
  EXPECT_EQ(Bits(expected.probe_time), Bits(actual.probe_time));
  EXPECT_EQ(Bits(expected.probe_peak), Bits(actual.probe_peak));
  EXPECT_EQ(expected.probes, actual.probes);
  EXPECT_EQ(expected.run_id, actual.run_id);
}

void ExpectSame(const ParticipantStatus& expected, const ParticipantStatus& actual) {
  EXPECT_EQ(expected.vehicle, actual.vehicle);
  EXPECT_EQ(expected.state, actual.state);
  EXPECT_EQ(expected.certificate, actual.certificate);
  EXPECT_EQ(expected.reason, actual.reason);
  EXPECT_EQ(expected.graph_seq, actual.graph_seq);
  EXPECT_EQ(expected.run_id, actual.run_id);
}

void ExpectSame(const RunStatus& expected, const RunStatus& actual) {
  EXPECT_EQ(expected.state, actual.state);
  EXPECT_EQ(expected.step, actual.step);
  EXPECT_EQ(expected.steps_total, actual.steps_total);
  EXPECT_EQ(expected.t, actual.t);
  EXPECT_EQ(expected.lost_mask, actual.lost_mask);
  EXPECT_EQ(expected.deadline_misses, actual.deadline_misses);
  EXPECT_EQ(expected.wall_seconds, actual.wall_seconds);
  EXPECT_EQ(expected.stalled_mask, actual.stalled_mask);
  EXPECT_EQ(expected.run_id, actual.run_id);
}

void ExpectSame(const FdirStatus& expected, const FdirStatus& actual) {
  EXPECT_EQ(expected.vehicle, actual.vehicle);
  EXPECT_EQ(expected.step, actual.step);
  EXPECT_EQ(Bits(expected.t), Bits(actual.t));
  EXPECT_EQ(expected.event, actual.event);
  EXPECT_EQ(expected.fdi_mode, actual.fdi_mode);
  EXPECT_EQ(expected.m, actual.m);
  EXPECT_EQ(expected.fault_type, actual.fault_type);
  EXPECT_EQ(expected.effectiveness, actual.effectiveness);
  EXPECT_EQ(expected.bound, actual.bound);
  EXPECT_EQ(expected.stuck_value, actual.stuck_value);
  EXPECT_EQ(expected.confidence, actual.confidence);
  EXPECT_EQ(Bits(expected.t_fault), Bits(actual.t_fault));
  EXPECT_EQ(Bits(expected.t_detected), Bits(actual.t_detected));
  EXPECT_EQ(Bits(expected.t_reconfigured), Bits(actual.t_reconfigured));
  EXPECT_EQ(Bits(expected.solve_ms), Bits(actual.solve_ms));
  EXPECT_EQ(expected.n, actual.n);
  EXPECT_EQ(expected.P, actual.P);
  EXPECT_EQ(expected.K, actual.K);
  EXPECT_EQ(Bits(expected.certificate), Bits(actual.certificate));
  EXPECT_EQ(expected.design_mode, actual.design_mode);
  EXPECT_EQ(expected.certified, actual.certified);
  EXPECT_EQ(Bits(expected.team_margin), Bits(actual.team_margin));
  EXPECT_EQ(expected.team_state, actual.team_state);
  EXPECT_EQ(expected.team_evaluations, actual.team_evaluations);
  EXPECT_EQ(expected.team_reason, actual.team_reason);
  EXPECT_EQ(expected.stuck_choice, actual.stuck_choice);
  EXPECT_EQ(Bits(expected.steady_rate_compensated), Bits(actual.steady_rate_compensated));
  EXPECT_EQ(Bits(expected.steady_rate_uncompensated), Bits(actual.steady_rate_uncompensated));
  EXPECT_EQ(Bits(expected.probe_energy), Bits(actual.probe_energy));
  EXPECT_EQ(Bits(expected.probe_time), Bits(actual.probe_time));
  EXPECT_EQ(Bits(expected.probe_peak), Bits(actual.probe_peak));
  EXPECT_EQ(expected.probes, actual.probes);
  EXPECT_EQ(expected.run_id, actual.run_id);
}

void ExpectSame(const FaultCommand& expected, const FaultCommand& actual) {
  EXPECT_EQ(expected.request_id, actual.request_id);
  EXPECT_EQ(expected.vehicle, actual.vehicle);
  EXPECT_EQ(expected.actuator, actual.actuator);
  EXPECT_EQ(expected.type, actual.type);
  EXPECT_EQ(Bits(expected.effectiveness), Bits(actual.effectiveness));
  EXPECT_EQ(expected.has_value, actual.has_value);
  EXPECT_EQ(Bits(expected.value), Bits(actual.value));
  EXPECT_EQ(expected.apply_now, actual.apply_now);
  EXPECT_EQ(Bits(expected.t_apply), Bits(actual.t_apply));
  EXPECT_EQ(expected.run_id, actual.run_id);
}

void ExpectSame(const FaultAck& expected, const FaultAck& actual) {
  EXPECT_EQ(expected.request_id, actual.request_id);
  EXPECT_EQ(expected.accepted, actual.accepted);
  EXPECT_EQ(Bits(expected.t_apply), Bits(actual.t_apply));
  // The text first (a readable failure), then every byte including those after the NUL.
  const auto text = [](const FaultAck& ack) {
    return std::string_view(ack.reason.data(), std::char_traits<char>::length(ack.reason.data()));
  };
  EXPECT_EQ(text(expected), text(actual));
  EXPECT_EQ(expected.reason, actual.reason);
  EXPECT_EQ(expected.run_id, actual.run_id);
}

void ExpectSame(const FaultApplied& expected, const FaultApplied& actual) {
  EXPECT_EQ(expected.step, actual.step);
  EXPECT_EQ(Bits(expected.t), Bits(actual.t));
  EXPECT_EQ(expected.vehicle, actual.vehicle);
  EXPECT_EQ(expected.actuator, actual.actuator);
  EXPECT_EQ(expected.type, actual.type);
  EXPECT_EQ(Bits(expected.effectiveness), Bits(actual.effectiveness));
  EXPECT_EQ(Bits(expected.stuck_value), Bits(actual.stuck_value));
  EXPECT_EQ(expected.request_id, actual.request_id);
  EXPECT_EQ(expected.scenario_index, actual.scenario_index);
  EXPECT_EQ(expected.run_id, actual.run_id);
}

void ExpectSame(const GraphState& expected, const GraphState& actual) {
  EXPECT_EQ(expected.seq, actual.seq);
  EXPECT_EQ(expected.graph_index, actual.graph_index);
  EXPECT_EQ(expected.name, actual.name);
  EXPECT_EQ(expected.step_from, actual.step_from);
  EXPECT_EQ(Bits(expected.t_switch), Bits(actual.t_switch));
  EXPECT_EQ(expected.directed, actual.directed);
  EXPECT_EQ(expected.edge_count, actual.edge_count);
  EXPECT_EQ(expected.edge_from, actual.edge_from);
  EXPECT_EQ(expected.edge_to, actual.edge_to);
  EXPECT_EQ(expected.run_id, actual.run_id);
}

void ExpectSame(const NeighbourSet& expected, const NeighbourSet& actual) {
  EXPECT_EQ(expected.vehicle, actual.vehicle);
  EXPECT_EQ(expected.seq, actual.seq);
  EXPECT_EQ(expected.step_from, actual.step_from);
  EXPECT_EQ(Bits(expected.t_switch), Bits(actual.t_switch));
  EXPECT_EQ(expected.pinned, actual.pinned);
  EXPECT_EQ(expected.count, actual.count);
  EXPECT_EQ(expected.in_neighbours, actual.in_neighbours);
  EXPECT_EQ(expected.run_id, actual.run_id);
}

void ExpectSame(const GraphSwitchCommand& expected, const GraphSwitchCommand& actual) {
  EXPECT_EQ(expected.request_id, actual.request_id);
  EXPECT_EQ(expected.graph, actual.graph);
  EXPECT_EQ(expected.apply_now, actual.apply_now);
  EXPECT_EQ(Bits(expected.t_apply), Bits(actual.t_apply));
  EXPECT_EQ(expected.run_id, actual.run_id);
}

void ExpectSame(const GraphSwitchAck& expected, const GraphSwitchAck& actual) {
  EXPECT_EQ(expected.request_id, actual.request_id);
  EXPECT_EQ(expected.accepted, actual.accepted);
  EXPECT_EQ(Bits(expected.t_apply), Bits(actual.t_apply));
  EXPECT_EQ(expected.seq, actual.seq);
  EXPECT_EQ(expected.reason, actual.reason);
  EXPECT_EQ(expected.run_id, actual.run_id);
}

void ExpectSame(const TeamCertChunk& expected, const TeamCertChunk& actual) {
  EXPECT_EQ(expected.vehicle, actual.vehicle);
  EXPECT_EQ(expected.to, actual.to);
  EXPECT_EQ(expected.session, actual.session);
  EXPECT_EQ(expected.kind, actual.kind);
  EXPECT_EQ(expected.phase, actual.phase);
  EXPECT_EQ(expected.step, actual.step);
  EXPECT_EQ(expected.commit_step, actual.commit_step);
  EXPECT_EQ(expected.proposer, actual.proposer);
  EXPECT_EQ(expected.seq, actual.seq);
  EXPECT_EQ(expected.length, actual.length);
  EXPECT_EQ(expected.offset, actual.offset);
  EXPECT_EQ(expected.count, actual.count);
  for (size_t k = 0; k < expected.data.size(); ++k) EXPECT_EQ(Bits(expected.data[k]), Bits(actual.data[k])) << k;
  EXPECT_EQ(expected.run_id, actual.run_id);
}

}  // namespace fdir::transport::testing
