#include "cyclone_convert.h"

#include <algorithm>
#include <array>
#include <cstddef>

namespace fdir::transport::internal {
namespace {

// messages.h and the IDL must list the same fields: the generated C structs
// then have exactly the plain structs' layout. A field added on one side only
// almost always fails here (update idl/fdir_msgs.idl and both converters).
#define FDIR_SAME_LAYOUT(Name)                                              \
  static_assert(sizeof(fdir_msgs_##Name) == sizeof(Name) &&                 \
                    alignof(fdir_msgs_##Name) == alignof(Name),             \
                #Name " in messages.h and idl/fdir_msgs.idl differ");
FDIR_SAME_LAYOUT(Measurement)
FDIR_SAME_LAYOUT(VehicleState)
FDIR_SAME_LAYOUT(Command)
FDIR_SAME_LAYOUT(PlantTruth)
FDIR_SAME_LAYOUT(Telemetry)
FDIR_SAME_LAYOUT(ParticipantStatus)
FDIR_SAME_LAYOUT(RunStatus)
FDIR_SAME_LAYOUT(FdirStatus)
FDIR_SAME_LAYOUT(FaultCommand)
FDIR_SAME_LAYOUT(FaultAck)
FDIR_SAME_LAYOUT(FaultApplied)
FDIR_SAME_LAYOUT(GraphState)
FDIR_SAME_LAYOUT(NeighbourSet)
FDIR_SAME_LAYOUT(GraphSwitchCommand)
FDIR_SAME_LAYOUT(GraphSwitchAck)
#undef FDIR_SAME_LAYOUT

// Sizes are part of the signatures, so an IDL array that drifts from
// kMaxStates/kMaxInputs fails to compile instead of truncating on the wire.
template <typename T, std::size_t N>
void CopyArray(const std::array<T, N>& in, T (&out)[N]) {
  std::copy(in.begin(), in.end(), out);
}
template <typename T, std::size_t N>
void CopyArray(const T (&in)[N], std::array<T, N>* out) {
  std::copy(in, in + N, out->begin());
}

}  // namespace

void ToCyclone(const Measurement& in, fdir_msgs_Measurement* out) {
  out->vehicle = in.vehicle;
  out->step = in.step;
  out->t = in.t;
  out->n = in.n;
  CopyArray(in.x, out->x);
  out->lost_mask = in.lost_mask;
  out->faults_applied = in.faults_applied;
  out->graph_seq = in.graph_seq;
}

void ToCyclone(const VehicleState& in, fdir_msgs_VehicleState* out) {
  out->vehicle = in.vehicle;
  out->step = in.step;
  out->t = in.t;
  out->n = in.n;
  CopyArray(in.x, out->x);
  out->m = in.m;
  CopyArray(in.u0, out->u0);
  out->fdir_reports = in.fdir_reports;
}

void ToCyclone(const Command& in, fdir_msgs_Command* out) {
  out->vehicle = in.vehicle;
  out->step = in.step;
  out->m = in.m;
  CopyArray(in.u, out->u);
}

void ToCyclone(const PlantTruth& in, fdir_msgs_PlantTruth* out) {
  out->vehicle = in.vehicle;
  out->step = in.step;
  out->t = in.t;
  out->n = in.n;
  CopyArray(in.x, out->x);
  out->m = in.m;
  CopyArray(in.u_commanded, out->u_commanded);
  CopyArray(in.u_applied, out->u_applied);
}

void ToCyclone(const Telemetry& in, fdir_msgs_Telemetry* out) {
  out->vehicle = in.vehicle;
  out->step = in.step;
  out->t = in.t;
  out->n = in.n;
  CopyArray(in.e, out->e);
  out->m = in.m;
  CopyArray(in.u, out->u);
  CopyArray(in.u_feedback, out->u_feedback);
}

void ToCyclone(const ParticipantStatus& in, fdir_msgs_ParticipantStatus* out) {
  out->vehicle = in.vehicle;
  out->state = in.state;
  out->certificate = in.certificate;
}

void ToCyclone(const RunStatus& in, fdir_msgs_RunStatus* out) {
  out->state = in.state;
  out->step = in.step;
  out->steps_total = in.steps_total;
  out->t = in.t;
  out->lost_mask = in.lost_mask;
  out->deadline_misses = in.deadline_misses;
  out->wall_seconds = in.wall_seconds;
}

void ToCyclone(const FdirStatus& in, fdir_msgs_FdirStatus* out) {
  out->vehicle = in.vehicle;
  out->step = in.step;
  out->t = in.t;
  out->event = in.event;
  out->fdi_mode = in.fdi_mode;
  out->m = in.m;
  CopyArray(in.fault_type, out->fault_type);
  CopyArray(in.effectiveness, out->effectiveness);
  CopyArray(in.bound, out->bound);
  CopyArray(in.stuck_value, out->stuck_value);
  CopyArray(in.confidence, out->confidence);
  out->t_fault = in.t_fault;
  out->t_detected = in.t_detected;
  out->t_reconfigured = in.t_reconfigured;
  out->solve_ms = in.solve_ms;
  out->n = in.n;
  CopyArray(in.P, out->P);
  CopyArray(in.K, out->K);
  out->certificate = in.certificate;
  out->design_mode = in.design_mode;
  out->certified = in.certified;
}

void ToCyclone(const FaultCommand& in, fdir_msgs_FaultCommand* out) {
  out->request_id = in.request_id;
  out->vehicle = in.vehicle;
  out->actuator = in.actuator;
  out->type = in.type;
  out->effectiveness = in.effectiveness;
  out->has_value = in.has_value;
  out->value = in.value;
  out->apply_now = in.apply_now;
  out->t_apply = in.t_apply;
}

void ToCyclone(const FaultAck& in, fdir_msgs_FaultAck* out) {
  out->request_id = in.request_id;
  out->accepted = in.accepted;
  out->t_apply = in.t_apply;
  CopyArray(in.reason, out->reason);
}

void ToCyclone(const FaultApplied& in, fdir_msgs_FaultApplied* out) {
  out->step = in.step;
  out->t = in.t;
  out->vehicle = in.vehicle;
  out->actuator = in.actuator;
  out->type = in.type;
  out->effectiveness = in.effectiveness;
  out->stuck_value = in.stuck_value;
  out->request_id = in.request_id;
  out->scenario_index = in.scenario_index;
}

void ToCyclone(const GraphState& in, fdir_msgs_GraphState* out) {
  out->seq = in.seq;
  out->graph_index = in.graph_index;
  CopyArray(in.name, out->name);
  out->step_from = in.step_from;
  out->t_switch = in.t_switch;
  out->directed = in.directed;
  out->edge_count = in.edge_count;
  CopyArray(in.edge_from, out->edge_from);
  CopyArray(in.edge_to, out->edge_to);
}

void ToCyclone(const NeighbourSet& in, fdir_msgs_NeighbourSet* out) {
  out->vehicle = in.vehicle;
  out->seq = in.seq;
  out->step_from = in.step_from;
  out->t_switch = in.t_switch;
  out->pinned = in.pinned;
  out->count = in.count;
  CopyArray(in.in_neighbours, out->in_neighbours);
}

void ToCyclone(const GraphSwitchCommand& in, fdir_msgs_GraphSwitchCommand* out) {
  out->request_id = in.request_id;
  CopyArray(in.graph, out->graph);
  out->apply_now = in.apply_now;
  out->t_apply = in.t_apply;
}

void ToCyclone(const GraphSwitchAck& in, fdir_msgs_GraphSwitchAck* out) {
  out->request_id = in.request_id;
  out->accepted = in.accepted;
  out->t_apply = in.t_apply;
  out->seq = in.seq;
  CopyArray(in.reason, out->reason);
}

void FromCyclone(const fdir_msgs_Measurement& in, Measurement* out) {
  out->vehicle = in.vehicle;
  out->step = in.step;
  out->t = in.t;
  out->n = in.n;
  CopyArray(in.x, &out->x);
  out->lost_mask = in.lost_mask;
  out->faults_applied = in.faults_applied;
  out->graph_seq = in.graph_seq;
}

void FromCyclone(const fdir_msgs_VehicleState& in, VehicleState* out) {
  out->vehicle = in.vehicle;
  out->step = in.step;
  out->t = in.t;
  out->n = in.n;
  CopyArray(in.x, &out->x);
  out->m = in.m;
  CopyArray(in.u0, &out->u0);
  out->fdir_reports = in.fdir_reports;
}

void FromCyclone(const fdir_msgs_Command& in, Command* out) {
  out->vehicle = in.vehicle;
  out->step = in.step;
  out->m = in.m;
  CopyArray(in.u, &out->u);
}

void FromCyclone(const fdir_msgs_PlantTruth& in, PlantTruth* out) {
  out->vehicle = in.vehicle;
  out->step = in.step;
  out->t = in.t;
  out->n = in.n;
  CopyArray(in.x, &out->x);
  out->m = in.m;
  CopyArray(in.u_commanded, &out->u_commanded);
  CopyArray(in.u_applied, &out->u_applied);
}

void FromCyclone(const fdir_msgs_Telemetry& in, Telemetry* out) {
  out->vehicle = in.vehicle;
  out->step = in.step;
  out->t = in.t;
  out->n = in.n;
  CopyArray(in.e, &out->e);
  out->m = in.m;
  CopyArray(in.u, &out->u);
  CopyArray(in.u_feedback, &out->u_feedback);
}

void FromCyclone(const fdir_msgs_ParticipantStatus& in, ParticipantStatus* out) {
  out->vehicle = in.vehicle;
  out->state = in.state;
  out->certificate = in.certificate;
}

void FromCyclone(const fdir_msgs_RunStatus& in, RunStatus* out) {
  out->state = in.state;
  out->step = in.step;
  out->steps_total = in.steps_total;
  out->t = in.t;
  out->lost_mask = in.lost_mask;
  out->deadline_misses = in.deadline_misses;
  out->wall_seconds = in.wall_seconds;
}

void FromCyclone(const fdir_msgs_FdirStatus& in, FdirStatus* out) {
  out->vehicle = in.vehicle;
  out->step = in.step;
  out->t = in.t;
  out->event = in.event;
  out->fdi_mode = in.fdi_mode;
  out->m = in.m;
  CopyArray(in.fault_type, &out->fault_type);
  CopyArray(in.effectiveness, &out->effectiveness);
  CopyArray(in.bound, &out->bound);
  CopyArray(in.stuck_value, &out->stuck_value);
  CopyArray(in.confidence, &out->confidence);
  out->t_fault = in.t_fault;
  out->t_detected = in.t_detected;
  out->t_reconfigured = in.t_reconfigured;
  out->solve_ms = in.solve_ms;
  out->n = in.n;
  CopyArray(in.P, &out->P);
  CopyArray(in.K, &out->K);
  out->certificate = in.certificate;
  out->design_mode = in.design_mode;
  out->certified = in.certified;
}

void FromCyclone(const fdir_msgs_FaultCommand& in, FaultCommand* out) {
  out->request_id = in.request_id;
  out->vehicle = in.vehicle;
  out->actuator = in.actuator;
  out->type = in.type;
  out->effectiveness = in.effectiveness;
  out->has_value = in.has_value;
  out->value = in.value;
  out->apply_now = in.apply_now;
  out->t_apply = in.t_apply;
}

void FromCyclone(const fdir_msgs_FaultAck& in, FaultAck* out) {
  out->request_id = in.request_id;
  out->accepted = in.accepted;
  out->t_apply = in.t_apply;
  CopyArray(in.reason, &out->reason);
}


void FromCyclone(const fdir_msgs_FaultApplied& in, FaultApplied* out) {
  out->step = in.step;
  out->t = in.t;
  out->vehicle = in.vehicle;
  out->actuator = in.actuator;
  out->type = in.type;
  out->effectiveness = in.effectiveness;
  out->stuck_value = in.stuck_value;
  out->request_id = in.request_id;
  out->scenario_index = in.scenario_index;
}

void FromCyclone(const fdir_msgs_GraphState& in, GraphState* out) {
  out->seq = in.seq;
  out->graph_index = in.graph_index;
  CopyArray(in.name, &out->name);
  out->step_from = in.step_from;
  out->t_switch = in.t_switch;
  out->directed = in.directed;
  out->edge_count = in.edge_count;
  CopyArray(in.edge_from, &out->edge_from);
  CopyArray(in.edge_to, &out->edge_to);
}

void FromCyclone(const fdir_msgs_NeighbourSet& in, NeighbourSet* out) {
  out->vehicle = in.vehicle;
  out->seq = in.seq;
  out->step_from = in.step_from;
  out->t_switch = in.t_switch;
  out->pinned = in.pinned;
  out->count = in.count;
  CopyArray(in.in_neighbours, &out->in_neighbours);
}

void FromCyclone(const fdir_msgs_GraphSwitchCommand& in, GraphSwitchCommand* out) {
  out->request_id = in.request_id;
  CopyArray(in.graph, &out->graph);
  out->apply_now = in.apply_now;
  out->t_apply = in.t_apply;
}

void FromCyclone(const fdir_msgs_GraphSwitchAck& in, GraphSwitchAck* out) {
  out->request_id = in.request_id;
  out->accepted = in.accepted;
  out->t_apply = in.t_apply;
  out->seq = in.seq;
  CopyArray(in.reason, &out->reason);
}

}  // namespace fdir::transport::internal
