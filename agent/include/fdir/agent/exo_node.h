// The exo-system's process of a chapter-6 team (auv_agent --vehicle EXO_ID, EXO_ID = exo.id of the
// scenario): the graph's root on the wire. It has no plant and commands nothing; the plant sends it
// a clock tick per step (an empty Measurement on MeasurementTopic(exo.id)), and on tick k it
// publishes its state w(t_k) = e^{S t_k} w0 (Ch6ExoLaw, exact at every step) as VehicleState
// (vehicle = exo.id, n = r) on StateTopic(exo.id). Only the vehicles the graph pins subscribe to
// that topic (NeighbourhoodOf: the exo node is their `leader`); it says ready once all of them are
// matched, so every pinned vehicle hears w(t_0).
#pragma once

#include <memory>

#include "fdir/agent/vehicle_law.h"
#include "fdir/scenario/scenario.h"
#include "fdir/runtime/plant_watch.h"
#include "fdir/transport/participant.h"

namespace fdir::agent {

class ExoNode {
 public:
  /// @throws std::invalid_argument when the scenario has no exo-system or it pins no vehicle.
  ExoNode(const scenario::Scenario& scenario, transport::Participant* participant);

  /// exit_code::kOk when the run finished, kFailed when it was aborted or interrupted.
  int Run();
  /// Before Run(): a restarted exo node (auv_agent --rejoin). Its state is a function of time
  /// alone (w(t_k) = e^{S t_k} w0), so nothing is persisted: Run() joins the running team instead
  /// of the start-up handshake and publishes w(t_k) for the step the plant says it is at
  /// (RunStatus: the tick of that step may have come while no exo process was up), then for every
  /// tick as before (docs/design/restart.md §8).
  void SetRejoin() { rejoin_ = true; }

 private:
  bool Ready() const;

  const scenario::Scenario& scenario_;
  const int id_;
  transport::Participant* participant_;
  std::unique_ptr<VehicleLaw> law_;
  int listeners_ = 0;
  bool rejoin_ = false;
  /// Publishes w(t) of step `step` (time `t`) on the state topic.
  void Publish(long step, double t);
  std::unique_ptr<transport::Reader<transport::Measurement>> tick_reader_;
  std::unique_ptr<transport::Reader<transport::RunStatus>> run_reader_;
  std::unique_ptr<transport::Writer<transport::VehicleState>> state_writer_;
  std::unique_ptr<transport::Writer<transport::ParticipantStatus>> status_writer_;
  runtime::PlantWatch plant_watch_{scenario_.timing.plant_timeout};  // a dead plant is noticed by its silence
};

}  // namespace fdir::agent
