// The graph_switcher process: publishes the graph in force (GraphState to the
// plant and the monitor, each follower's NeighbourSet to that follower only)
// for the scenario's schedule before the run, then serves operator switch
// commands until the plant reports the end. The seq rule is in graph_schedule.h.
#pragma once

#include <chrono>
#include <memory>
#include <vector>

#include "fdir/graph_switcher/graph_schedule.h"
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
  void HandleCommands();
  transport::GraphSwitchAck Answer(const transport::GraphSwitchCommand& command);
  double Now() const;  // simulated time the switcher believes the run is at

  const scenario::Scenario& scenario_;
  transport::Participant* participant_;
  std::unique_ptr<transport::Writer<transport::GraphState>> graph_writer_;
  std::vector<std::unique_ptr<transport::Writer<transport::NeighbourSet>>> neighbour_writers_;  // FollowerIds order
  std::unique_ptr<transport::Writer<transport::GraphSwitchAck>> ack_writer_;
  std::unique_ptr<transport::Writer<transport::ParticipantStatus>> status_writer_;
  std::unique_ptr<transport::Reader<transport::RunStatus>> run_reader_;
  std::unique_ptr<transport::Reader<transport::GraphSwitchCommand>> command_reader_;
  std::vector<PlannedSwitch> published_;
  int32_t next_seq_ = 0;
  transport::RunStatus run_{};
  std::chrono::steady_clock::time_point run_seen_{};  // when run_ arrived (realtime extrapolation)
  bool running_ = false, ended_ = false;
};

}  // namespace fdir::graph_switcher
