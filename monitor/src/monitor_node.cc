#include "fdir/monitor/monitor_node.h"

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <optional>
#include <sstream>
#include <thread>

#include <spdlog/spdlog.h>

#include <nlohmann/json.hpp>

#include "fdir/monitor/team_verification.h"
#include "fdir/scenario/graph_checks.h"
#include "supervisor_free/graph.h"
#include "fdir/runtime/exit_codes.h"
#include "fdir/runtime/process_usage.h"
#include "fdir/runtime/shutdown.h"
#include "fdir/runtime/wire_codec.h"
#include "fdir/transport/topics.h"

namespace fdir::monitor {
namespace {
using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;
std::tuple<int, int64_t, int32_t, double, int32_t> ReportKey(const transport::FdirStatus& r) {
  return {r.vehicle, r.step, r.event, r.t, r.team_state};
}
std::tuple<int, int64_t, int32_t, int64_t, int32_t> FaultKey(const transport::FaultApplied& a) {
  return {a.vehicle, a.step, a.actuator, a.request_id, a.scenario_index};
}
}  // namespace

MonitorNode::MonitorNode(const scenario::Scenario& scenario, transport::Participant* participant, MonitorOptions options)
    : scenario_(scenario), participant_(participant), options_(std::move(options)), out_dir_(options_.out_dir), record_(scenario) {
  std::filesystem::create_directories(out_dir_);
  if (options_.resume) resumed_ = LoadEvents(out_dir_ + "/events.jsonl", &record_);
  for (const transport::FdirStatus& r : record_.fdir_reports()) logged_reports_.insert(ReportKey(r));
  for (const transport::FaultApplied& a : record_.applied_faults()) logged_faults_.insert(FaultKey(a));
  lost_mask_ = resumed_.lost_mask;
  events_ = std::make_unique<EventLog>(out_dir_ + "/events.jsonl", options_.resume);
  trajectory_ = std::make_unique<TrajectoryStream>(&record_, out_dir_ + "/trajectory.csv", options_.resume);
  const long from = trajectory_->next_step();
  events_->Note(options_.resume ? "monitor_resume" : "monitor_start", from, static_cast<double>(from) * scenario.timing.control_period,
                nlohmann::json{{"rows_on_disk", trajectory_->rows_written()}});
  events_->Flush();
  truth_reader_ = participant_->CreateReader<transport::PlantTruth>(transport::kPlantTruthTopic);
  telemetry_reader_ = participant_->CreateReader<transport::Telemetry>(transport::kTelemetryTopic);
  run_reader_ = participant_->CreateReader<transport::RunStatus>(transport::kRunStatusTopic);
  fault_command_reader_ = participant_->CreateReader<transport::FaultCommand>(transport::kFaultCommandTopic);
  fault_ack_reader_ = participant_->CreateReader<transport::FaultAck>(transport::kFaultAckTopic);
  fault_applied_reader_ = participant_->CreateReader<transport::FaultApplied>(transport::kFaultAppliedTopic);
  if (scenario.topology.Switching())
    graph_reader_ = participant_->CreateReader<transport::GraphState>(transport::kGraphStateTopic);
  for (int id : scenario.FollowerIds())
    fdir_readers_.push_back(participant_->CreateReader<transport::FdirStatus>(transport::FdirStatusTopic(id)));
  status_writer_ = participant_->CreateWriter<transport::ParticipantStatus>(transport::kParticipantStatusTopic);
  participant_reader_ = participant_->CreateReader<transport::ParticipantStatus>(transport::kParticipantStatusTopic);
}

void MonitorNode::Drain() {
  transport::PlantTruth truth;
  while (truth_reader_->Take(&truth)) record_.Add(truth);
  // A restarted agent that took its vehicle back (it repeats the announcement until it runs); before
  // the telemetry, whose newest step and time mark the outage's start.
  transport::ParticipantStatus status;
  while (participant_reader_->Take(&status)) {
    if (status.state != transport::kRejoined || !scenario_.HasVehicle(status.vehicle) ||  // not the exo node
        !rejoins_seen_.insert({status.vehicle, status.graph_seq}).second)
      continue;
    Rejoin r;
    r.vehicle = status.vehicle;
    r.step = status.graph_seq;
    r.t = static_cast<double>(r.step) * scenario_.timing.control_period;
    // The previous process sent telemetry up to step R - 2 or R - 1 (R = r.step); the new one sends
    // R - 1 again, then R on. The outage is the largest gap between first-heard times among R - 2, R - 1
    // and R (now for a step not heard yet): right also when the announcement is heard after the new
    // process's telemetry (its reader matched late; it happened under load).
    const auto now = Clock::now();
    const auto& heard = heard_telemetry_[r.vehicle];
    auto at = [&](long step) -> std::optional<Clock::time_point> {
      const auto it = heard.find(step);
      return it == heard.end() ? std::nullopt : std::optional<Clock::time_point>(it->second);
    };
    const auto before = at(r.step - 2), last = at(r.step - 1), first = at(r.step);
    const auto gap_before = before && last ? *last - *before : Clock::duration::min();  // R - 1 came from the new process
    const auto gap_after = last ? first.value_or(now) - *last : Clock::duration::min();    // R - 1 from the previous one
    if (gap_before > gap_after) {
      r.outage_step = r.step - 1;
      r.outage_seconds = std::chrono::duration<double>(gap_before).count();
    } else if (last) {
      r.outage_step = r.step;
      r.outage_seconds = std::chrono::duration<double>(gap_after).count();
    } else {  // R - 1 not heard: out from it
      r.outage_step = before ? r.step - 1 : 0;
      r.outage_seconds = before ? std::chrono::duration<double>(now - *before).count() : 0.0;
    }
    rejoins_.push_back(r);
    spdlog::info("team_monitor: vehicle {} rejoined at step {} (a restarted agent); out from step {}, {:.2f} s", r.vehicle,
                 r.step, r.outage_step, r.outage_seconds);
    events_->Note("rejoin", r.step, r.t, nlohmann::json{{"vehicle", r.vehicle}, {"outage_step", r.outage_step},
                                                        {"outage_seconds", r.outage_seconds}});
    if (const auto open = open_stall_.find(r.vehicle); open != open_stall_.end()) {
      stalls_[open->second].end = "rejoined";
      stalls_[open->second].rejoined_step = r.step;
    }
  }
  transport::Telemetry telemetry;
  while (telemetry_reader_->Take(&telemetry)) {
    record_.Add(telemetry);
    auto& heard = heard_telemetry_[telemetry.vehicle];
    heard.try_emplace(telemetry.step, Clock::now());  // the first time: a re-sent step keeps its first
    // The steps around a rejoin are all it needs, however late its announcement comes (seconds).
    while (heard.size() > 4096) heard.erase(heard.begin());
  }
  transport::FaultApplied applied;
  while (fault_applied_reader_->Take(&applied)) {
    if (const auto logged = logged_faults_.find(FaultKey(applied)); logged != logged_faults_.end()) {
      logged_faults_.erase(logged);  // logged before the monitor was killed (the fault log is transient-local)
      continue;
    }
    try {
      events_->Fault(applied);
      record_.Add(applied);
    } catch (const runtime::WireError& e) {
      spdlog::warn("fault record dropped: {}", e.what());
    }
  }
  transport::FdirStatus fdir;
  for (auto& reader : fdir_readers_)
    while (reader->Take(&fdir)) {
      if (const auto logged = logged_reports_.find(ReportKey(fdir)); logged != logged_reports_.end()) {
        logged_reports_.erase(logged);  // logged before the monitor was killed
        continue;
      }
      try {
        record_.Add(fdir);
        events_->Fdir(fdir);
      } catch (const runtime::WireError& e) {
        spdlog::warn("FDIR report dropped: {}", e.what());
      }
    }
  transport::FaultCommand command;
  // An operator resends a command it heard no answer to, and the plant answers it again
  // (operator_request.h): each is recorded once.
  while (fault_command_reader_->Take(&command)) {
    if (!commands_.emplace(command.request_id, command).second) continue;
    record_.Add(command);
  }
  transport::FaultAck ack;
  while (fault_ack_reader_->Take(&ack)) {
    if (!acked_.insert(ack.request_id).second) continue;
    record_.Add(ack);
    unlogged_acks_.push_back(ack);
  }
  // An answer may overtake its command (two writers): log each once both are here.
  for (auto it = unlogged_acks_.begin(); it != unlogged_acks_.end();) {
    const auto c = commands_.find(it->request_id);
    if (c == commands_.end()) {
      ++it;
      continue;
    }
    events_->FaultCommand(c->second, *it);
    it = unlogged_acks_.erase(it);
  }
  transport::GraphState graph;
  while (graph_reader_ && graph_reader_->Take(&graph)) {
    record_.Add(graph);
    events_->Graph(graph);
  }
  transport::RunStatus run;
  while (run_reader_->Take(&run)) {
    plant_watch_.Heard();
    if (run.state == transport::kRunning) running_ = true;
    for (int id : scenario_.VehicleIds()) {
      const uint64_t bit = uint64_t{1} << id;
      if ((run.stalled_mask & bit) && !(stalled_mask_ & bit)) {
        Stall st;
        st.vehicle = id;
        st.step = run.step;
        st.t = run.t;
        st.seconds = transport::kStallAfterSeconds;
        st.end = "ongoing";
        st.rejoined_step = -1;
        open_stall_[id] = stalls_.size();
        stalls_.push_back(st);
        start_wall_[id] = run.wall_seconds - transport::kStallAfterSeconds;
      }
      const auto open = open_stall_.find(id);
      if (open == open_stall_.end()) continue;
      Stall& st = stalls_[open->second];
      st.seconds = std::max(st.seconds, run.wall_seconds - start_wall_[id]);
      if (!(run.stalled_mask & bit) || (run.lost_mask & bit)) {
        st.end = (run.lost_mask & bit) ? "lost" : st.end == "rejoined" ? "rejoined" : "back";
        events_->Note("stall", st.step, st.t, nlohmann::json{{"vehicle", id}, {"seconds", st.seconds}, {"end", st.end}});
        open_stall_.erase(open);
      }
    }
    stalled_mask_ = run.stalled_mask;
    if (run.state == transport::kFinished || run.state == transport::kAborted) final_status_ = run;
    for (int id : scenario_.VehicleIds()) {
      const uint64_t bit = uint64_t{1} << id;
      if ((run.lost_mask & bit) && !(lost_mask_ & bit)) events_->Loss(id, run.step, run.t);
    }
    if ((run.lost_mask | lost_mask_) != lost_mask_) CheckRemainingGraph(run.lost_mask | lost_mask_, run.step, run.t);
    lost_mask_ |= run.lost_mask;
    heard_step_ = std::max<long>(heard_step_, run.step);
    heard_t_ = std::max(heard_t_, run.t);
  }
}

void MonitorNode::Stream(bool final) {
  for (const StepGap& gap : trajectory_->Advance(lost_mask_, final)) {
    spdlog::warn("team_monitor: steps {}..{} were not recorded (no monitor took them)", gap.first, gap.last);
    events_->Gap(gap, scenario_.timing.control_period);
    gaps_.push_back(gap);
  }
  events_->Flush();
}

RunOutcome MonitorNode::Outcome(const std::string& status) const {
  RunOutcome outcome;
  outcome.status = status;
  outcome.last_status = final_status_.value_or(transport::RunStatus{});
  if (!final_status_) {
    outcome.last_status.lost_mask = lost_mask_;
    outcome.last_status.step = heard_step_;
    outcome.last_status.t = heard_t_;
  }
  outcome.backends = options_.backends;
  outcome.stalls = stalls_;
  outcome.rejoins = rejoins_;
  outcome.topology = topology_;
  outcome.plant_lost = plant_lost_;
  outcome.provenance = options_.provenance;
  RecordingState& rec = outcome.recording;
  rec.steps_expected = scenario_.timing.Steps() + 1;
  rec.monitor_restarts = resumed_.monitor_restarts + (options_.resume ? 1 : 0);
  for (const StepGap& g : resumed_.gaps) rec.missing_steps.emplace_back(g.first, g.last);
  for (const StepGap& g : gaps_) rec.missing_steps.emplace_back(g.first, g.last);
  const long next = trajectory_->next_step();
  if (next < rec.steps_expected) rec.missing_steps.emplace_back(next, rec.steps_expected - 1);
  rec.complete = rec.missing_steps.empty();
  if (!rec.complete) {
    std::ostringstream note;
    long count = 0;
    for (const auto& [a, b] : rec.missing_steps) count += b - a + 1;
    note << count << " of " << rec.steps_expected << " steps are not in trajectory.csv:";
    for (const auto& [a, b] : rec.missing_steps) note << " " << a << ".." << b;
    if (status == "running")
      note << " (the run is in progress: this summary is rewritten every few seconds and at the end)";
    else if (!plant_lost_.empty())
      note << " (plant lost: " << plant_lost_ << ")";
    else if (status != "finished")
      note << " (the run or the monitor was stopped before the end)";
    if (!gaps_.empty() || !resumed_.gaps.empty())
      note << "; steps were lost while no monitor recorded (killed and restarted)";
    note << ". J, the final errors and the plots cover steps 0.." << record_.steps_recorded() - 1
         << ", the recording's unbroken beginning.";
    rec.note = note.str();
  }
  return outcome;
}

void MonitorNode::CheckRemainingGraph(uint64_t lost_mask, long step, double t) {
  std::vector<int> lost;
  for (int id : scenario_.VehicleIds())
    if (lost_mask & (uint64_t{1} << id)) lost.push_back(id);
  // The graph in force: the scenario's, or the newest switched-to graph recorded.
  supervisor_free::Graph graph = scenario::GraphOf(scenario_);
  const auto switches = record_.GraphSwitches();
  if (!switches.empty()) {
    const auto& g = switches.back();
    graph = scenario_.GraphNamed(std::string(g.name.data(), strnlen(g.name.data(), g.name.size())));
  }
  const supervisor_free::Graph remaining = supervisor_free::WithoutVehicles(graph, lost);
  const std::optional<int> root = scenario_.RootId();
  const bool tree = root ? supervisor_free::HasSpanningTreeRootedAt(remaining, *root) : supervisor_free::HasSpanningTree(remaining);
  topology_ = TopologyAfterLoss{lost, tree, step, t};
  if (tree) return;
  spdlog::error("team_monitor: from step {} (t = {:.3f} s) the graph without the lost vehicle(s) has no spanning tree{}: "
                "the team cannot reach consensus", step, t, root ? " rooted at the leader" : "");
  events_->Note("no_spanning_tree", step, t, nlohmann::json{{"lost", lost}});
}

bool MonitorNode::PlantLost() {
  if (!plant_lost_.empty()) return true;
  if (!plant_watch_.Lost()) return false;
  char why[160];
  std::snprintf(why, sizeof why, "sim_plant not heard for %.2f s after step %ld (dead?): the run stopped there",
                plant_watch_.silent_seconds(), heard_step_);
  plant_lost_ = why;
  spdlog::error("team_monitor: plant lost: {}; writing the partial results", plant_lost_);
  events_->Note("plant_lost", std::max(heard_step_, 0L), heard_t_, nlohmann::json{{"reason", plant_lost_}});
  return true;
}

int MonitorNode::Run() {
  const int vehicles = static_cast<int>(scenario_.vehicles.size());
  auto next_announce = Clock::now();
  // Start-up: announce readiness once every producer is matched. A resumed monitor joins a running
  // team: the plant's periodic RunStatus lets it in.
  while (!running_ && !final_status_) {
    if (runtime::ShutdownRequested()) {
      WriteSummary(record_, Outcome("aborted"), out_dir_ + "/summary.json");
      return exit_code::kFailed;
    }
    Drain();
    if (PlantLost()) {
      WriteSummary(record_, Outcome("aborted"), out_dir_ + "/summary.json");
      return exit_code::kFailed;
    }
    const bool ready = truth_reader_->MatchedWriters() >= 1 && telemetry_reader_->MatchedWriters() >= vehicles &&
                       run_reader_->MatchedWriters() >= 1 && status_writer_->MatchedReaders() >= 1 &&
                       fault_applied_reader_->MatchedWriters() >= 1 &&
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
  spdlog::info("team_monitor: recording{}", options_.resume ? " (resumed after step " + std::to_string(trajectory_->next_step() - 1) + ")" : "");
  // The monitor is not on the lockstep's critical path: it drains in batches
  // instead of waking for every sample (keep-all QoS holds them meanwhile),
  // streams what is final to disk and, every few seconds, a partial summary.
  const runtime::ProcessUsage usage_start = runtime::ProcessUsage::Now();
  auto next_summary = Clock::now() + 5s;
  while (!final_status_) {
    if (runtime::ShutdownRequested()) break;
    std::this_thread::sleep_for(20ms);
    Drain();
    if (PlantLost()) break;
    Stream(false);
    if (Clock::now() >= next_summary) {
      WriteSummary(record_, Outcome("running"), out_dir_ + "/summary.json");
      next_summary = Clock::now() + 5s;
    }
  }
  // The plant's end marker may overtake the last samples on other topics.
  const auto deadline = Clock::now() + 10s;
  if (final_status_) {
    while (trajectory_->next_step() <= final_status_->step - 1 && Clock::now() < deadline) {
      participant_->WaitForData(50ms);
      Drain();
      Stream(false);
    }
  }
  Stream(true);
  // The recording alone: the team check and the plots after it are not a cost per step.
  spdlog::info("team_monitor: {}", runtime::PerStepText(runtime::ProcessUsage::Now() - usage_start, record_.steps_recorded()));
  const std::string status = final_status_ && final_status_->state == transport::kFinished ? "finished" : "aborted";
  RunOutcome outcome = Outcome(status);
  if (final_status_ && trajectory_->next_step() <= final_status_->step - 1)
    spdlog::error("team_monitor: samples are missing after the end of the run (recorded {} complete steps)", record_.steps_recorded());
  // A locally certified gain can still leave the team unstable (docs/design/ch3.md, FLAW-4): say so.
  outcome.team_checks = VerifyTeam(record_);
  for (const TeamCheck& c : outcome.team_checks)
    if (!c.stable)
      spdlog::warn("team_monitor: from t = {:.2f} s (after {} of vehicle {}) the true team closed loop is not stable: "
                   "max Re eig {:+.4g}", c.t, c.event, c.vehicle, c.margin);
  events_->Note("run_end", outcome.last_status.step, outcome.last_status.t,
                nlohmann::json{{"status", status}, {"complete", outcome.recording.complete}});
  events_->Flush();
  WriteSummary(record_, outcome, out_dir_ + "/summary.json");
  if (!outcome.recording.complete) spdlog::warn("team_monitor: partial results: {}", outcome.recording.note);
  if (record_.steps_recorded() >= 2)
    WritePlots(record_, out_dir_);
  else
    spdlog::warn("team_monitor: the run recorded {} steps: no plots", record_.steps_recorded());
  spdlog::info("team_monitor: results in {} ({} steps, status {})", out_dir_, record_.steps_recorded(), outcome.status);
  return outcome.status == "finished" ? exit_code::kOk : exit_code::kFailed;
}

}  // namespace fdir::monitor
