#include "fast_convert.h"

#include <type_traits>

namespace fdir::transport::internal {
namespace {

// The generated arrays must be the very std::array types of messages.h, so a
// change of kMaxStates/kMaxInputs without the IDL fails here, not on the wire.
static_assert(std::is_same_v<std::remove_cvref_t<decltype(fdir_msgs::Measurement().x())>, StateArray>);
static_assert(std::is_same_v<std::remove_cvref_t<decltype(fdir_msgs::Command().u())>, InputArray>);
static_assert(std::is_same_v<std::remove_cvref_t<decltype(fdir_msgs::FdirStatus().fault_type())>,
                             decltype(FdirStatus::fault_type)>);
static_assert(std::is_same_v<std::remove_cvref_t<decltype(fdir_msgs::FdirStatus().P())>,
                             decltype(FdirStatus::P)>);
static_assert(std::is_same_v<std::remove_cvref_t<decltype(fdir_msgs::FdirStatus().K())>,
                             decltype(FdirStatus::K)>);
static_assert(std::is_same_v<std::remove_cvref_t<decltype(fdir_msgs::FaultAck().reason())>,
                             decltype(FaultAck::reason)>);
static_assert(std::is_same_v<std::remove_cvref_t<decltype(fdir_msgs::ParticipantStatus().reason())>,
                             decltype(ParticipantStatus::reason)>);
static_assert(std::is_same_v<std::remove_cvref_t<decltype(fdir_msgs::GraphState().edge_from())>,
                             decltype(GraphState::edge_from)>);
static_assert(std::is_same_v<std::remove_cvref_t<decltype(fdir_msgs::NeighbourSet().in_neighbours())>,
                             decltype(NeighbourSet::in_neighbours)>);
static_assert(std::is_same_v<std::remove_cvref_t<decltype(fdir_msgs::GraphSwitchCommand().graph())>, GraphName>);

// Each message's fields, listed once for both directions: visit(plain field,
// generated field). The generated accessors return a reference on a mutable
// object and a value or const reference on a const one, so one list serves
// ToFast (assigning into the generated type) and FromFast (out of it).
template <class P, class M>
concept SameMessage = std::is_same_v<std::remove_const_t<P>, M>;

template <class P, class F, class V>
  requires SameMessage<P, Measurement>
void Fields(P& plain, F& fast, V&& visit) {
  visit(plain.vehicle, fast.vehicle());
  visit(plain.step, fast.step());
  visit(plain.t, fast.t());
  visit(plain.n, fast.n());
  visit(plain.x, fast.x());
  visit(plain.lost_mask, fast.lost_mask());
  visit(plain.faults_applied, fast.faults_applied());
  visit(plain.graph_seq, fast.graph_seq());
  visit(plain.held_step, fast.held_step());
  visit(plain.m, fast.m());
  visit(plain.u_held, fast.u_held());
  visit(plain.run_id, fast.run_id());
}

template <class P, class F, class V>
  requires SameMessage<P, VehicleState>
void Fields(P& plain, F& fast, V&& visit) {
  visit(plain.vehicle, fast.vehicle());
  visit(plain.step, fast.step());
  visit(plain.t, fast.t());
  visit(plain.n, fast.n());
  visit(plain.x, fast.x());
  visit(plain.m, fast.m());
  visit(plain.u0, fast.u0());
  visit(plain.fdir_reports, fast.fdir_reports());
  visit(plain.run_id, fast.run_id());
}

template <class P, class F, class V>
  requires SameMessage<P, Command>
void Fields(P& plain, F& fast, V&& visit) {
  visit(plain.vehicle, fast.vehicle());
  visit(plain.step, fast.step());
  visit(plain.m, fast.m());
  visit(plain.u, fast.u());
  visit(plain.run_id, fast.run_id());
}

template <class P, class F, class V>
  requires SameMessage<P, PlantTruth>
void Fields(P& plain, F& fast, V&& visit) {
  visit(plain.vehicle, fast.vehicle());
  visit(plain.step, fast.step());
  visit(plain.t, fast.t());
  visit(plain.n, fast.n());
  visit(plain.x, fast.x());
  visit(plain.m, fast.m());
  visit(plain.u_commanded, fast.u_commanded());
  visit(plain.u_applied, fast.u_applied());
  visit(plain.command_step, fast.command_step());
  visit(plain.run_id, fast.run_id());
}

template <class P, class F, class V>
  requires SameMessage<P, Telemetry>
void Fields(P& plain, F& fast, V&& visit) {
  visit(plain.vehicle, fast.vehicle());
  visit(plain.step, fast.step());
  visit(plain.t, fast.t());
  visit(plain.n, fast.n());
  visit(plain.e, fast.e());
  visit(plain.m, fast.m());
  visit(plain.u, fast.u());
  visit(plain.u_feedback, fast.u_feedback());
  visit(plain.probe_energy, fast.probe_energy());
  visit(plain.probe_time, fast.probe_time());
  visit(plain.probe_peak, fast.probe_peak());
  visit(plain.probes, fast.probes());
  visit(plain.run_id, fast.run_id());
}

template <class P, class F, class V>
  requires SameMessage<P, ParticipantStatus>
void Fields(P& plain, F& fast, V&& visit) {
  visit(plain.vehicle, fast.vehicle());
  visit(plain.state, fast.state());
  visit(plain.certificate, fast.certificate());
  visit(plain.reason, fast.reason());
  visit(plain.graph_seq, fast.graph_seq());
  visit(plain.run_id, fast.run_id());
}

template <class P, class F, class V>
  requires SameMessage<P, RunStatus>
void Fields(P& plain, F& fast, V&& visit) {
  visit(plain.state, fast.state());
  visit(plain.step, fast.step());
  visit(plain.steps_total, fast.steps_total());
  visit(plain.t, fast.t());
  visit(plain.lost_mask, fast.lost_mask());
  visit(plain.deadline_misses, fast.deadline_misses());
  visit(plain.wall_seconds, fast.wall_seconds());
  visit(plain.stalled_mask, fast.stalled_mask());
  visit(plain.run_id, fast.run_id());
}

template <class P, class F, class V>
  requires SameMessage<P, FdirStatus>
void Fields(P& plain, F& fast, V&& visit) {
  visit(plain.vehicle, fast.vehicle());
  visit(plain.step, fast.step());
  visit(plain.t, fast.t());
  visit(plain.event, fast.event());
  visit(plain.fdi_mode, fast.fdi_mode());
  visit(plain.m, fast.m());
  visit(plain.fault_type, fast.fault_type());
  visit(plain.effectiveness, fast.effectiveness());
  visit(plain.bound, fast.bound());
  visit(plain.stuck_value, fast.stuck_value());
  visit(plain.confidence, fast.confidence());
  visit(plain.t_fault, fast.t_fault());
  visit(plain.t_detected, fast.t_detected());
  visit(plain.t_reconfigured, fast.t_reconfigured());
  visit(plain.solve_ms, fast.solve_ms());
  visit(plain.n, fast.n());
  visit(plain.P, fast.P());
  visit(plain.K, fast.K());
  visit(plain.certificate, fast.certificate());
  visit(plain.design_mode, fast.design_mode());
  visit(plain.certified, fast.certified());
  visit(plain.team_margin, fast.team_margin());
  visit(plain.team_state, fast.team_state());
  visit(plain.team_evaluations, fast.team_evaluations());
  visit(plain.team_reason, fast.team_reason());
  visit(plain.stuck_choice, fast.stuck_choice());
  visit(plain.steady_rate_compensated, fast.steady_rate_compensated());
  visit(plain.steady_rate_uncompensated, fast.steady_rate_uncompensated());
  visit(plain.probe_energy, fast.probe_energy());
  visit(plain.probe_time, fast.probe_time());
  visit(plain.probe_peak, fast.probe_peak());
  visit(plain.probes, fast.probes());
  visit(plain.run_id, fast.run_id());
}

template <class P, class F, class V>
  requires SameMessage<P, FaultCommand>
void Fields(P& plain, F& fast, V&& visit) {
  visit(plain.request_id, fast.request_id());
  visit(plain.vehicle, fast.vehicle());
  visit(plain.actuator, fast.actuator());
  visit(plain.type, fast.type());
  visit(plain.effectiveness, fast.effectiveness());
  visit(plain.has_value, fast.has_value());
  visit(plain.value, fast.value());
  visit(plain.apply_now, fast.apply_now());
  visit(plain.t_apply, fast.t_apply());
  visit(plain.run_id, fast.run_id());
}

template <class P, class F, class V>
  requires SameMessage<P, FaultAck>
void Fields(P& plain, F& fast, V&& visit) {
  visit(plain.request_id, fast.request_id());
  visit(plain.accepted, fast.accepted());
  visit(plain.t_apply, fast.t_apply());
  visit(plain.reason, fast.reason());
  visit(plain.run_id, fast.run_id());
}

template <class P, class F, class V>
  requires SameMessage<P, FaultApplied>
void Fields(P& plain, F& fast, V&& visit) {
  visit(plain.step, fast.step());
  visit(plain.t, fast.t());
  visit(plain.vehicle, fast.vehicle());
  visit(plain.actuator, fast.actuator());
  visit(plain.type, fast.type());
  visit(plain.effectiveness, fast.effectiveness());
  visit(plain.stuck_value, fast.stuck_value());
  visit(plain.request_id, fast.request_id());
  visit(plain.scenario_index, fast.scenario_index());
  visit(plain.run_id, fast.run_id());
}

template <class P, class F, class V>
  requires SameMessage<P, GraphState>
void Fields(P& plain, F& fast, V&& visit) {
  visit(plain.seq, fast.seq());
  visit(plain.graph_index, fast.graph_index());
  visit(plain.name, fast.name());
  visit(plain.step_from, fast.step_from());
  visit(plain.t_switch, fast.t_switch());
  visit(plain.directed, fast.directed());
  visit(plain.edge_count, fast.edge_count());
  visit(plain.edge_from, fast.edge_from());
  visit(plain.edge_to, fast.edge_to());
  visit(plain.run_id, fast.run_id());
}

template <class P, class F, class V>
  requires SameMessage<P, NeighbourSet>
void Fields(P& plain, F& fast, V&& visit) {
  visit(plain.vehicle, fast.vehicle());
  visit(plain.seq, fast.seq());
  visit(plain.step_from, fast.step_from());
  visit(plain.t_switch, fast.t_switch());
  visit(plain.pinned, fast.pinned());
  visit(plain.count, fast.count());
  visit(plain.in_neighbours, fast.in_neighbours());
  visit(plain.run_id, fast.run_id());
}

template <class P, class F, class V>
  requires SameMessage<P, GraphSwitchCommand>
void Fields(P& plain, F& fast, V&& visit) {
  visit(plain.request_id, fast.request_id());
  visit(plain.graph, fast.graph());
  visit(plain.apply_now, fast.apply_now());
  visit(plain.t_apply, fast.t_apply());
  visit(plain.run_id, fast.run_id());
}

template <class P, class F, class V>
  requires SameMessage<P, GraphSwitchAck>
void Fields(P& plain, F& fast, V&& visit) {
  visit(plain.request_id, fast.request_id());
  visit(plain.accepted, fast.accepted());
  visit(plain.t_apply, fast.t_apply());
  visit(plain.seq, fast.seq());
  visit(plain.reason, fast.reason());
  visit(plain.run_id, fast.run_id());
}

template <class P, class F, class V>
  requires SameMessage<P, TeamCertChunk>
void Fields(P& plain, F& fast, V&& visit) {
  visit(plain.vehicle, fast.vehicle());
  visit(plain.to, fast.to());
  visit(plain.session, fast.session());
  visit(plain.kind, fast.kind());
  visit(plain.phase, fast.phase());
  visit(plain.step, fast.step());
  visit(plain.commit_step, fast.commit_step());
  visit(plain.proposer, fast.proposer());
  visit(plain.seq, fast.seq());
  visit(plain.length, fast.length());
  visit(plain.offset, fast.offset());
  visit(plain.count, fast.count());
  visit(plain.data, fast.data());
  visit(plain.run_id, fast.run_id());
}

// `auto& fast`: a generated accessor that returned a copy would not compile here, not write into a temporary.
constexpr auto kIntoFast = [](const auto& plain, auto& fast) { fast = plain; };
constexpr auto kFromFast = [](auto& plain, const auto& fast) { plain = fast; };

}  // namespace

template <typename Plain>
void ToFast(const Plain& in, FastType<Plain>* out) {
  Fields(in, *out, kIntoFast);
}
template <typename Plain>
void FromFast(const FastType<Plain>& in, Plain* out) {
  Fields(*out, in, kFromFast);
}

#define FDIR_FAST_CONVERSIONS(Message)                                     \
  template void ToFast<Message>(const Message&, FastType<Message>*); \
  template void FromFast<Message>(const FastType<Message>&, Message*);
FDIR_FAST_CONVERSIONS(Measurement)
FDIR_FAST_CONVERSIONS(VehicleState)
FDIR_FAST_CONVERSIONS(Command)
FDIR_FAST_CONVERSIONS(PlantTruth)
FDIR_FAST_CONVERSIONS(Telemetry)
FDIR_FAST_CONVERSIONS(ParticipantStatus)
FDIR_FAST_CONVERSIONS(RunStatus)
FDIR_FAST_CONVERSIONS(FdirStatus)
FDIR_FAST_CONVERSIONS(FaultCommand)
FDIR_FAST_CONVERSIONS(FaultAck)
FDIR_FAST_CONVERSIONS(FaultApplied)
FDIR_FAST_CONVERSIONS(GraphState)
FDIR_FAST_CONVERSIONS(NeighbourSet)
FDIR_FAST_CONVERSIONS(GraphSwitchCommand)
FDIR_FAST_CONVERSIONS(GraphSwitchAck)
FDIR_FAST_CONVERSIONS(TeamCertChunk)
#undef FDIR_FAST_CONVERSIONS

}  // namespace fdir::transport::internal
