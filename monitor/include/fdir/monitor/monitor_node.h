// The team_monitor process: records the run from the topics and writes the results.
#pragma once

#include <memory>
#include <vector>
#include <string>

#include "fdir/monitor/results_writer.h"
#include "fdir/monitor/run_record.h"
#include "fdir/transport/participant.h"

namespace fdir::monitor {

class MonitorNode {
 public:
  MonitorNode(const scenario::Scenario& scenario, transport::Participant* participant, std::string out_dir,
              std::string backends);

  /// Records until the plant reports the end, waits for the last samples,
  /// writes the results. 0: finished and written; 1: aborted (partial results written).
  int Run();

 private:
  void Drain();

  const scenario::Scenario& scenario_;
  transport::Participant* participant_;
  std::string out_dir_, backends_;
  RunRecord record_;
  std::unique_ptr<transport::Reader<transport::PlantTruth>> truth_reader_;
  std::unique_ptr<transport::Reader<transport::Telemetry>> telemetry_reader_;
  std::unique_ptr<transport::Reader<transport::RunStatus>> run_reader_;
  std::vector<std::unique_ptr<transport::Reader<transport::FdirStatus>>> fdir_readers_;  // one per follower
  std::unique_ptr<transport::Reader<transport::FaultCommand>> fault_command_reader_;
  std::unique_ptr<transport::Reader<transport::FaultAck>> fault_ack_reader_;
  std::unique_ptr<transport::Reader<transport::GraphState>> graph_reader_;  // switching topologies only
  std::unique_ptr<transport::Writer<transport::ParticipantStatus>> status_writer_;
  std::optional<transport::RunStatus> final_status_;
  bool running_ = false;
};

}  // namespace fdir::monitor
