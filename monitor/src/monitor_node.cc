#include "fdir/monitor/monitor_node.h"

#include <algorithm>
#include <filesystem>
#include <thread>

#include <spdlog/spdlog.h>

#include "fdir/monitor/team_verification.h"
#include "fdir/runtime/exit_codes.h"
#include "fdir/runtime/shutdown.h"
#include "fdir/runtime/wire_codec.h"
#include "fdir/transport/topics.h"

namespace fdir::monitor {
namespace {
using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;
}  // namespace

MonitorNode::MonitorNode(const scenario::Scenario& scenario, transport::Participant* participant, std::string out_dir,
                         std::string backends)
    : scenario_(scenario), participant_(participant), out_dir_(std::move(out_dir)), backends_(std::move(backends)), record_(scenario) {
  truth_reader_ = participant_->CreateReader<transport::PlantTruth>(transport::kPlantTruthTopic);
  telemetry_reader_ = participant_->CreateReader<transport::Telemetry>(transport::kTelemetryTopic);
  run_reader_ = participant_->CreateReader<transport::RunStatus>(transport::kRunStatusTopic);
  fault_command_reader_ = participant_->CreateReader<transport::FaultCommand>(transport::kFaultCommandTopic);
  fault_ack_reader_ = participant_->CreateReader<transport::FaultAck>(transport::kFaultAckTopic);
  if (scenario.topology.Switching())
    graph_reader_ = participant_->CreateReader<transport::GraphState>(transport::kGraphStateTopic);
  for (int id : scenario.FollowerIds())
    fdir_readers_.push_back(participant_->CreateReader<transport::FdirStatus>(transport::FdirStatusTopic(id)));
  status_writer_ = participant_->CreateWriter<transport::ParticipantStatus>(transport::kParticipantStatusTopic);
}

void MonitorNode::Drain() {
  transport::PlantTruth truth;
  while (truth_reader_->Take(&truth)) record_.Add(truth);
  transport::Telemetry telemetry;
  while (telemetry_reader_->Take(&telemetry)) record_.Add(telemetry);
  transport::FdirStatus fdir;
  for (auto& reader : fdir_readers_)
    while (reader->Take(&fdir)) {
      try {
        record_.Add(fdir);
      } catch (const runtime::WireError& e) {
        spdlog::warn("FDIR report dropped: {}", e.what());
      }
    }
  transport::FaultCommand command;
  while (fault_command_reader_->Take(&command)) record_.Add(command);
  transport::FaultAck ack;
  while (fault_ack_reader_->Take(&ack)) record_.Add(ack);
  transport::GraphState graph;
  while (graph_reader_ && graph_reader_->Take(&graph)) record_.Add(graph);
  transport::RunStatus run;
  while (run_reader_->Take(&run)) {
    if (run.state == transport::kRunning) running_ = true;
    if (run.state == transport::kFinished || run.state == transport::kAborted) final_status_ = run;
  }
}

int MonitorNode::Run() {
  std::filesystem::create_directories(out_dir_);
  const int vehicles = static_cast<int>(scenario_.vehicles.size());
  auto next_announce = Clock::now();
  // Start-up: announce readiness once every producer is matched.
  while (!running_ && !final_status_) {
    if (runtime::ShutdownRequested()) return exit_code::kFailed;
    Drain();
    const bool ready = truth_reader_->MatchedWriters() >= 1 && telemetry_reader_->MatchedWriters() >= vehicles &&
                       run_reader_->MatchedWriters() >= 1 && status_writer_->MatchedReaders() >= 1 &&
                       (!graph_reader_ || graph_reader_->MatchedWriters() >= 1) &&
                       std::all_of(fdir_readers_.begin(), fdir_readers_.end(), [](const auto& r) { return r->MatchedWriters() >= 1; });
    if (ready && Clock::now() >= next_announce) {
      transport::ParticipantStatus status;
      status.vehicle = transport::kMonitorId;
      status.state = transport::kReady;
      status_writer_->Write(status);
      next_announce = Clock::now() + 100ms;
    }
    participant_->WaitForData(20ms);
  }
  spdlog::info("team_monitor: recording");
  // The monitor is not on the lockstep's critical path: it drains in batches
  // instead of waking for every sample (keep-all QoS holds them meanwhile).
  while (!final_status_) {
    if (runtime::ShutdownRequested()) break;
    std::this_thread::sleep_for(20ms);
    Drain();
  }
  // The plant's end marker may overtake the last samples on other topics.
  const auto deadline = Clock::now() + 10s;
  if (final_status_) {
    while (!record_.Complete(final_status_->step - 1, final_status_->lost_mask) && Clock::now() < deadline) {
      participant_->WaitForData(50ms);
      Drain();
    }
  }
  RunOutcome outcome;
  outcome.status = final_status_ && final_status_->state == transport::kFinished ? "finished" : "aborted";
  outcome.last_status = final_status_.value_or(transport::RunStatus{});
  outcome.backends = backends_;
  if (final_status_ && !record_.Complete(final_status_->step - 1, final_status_->lost_mask))
    spdlog::error("team_monitor: samples are missing after the end of the run (recorded {} complete steps)", record_.steps_recorded());
  // A locally certified gain can still leave the team unstable (docs/design/ch3.md, FLAW-4): say so.
  outcome.team_checks = VerifyTeam(record_);
  for (const TeamCheck& c : outcome.team_checks)
    if (!c.stable)
      spdlog::warn("team_monitor: from t = {:.2f} s (after {} of vehicle {}) the true team closed loop is not stable: "
                   "max Re eig {:+.4g}", c.t, c.event, c.vehicle, c.margin);
  WriteTrajectory(record_, out_dir_ + "/trajectory.csv");
  WriteSummary(record_, outcome, out_dir_ + "/summary.json");
  if (record_.steps_recorded() >= 2)
    WritePlots(record_, out_dir_);
  else
    spdlog::warn("team_monitor: the run recorded {} steps: no plots", record_.steps_recorded());
  spdlog::info("team_monitor: results in {} ({} steps, status {})", out_dir_, record_.steps_recorded(), outcome.status);
  return outcome.status == "finished" ? exit_code::kOk : exit_code::kFailed;
}

}  // namespace fdir::monitor
