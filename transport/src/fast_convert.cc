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
static_assert(std::is_same_v<std::remove_cvref_t<decltype(fdir_msgs::GraphState().edge_from())>,
                             decltype(GraphState::edge_from)>);
static_assert(std::is_same_v<std::remove_cvref_t<decltype(fdir_msgs::NeighbourSet().in_neighbours())>,
                             decltype(NeighbourSet::in_neighbours)>);
static_assert(std::is_same_v<std::remove_cvref_t<decltype(fdir_msgs::GraphSwitchCommand().graph())>, GraphName>);

}  // namespace

void ToFast(const Measurement& in, fdir_msgs::Measurement* out) {
  out->vehicle(in.vehicle);
  out->step(in.step);
  out->t(in.t);
  out->n(in.n);
  out->x(in.x);
  out->lost_mask(in.lost_mask);
  out->faults_applied(in.faults_applied);
  out->graph_seq(in.graph_seq);
}

void ToFast(const VehicleState& in, fdir_msgs::VehicleState* out) {
  out->vehicle(in.vehicle);
  out->step(in.step);
  out->t(in.t);
  out->n(in.n);
  out->x(in.x);
  out->m(in.m);
  out->u0(in.u0);
  out->fdir_reports(in.fdir_reports);
}

void ToFast(const Command& in, fdir_msgs::Command* out) {
  out->vehicle(in.vehicle);
  out->step(in.step);
  out->m(in.m);
  out->u(in.u);
}

void ToFast(const PlantTruth& in, fdir_msgs::PlantTruth* out) {
  out->vehicle(in.vehicle);
  out->step(in.step);
  out->t(in.t);
  out->n(in.n);
  out->x(in.x);
  out->m(in.m);
  out->u_commanded(in.u_commanded);
  out->u_applied(in.u_applied);
}

void ToFast(const Telemetry& in, fdir_msgs::Telemetry* out) {
  out->vehicle(in.vehicle);
  out->step(in.step);
  out->t(in.t);
  out->n(in.n);
  out->e(in.e);
  out->m(in.m);
  out->u(in.u);
  out->u_feedback(in.u_feedback);
}

void ToFast(const ParticipantStatus& in, fdir_msgs::ParticipantStatus* out) {
  out->vehicle(in.vehicle);
  out->state(in.state);
  out->certificate(in.certificate);
}

void ToFast(const RunStatus& in, fdir_msgs::RunStatus* out) {
  out->state(in.state);
  out->step(in.step);
  out->steps_total(in.steps_total);
  out->t(in.t);
  out->lost_mask(in.lost_mask);
  out->deadline_misses(in.deadline_misses);
  out->wall_seconds(in.wall_seconds);
}

void ToFast(const FdirStatus& in, fdir_msgs::FdirStatus* out) {
  out->vehicle(in.vehicle);
  out->step(in.step);
  out->t(in.t);
  out->event(in.event);
  out->fdi_mode(in.fdi_mode);
  out->m(in.m);
  out->fault_type(in.fault_type);
  out->effectiveness(in.effectiveness);
  out->bound(in.bound);
  out->stuck_value(in.stuck_value);
  out->confidence(in.confidence);
  out->t_fault(in.t_fault);
  out->t_detected(in.t_detected);
  out->t_reconfigured(in.t_reconfigured);
  out->solve_ms(in.solve_ms);
  out->n(in.n);
  out->P(in.P);
  out->K(in.K);
  out->certificate(in.certificate);
  out->design_mode(in.design_mode);
  out->certified(in.certified);
}

void ToFast(const FaultCommand& in, fdir_msgs::FaultCommand* out) {
  out->request_id(in.request_id);
  out->vehicle(in.vehicle);
  out->actuator(in.actuator);
  out->type(in.type);
  out->effectiveness(in.effectiveness);
  out->has_value(in.has_value);
  out->value(in.value);
  out->apply_now(in.apply_now);
  out->t_apply(in.t_apply);
}

void ToFast(const FaultAck& in, fdir_msgs::FaultAck* out) {
  out->request_id(in.request_id);
  out->accepted(in.accepted);
  out->t_apply(in.t_apply);
  out->reason(in.reason);
}

void ToFast(const FaultApplied& in, fdir_msgs::FaultApplied* out) {
  out->step(in.step);
  out->t(in.t);
  out->vehicle(in.vehicle);
  out->actuator(in.actuator);
  out->type(in.type);
  out->effectiveness(in.effectiveness);
  out->stuck_value(in.stuck_value);
  out->request_id(in.request_id);
  out->scenario_index(in.scenario_index);
}

void ToFast(const GraphState& in, fdir_msgs::GraphState* out) {
  out->seq(in.seq);
  out->graph_index(in.graph_index);
  out->name(in.name);
  out->step_from(in.step_from);
  out->t_switch(in.t_switch);
  out->directed(in.directed);
  out->edge_count(in.edge_count);
  out->edge_from(in.edge_from);
  out->edge_to(in.edge_to);
}

void ToFast(const NeighbourSet& in, fdir_msgs::NeighbourSet* out) {
  out->vehicle(in.vehicle);
  out->seq(in.seq);
  out->step_from(in.step_from);
  out->t_switch(in.t_switch);
  out->pinned(in.pinned);
  out->count(in.count);
  out->in_neighbours(in.in_neighbours);
}

void ToFast(const GraphSwitchCommand& in, fdir_msgs::GraphSwitchCommand* out) {
  out->request_id(in.request_id);
  out->graph(in.graph);
  out->apply_now(in.apply_now);
  out->t_apply(in.t_apply);
}

void ToFast(const GraphSwitchAck& in, fdir_msgs::GraphSwitchAck* out) {
  out->request_id(in.request_id);
  out->accepted(in.accepted);
  out->t_apply(in.t_apply);
  out->seq(in.seq);
  out->reason(in.reason);
}

void FromFast(const fdir_msgs::Measurement& in, Measurement* out) {
  out->vehicle = in.vehicle();
  out->step = in.step();
  out->t = in.t();
  out->n = in.n();
  out->x = in.x();
  out->lost_mask = in.lost_mask();
  out->faults_applied = in.faults_applied();
  out->graph_seq = in.graph_seq();
}

void FromFast(const fdir_msgs::VehicleState& in, VehicleState* out) {
  out->vehicle = in.vehicle();
  out->step = in.step();
  out->t = in.t();
  out->n = in.n();
  out->x = in.x();
  out->m = in.m();
  out->u0 = in.u0();
  out->fdir_reports = in.fdir_reports();
}

void FromFast(const fdir_msgs::Command& in, Command* out) {
  out->vehicle = in.vehicle();
  out->step = in.step();
  out->m = in.m();
  out->u = in.u();
}

void FromFast(const fdir_msgs::PlantTruth& in, PlantTruth* out) {
  out->vehicle = in.vehicle();
  out->step = in.step();
  out->t = in.t();
  out->n = in.n();
  out->x = in.x();
  out->m = in.m();
  out->u_commanded = in.u_commanded();
  out->u_applied = in.u_applied();
}

void FromFast(const fdir_msgs::Telemetry& in, Telemetry* out) {
  out->vehicle = in.vehicle();
  out->step = in.step();
  out->t = in.t();
  out->n = in.n();
  out->e = in.e();
  out->m = in.m();
  out->u = in.u();
  out->u_feedback = in.u_feedback();
}

void FromFast(const fdir_msgs::ParticipantStatus& in, ParticipantStatus* out) {
  out->vehicle = in.vehicle();
  out->state = in.state();
  out->certificate = in.certificate();
}

void FromFast(const fdir_msgs::RunStatus& in, RunStatus* out) {
  out->state = in.state();
  out->step = in.step();
  out->steps_total = in.steps_total();
  out->t = in.t();
  out->lost_mask = in.lost_mask();
  out->deadline_misses = in.deadline_misses();
  out->wall_seconds = in.wall_seconds();
}

void FromFast(const fdir_msgs::FdirStatus& in, FdirStatus* out) {
  out->vehicle = in.vehicle();
  out->step = in.step();
  out->t = in.t();
  out->event = in.event();
  out->fdi_mode = in.fdi_mode();
  out->m = in.m();
  out->fault_type = in.fault_type();
  out->effectiveness = in.effectiveness();
  out->bound = in.bound();
  out->stuck_value = in.stuck_value();
  out->confidence = in.confidence();
  out->t_fault = in.t_fault();
  out->t_detected = in.t_detected();
  out->t_reconfigured = in.t_reconfigured();
  out->solve_ms = in.solve_ms();
  out->n = in.n();
  out->P = in.P();
  out->K = in.K();
  out->certificate = in.certificate();
  out->design_mode = in.design_mode();
  out->certified = in.certified();
}

void FromFast(const fdir_msgs::FaultCommand& in, FaultCommand* out) {
  out->request_id = in.request_id();
  out->vehicle = in.vehicle();
  out->actuator = in.actuator();
  out->type = in.type();
  out->effectiveness = in.effectiveness();
  out->has_value = in.has_value();
  out->value = in.value();
  out->apply_now = in.apply_now();
  out->t_apply = in.t_apply();
}

void FromFast(const fdir_msgs::FaultAck& in, FaultAck* out) {
  out->request_id = in.request_id();
  out->accepted = in.accepted();
  out->t_apply = in.t_apply();
  out->reason = in.reason();
}


void FromFast(const fdir_msgs::FaultApplied& in, FaultApplied* out) {
  out->step = in.step();
  out->t = in.t();
  out->vehicle = in.vehicle();
  out->actuator = in.actuator();
  out->type = in.type();
  out->effectiveness = in.effectiveness();
  out->stuck_value = in.stuck_value();
  out->request_id = in.request_id();
  out->scenario_index = in.scenario_index();
}

void FromFast(const fdir_msgs::GraphState& in, GraphState* out) {
  out->seq = in.seq();
  out->graph_index = in.graph_index();
  out->name = in.name();
  out->step_from = in.step_from();
  out->t_switch = in.t_switch();
  out->directed = in.directed();
  out->edge_count = in.edge_count();
  out->edge_from = in.edge_from();
  out->edge_to = in.edge_to();
}

void FromFast(const fdir_msgs::NeighbourSet& in, NeighbourSet* out) {
  out->vehicle = in.vehicle();
  out->seq = in.seq();
  out->step_from = in.step_from();
  out->t_switch = in.t_switch();
  out->pinned = in.pinned();
  out->count = in.count();
  out->in_neighbours = in.in_neighbours();
}

void FromFast(const fdir_msgs::GraphSwitchCommand& in, GraphSwitchCommand* out) {
  out->request_id = in.request_id();
  out->graph = in.graph();
  out->apply_now = in.apply_now();
  out->t_apply = in.t_apply();
}

void FromFast(const fdir_msgs::GraphSwitchAck& in, GraphSwitchAck* out) {
  out->request_id = in.request_id();
  out->accepted = in.accepted();
  out->t_apply = in.t_apply();
  out->seq = in.seq();
  out->reason = in.reason();
}

}  // namespace fdir::transport::internal
