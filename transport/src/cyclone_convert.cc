#include "cyclone_convert.h"

#include <algorithm>
#include <array>
#include <cstddef>

namespace fdir::transport::internal {
namespace {

// Sizes are part of the signatures, so an IDL array that drifts from
// kMaxStates/kMaxInputs fails to compile instead of truncating on the wire.
template <std::size_t N>
void CopyArray(const std::array<double, N>& in, double (&out)[N]) {
  std::copy(in.begin(), in.end(), out);
}
template <std::size_t N>
void CopyArray(const double (&in)[N], std::array<double, N>* out) {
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
}

void ToCyclone(const VehicleState& in, fdir_msgs_VehicleState* out) {
  out->vehicle = in.vehicle;
  out->step = in.step;
  out->t = in.t;
  out->n = in.n;
  CopyArray(in.x, out->x);
  out->m = in.m;
  CopyArray(in.u0, out->u0);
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

void FromCyclone(const fdir_msgs_Measurement& in, Measurement* out) {
  out->vehicle = in.vehicle;
  out->step = in.step;
  out->t = in.t;
  out->n = in.n;
  CopyArray(in.x, &out->x);
  out->lost_mask = in.lost_mask;
}

void FromCyclone(const fdir_msgs_VehicleState& in, VehicleState* out) {
  out->vehicle = in.vehicle;
  out->step = in.step;
  out->t = in.t;
  out->n = in.n;
  CopyArray(in.x, &out->x);
  out->m = in.m;
  CopyArray(in.u0, &out->u0);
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

}  // namespace fdir::transport::internal
