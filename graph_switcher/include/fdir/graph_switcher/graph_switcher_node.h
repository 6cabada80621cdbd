// The graph_switcher process: publishes the graph in force (GraphState to the
// plant and the monitor, each follower's NeighbourSet to that follower only)
// for the scenario's schedule before the run, then serves operator switch
// commands until the plant reports the end. The seq rule is in graph_schedule.h.
//
// An operator switch is made in two steps: its NeighbourSets go out pending (no step), each
// follower that must subscribe to new in-neighbours confirms when its readers are matched
// (ParticipantStatus kMatched), and only then does the switch get its step, the first the lead
// allows from the switcher's step at that moment (GraphState and NeighbourSets with that step,
// the same samples for every process), which the acknowledgement gives. Without every
// confirmation within kMatchConfirmTimeout the switch is withdrawn and refused, naming who did
// not confirm.
#pragma once

#include "fdir/runtime/plant_watch.h"

#include <chrono>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "fdir/graph_switcher/graph_schedule.h"
#include "fdir/runtime/operator_request.h"
#include "fdir/transport/participant.h"

namespace fdir::graph_switcher {

class GraphSwitcherNode {
 public:
  GraphSwitcherNode(const scenario::Scenario& scenario, transport::Participant* participant);

  /// 0: the run ended (finished, aborted or SIGTERM after the start); 1: start-up failed.
  int Run();

 private:
  bool Matched() const;
  /// Publishes `change` to the plant, the monitor and every follower.
  void Publish(const PlannedSwitch& change);
  bool WaitForAcknowledgments(std::chrono::milliseconds timeout);
  /// Takes RunStatus samples; true once the plant has announced the end.
  bool DrainRunStatus();
  /// Running or starting: true (logged) when the plant has not been heard for timing.plant_timeout.
  bool PlantLost();
  void HandleCommands();
  /// The answer to `command` now (a refusal, or acceptance without confirmations to wait for), or
  /// none: it waits, pending, for its followers' confirmations (ServePending answers it).
  std::optional<transport::GraphSwitchAck> Answer(const transport::GraphSwitchCommand& command);
  /// Takes the followers' confirmations; gives the pending switch its step once all are in, or
  /// withdraws and refuses it after kMatchConfirmTimeout or at the end of the run.
  void ServePending();
  transport::GraphSwitchAck Commit();
  transport::GraphSwitchAck Withdraw(const std::string& reason);
  size_t IndexOf(int vehicle) const;  // in neighbour_writers_
  double Now() const;  // simulated time the switcher believes the run is at

  const scenario::Scenario& scenario_;
  transport::Participant* participant_;
  std::unique_ptr<transport::Writer<transport::GraphState>> graph_writer_;
  std::vector<std::unique_ptr<transport::Writer<transport::NeighbourSet>>> neighbour_writers_;  // FollowerIds order
  std::unique_ptr<transport::Writer<transport::GraphSwitchAck>> ack_writer_;
  runtime::ReplyCache<transport::GraphSwitchAck> replies_;  // an operator's resent request gets its first answer
  std::unique_ptr<transport::Writer<transport::ParticipantStatus>> status_writer_;
  std::unique_ptr<transport::Reader<transport::RunStatus>> run_reader_;
  std::unique_ptr<transport::Reader<transport::GraphSwitchCommand>> command_reader_;
  runtime::PlantWatch plant_watch_{scenario_.timing.plant_timeout};  // a dead plant is noticed by its silence (runtime/plant_watch.h)
  std::unique_ptr<transport::Reader<transport::ParticipantStatus>> confirm_reader_;  // followers' kMatched
  struct PendingSwitch {
    transport::GraphSwitchCommand command;
    PlannedSwitch change;  // step_from: transport::kPendingStep until Commit
    std::string name;
    long requested_step = 0;  // the step it would have acted from without the wait
    std::set<int> unconfirmed;
    bool plant_held = false;  // lockstep: a RunStatus kHeld arrived since it was published
    std::chrono::steady_clock::time_point deadline;
  };
  std::optional<PendingSwitch> pending_;
  std::vector<PlannedSwitch> published_;
  int32_t next_seq_ = 0;
  transport::RunStatus run_{};
  std::chrono::steady_clock::time_point run_seen_{};  // when run_ arrived (realtime extrapolation)
  bool running_ = false, ended_ = false;
};

}  // namespace fdir::graph_switcher
