#include "fdir/graph_switcher/graph_switcher_node.h"

#include <algorithm>

#include <spdlog/spdlog.h>

#include "fdir/runtime/conversions.h"
#include "fdir/runtime/exit_codes.h"
#include "fdir/runtime/process_usage.h"
#include "fdir/runtime/shutdown.h"
#include "fdir/transport/text_field.h"
#include "fdir/transport/topics.h"

namespace fdir::graph_switcher {
namespace {
using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

}  // namespace

GraphSwitcherNode::GraphSwitcherNode(const scenario::Scenario& scenario, transport::Participant* participant)
    : scenario_(scenario), participant_(participant) {
  graph_writer_ = participant_->CreateWriter<transport::GraphState>(transport::kGraphStateTopic);
  for (int id : scenario_.FollowerIds())
    neighbour_writers_.push_back(participant_->CreateWriter<transport::NeighbourSet>(transport::NeighbourSetTopic(id)));
  ack_writer_ = participant_->CreateWriter<transport::GraphSwitchAck>(transport::kGraphSwitchAckTopic);
  status_writer_ = participant_->CreateWriter<transport::ParticipantStatus>(transport::kParticipantStatusTopic);
  run_reader_ = participant_->CreateReader<transport::RunStatus>(transport::kRunStatusTopic);
  command_reader_ = participant_->CreateReader<transport::GraphSwitchCommand>(transport::kGraphSwitchCommandTopic);
  confirm_reader_ = participant_->CreateReader<transport::ParticipantStatus>(transport::kParticipantStatusTopic);
}

bool GraphSwitcherNode::Matched() const {
  // GraphState goes to the plant and the monitor; volatile topics reach only matched readers.
  if (graph_writer_->MatchedReaders() < 2 || status_writer_->MatchedReaders() < 1 || run_reader_->MatchedWriters() < 1) return false;
  return std::all_of(neighbour_writers_.begin(), neighbour_writers_.end(), [](const auto& w) { return w->MatchedReaders() >= 1; });
}

void GraphSwitcherNode::Publish(const PlannedSwitch& change) {
  graph_writer_->Write(MakeGraphState(scenario_, change));
  const auto sets = MakeNeighbourSets(scenario_, change);
  for (size_t i = 0; i < sets.size(); ++i) neighbour_writers_[i]->Write(sets[i]);
  published_.push_back(change);
}

bool GraphSwitcherNode::WaitForAcknowledgments(std::chrono::milliseconds timeout) {
  bool ok = graph_writer_->WaitForAcknowledgments(timeout);
  for (auto& w : neighbour_writers_) ok = w->WaitForAcknowledgments(timeout) && ok;
  return ok;
}

bool GraphSwitcherNode::DrainRunStatus() {
  transport::RunStatus run;
  while (run_reader_->Take(&run)) {
    plant_watch_.Heard();
    if (run.state == transport::kRunning || run.state == transport::kHeld) running_ = true;
    if (run.state == transport::kHeld && pending_) pending_->plant_held = true;
    if (run.state == transport::kFinished || run.state == transport::kAborted) ended_ = true;
    if (run.step >= run_.step || ended_) {
      run_ = run;
      run_seen_ = Clock::now();
    }
  }
  return ended_;
}

double GraphSwitcherNode::Now() const {
  double t = run_.t;
  // Realtime: the plant ticks at the wall clock, so extrapolate from its last report.
  if (running_ && !ended_ && scenario_.timing.mode == scenario::TimeMode::kRealtime)
    t += std::chrono::duration<double>(Clock::now() - run_seen_).count() * scenario_.timing.warp;
  return std::min(t, scenario_.timing.duration);
}

std::optional<transport::GraphSwitchAck> GraphSwitcherNode::Answer(const transport::GraphSwitchCommand& command) {
  transport::GraphSwitchAck ack;
  ack.request_id = command.request_id;
  const auto name = NameOf(command.graph);
  if (!name) {
    transport::SetText(ack.reason, "malformed graph name: not NUL-terminated within " + std::to_string(transport::kGraphNameLength) + " characters");
    return ack;
  }
  if (name->empty()) {
    transport::SetText(ack.reason, "empty graph name");
    return ack;
  }
  if (ended_) {
    transport::SetText(ack.reason, "the run has ended");
    return ack;
  }
  if (pending_) {
    transport::SetText(ack.reason, "operator switch request " + std::to_string(pending_->command.request_id) + " (graph " + pending_->name +
                        ") still waits for its followers' match confirmations; try again");
    return ack;
  }
  const double now = Now();
  const double t_apply = command.apply_now ? now : command.t_apply;
  const std::string problem = SwitchProblem(scenario_, *name, t_apply, now);
  if (!problem.empty()) {
    transport::SetText(ack.reason, problem);
    return ack;
  }
  const double h = scenario_.timing.control_period;
  const long current = std::max(static_cast<long>(run_.step), scenario_.timing.StepAt(now) - 1);
  PlannedSwitch change;
  change.seq = next_seq_;
  change.graph = *scenario_.topology.GraphIndex(*name);
  change.step_from = OperatorStepFrom(scenario_.timing, current, t_apply);
  change.t_switch = static_cast<double>(change.step_from) * h;
  if (change.step_from > scenario_.timing.Steps()) {
    transport::SetText(ack.reason, "too late: the earliest step it could act from (t = " + std::to_string(change.t_switch) +
                        " s) is after the end of the mission");
    return ack;
  }
  ++next_seq_;
  DrainRunStatus();  // a kHeld from now on is for this switch
  PendingSwitch pending;
  pending.command = command;
  pending.name = *name;
  pending.requested_step = change.step_from;
  pending.change = change;
  pending.change.step_from = transport::kPendingStep;
  pending.change.t_switch = 0.0;
  for (int id : FollowersToConfirm(scenario_, change, run_.lost_mask)) pending.unconfirmed.insert(id);
  pending.deadline = Clock::now() + runtime::Seconds(kMatchConfirmTimeout);
  // The followers subscribe to their new in-neighbours now, a lockstep plant holds; no step yet.
  graph_writer_->Write(MakeGraphState(scenario_, pending.change));
  for (const auto& set : MakeNeighbourSets(scenario_, pending.change)) neighbour_writers_[IndexOf(set.vehicle)]->Write(set);
  spdlog::info("graph_switcher: operator switch to graph {} (seq {}) pending: waiting for the match confirmations of {} "
               "follower(s)", *name, change.seq, pending.unconfirmed.size());
  pending_ = std::move(pending);
  return std::nullopt;
}

size_t GraphSwitcherNode::IndexOf(int vehicle) const {
  const auto ids = scenario_.FollowerIds();
  return static_cast<size_t>(std::find(ids.begin(), ids.end(), vehicle) - ids.begin());
}

transport::GraphSwitchAck GraphSwitcherNode::Commit() {
  PendingSwitch p = std::move(*pending_);
  pending_.reset();
  const double h = scenario_.timing.control_period;
  const double now = Now();
  const long current = std::max(static_cast<long>(run_.step), scenario_.timing.StepAt(now) - 1);
  p.change.step_from = OperatorStepFrom(scenario_.timing, current, p.command.apply_now ? now : p.command.t_apply);
  p.change.t_switch = static_cast<double>(p.change.step_from) * h;
  transport::GraphSwitchAck ack;
  ack.request_id = p.command.request_id;
  if (p.change.step_from > scenario_.timing.Steps()) {
    PlannedSwitch withdrawn = p.change;
    withdrawn.step_from = transport::kWithdrawnStep;
    graph_writer_->Write(MakeGraphState(scenario_, withdrawn));
    for (const auto& set : MakeNeighbourSets(scenario_, withdrawn)) neighbour_writers_[IndexOf(set.vehicle)]->Write(set);
    transport::SetText(ack.reason, "too late: once its followers had matched, the earliest step it could act from (t = " +
                        std::to_string(p.change.t_switch) + " s) is after the end of the mission");
    return ack;
  }
  Publish(p.change);
  spdlog::info("graph_switcher: operator switch to graph {} (seq {}) from step {} (t = {:.3f} s); confirmed by every "
               "follower, {} step(s) after the earliest step at the request", p.name, p.change.seq, p.change.step_from,
               p.change.t_switch, p.change.step_from - p.requested_step);
  ack.accepted = 1;
  ack.t_apply = p.change.t_switch;
  ack.seq = p.change.seq;
  return ack;
}

transport::GraphSwitchAck GraphSwitcherNode::Withdraw(const std::string& reason) {
  PendingSwitch p = std::move(*pending_);
  pending_.reset();
  p.change.step_from = transport::kWithdrawnStep;
  graph_writer_->Write(MakeGraphState(scenario_, p.change));
  for (const auto& set : MakeNeighbourSets(scenario_, p.change)) neighbour_writers_[IndexOf(set.vehicle)]->Write(set);
  transport::GraphSwitchAck ack;
  ack.request_id = p.command.request_id;
  transport::SetText(ack.reason, reason);
  return ack;
}

void GraphSwitcherNode::ServePending() {
  transport::ParticipantStatus status;
  while (confirm_reader_->Take(&status))
    if (pending_ && status.state == transport::kMatched && status.graph_seq == pending_->change.seq)
      pending_->unconfirmed.erase(status.vehicle);
  if (!pending_) return;
  std::optional<transport::GraphSwitchAck> ack;
  // Lockstep: the step is counted from the step the plant holds at (it cannot pass it meanwhile).
  const bool plant_ready = pending_->plant_held || !running_ || scenario_.timing.mode != scenario::TimeMode::kLockstep;
  if (pending_->unconfirmed.empty() && plant_ready) {
    ack = Commit();
  } else if (ended_ || Clock::now() > pending_->deadline) {
    std::string who;
    for (int id : pending_->unconfirmed) who += (who.empty() ? "" : ", ") + std::to_string(id);
    const std::string within = std::to_string(kMatchConfirmTimeout).substr(0, 3) + " s";
    ack = Withdraw(ended_ ? "the run ended before the switch could be given a step"
                   : !who.empty() ? "vehicle(s) " + who + " did not confirm matching their new in-neighbours within " + within +
                                        ": not switched"
                                  : "the plant did not hold for the switch within " + within + ": not switched");
  }
  if (!ack) return;
  if (!ack->accepted) spdlog::warn("graph_switcher: rejected switch request {}: {}", ack->request_id, ack->reason.data());
  replies_.Remember(*ack);
  ack_writer_->Write(*ack);
}

void GraphSwitcherNode::HandleCommands() {
  transport::GraphSwitchCommand command;
  while (command_reader_->Take(&command)) {
    // A resent request (its answer was not heard): the first answer again, or, still pending, none yet.
    if (const transport::GraphSwitchAck* answered = replies_.Find(command.request_id)) {
      ack_writer_->Write(*answered);
      continue;
    }
    if (pending_ && pending_->command.request_id == command.request_id) continue;
    const auto ack = Answer(command);
    if (!ack) continue;  // pending: ServePending answers
    if (!ack->accepted) spdlog::warn("graph_switcher: rejected switch request {}: {}", command.request_id, ack->reason.data());
    replies_.Remember(*ack);
    ack_writer_->Write(*ack);
  }
  ServePending();
}

bool GraphSwitcherNode::PlantLost() {
  if (!plant_watch_.Lost() || ended_) return false;
  spdlog::error("graph_switcher: the plant is lost: no run status for {:.2f} s after step {}; stopping",
                plant_watch_.silent_seconds(), run_.step);
  return true;
}

int GraphSwitcherNode::Run() {
  const auto schedule = ScheduledSwitches(scenario_);
  spdlog::info("graph_switcher: {} graphs, {} scheduled switches over {} s, waiting for the team",
               scenario_.topology.graphs.size(), schedule.size(), scenario_.timing.duration);
  const auto deadline = Clock::now() + runtime::Seconds(scenario_.timing.start_timeout);
  // 1. Every reader of what we publish is matched (the plant, the monitor, each follower).
  while (!Matched()) {
    if (runtime::ShutdownRequested() || PlantLost()) return exit_code::kFailed;
    if (DrainRunStatus() || running_) {
      spdlog::error("graph_switcher: the run started (or ended) before the switcher was matched with the team");
      return exit_code::kFailed;
    }
    if (Clock::now() > deadline) {
      spdlog::error("graph_switcher: start-up timeout after {} s: GraphState readers {} (want 2: plant, monitor), "
                    "followers' NeighbourSet readers {}/{}", scenario_.timing.start_timeout, graph_writer_->MatchedReaders(),
                    std::count_if(neighbour_writers_.begin(), neighbour_writers_.end(), [](const auto& w) { return w->MatchedReaders() >= 1; }),
                    neighbour_writers_.size());
      return exit_code::kFailed;
    }
    participant_->WaitForData(20ms);
  }
  // 2. The whole schedule, delivered before the plant may start.
  for (const auto& change : schedule) {
    Publish(change);
    spdlog::info("graph_switcher: scheduled graph {} (seq {}) from step {} (t = {:.3f} s)",
                 scenario_.topology.graphs[static_cast<size_t>(change.graph)].name, change.seq, change.step_from, change.t_switch);
  }
  next_seq_ = static_cast<int32_t>(schedule.size());
  if (!WaitForAcknowledgments(10s)) {
    spdlog::error("graph_switcher: the schedule was not acknowledged by every reader within 10 s");
    return exit_code::kFailed;
  }
  // 3. Ready until the plant starts; then serve operator commands until the end.
  auto next_announce = Clock::now();
  while (!running_ && !ended_) {
    if (runtime::ShutdownRequested()) return exit_code::kFailed;
    DrainRunStatus();
    if (PlantLost()) return exit_code::kFailed;
    HandleCommands();
    if (Clock::now() >= next_announce) {
      transport::ParticipantStatus status;
      status.vehicle = kGraphSwitcherId;
      status.state = transport::kReady;
      status_writer_->Write(status);
      next_announce = Clock::now() + 100ms;
    }
    participant_->WaitForData(20ms);
  }
  if (running_) spdlog::info("graph_switcher: the run started");
  const runtime::ProcessUsage usage_start = runtime::ProcessUsage::Now();
  const long first_step = run_.step;
  while (!DrainRunStatus() && !runtime::ShutdownRequested()) {
    if (PlantLost()) return exit_code::kFailed;
    HandleCommands();
    participant_->WaitForData(50ms);
  }
  HandleCommands();
  const runtime::ProcessUsage usage_used = runtime::ProcessUsage::Now() - usage_start;
  ack_writer_->WaitForAcknowledgments(2s);
  WaitForAcknowledgments(2s);
  spdlog::info("graph_switcher: run {} at t = {:.3f} s; {} graph states published ({} scheduled)",
               run_.state == transport::kFinished ? "finished" : run_.state == transport::kAborted ? "aborted" : "stopped", run_.t,
               published_.size(), schedule.size());
  spdlog::info("graph_switcher: {}", runtime::PerStepText(usage_used, static_cast<long>(run_.step) - first_step + 1));
  return exit_code::kOk;
}

}  // namespace fdir::graph_switcher
