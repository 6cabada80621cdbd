#include "fdir/agent/exo_node.h"

#include <algorithm>
#include <optional>
#include <stdexcept>
#include <utility>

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

void ExoNode::Publish(long step, double t) {
  // w(t_k) of the plant's step k: the pinned vehicles wait for exactly this step (lockstep).
  const SharedState shared = law_->Share(Eigen::VectorXd(), t);
  transport::VehicleState s;
  s.vehicle = id_;
  s.step = step;
  s.t = t;
  s.n = static_cast<int32_t>(shared.x.size());
  runtime::CopyTo(shared.x, &s.x);
  state_writer_->Write(s);
}

int ExoNode::Run() {
  auto next_announce = Clock::now();
  bool running = false;
  long last_published = -1;  // the newest step whose w(t) this process published
  // Rejoining: the step the plant is at (its tick may have been sent while no exo process was up).
  std::optional<std::pair<long, double>> plant_at;
  const auto rejoin_deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                                  std::chrono::duration<double>(scenario_.timing.lost_timeout));
  while (!running) {
    if (runtime::ShutdownRequested()) return exit_code::kFailed;
    transport::RunStatus run;
    while (run_reader_->Take(&run)) {
      plant_watch_.Heard();
      if (run.state == transport::kRunning && !rejoin_) running = true;
      if (rejoin_ && (run.state == transport::kRunning || run.state == transport::kHeld)) plant_at.emplace(run.step, run.t);
      if (run.state == transport::kAborted || run.state == transport::kFinished) {
        spdlog::error("exo node {}: the run did not start (aborted)", id_);
        return exit_code::kFailed;
      }
    }
    if (rejoin_ && plant_at && Ready()) {
      Publish(plant_at->first, plant_at->second);  // a duplicate of a state published before is harmless
      last_published = plant_at->first;
      spdlog::info("exo node {}: rejoined the running team at step {} (t = {:.3f} s): w(t) published again", id_,
                   plant_at->first, plant_at->second);
      running = true;
      break;
    }
    if (rejoin_ && Clock::now() > rejoin_deadline) {
      spdlog::error("exo node {}: cannot rejoin: {} within lost_timeout = {} s", id_,
                    plant_at ? "not every endpoint matched" : "no running plant heard", scenario_.timing.lost_timeout);
      return exit_code::kFailed;
    }
    if (!rejoin_ && !running && Clock::now() >= next_announce && Ready()) {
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
  // Rejoined: kRejoined to the plant (it then waits for the dead process's readers no longer than
  // for a restarted agent's), a few times: a volatile sample can precede the plant's match.
  const auto announce_until = Clock::now() + 2s;
  auto next_rejoin_announce = Clock::now();
  while (exit < 0) {
    if (runtime::ShutdownRequested()) return exit_code::kFailed;
    if (rejoin_ && plant_at && Clock::now() >= next_rejoin_announce && Clock::now() < announce_until) {
      transport::ParticipantStatus status;
      status.vehicle = id_;
      status.state = transport::kRejoined;
      status.graph_seq = static_cast<int32_t>(plant_at->first);
      status_writer_->Write(status);
      next_rejoin_announce = Clock::now() + 200ms;
    }
    transport::Measurement tick;
    while (tick_reader_->Take(&tick)) {
      Publish(tick.step, tick.t);
      last_published = std::max(last_published, static_cast<long>(tick.step));
      ++published;
    }
    transport::RunStatus run;
    while (run_reader_->Take(&run)) {
      plant_watch_.Heard();
      // Rejoined: a tick sent before the plant matched the new tick reader is lost (volatile); the
      // plant's status names its step too (its heartbeat comes several times a second).
      if (rejoin_ && (run.state == transport::kRunning || run.state == transport::kHeld) && run.step > last_published) {
        Publish(run.step, run.t);
        last_published = run.step;
      }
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
