#include "fdir/agent/agent_node.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <thread>
#include <stdexcept>
#include <string>

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "fdir/runtime/conversions.h"
#include "fdir/runtime/exit_codes.h"
#include "fdir/runtime/plant_watch.h"
#include "fdir/runtime/process_usage.h"
#include "fdir/runtime/shutdown.h"
#include "fdir/runtime/wire_codec.h"
#include "fdir/scenario/graph_checks.h"
#include "fdir/scenario/graph_in_force.h"
#include "fdir/transport/text_field.h"
#include "fdir/transport/topics.h"
#include "supervisor_free/graph.h"
#include "supervisor_free/actuator_sets.h"

namespace fdir::agent {
namespace {

// The dither's cost so far, as Telemetry and FdirStatus carry it (the same four fields).
template <typename Message>
void CopyProbeAccount(const fdi::ProbeAccount& a, Message* m) {
  m->probe_energy = a.energy;
  m->probe_time = a.seconds;
  m->probe_peak = a.peak;
  m->probes = a.probes;
}

using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;
using runtime::CopyTo;
using runtime::Seconds;
using runtime::ToVector;

InboxSources SourcesOf(const scenario::Scenario& scenario, const NeighbourhoodView& view, bool leader, bool fault_log) {
  InboxSources sources;
  sources.states = view.sources;
  if (!leader)
    for (int j : view.sources)
      if (j != view.leader) sources.fdir.push_back(j);
  sources.fault_log = fault_log;
  sources.neighbour_sets = !leader && scenario.topology.Switching();
  if (view.leader && !leader) sources.always.push_back(*view.leader);
  return sources;
}

/// Switching topology, from the scenario's schedule alone (what every process knows before the
/// run): the in-neighbours of `vehicle` in the graph scheduled at step 0 and in every graph
/// scheduled to act at steps 1..lead - 1.
std::vector<int> InitialInNeighbours(const scenario::Scenario& scenario, int vehicle, long lead) {
  std::vector<int> out;
  for (const auto& entry : scenario.Switches(scenario.timing.duration)) {
    if (scenario.timing.StepAt(entry.t) >= lead) continue;
    const auto graph = scenario.GraphNamed(scenario.topology.graphs[static_cast<size_t>(entry.graph)].name);
    const auto in = supervisor_free::InNeighbours(graph, vehicle);
    out.insert(out.end(), in.begin(), in.end());
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

std::string List(const std::vector<int>& ids) {
  std::string list;
  for (int j : ids) list.append(" ").append(std::to_string(j));
  return list.empty() ? " none" : list;
}

}  // namespace

NeighbourhoodView NeighbourhoodOf(const scenario::Scenario& scenario, int vehicle_id) {
  NeighbourhoodView view;
  view.self = vehicle_id;
  view.leader = scenario.RootId();  // the leader vehicle, or the exo node (chapter 6)
  const supervisor_free::Graph graph = scenario::GraphOf(scenario);
  if (view.leader && vehicle_id == *view.leader) {
    // The leader listens to no one; every follower takes its u_0 (k_i0 u_0, docs/design/ch3.md §2),
    // except in chapter 4, where only the pinned followers get x_0 (docs/design/ch4.md §1), and in
    // chapter 6, where only the pinned vehicles hear the exo-system (docs/design/ch6.md §14).
    if (LeaderStateToEveryFollower(scenario)) {
      view.listeners = static_cast<int>(scenario.FollowerIds().size());
    } else {
      for (int other : scenario.FollowerIds())
        if (supervisor_free::LocalRowsOf(graph, other).pinning > 0) ++view.listeners;
    }
    return view;
  }
  const supervisor_free::LocalRows rows = supervisor_free::LocalRowsOf(graph, vehicle_id);
  view.pinned = rows.pinning > 0;
  view.in_neighbours = rows.neighbours;
  if (scenario.topology.Switching()) {
    // Step 0's subscriptions; later ones follow the NeighbourSets (AgentNode::UpdateSubscriptions).
    const long lead = scenario::SubscriptionLeadSteps(scenario.timing.control_period);
    view.sources = InitialInNeighbours(scenario, vehicle_id, lead);
    if (view.leader) view.sources.insert(view.sources.begin(), *view.leader);
    for (int other : scenario.FollowerIds()) {
      if (other == vehicle_id) continue;
      const auto others_in = InitialInNeighbours(scenario, other, lead);
      if (std::find(others_in.begin(), others_in.end(), vehicle_id) != others_in.end()) ++view.listeners;
    }
    return view;
  }
  view.sources = view.in_neighbours;
  if (view.leader && (view.pinned || LeaderStateToEveryFollower(scenario)))
    view.sources.insert(view.sources.begin(), *view.leader);
  for (int other : scenario.FollowerIds()) {
    if (other == vehicle_id) continue;
    const auto others_in = supervisor_free::InNeighbours(graph, other);
    if (std::find(others_in.begin(), others_in.end(), vehicle_id) != others_in.end()) ++view.listeners;
  }
  return view;
}

AgentNode::AgentNode(const scenario::Scenario& scenario, int vehicle_id, transport::Participant* participant)
    : scenario_(scenario),
      id_(vehicle_id),
      participant_(participant),
      view_(NeighbourhoodOf(scenario, vehicle_id)),
      lockstep_(scenario.timing.mode == scenario::TimeMode::kLockstep),
      n_(scenario.ModelOf(vehicle_id).n()),
      m_(scenario.ModelOf(vehicle_id).m()),
      law_(MakeVehicleLaw(scenario, vehicle_id)),
      fault_monitor_(law_->Reconfigurable() ? MakeFaultMonitor(scenario, vehicle_id) : nullptr),
      inbox_(vehicle_id, SourcesOf(scenario, view_, !law_->Reconfigurable(), fault_monitor_ && fault_monitor_->NeedsFaultLog()),
             Neighbourhood{0, view_.pinned, view_.in_neighbours}),
      lead_steps_(scenario::SubscriptionLeadSteps(scenario.timing.control_period)) {
  spdlog::info("vehicle {}{}: {}; pinned {}, {} in-neighbours, {} listeners", id_, law_->Reconfigurable() ? "" : " (leader)",
               law_->Describe(), view_.pinned, view_.in_neighbours.size(), view_.listeners);
  if (FdiAfterCommand()) fdi_worker_ = std::make_unique<FdiWorker>(*fault_monitor_, n_);
  // Per step: measurement, own state and command, and a state of each source.
  hops_ = runtime::HopTimes("auv_agent_" + std::to_string(id_),
                            static_cast<std::size_t>(scenario.timing.Steps() + 1) * (3 + view_.sources.size()));
  measurement_reader_ = participant_->CreateReader<transport::Measurement>(transport::MeasurementTopic(id_));
  run_reader_ = participant_->CreateReader<transport::RunStatus>(transport::kRunStatusTopic);
  for (int source : view_.sources)
    state_readers_[source] = participant_->CreateReader<transport::VehicleState>(transport::StateTopic(source));
  if (scenario.topology.Switching() && fault_monitor_)
    neighbour_set_reader_ = participant_->CreateReader<transport::NeighbourSet>(transport::NeighbourSetTopic(id_));
  // The oracle reads the plant's fault log, so faults injected with fault_inject reach it too.
  if (fault_monitor_ && fault_monitor_->NeedsFaultLog())
    fault_log_reader_ = participant_->CreateReader<transport::FaultApplied>(transport::kFaultAppliedTopic);
  // Under switching a follower may gain listeners at any switch.
  if (view_.listeners > 0 || (scenario.topology.Switching() && fault_monitor_))
    state_writer_ = participant_->CreateWriter<transport::VehicleState>(transport::StateTopic(id_));
  if (fault_monitor_) {
    fdir_writer_ = participant_->CreateWriter<transport::FdirStatus>(transport::FdirStatusTopic(id_));
    // The followers it hears (under switching: those of step 0; then UpdateSubscriptions).
    for (int j : view_.sources)
      if (j != view_.leader)
        fdir_readers_[j] = participant_->CreateReader<transport::FdirStatus>(transport::FdirStatusTopic(j));
  }
  command_writer_ = participant_->CreateWriter<transport::Command>(transport::CommandTopic(id_));
  telemetry_writer_ = participant_->CreateWriter<transport::Telemetry>(transport::kTelemetryTopic);
  status_writer_ = participant_->CreateWriter<transport::ParticipantStatus>(transport::kParticipantStatusTopic);
  if (TeamCertifiable* team = fault_monitor_ ? law_->team_certifiable() : nullptr; team && TeamCertSession::AppliesTo(scenario)) {
    team_cert_ = std::make_unique<TeamCertSession>(scenario, id_, participant_, team->TeamLoop(), team->HealthyGain());
    spdlog::info("vehicle {}: team certificate on, links{}", id_, List(team_cert_->links()));
  }
}

void AgentNode::Drain() {
  transport::VehicleState s;
  for (auto& [source, reader] : state_readers_)
    while (reader->Take(&s)) {
      ++samples_from_[source];
      if (Audit(source, s)) {
        hops_.Note(runtime::HopTimes::kStateTaken, s.step, id_, source);
        inbox_.AddState(source, s);
      }
    }
  transport::FdirStatus f;
  for (auto& [source, reader] : fdir_readers_)
    while (reader->Take(&f)) inbox_.AddFdir(source, f, scenario_.ModelOf(source).m());
  if (fault_log_reader_) {
    transport::FaultApplied record;
    while (fault_log_reader_->Take(&record)) inbox_.AddFaultRecord(record);
  }
  if (neighbour_set_reader_) {
    transport::NeighbourSet set;
    while (neighbour_set_reader_->Take(&set)) inbox_.AddNeighbourSet(set);
  }
}

bool AgentNode::Ready() const {
  if (measurement_reader_->MatchedWriters() < 1 || run_reader_->MatchedWriters() < 1) return false;
  for (const auto& [source, reader] : state_readers_)
    if (reader->MatchedWriters() < 1) return false;
  if (state_writer_ && state_writer_->MatchedReaders() < view_.listeners) return false;
  // FDIR reports go to the followers that listen to this one, and to the monitor.
  if (fdir_writer_ && fdir_writer_->MatchedReaders() < view_.listeners + 1) return false;
  for (const auto& [source, reader] : fdir_readers_)
    if (reader->MatchedWriters() < 1) return false;
  if (fault_log_reader_ && fault_log_reader_->MatchedWriters() < 1) return false;
  if (neighbour_set_reader_ && neighbour_set_reader_->MatchedWriters() < 1) return false;
  if (team_cert_ && !team_cert_->Matched()) return false;
  return command_writer_->MatchedReaders() >= 1 && telemetry_writer_->MatchedReaders() >= 1 &&
         status_writer_->MatchedReaders() >= 1;
}

std::vector<int> AgentNode::NeededAround(long step, long lead) const {
  // Before the first NeighbourSet: step 0's subscriptions from the scenario's schedule.
  if (inbox_.tracker().size() == 0) return view_.sources;
  std::vector<int> needed = inbox_.tracker().InNeighboursAround(step, lead);
  if (view_.leader && std::find(needed.begin(), needed.end(), *view_.leader) == needed.end())
    needed.insert(needed.begin(), *view_.leader);
  return needed;
}

bool AgentNode::Audit(int source, const transport::VehicleState& s) {
  if (!neighbour_set_reader_) return true;
  // Lockstep: a reader is created for steps from reader_from_step_ on; a state of an earlier step
  // is the writer's history, handed to the new reader (transient-local states) or written while it
  // was created, and is never used.
  if (const auto from = reader_from_step_.find(source);
      lockstep_ && from != reader_from_step_.end() && s.step < from->second) {
    ++historical_states_;
    return false;
  }
  ++states_received_;
  const std::vector<int> allowed = NeededAround(s.step, lead_steps_);
  if (s.vehicle != source || std::find(allowed.begin(), allowed.end(), source) == allowed.end()) {
    ++foreign_states_;
    spdlog::warn("vehicle {}: state of step {} received from vehicle {}, not an in-neighbour (current or announced)", id_,
                 s.step, source);
  }
  return true;
}

void AgentNode::UpdateSubscriptions(long step) {
  if (!neighbour_set_reader_ || inbox_.tracker().size() == 0) return;
  subscribed_for_ = step;
  const std::vector<int> needed = NeededAround(step, lead_steps_ - 1);
  auto wanted = [&](int j) { return std::find(needed.begin(), needed.end(), j) != needed.end(); };
  bool changed = false;
  for (auto it = state_readers_.begin(); it != state_readers_.end();) {
    if (wanted(it->first)) {
      ++it;
      continue;
    }
    transport::VehicleState s;
    while (it->second->Take(&s)) Audit(it->first, s);  // what reached this process is counted
    fdir_readers_.erase(it->first);  // reports of a vehicle no longer heard are not applied
    reader_from_step_.erase(it->first);
    it = state_readers_.erase(it);
    ++readers_removed_;
    changed = true;
  }
  for (int j : needed) {
    if (state_readers_.count(j)) continue;
    state_readers_[j] = participant_->CreateReader<transport::VehicleState>(transport::StateTopic(j));
    reader_from_step_[j] = step;
    if (j != view_.leader) fdir_readers_[j] = participant_->CreateReader<transport::FdirStatus>(transport::FdirStatusTopic(j));
    ++readers_created_;
    changed = true;
  }
  if (!changed) return;
  std::vector<int> fdir;
  for (int j : needed)
    if (j != view_.leader) fdir.push_back(j);
  inbox_.SetHeard(needed, fdir);
  spdlog::debug("vehicle {}: from step {} subscribed to{}", id_, step, List(needed));
}

void AgentNode::ConfirmPendingMatches() {
  if (!neighbour_set_reader_) return;
  const std::vector<int> pending = inbox_.tracker().Pending();
  // A lockstep plant holds while a switch is pending: subscribe now, not at the next step.
  if (!pending.empty()) UpdateSubscriptions(subscribed_for_);
  std::erase_if(confirmed_pending_, [&](int seq) { return std::find(pending.begin(), pending.end(), seq) == pending.end(); });
  auto matched = [&](const auto& readers, int j) {
    const auto it = readers.find(j);
    return it != readers.end() && it->second->MatchedWriters() >= 1;
  };
  for (int seq : pending) {
    if (confirmed_pending_.count(seq)) continue;
    const std::vector<int> in = inbox_.tracker().PendingInNeighbours(seq);
    if (!std::all_of(in.begin(), in.end(), [&](int j) { return matched(state_readers_, j) && matched(fdir_readers_, j); }))
      continue;
    transport::ParticipantStatus status;
    status.vehicle = id_;
    status.state = transport::kMatched;
    status.graph_seq = seq;
    status_writer_->Write(status);
    confirmed_pending_.insert(seq);
    spdlog::info("vehicle {}: readers of pending graph {} matched (in-neighbours{}); confirmed to the graph_switcher", id_,
                 seq, List(in));
  }
}

void AgentNode::AwaitMatched(long step) {
  if (!neighbour_set_reader_ || !lockstep_) return;
  const std::vector<int> needed = NeededAround(step, 0);  // the graph in force at `step`
  const auto deadline = Clock::now() + Seconds(scenario_.timing.lost_timeout / 2.0);
  auto unmatched = [&] {
    std::string which;
    for (int j : needed) {
      const auto reader = state_readers_.find(j);
      if (reader != state_readers_.end() && reader->second->MatchedWriters() < 1) which += " state of " + std::to_string(j);
      const auto fdir = fdir_readers_.find(j);
      if (fdir != fdir_readers_.end() && fdir->second->MatchedWriters() < 1) which += " reports of " + std::to_string(j);
    }
    return which;
  };
  for (std::string which = unmatched(); !which.empty(); which = unmatched()) {
    SayAlive();
    if (PlantLost()) return;  // Run() stops
    if (Clock::now() > deadline || runtime::ShutdownRequested()) {
      spdlog::warn("vehicle {}: readers for step {} not matched within {:.2f} s:{}", id_, step, scenario_.timing.lost_timeout / 2.0,
                   which);
      return;
    }
    std::this_thread::sleep_for(200us);
  }
}

bool AgentNode::Handshake() {
  auto next_announce = Clock::now();
  while (!runtime::ShutdownRequested()) {
    transport::RunStatus run;
    while (run_reader_->Take(&run)) {
      plant_watch_.Heard();
      if (run.state == transport::kRunning) return true;
      if (run.state == transport::kAborted || run.state == transport::kFinished) return false;
    }
    if (plant_watch_.Lost()) {
      spdlog::error("vehicle {}: the plant is lost before the start: no run status for {:.2f} s", id_,
                    plant_watch_.silent_seconds());
      return false;
    }
    Drain();  // a fast neighbour may already be at step 0
    UpdateSubscriptions(0);  // the schedule arrives before the run starts
    ConfirmPendingMatches();
    if (Clock::now() >= next_announce && Ready()) {
      transport::ParticipantStatus status;
      status.vehicle = id_;
      status.state = transport::kReady;
      status.certificate = law_->certificate();
      status_writer_->Write(status);
      next_announce = Clock::now() + 100ms;
    }
    participant_->WaitForData(20ms);
  }
  return false;
}

void AgentNode::PublishState(const transport::Measurement& m) {
  if (!state_writer_) return;
  const SharedState shared = law_->Share(ToVector(m.x, n_), m.t);
  transport::VehicleState s;
  s.vehicle = id_;
  s.step = m.step;
  s.t = m.t;
  s.n = static_cast<int32_t>(shared.x.size());  // the method's shared vector: x_i, xbar_i or [y_i; yhat_i]
  CopyTo(shared.x, &s.x);
  if (shared.u0) {
    s.m = m_;
    CopyTo(*shared.u0, &s.u0);
  }
  s.fdir_reports = fdir_reports_published_;
  state_writer_->Write(s);
  hops_.Note(runtime::HopTimes::kStateWritten, s.step, id_);
}

void AgentNode::OnVehiclesLost(const transport::Measurement& m) {
  std::vector<int> lost;
  for (int id : scenario_.VehicleIds())
    if (topology_lost_ & (uint64_t{1} << id)) lost.push_back(id);
  if (scenario_.topology.Switching()) {
    // The graph in force changes with the schedule: the switched design covers every graph.
    spdlog::info("vehicle {}: vehicle(s){} lost under a switching topology: no re-design", id_, List(lost));
    return;
  }
  const supervisor_free::Graph remaining = supervisor_free::WithoutVehicles(scenario::GraphOf(scenario_), lost);
  const bool tree = view_.leader ? supervisor_free::HasSpanningTreeRootedAt(remaining, *view_.leader)
                                 : supervisor_free::HasSpanningTree(remaining);
  if (!tree)
    spdlog::error("vehicle {}: without vehicle(s){} the graph has no spanning tree{}: the team cannot reach consensus", id_,
                  List(lost), view_.leader ? " rooted at the leader" : "");
  if (team_cert_) team_cert_->OnVehiclesLost(remaining, lost);  // no certificate link to a lost vehicle
  if (!fault_monitor_) return;  // the leader designs nothing from the graph
  std::optional<supervisor_free::ReconfigurationResult> result;
  try {
    result = law_->OnTopology(remaining, last_report_ ? last_report_->faults : std::vector<supervisor_free::ActuatorFault>{});
  } catch (const std::exception& e) {
    result = supervisor_free::ReconfigurationResult{};
    result->status = supervisor_free::DesignStatus::kUncertified;
    result->message = e.what();
  }
  fdi::FaultReport report = last_report_.value_or(fdi::FaultReport{});
  report.t_reported = m.t;
  if (result) {  // its rows changed
    const bool certified = result->status == supervisor_free::DesignStatus::kCertified;
    if (certified)
      spdlog::info("vehicle {}: re-designed for the graph without vehicle(s){} at t = {:.3f} s ({} mode, {:.3f} ms), "
                   "certificate max Re eig = {:.5f}", id_, List(lost), m.t, supervisor_free::ToString(result->mode_used),
                   result->solve_ms, result->certificate.margin);
    else
      spdlog::error("vehicle {}: no certified gain for the graph without vehicle(s){} at t = {:.3f} s; keeping the current "
                    "gain ({})", id_, List(lost), m.t, result->message);
    // The same report as after a fault: the loop now in force, with the faults it was designed for.
    WriteFdir(RedesignStatus(m, report, *result));
  }
  // This vehicle's last team decision was dropped (a member fell silent inside it: this loss, in
  // lockstep the step after the held one): it proposes again, to the remaining team, at this step,
  // the step at which every vehicle takes the loss (docs/design/restart.md §5). In ComputeAndPublish,
  // once this step's state is out: the members wait for it before they vote.
  if (law_->team_certifiable() && team_cert_ && last_report_ && last_team_code_ == transport::kTeamDropped) {
    spdlog::info("vehicle {}: its team decision of the faults reported at t = {:.3f} s was dropped; proposing again to the "
                 "team without vehicle(s){}", id_, last_report_->t_reported, List(lost));
    repropose_ = true;
  }
}

void AgentNode::WriteFdir(transport::FdirStatus status) {
  // What the dither cost so far (the commands before this report's step).
  CopyProbeAccount(excitation_, &status);
  if (!replay_) fdir_writer_->Write(status);  // replaying: sent by the previous process
  ++fdir_reports_published_;
  last_fdir_ = status;
  checkpoint_due_ = true;
}

void AgentNode::ReconfigureWithTeam(const transport::Measurement& m, const fdi::FaultReport& report, TeamCertifiable& law) {
  supervisor_free::ReconfigurationResult local;
  TeamDecision d;
  if (replay_) {
    // Replaying: the team's decision is the journal's (the session ran with the previous process).
    if (replay_adoption_ >= replay_->adoptions.size())
      throw RejoinError(fmt::format("agent journal {}: step {}: a team-certified re-design the record does not hold (the "
                                    "journal does not reproduce this vehicle)", JournalPath(state_dir_, id_), m.step));
    const TeamAdoption& a = replay_->adoptions[replay_adoption_++];
    d.adopted = a.ToResult();
    d.code = a.team_code;
    d.margin = a.team_margin;
    d.commit_step = a.commit_step;
    d.reason = "replayed from the journal";
  } else {
    local = law.Design(report);
    // The plant holds at step m.step while the team certifies (it waits for Command(m.step)); this
    // keeps it from declaring this vehicle lost.
    auto keep_alive = [&] {
      transport::ParticipantStatus status;
      status.vehicle = id_;
      status.state = transport::kCertifying;
      status.certificate = law_->certificate();
      status_writer_->Write(status);
    };
    // With actuator limits the transient query starts from this step's consensus error.
    if (team_cert_->WantsError()) team_cert_->SetCurrentError(m.step, law.ConsensusError(InputFor(m, ToVector(m.x, n_))));
    d = team_cert_->Decide(m.step, law.TeamLoop(), local, law.HealthyGain(), keep_alive);
    TeamAdoption adoption = TeamAdoption::Of(d.adopted);
    adoption.team_code = d.code;
    adoption.team_margin = d.margin;
    adoption.commit_step = d.commit_step;
    record_.adoptions.push_back(std::move(adoption));
  }
  last_team_code_ = d.code;
  if (d.commit_step > m.step) {
    // Cooperative: the re-tuned neighbours have sent Command(m.step); everyone switches at the next step.
    spdlog::info("vehicle {}: team decision at t = {:.3f} s acts from step {}: {} ({} team certificates, {:.1f} ms, {} "
                 "messages sent)", id_, report.t_reported, d.commit_step, d.reason, d.evaluations, d.wall_ms, d.messages);
    pending_team_ = PendingTeamAdoption{d, report};
    return;
  }
  law.Adopt(d.adopted);
  const bool certified = d.adopted.status == supervisor_free::DesignStatus::kCertified;
  if (certified)
    spdlog::info("vehicle {}: reconfigured at t = {:.3f} s ({} mode), team certificate max Re eig = {:.5f}: {} "
                 "({} team certificates, {:.1f} ms, {} messages sent)",
                 id_, report.t_reported, supervisor_free::ToString(d.adopted.mode_used), d.margin, d.reason, d.evaluations,
                 d.wall_ms, d.messages);
  else
    spdlog::error("vehicle {}: no team-certified gain for the reported faults at t = {:.3f} s: {} ({} team certificates, "
                  "{:.1f} ms)", id_, report.t_reported, d.reason, d.evaluations, d.wall_ms);
  supervisor_free::ReconfigurationResult reported = d.adopted;
  reported.solve_ms = local.solve_ms;  // the local design's time; the team's is in the log
  WriteTeamReport(m, report, reported, d.margin, d.code, d.evaluations, d.reason, d.stuck);
}

void AgentNode::WriteTeamReport(const transport::Measurement& m, const fdi::FaultReport& report,
                                const supervisor_free::ReconfigurationResult& result, double margin, int32_t code,
                                int evaluations, const std::string& reason, const StuckFigures& stuck) {
  transport::FdirStatus s = RedesignStatus(m, report, result);
  s.team_margin = margin;
  s.team_state = code;
  s.team_evaluations = evaluations;
  s.stuck_choice = stuck.choice;
  s.steady_rate_compensated = stuck.compensated;
  s.steady_rate_uncompensated = stuck.uncompensated;
  transport::SetText(s.team_reason, reason);  // a long reason loses its middle: its end says what is in force
  WriteFdir(s);
}

void AgentNode::ApplyTeamCommits(const transport::Measurement& m) {
  TeamCertifiable* law = law_->team_certifiable();
  if (!team_cert_ || !law) return;
  if (pending_team_ && m.step >= pending_team_->decision.commit_step) {
    const TeamDecision& d = pending_team_->decision;
    law->Adopt(d.adopted);
    spdlog::info("vehicle {}: reconfigured from step {} (t = {:.3f} s), team certificate max Re eig = {:.5f}, links{} "
                 "re-tuned x{:.2f}: {}", id_, m.step, m.t, d.margin, List(d.retuned), d.retune_scale, d.reason);
    WriteTeamReport(m, pending_team_->report, d.adopted, d.margin, d.code, d.evaluations, d.reason, d.stuck);
    pending_team_.reset();
  }
  // A neighbour's proposal that re-tunes this vehicle, committed for this step (replaying: the journal's).
  std::optional<supervisor_free::AgentLoop> loop;
  double margin = 0.0;
  std::string why;
  if (replay_) {
    if (replay_adoption_ < replay_->adoptions.size() && replay_->adoptions[replay_adoption_].team_code == transport::kTeamRetuned) {
      const TeamAdoption& a = replay_->adoptions[replay_adoption_++];
      loop = supervisor_free::AgentLoop{law->TeamLoop().B_eff, a.K};
      margin = a.team_margin;
      why = "re-tuned gain replayed from the journal";
    }
  } else if ((loop = team_cert_->TakeCommitted(m.step, law->TeamLoop()))) {
    const supervisor_free::TeamCertOutcome& o = team_cert_->outcome();
    margin = o.margin;
    why = "gain re-tuned x" + fmt::format("{:.2f}", o.retune_scale) + " by vehicle " + std::to_string(o.proposer) +
          "'s proposal (team margin " + fmt::format("{:+.4f}", o.margin) + "), committed at step " +
          std::to_string(o.commit_step);
    TeamAdoption adoption;
    adoption.certified = true;
    adoption.K = loop->K;
    adoption.team_code = transport::kTeamRetuned;
    adoption.team_margin = margin;
    adoption.commit_step = m.step;
    record_.adoptions.push_back(std::move(adoption));
  }
  if (!loop) return;
  law->AdoptTeamGain(loop->K, margin);
  spdlog::info("vehicle {}: {}", id_, why);
  fdi::FaultReport report = last_report_.value_or(fdi::FaultReport{});
  report.t_reported = m.t;
  supervisor_free::ReconfigurationResult result;
  result.status = supervisor_free::DesignStatus::kCertified;
  result.K = loop->K;
  result.certificate.margin = margin;
  result.certificate.certified = true;
  WriteTeamReport(m, report, result, margin, transport::kTeamRetuned, 0, why);
}

void AgentNode::Reconfigure(const transport::Measurement& m, const fdi::FaultReport& report) {
  // Sets of indistinguishable actuators (chapter 4): the set, and the member when the FDI's dither told it.
  for (const supervisor_free::ActuatorSetFault& f : report.sets)
    spdlog::info("vehicle {}: FDI reports set {{{}}}: {} a = {:.4f}{}{} (t_fault {:.3f} s, reported {:.3f} s)", id_,
                 supervisor_free::SetName(f.actuators), supervisor_free::ToString(f.type), f.effectiveness,
                 f.type == supervisor_free::FaultType::kStuck ? fmt::format(", stuck at {:.4f}", f.stuck_value) : "",
                 f.member ? fmt::format(", member {} (told by the dither)", f.member) : ", member not told", report.t_fault,
                 report.t_reported);
  if (report.probe_time > 0.0)
    spdlog::info("vehicle {}: FDI dither so far: {:.2f} s, energy {:.4g} (input units^2 s, in J through u_feedback), peak {:.4g}",
                 id_, report.probe_time, report.probe_energy, report.probe_peak);
  last_report_ = report;
  supervisor_free::ReconfigurationResult result;
  try {
    if (TeamCertifiable* team = law_->team_certifiable(); team && team_cert_) {
      ReconfigureWithTeam(m, report, *team);
      return;
    }
    result = law_->Reconfigure(report);
  } catch (const RejoinError&) {
    throw;  // a replay that does not reproduce the journal: the rejoin is refused, naming the step
  } catch (const std::exception& e) {
    // A report the design cannot take (every actuator lost: nothing to reconfigure with, or a
    // design that fails) leaves the law untouched: the gain in force stays, reported uncertified.
    result = supervisor_free::ReconfigurationResult{};
    result.status = supervisor_free::DesignStatus::kUncertified;
    result.message = e.what();
  }
  const bool certified = result.status == supervisor_free::DesignStatus::kCertified;
  if (certified)
    spdlog::info("vehicle {}: reconfigured at t = {:.3f} s ({} mode, {:.3f} ms), certificate max Re eig = {:.5f}", id_,
                 report.t_reported, supervisor_free::ToString(result.mode_used), result.solve_ms, result.certificate.margin);
  else
    spdlog::error("vehicle {}: no certified gain for the reported faults at t = {:.3f} s; keeping the current gain ({})", id_,
                  report.t_reported, result.message);
  WriteFdir(RedesignStatus(m, report, result));
}

transport::FdirStatus AgentNode::RedesignStatus(const transport::Measurement& m, const fdi::FaultReport& report,
                                                const supervisor_free::ReconfigurationResult& result) const {
  // The report carries the loop now in force: the new one (applied from this step's command) or the old.
  const bool certified = result.status == supervisor_free::DesignStatus::kCertified;
  transport::FdirStatus s = runtime::FdirHeader(id_, m, certified ? transport::kFdirReconfigured : transport::kFdirUncertified,
                                                runtime::FdiModeCode(fault_monitor_->mode()), m_, law_->Loop());
  runtime::PackFaults(report, &s);
  s.t_reconfigured = certified ? report.t_reported : std::nan("");
  s.solve_ms = result.solve_ms;
  if (certified) s.design_mode = runtime::DesignModeCode(result.mode_used);
  s.certified = certified ? 1 : 0;
  return s;
}

Eigen::VectorXd AgentNode::SharedOf(const transport::VehicleState& s) const {
  if (s.n < 0 || static_cast<size_t>(s.n) > s.x.size())
    throw std::invalid_argument("vehicle " + std::to_string(id_) + ": the state shared by vehicle " +
                                std::to_string(s.vehicle) + " has n = " + std::to_string(s.n) + " (0 to " +
                                std::to_string(s.x.size()) + ")");
  return ToVector(s.x, static_cast<int>(s.n));
}

LawInput AgentNode::InputFor(const transport::Measurement& m, const Eigen::VectorXd& x) const {
  // The state of step k of each source (lockstep) or the newest one (realtime).
  auto state_of = [&](int source) { return lockstep_ ? inbox_.StateAt(source, m.step) : inbox_.Newest(source); };
  LawInput in;
  in.t = m.t;
  in.x = x;
  const Neighbourhood& hood = inbox_.neighbourhood();
  if (view_.leader && *view_.leader != id_) {
    if (const transport::VehicleState* s = state_of(*view_.leader)) {
      if (hood.pinned) in.x_leader = SharedOf(*s);
      in.u0 = ToVector(s->u0, m_);
    }
  }
  // Each sender's vector has the size its own model and method give it (heterogeneous teams).
  for (int j : hood.in_neighbours)
    if (const transport::VehicleState* s = state_of(j)) in.neighbours.push_back(SharedOf(*s));
  return in;
}

void AgentNode::ComputeAndPublish(const transport::Measurement& m) {
  const Eigen::VectorXd x = ToVector(m.x, n_);
  record_.measurement = m;
  if (fault_monitor_) {
    // Neighbours' reports first: a re-design at this step uses the loops they reported before it.
    std::vector<transport::FdirStatus> reports;
    if (replay_) {
      reports = replay_->neighbour_reports;
      for (const transport::FdirStatus& s : reports) inbox_.CountTaken(s.vehicle, 1);
    } else {
      reports = inbox_.TakeFdir(lockstep_ ? std::optional<long>(m.step) : std::nullopt);
      record_.neighbour_reports = reports;
    }
    for (const transport::FdirStatus& s : reports) {
      // Detection and isolation reports are news, not a new loop: only a certified gain changes it.
      if (s.event != transport::kFdirReconfigured || s.n != scenario_.ModelOf(s.vehicle).n()) continue;
      law_->OnNeighbourLoop(s.vehicle, runtime::NeighbourLoopOf(s, scenario_.ModelOf(s.vehicle).B));
      spdlog::info("vehicle {}: neighbour {} reports a reconfigured loop (t = {:.3f} s)", id_, s.vehicle, s.t);
    }
    if (std::exchange(repropose_, false)) {  // after a loss (OnVehiclesLost): the dropped decision again
      fdi::FaultReport report = *last_report_;
      report.t_reported = m.t;
      ReconfigureWithTeam(m, report, *law_->team_certifiable());
    }
    if (!FdiAfterCommand()) {
      // Lockstep: the FDI of step k, run while the neighbours' states travel (ObserveEarly), or now.
      FaultMonitorOutput found = early_ && early_->first == m.step ? std::move(early_->second) : Observe(m, x);
      early_.reset();
      Act(m, found);
    } else {
      Act(m, fdi_worker_->Take());  // realtime: what the FDI thread found since the last step
    }
  }
  record_.input = replay_ ? replay_->input : InputFor(m, x);
  // The team certificate's same-step barrier: this vehicle's FDI of m.step has run (a proposal of its
  // own at this step was decided in Act); the sessions made at this step may have its vote. With
  // actuator limits a transient query of this step starts from this step's consensus error.
  if (team_cert_) {
    if (team_cert_->WantsError()) team_cert_->SetCurrentError(m.step, law_->team_certifiable()->ConsensusError(record_.input));
    team_cert_->StepReady(m.step);
  }
  ControlOutput out = law_->Step(record_.input);
  if (fault_monitor_) {
    const Eigen::VectorXd probe = fdi_worker_ ? fdi_worker_->Probe(m.t, m_) : fault_monitor_->Probe(m.t, m_);
    out.u += probe;
    out.u_feedback += probe;
    excitation_.Add(probe, scenario_.timing.control_period);
  }
  if (!replay_) {
    // Step m.step + 1's readers exist, and are matched, before the plant can start that step.
    UpdateSubscriptions(m.step + 1);
    AwaitMatched(m.step + 1);
    ConfirmPendingMatches();
  }
  transport::Command c;
  c.vehicle = id_;
  c.step = m.step;
  c.m = m_;
  CopyTo(out.u, &c.u);
  transport::Telemetry t;
  t.vehicle = id_;
  t.step = m.step;
  t.t = m.t;
  t.n = static_cast<int32_t>(out.e.size());  // the method's error: n (consensus) or the output's size (ch6)
  CopyTo(out.e, &t.e);
  t.m = m_;
  CopyTo(out.u, &t.u);
  CopyTo(out.u_feedback, &t.u_feedback);
  CopyProbeAccount(excitation_, &t);
  if (replay_) {
    // The replayed step must give the command the previous process sent, bit for bit.
    if (c.u != replay_->command.u || fdir_reports_published_ != replay_->fdir_reports)
      throw RejoinError(fmt::format("agent journal {}: step {}: the replayed {} differs from the previous process's (the "
                                    "journal does not reproduce this vehicle)", JournalPath(state_dir_, id_), m.step,
                                    c.u != replay_->command.u ? "command" : "FDIR report count"));
  } else {
    Commit(c, t);  // on disk before the command is on the wire
    command_writer_->Write(c);
    hops_.Note(runtime::HopTimes::kCommandWritten, c.step, id_);
  }
  if (fdi_worker_) {
    // Realtime, estimator: the command is on the wire; the FDI thread takes this step (and the ones
    // skipped before it, first) and what it finds acts on the first command after that (fdi_worker.h).
    fdi_worker_->Post(std::exchange(fdi_skipped_, SkippedMeasurements{}), m);
  }
  // Telemetry is for the monitor only: a dead or stalled monitor costs samples, never the mission.
  if (!replay_ && !telemetry_writer_->TryWrite(t) && telemetry_dropped_++ == 0)
    spdlog::warn("vehicle {}: telemetry of step {} dropped: the monitor does not take it (dead or stalled?)", id_, m.step);
  inbox_.Prune(m.step);  // earlier steps are never needed again
}

FaultMonitorOutput AgentNode::Observe(const transport::Measurement& m, const Eigen::VectorXd& x) {
  const auto start = Clock::now();
  // The thread clock is a system call (no vDSO): read only when the benchmark records (hops_.on()).
  const double cpu_start = hops_.on() ? runtime::ThreadCpuSeconds() : 0.0;
  std::vector<transport::FaultApplied> records;
  if (replay_) {
    records = replay_->fault_records;
    inbox_.CountFaultRecordsTaken(static_cast<int32_t>(records.size()));
  } else {
    records = inbox_.TakeFaultRecords(m.faults_applied);
    record_.fault_records = records;
  }
  FaultMonitorOutput found = fault_monitor_->Observe(m, x, records);
  if (hops_.on()) fdi_cpu_seconds_ += runtime::ThreadCpuSeconds() - cpu_start;
  fdi_time_ += Clock::now() - start;
  fdi_max_ = std::max<std::chrono::nanoseconds>(fdi_max_, Clock::now() - start);
  return found;
}

void AgentNode::ObserveEarly(const transport::Measurement& m) {
  // The estimator needs only this vehicle's measurement and its previous command: in lockstep it
  // runs before the neighbours' states are in, with the same inputs and so the same outputs as
  // when it ran after them; ComputeAndPublish applies the result where it always did.
  if (!lockstep_ || !fault_monitor_ || fault_monitor_->NeedsFaultLog()) return;  // see FdiAfterCommand
  early_.emplace(m.step, Observe(m, ToVector(m.x, n_)));
}

void AgentNode::Act(const transport::Measurement& m, const FaultMonitorOutput& found) {
  for (const fdi::FdiEvent& event : found.news) {
    const int32_t kind = event.kind == fdi::FdiEvent::Kind::kDetected  ? transport::kFdirDetected
                         : event.kind == fdi::FdiEvent::Kind::kCleared ? transport::kFdirCleared
                                                                       : transport::kFdirIsolated;
    transport::FdirStatus s = runtime::FdirHeader(id_, m, kind, runtime::FdiModeCode(fault_monitor_->mode()), m_, law_->Loop());
    runtime::PackChannels(found.channels, &s);
    s.t_fault = event.status.t_fault_start;
    s.t_detected = event.status.t_detected;
    s.certified = 1;  // the gain in force is still the certified one
    WriteFdir(s);
    spdlog::info("vehicle {}: FDI {} actuator {} at t = {:.3f} s ({}, confidence {:.2f})", id_, fdi::ToString(event.kind),
                 event.set.empty() ? std::to_string(event.actuator) : "set {" + supervisor_free::SetName(event.set) + "}", event.t,
                 fdi::ToString(event.status.state), event.status.confidence);
  }
  for (const fdi::DataGap& gap : found.gaps)
    spdlog::warn("vehicle {}: FDI data gap {:.3f}-{:.3f} s ({}): nothing concluded from it, detection resumes after it", id_,
                 gap.t_begin, gap.t_end, gap.reason);
  if (found.report) Reconfigure(m, *found.report);
}

void AgentNode::SayAlive() {
  if (!lockstep_) return;
  const auto now = Clock::now();
  if (now - alive_sent_ < kAliveAfter) return;
  transport::ParticipantStatus status;
  status.vehicle = id_;
  status.state = transport::kAlive;
  status_writer_->Write(status);
  alive_sent_ = now;
}

void AgentNode::TakeRunStatus() {
  transport::RunStatus run;
  while (run_reader_->Take(&run)) {
    plant_watch_.Heard();
    if (run.state == transport::kFinished) exit_code_ = exit_code::kOk;
    if (run.state == transport::kAborted) exit_code_ = exit_code::kFailed;
    if (run.state == transport::kRunning || run.state == transport::kHeld)
      for (int source : inbox_.DropLost(run.lost_mask & ~(uint64_t{1} << id_)))
        spdlog::warn("vehicle {}: neighbour {} was declared lost by the plant (at step {}); dropped", id_, source, run.step);
  }
}

bool AgentNode::PlantLost() {
  TakeRunStatus();  // a status that waited in the reader (a long re-design meanwhile) is a sign of life
  if (!plant_watch_.Lost()) return false;
  if (!plant_lost_logged_)
    spdlog::error("vehicle {}: the plant is lost: no run status for {:.2f} s; stopping", id_, plant_watch_.silent_seconds());
  plant_lost_logged_ = true;
  return true;
}

int AgentNode::Run() {
  if (resend_) {
    if (!Rejoin()) return exit_code_ >= 0 ? exit_code_ : exit_code::kFailed;
  } else if (!Handshake()) {
    spdlog::error("vehicle {}: the run did not start (aborted or interrupted)", id_);
    return exit_code::kFailed;
  }
  // Lockstep: a neighbour's state is waited for until the plant declares it lost (it is silent for
  // lost_timeout: the lost mask comes at once on RunStatus) and a margin more for that news; a
  // stall shorter than lost_timeout changes nothing. Only a state that never comes while its
  // sender lives (a lost sample) is skipped, at that step only.
  const runtime::ProcessUsage usage_start = runtime::ProcessUsage::Now();
  const auto neighbour_timeout = lockstep_ ? Seconds(scenario_.timing.lost_timeout + kLossNoticeMargin)
                                           : Seconds(0.5 * scenario_.timing.control_period / scenario_.timing.warp);
  while (exit_code_ < 0) {
    if (runtime::ShutdownRequested()) return exit_code::kFailed;
    if (PlantLost()) return exit_code::kFailed;
    if (neighbour_set_reader_) {  // a pending switch can arrive while no step is under way (plant held)
      Drain();
      ConfirmPendingMatches();
    }
    TakeRunStatus();
    transport::Measurement m;
    while (measurement_reader_->Take(&m)) {
      // A step already taken is dropped: after a rejoin, one the previous process computed, or the
      // current one twice (the plant repeats it on kRejoined, and a Cyclone writer hands a new Fast
      // DDS reader its history too: computed twice, the law's states would advance twice).
      if (m.step <= taken_step_) continue;
      taken_step_ = m.step;
      hops_.Note(runtime::HopTimes::kMeasurementTaken, m.step, id_);  // the first take of a step only
      if (!rejoin_confirmed_) {
        rejoin_confirmed_ = true;
        spdlog::info("vehicle {}: rejoined: the plant's measurement of step {} is here", id_, m.step);
      }
      newest_measurement_step_ = std::max<long>(newest_measurement_step_, m.step);
      pending_.push_back(m);
    }
    // Rejoined: the plant sends the current measurement again on each announcement (a volatile
    // sample can precede the plant's match of this new reader).
    if (!rejoin_confirmed_ && Clock::now() - rejoin_sent_ >= kAliveAfter) AnnounceRejoin();
    // Team certificate: answer the sessions of other vehicles (the plant holds while one runs).
    if (team_cert_) team_cert_->Service(newest_measurement_step_ - 1, law_->team_certifiable()->TeamLoop());
    // In realtime a backlog is stale: act on the newest measurement only. The FDI still sees every
    // skipped one, after the next command is out (SkippedMeasurements says why).
    while (!lockstep_ && pending_.size() > 1) {
      if (FdiAfterCommand()) fdi_skipped_.Skip(std::move(pending_.front()));
      pending_.pop_front();
    }
    while (!pending_.empty()) {
      const transport::Measurement& current = pending_.front();
      if (current.lost_mask & (uint64_t{1} << id_)) {
        spdlog::error("vehicle {}: the plant declared this vehicle lost; stopping", id_);
        return exit_code::kDeclaredLost;
      }
      for (int source : inbox_.DropLost(current.lost_mask))
        spdlog::warn("vehicle {}: neighbour {} was declared lost by the plant; dropped", id_, source);
      // Before this step's state goes out: its FDIR report count covers a re-design for the loss.
      if (const uint64_t others = current.lost_mask & ~(uint64_t{1} << id_); others != topology_lost_) {
        topology_lost_ = others;
        OnVehiclesLost(current);
      }
      if (team_cert_ && state_published_step_ < current.step) {
        // A session that re-tunes this vehicle from this step: its decision first (the plant moved on).
        if (team_cert_->Holds(current.step)) break;
        ApplyTeamCommits(current);
      }
      if (state_published_step_ < current.step) {
        PublishState(current);
        state_published_step_ = current.step;
        waiting_since_ = Clock::now();
        ObserveEarly(current);
      }
      Drain();
      ConfirmPendingMatches();
      const StepGaps gaps = inbox_.Gaps(current);
      if (inbox_.TakeNeighbourhoodChange()) {
        const Neighbourhood& hood = inbox_.neighbourhood();
        spdlog::info("vehicle {}: graph {} in force from step {}: in-neighbours{}{}", id_, hood.graph_seq, current.step,
                     List(hood.in_neighbours), hood.pinned ? ", pinned" : "");
      }
      if (!gaps.complete()) {
        if (Clock::now() - *waiting_since_ < neighbour_timeout) {  // wait for more data
          if (Clock::now() - *waiting_since_ >= kAliveAfter) SayAlive();
          break;
        }
        if (gaps.graph)
          spdlog::warn("vehicle {}: no neighbour set for graph {} at step {}; keeping graph {}", id_, current.graph_seq,
                       current.step, inbox_.neighbourhood().graph_seq);
        if (gaps.fault_log)
          spdlog::warn("vehicle {}: the plant's fault-log record(s) announced by the measurement of step {} never arrived "
                       "within {:.2f} s; the oracle FDI goes on without them", id_, current.step,
                       std::chrono::duration<double>(neighbour_timeout).count());
        if (lockstep_)
          for (const auto& [source, count] : inbox_.GiveUpMissingReports(current.step))
            spdlog::warn("vehicle {}: {} FDIR report(s) of neighbour {} announced by its state of step {} never arrived "
                         "within {:.2f} s (published before this process's reader matched it?); not applied", id_, count,
                         source, current.step, std::chrono::duration<double>(neighbour_timeout).count());
        if (lockstep_)
          for (int source : inbox_.SkipMissing(current.step))
            spdlog::warn("vehicle {}: no state from neighbour {} for step {} within {:.2f} s, and the plant has not declared "
                         "it lost; computed without it at this step (waited for again from the next)", id_, source,
                         current.step, std::chrono::duration<double>(neighbour_timeout).count());
      }
      // The plant says which command it held over the last step: an older one than the last sent
      // means that command came late (realtime), or was rejected.
      if (current.held_step >= 0 && current.held_step < current.step - 1) ++late_commands_;
      neighbour_wait_ += Clock::now() - *waiting_since_;
      const auto compute_start = Clock::now();
      ComputeAndPublish(current);
      compute_time_ += Clock::now() - compute_start;
      ++steps_computed_;
      pending_.pop_front();
    }
    if (exit_code_ >= 0) break;
    // At most 100 ms: the plant's liveliness and the alive signal are looked at meanwhile.
    const auto wait = pending_.empty() ? std::chrono::nanoseconds(100ms)
                                       : std::clamp<std::chrono::nanoseconds>(neighbour_timeout - (Clock::now() - *waiting_since_), 0ns, 100ms);
    participant_->WaitForData(wait);
  }
  const runtime::ProcessUsage usage_used = runtime::ProcessUsage::Now() - usage_start;
  command_writer_->WaitForAcknowledgments(5s);
  if (fdir_writer_) {
    // A restarted neighbour's previous process, or a lost one's, left its report reader matched (until
    // its DDS lease expires), and it never acknowledges: with more readers than the listeners and the
    // monitor, or a vehicle lost, one may be dead, and the live ones (which acknowledge within
    // milliseconds) get 1 s, not 5 s, so that the run does not end 5 s late after every restart or
    // loss. Switching: the listeners are not known here.
    const bool dead_reader = topology_lost_ != 0 || (!neighbour_set_reader_ && fdir_writer_->MatchedReaders() > view_.listeners + 1);
    fdir_writer_->WaitForAcknowledgments(dead_reader ? 1s : 5s);
  }
  telemetry_writer_->WaitForAcknowledgments(5s);
  if (team_cert_) {
    const TeamCertTiming& tc = team_cert_->timing();
    spdlog::info("vehicle {}: team certificates proposed {}, wall per certificate mean {:.2f} ms, max {:.2f} ms; "
                 "protocol messages sent as proposer {}; DDS samples written {}",
                 id_, tc.sessions, tc.sessions ? tc.wall_ms_total / static_cast<double>(tc.sessions) : 0.0, tc.wall_ms_max,
                 tc.messages_total, tc.chunks_sent);
  }
  if (fdi_worker_) {
    fdi_time_ = fdi_worker_->busy();
    fdi_max_ = fdi_worker_->longest();
    if (!fdi_worker_->lowered_priority())
      spdlog::warn("vehicle {}: the FDI thread's priority could not be lowered; it competed with the commands", id_);
  }
  const double steps = std::max<double>(1.0, static_cast<double>(steps_computed_));
  std::string per_source;
  for (const auto& [source, count] : samples_from_) per_source += " " + std::to_string(source) + ":" + std::to_string(count);
  spdlog::info("vehicle {}: state samples taken per source (id:count){}", id_, per_source.empty() ? " none" : per_source);
  if (neighbour_set_reader_)
    spdlog::info("vehicle {}: state samples received {}, from vehicles not in-neighbours (current or announced) {}; "
                 "readers created {}, removed {}; history retransmitted to a new reader (discarded) {}",
                 id_, states_received_, foreign_states_, readers_created_, readers_removed_, historical_states_);
  spdlog::info("vehicle {}: run {}; commands held late by the plant {}; timing per step: wait for neighbours {:.1f} us, "
               "control and publish {:.1f} us; FDI {:.1f} us{}", id_, exit_code_ == exit_code::kOk ? "finished" : "aborted",
               late_commands_,
               std::chrono::duration<double, std::micro>(neighbour_wait_).count() / steps,
               std::chrono::duration<double, std::micro>(compute_time_).count() / steps,
               std::chrono::duration<double, std::micro>(fdi_time_).count() / steps,
               fdi_worker_ || !hops_.on() ? "" : fmt::format(" (its own CPU {:.1f} us)", 1e6 * fdi_cpu_seconds_ / steps));
  spdlog::info("vehicle {}: {}", id_, runtime::PerStepText(usage_used, steps_computed_));
  if (std::string error; !hops_.Write(&error)) spdlog::warn("vehicle {}: hop times: {}", id_, error);
  if (fault_monitor_)
    spdlog::info("vehicle {}: longest FDI call {:.2f} ms (wall; realtime: on its own thread, with the skipped steps it caught up on)", id_,
                 std::chrono::duration<double, std::milli>(fdi_max_).count());
  return exit_code_;
}

void AgentNode::Persist(const std::string& out_dir, bool rejoin) {
  state_dir_ = out_dir;
  who_ = {id_, participant_->run_id(), n_, m_};
  if (!rejoin) {
    journal_ = std::make_unique<StepJournal>(JournalPath(out_dir, id_), who_);
    checkpointer_ = std::make_unique<CheckpointWriter>(StatePath(out_dir, id_));
    spdlog::info("vehicle {}: persisting its steps in {} (checkpoint {})", id_, JournalPath(out_dir, id_), StatePath(out_dir, id_));
    return;
  }
  const AgentCheckpoint checkpoint = ReadCheckpoint(StatePath(out_dir, id_), who_);
  const JournalContents journal = ReadJournal(JournalPath(out_dir, id_), who_);
  if (static_cast<long>(journal.steps.size()) < checkpoint.records ||
      journal.steps[static_cast<size_t>(checkpoint.records - 1)].measurement.step != checkpoint.step)
    throw RejoinError(fmt::format("agent journal {}: holds {} steps, but the state file {} covers {} steps up to step {}",
                                  JournalPath(out_dir, id_), journal.steps.size(), StatePath(out_dir, id_), checkpoint.records,
                                  checkpoint.step));
  if (journal.torn_bytes > 0)
    spdlog::warn("vehicle {}: the journal's last record was torn ({} bytes, the process died inside its write): dropped; "
                 "its command was never sent", id_, journal.torn_bytes);
  const auto start = Clock::now();
  Replay(journal, checkpoint);
  spdlog::info("vehicle {}: rebuilt from {}: replayed {} steps (up to step {}) in {:.3f} s; the state of step {} equals "
               "the state file's", id_, JournalPath(out_dir, id_), journal.steps.size(), journal.steps.back().measurement.step,
               std::chrono::duration<double>(Clock::now() - start).count(), checkpoint.step);
  resend_ = journal.steps.back();
  journal_ = std::make_unique<StepJournal>(JournalPath(out_dir, id_), journal.bytes);
  journal_->set_records(static_cast<long>(journal.steps.size()));
  checkpointer_ = std::make_unique<CheckpointWriter>(StatePath(out_dir, id_));
}

void AgentNode::Commit(const transport::Command& c, const transport::Telemetry& t) {
  if (!journal_) {
    record_ = JournalStep{};  // not persisting: nothing is kept from step to step
    return;
  }
  record_.command = c;
  record_.telemetry = t;
  record_.fdir_reports = fdir_reports_published_;
  if (neighbour_set_reader_) {
    // Switching: what it follows of the graph, when it changed (neighbour sets, readers, counts).
    FollowedTopology now{inbox_.Followed(), {reader_from_step_.begin(), reader_from_step_.end()}};
    if (!followed_ || *followed_ != now) record_.followed = followed_ = std::move(now);
  }
  record_.wall_unix_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(
                             std::chrono::system_clock::now().time_since_epoch()).count();
  journal_->Append(record_);
  const long step = record_.measurement.step;
  record_ = JournalStep{};
  if (checkpoint_due_ || Clock::now() - checkpoint_at_ >= kCheckpointPeriod) WriteCheckpointNow(step);
}

void AgentNode::WriteCheckpointNow(long step) {
  AgentCheckpoint c;
  c.who = who_;
  c.step = step;
  c.records = journal_->records();
  c.fdir_reports = fdir_reports_published_;
  c.lost_mask = topology_lost_;
  const runtime::LoopInForce loop = law_->Loop();
  c.K = loop.K;
  c.certificate = loop.certificate;
  c.last_report = last_fdir_;
  checkpointer_->Submit(std::move(c));  // written by its own thread (an fsync can take seconds)
  checkpoint_at_ = Clock::now();
  checkpoint_due_ = false;
  if (const std::string problem = checkpointer_->TakeError(); !problem.empty())
    spdlog::error("vehicle {}: {}; a restart would rejoin from an older checkpoint", id_, problem);
}

void AgentNode::Replay(const JournalContents& journal, const AgentCheckpoint& checkpoint) {
  const std::string file = JournalPath(state_dir_, id_);
  std::map<int, std::vector<transport::FdirStatus>> taken;  // per neighbour, the reports applied
  for (size_t i = 0; i < journal.steps.size(); ++i) {
    const JournalStep& r = journal.steps[i];
    for (const transport::FdirStatus& f : r.neighbour_reports) taken[f.vehicle].push_back(f);
    replay_ = &r;
    replay_adoption_ = 0;
    const transport::Measurement& m = r.measurement;
    inbox_.DropLost(m.lost_mask);
    if (const uint64_t others = m.lost_mask & ~(uint64_t{1} << id_); others != topology_lost_) {
      topology_lost_ = others;
      OnVehiclesLost(m);
    }
    ApplyTeamCommits(m);   // a cooperative decision of an earlier step acts from this one
    ComputeAndPublish(m);  // replay_ set: nothing is sent, the journal's inputs are used
    if (r.followed) followed_ = r.followed;
    if (replay_adoption_ != r.adoptions.size())
      throw RejoinError(fmt::format("agent journal {}: step {}: {} team decisions recorded, {} replayed", file, m.step,
                                    r.adoptions.size(), replay_adoption_));
    if (static_cast<long>(i) + 1 != checkpoint.records) continue;
    // The state file's step: the rebuilt agent must hold exactly the persisted state.
    const runtime::LoopInForce loop = law_->Loop();
    std::string differs;
    if (loop.K.rows() != checkpoint.K.rows() || loop.K.cols() != checkpoint.K.cols() || loop.K != checkpoint.K) differs = "gain K";
    else if (loop.certificate != checkpoint.certificate) differs = "certificate";
    else if (fdir_reports_published_ != checkpoint.fdir_reports) differs = "fdir_reports";
    else if (topology_lost_ != checkpoint.lost_mask) differs = "lost_mask";
    else if (last_fdir_.has_value() != checkpoint.last_report.has_value()) differs = "last_report";
    else if (last_fdir_) {
      const transport::FdirStatus &a = *last_fdir_, &b = *checkpoint.last_report;
      const bool same_margin = a.team_margin == b.team_margin || (std::isnan(a.team_margin) && std::isnan(b.team_margin));
      bool same = a.event == b.event && a.step == b.step && a.t == b.t && a.certified == b.certified &&
                  a.design_mode == b.design_mode && a.team_state == b.team_state && same_margin;
      for (int k = 0; k < m_; ++k)
        same = same && a.fault_type[static_cast<size_t>(k)] == b.fault_type[static_cast<size_t>(k)] &&
               a.effectiveness[static_cast<size_t>(k)] == b.effectiveness[static_cast<size_t>(k)];
      if (!same) differs = "last_report";
    }
    if (!differs.empty())
      throw RejoinError(fmt::format("agent state file {}: after replaying {} journal steps (to step {}) the agent's {} differs "
                                    "from the state file's: the journal does not reproduce it",
                                    StatePath(state_dir_, id_), checkpoint.records, checkpoint.step, differs));
  }
  replay_ = nullptr;
  record_ = JournalStep{};
  early_.reset();
  if (neighbour_set_reader_) {
    if (!followed_)
      throw RejoinError(fmt::format("agent journal {}: no record holds the neighbour sets this vehicle followed (a "
                                    "switching topology)", file));
    RestoreFollowed(*followed_, journal.steps.back().measurement.step);
  }
  // The neighbours' report writers hand the new readers every report again (transient-local).
  for (auto& [source, reports] : taken) inbox_.TakenBefore(source, std::move(reports));
  // So does the plant's fault log (an oracle FDI's records): the ones the previous process took are skipped.
  inbox_.SkipFaultRecordsTaken();
}

void AgentNode::RestoreFollowed(const FollowedTopology& f, long last) {
  try {
    inbox_.Restore(f.inbox);
  } catch (const std::invalid_argument& e) {
    throw RejoinError(fmt::format("agent journal {}: the neighbour sets followed: {}", JournalPath(state_dir_, id_), e.what()));
  }
  inbox_.DropLost(topology_lost_);
  reader_from_step_ = {f.reader_from_step.begin(), f.reader_from_step.end()};
  auto listed = [](const std::vector<int>& ids, int j) { return std::find(ids.begin(), ids.end(), j) != ids.end(); };
  std::erase_if(state_readers_, [&](const auto& entry) { return !listed(f.inbox.states, entry.first); });
  std::erase_if(fdir_readers_, [&](const auto& entry) { return !listed(f.inbox.fdir, entry.first); });
  for (int j : f.inbox.states)
    if (!state_readers_.count(j))
      state_readers_[j] = participant_->CreateReader<transport::VehicleState>(transport::StateTopic(j));
  for (int j : f.inbox.fdir)
    if (!fdir_readers_.count(j)) fdir_readers_[j] = participant_->CreateReader<transport::FdirStatus>(transport::FdirStatusTopic(j));
  subscribed_for_ = last + 1;  // the previous process subscribed for the next step before its command
  const NeighbourSet* in_force = inbox_.tracker().InForce();
  spdlog::info("vehicle {}: follows graph {} as the previous process left it after step {}: in-neighbours{}{}; "
               "subscribed to{}", id_, in_force ? in_force->seq : -1, last, List(inbox_.neighbourhood().in_neighbours),
               inbox_.neighbourhood().pinned ? ", pinned" : "", List(f.inbox.states));
}

void AgentNode::AnnounceRejoin() {
  transport::ParticipantStatus status;
  status.vehicle = id_;
  status.state = transport::kRejoined;
  status.graph_seq = static_cast<int32_t>(rejoin_step_);
  status.certificate = law_->certificate();
  status_writer_->Write(status);
  rejoin_sent_ = alive_sent_ = Clock::now();
}

bool AgentNode::Rejoin() {
  // The previous process is gone; in lockstep the plant waits for this vehicle's command (up to
  // lost_timeout of silence, kept alive meanwhile) and its listeners for its state.
  const auto deadline = Clock::now() + Seconds(scenario_.timing.lost_timeout);
  bool running = false;
  uint64_t lost = 0;
  // Ready() without the vehicles the plant has declared lost (their processes are gone).
  auto ready = [&] {
    const int lost_count = std::popcount(lost & ~(uint64_t{1} << id_));
    if (measurement_reader_->MatchedWriters() < 1 || run_reader_->MatchedWriters() < 1) return false;
    for (const auto& [source, reader] : state_readers_)
      if (!(lost & (uint64_t{1} << source)) && reader->MatchedWriters() < 1) return false;
    for (const auto& [source, reader] : fdir_readers_)
      if (!(lost & (uint64_t{1} << source)) && reader->MatchedWriters() < 1) return false;
    // Switching: the listeners now are not step 0's (view_.listeners), and no vehicle knows
    // another's neighbour set; a listener matched late still gets the newest states (transient-local).
    const int listeners = neighbour_set_reader_ ? 0 : view_.listeners - lost_count;
    if (state_writer_ && state_writer_->MatchedReaders() < listeners) return false;
    if (fdir_writer_ && fdir_writer_->MatchedReaders() < listeners + 1) return false;
    if (fault_log_reader_ && fault_log_reader_->MatchedWriters() < 1) return false;
    // A team-certificate session held at the current step is run again for this vehicle (restart.md §5):
    // its links' chunks must reach it.
    if (team_cert_ && !team_cert_->Matched(lost)) return false;
    return command_writer_->MatchedReaders() >= 1 && telemetry_writer_->MatchedReaders() >= 1 &&
           status_writer_->MatchedReaders() >= 1;
  };
  while (!runtime::ShutdownRequested()) {
    transport::RunStatus run;
    while (run_reader_->Take(&run)) {
      plant_watch_.Heard();
      if (run.state == transport::kFinished || run.state == transport::kAborted) {
        spdlog::error("vehicle {}: cannot rejoin: the run has {}", id_, run.state == transport::kFinished ? "finished" : "been aborted");
        return false;
      }
      lost |= run.lost_mask;
      if (run.lost_mask & (uint64_t{1} << id_)) {
        spdlog::error("vehicle {}: cannot rejoin: the plant declared this vehicle lost (at step {} or before): a lost "
                      "vehicle does not rejoin, its neighbours re-designed for the graph without it", id_, run.step);
        exit_code_ = exit_code::kDeclaredLost;
        return false;
      }
      running = running || run.state == transport::kRunning || run.state == transport::kHeld;
    }
    if (plant_watch_.Lost()) {
      spdlog::error("vehicle {}: cannot rejoin: no run status from the plant for {:.2f} s", id_, plant_watch_.silent_seconds());
      return false;
    }
    Drain();
    SayAlive();
    if (running && ready()) break;
    if (Clock::now() > deadline) {
      spdlog::error("vehicle {}: cannot rejoin: {} within lost_timeout = {} s", id_,
                    running ? "not every endpoint matched" : "no running plant heard", scenario_.timing.lost_timeout);
      return false;
    }
    participant_->WaitForData(20ms);
  }
  if (runtime::ShutdownRequested()) return false;
  for (int source : inbox_.DropLost(lost & ~(uint64_t{1} << id_)))
    spdlog::warn("vehicle {}: neighbour {} was declared lost by the plant while this vehicle was out; dropped", id_, source);
  const long last = resend_->measurement.step;
  rejoin_step_ = last + 1;
  taken_step_ = last;
  state_published_step_ = last;
  newest_measurement_step_ = last;
  rejoin_confirmed_ = false;
  AnnounceRejoin();
  // The last step's command and telemetry again: the previous process may have died before
  // sending them (the journal record goes first); a duplicate is ignored by the plant (a step
  // already integrated) and overwrites the same values at the monitor.
  command_writer_->Write(resend_->command);
  telemetry_writer_->TryWrite(resend_->telemetry);
  const double outage = static_cast<double>(std::chrono::duration_cast<std::chrono::nanoseconds>(
                            std::chrono::system_clock::now().time_since_epoch()).count() - resend_->wall_unix_ns) * 1e-9;
  spdlog::info("vehicle {}: rejoining at step {} ({:.3f} s after the previous process committed step {}), fdir reports {}",
               id_, rejoin_step_, outage, last, fdir_reports_published_);
  resend_.reset();
  return true;
}

}  // namespace fdir::agent
