#include "fdir/agent/exo_node.h"

#include <stdexcept>

#include <spdlog/spdlog.h>

#include "fdir/agent/agent_node.h"
#include "fdir/runtime/conversions.h"
#include "fdir/runtime/exit_codes.h"
#include "fdir/runtime/shutdown.h"
#include "fdir/transport/topics.h"

namespace fdir::agent {
namespace {

using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

int ExoIdOf(const scenario::Scenario& scenario) {
  if (!scenario.exo)
    throw std::invalid_argument("scenario '" + scenario.name + "' has no exo-system: no top-level exo entry, nothing to run");
  return scenario.exo->id;
}

}  // namespace

ExoNode::ExoNode(const scenario::Scenario& scenario, transport::Participant* participant)
    : scenario_(scenario), id_(ExoIdOf(scenario)), participant_(participant), law_(MakeVehicleLaw(scenario, id_)) {
  listeners_ = NeighbourhoodOf(scenario, id_).listeners;  // the pinned vehicles
  spdlog::info("exo node {}: {}; {} listeners", id_, law_->Describe(), listeners_);
  tick_reader_ = participant_->CreateReader<transport::Measurement>(transport::MeasurementTopic(id_));
  run_reader_ = participant_->CreateReader<transport::RunStatus>(transport::kRunStatusTopic);
  state_writer_ = participant_->CreateWriter<transport::VehicleState>(transport::StateTopic(id_));
  status_writer_ = participant_->CreateWriter<transport::ParticipantStatus>(transport::kParticipantStatusTopic);
}

bool ExoNode::Ready() const {
  return tick_reader_->MatchedWriters() >= 1 && run_reader_->MatchedWriters() >= 1 &&
         state_writer_->MatchedReaders() >= listeners_ && status_writer_->MatchedReaders() >= 1;
}

int ExoNode::Run() {
  auto next_announce = Clock::now();
  bool running = false;
  while (!running) {
    if (runtime::ShutdownRequested()) return exit_code::kFailed;
    transport::RunStatus run;
    while (run_reader_->Take(&run)) {
      plant_watch_.Heard();
      if (run.state == transport::kRunning) running = true;
      if (run.state == transport::kAborted || run.state == transport::kFinished) {
        spdlog::error("exo node {}: the run did not start (aborted)", id_);
        return exit_code::kFailed;
      }
    }
    if (!running && Clock::now() >= next_announce && Ready()) {
      transport::ParticipantStatus status;
      status.vehicle = id_;
      status.state = transport::kReady;
      status_writer_->Write(status);
      next_announce = Clock::now() + 100ms;
    }
    if (!running && plant_watch_.Lost()) {
      spdlog::error("exo node {}: the plant is lost before the start: no run status for {:.2f} s", id_, plant_watch_.silent_seconds());
      return exit_code::kFailed;
    }
    if (!running) participant_->WaitForData(20ms);
  }
  const int matched_at_start = state_writer_->MatchedReaders();  // the vehicles may leave before the end
  long published = 0;
  int exit = -1;
  while (exit < 0) {
    if (runtime::ShutdownRequested()) return exit_code::kFailed;
    transport::Measurement tick;
    while (tick_reader_->Take(&tick)) {
      // w(t_k) of the plant's step k: the pinned vehicles wait for exactly this step (lockstep).
      const SharedState shared = law_->Share(Eigen::VectorXd(), tick.t);
      transport::VehicleState s;
      s.vehicle = id_;
      s.step = tick.step;
      s.t = tick.t;
      s.n = static_cast<int32_t>(shared.x.size());
      runtime::CopyTo(shared.x, &s.x);
      state_writer_->Write(s);
      ++published;
    }
    transport::RunStatus run;
    while (run_reader_->Take(&run)) {
      plant_watch_.Heard();
      if (run.state == transport::kFinished) exit = exit_code::kOk;
      if (run.state == transport::kAborted) exit = exit_code::kFailed;
    }
    if (exit < 0 && plant_watch_.Lost()) {
      spdlog::error("exo node {}: the plant is lost: no run status for {:.2f} s; stopping", id_, plant_watch_.silent_seconds());
      return exit_code::kFailed;
    }
    if (exit < 0) participant_->WaitForData(100ms);
  }
  state_writer_->WaitForAcknowledgments(5s);
  spdlog::info("exo node {}: run {}; published {} exo states to {} matched readers (the pinned vehicles, at the start)", id_,
               exit == exit_code::kOk ? "finished" : "aborted", published, matched_at_start);
  return exit;
}

}  // namespace fdir::agent
