#include "fdir/sim_plant/plant_node.h"
#include "fdir/sim_plant/realtime_schedule.h"

#include <algorithm>
#include <cmath>
#include <thread>

#include <spdlog/spdlog.h>

#include "fdir/runtime/conversions.h"
#include "fdir/runtime/exit_codes.h"
#include "fdir/runtime/process_usage.h"
#include "fdir/runtime/shutdown.h"
#include "fdir/runtime/wire_codec.h"
#include "fdir/scenario/graph_in_force.h"
#include "fdir/sim_plant/fault_validation.h"
#include "fdir/transport/text_field.h"
#include "fdir/transport/topics.h"

namespace fdir::sim_plant {
namespace {

using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;
using runtime::CopyTo;
using runtime::Seconds;

// ParticipantStatus.vehicle of the graph_switcher process (graph_switcher/ owns the name).
constexpr int32_t kGraphSwitcherParticipantId = -2;

}  // namespace

PlantNode::PlantNode(const scenario::Scenario& scenario, transport::Participant* participant)
    : scenario_(scenario), participant_(participant), plant_(scenario), steps_total_(scenario.timing.Steps()),
      hops_("sim_plant", 2 * static_cast<std::size_t>(steps_total_ + 1) * scenario.vehicles.size()) {
  for (const auto& v : plant_.vehicles()) {
    measurement_writers_.push_back(participant_->CreateWriter<transport::Measurement>(transport::MeasurementTopic(v.id)));
    command_readers_.push_back(participant_->CreateReader<transport::Command>(transport::CommandTopic(v.id)));
  }
  truth_writer_ = participant_->CreateWriter<transport::PlantTruth>(transport::kPlantTruthTopic);
  status_writer_ = participant_->CreateWriter<transport::RunStatus>(transport::kRunStatusTopic);
  participant_reader_ = participant_->CreateReader<transport::ParticipantStatus>(transport::kParticipantStatusTopic);
  fault_reader_ = participant_->CreateReader<transport::FaultCommand>(transport::kFaultCommandTopic);
  fault_ack_writer_ = participant_->CreateWriter<transport::FaultAck>(transport::kFaultAckTopic);
  fault_applied_writer_ = participant_->CreateWriter<transport::FaultApplied>(transport::kFaultAppliedTopic);
  if (scenario_.topology.Switching())  // a graph_switcher runs
    graph_reader_ = participant_->CreateReader<transport::GraphState>(transport::kGraphStateTopic);
  if (scenario_.exo)  // the exo-system's process (docs/design/ch6.md §14) steps on this tick
    exo_tick_writer_ = participant_->CreateWriter<transport::Measurement>(transport::MeasurementTopic(scenario_.exo->id));
  faults_applied_.assign(plant_.vehicles().size(), 0);
  last_answer_.assign(plant_.vehicles().size(), Clock::now());
  last_command_step_.assign(plant_.vehicles().size(), -1);
  held_step_.assign(plant_.vehicles().size(), -1);
  stall_start_.assign(plant_.vehicles().size(), Clock::now());
  stall_step_.assign(plant_.vehicles().size(), 0);
  last_measurement_.assign(plant_.vehicles().size(), transport::Measurement{});
  for (auto& m : last_measurement_) m.step = -1;
}

uint64_t PlantNode::lost_mask() const {
  uint64_t mask = 0;
  for (const auto& v : plant_.vehicles())
    if (v.lost) mask |= uint64_t{1} << v.id;
  return mask;
}

PlantNode::~PlantNode() { StopHeartbeat(); }

void PlantNode::PublishRunStatus(int32_t state) {
  transport::RunStatus status;
  status.state = state;
  status.step = plant_.step();
  status.steps_total = steps_total_;
  status.t = plant_.time();
  status.lost_mask = lost_mask();
  status.deadline_misses = deadline_misses_;
  status.wall_seconds = state == transport::kWaiting ? 0.0 : std::chrono::duration<double>(Clock::now() - run_start_).count();
  status.stalled_mask = stalled_mask_;
  const std::lock_guard lock(status_mutex_);
  status_writer_->Write(status);
  last_status_ = status;
  last_status_at_ = Clock::now();
}

void PlantNode::StartHeartbeat() {
  heartbeat_ = std::thread([this] {
    std::unique_lock lock(status_mutex_);
    while (!heartbeat_stop_) {
      heartbeat_wake_.wait_for(lock, kStatusPeriod);
      if (heartbeat_stop_ || Clock::now() - last_status_at_ < kStatusPeriod) continue;
      transport::RunStatus status = last_status_;
      // Only the stepping thread says the plant holds for a switch (the switcher acts on kHeld).
      if (status.state == transport::kHeld) status.state = transport::kRunning;
      status_writer_->Write(status);
      last_status_at_ = Clock::now();
    }
  });
}

void PlantNode::StopHeartbeat() {
  {
    const std::lock_guard lock(status_mutex_);
    heartbeat_stop_ = true;
  }
  heartbeat_wake_.notify_all();
  if (heartbeat_.joinable()) heartbeat_.join();
}

void PlantNode::DrainParticipants() {
  transport::ParticipantStatus status;
  while (participant_reader_->Take(&status)) {
    // A restarted exo node (chapter 6): no vehicle of the plant; its dead process's readers only
    // make the end of the run wait as for a restarted agent's.
    if (status.state == transport::kRejoined && scenario_.exo && status.vehicle == scenario_.exo->id) {
      if (rejoin_logged_.insert({status.vehicle, status.graph_seq}).second)
        spdlog::info("exo node {} rejoined (restarted) at step {} while the plant is at step {}", status.vehicle,
                     status.graph_seq, plant_.step());
      continue;
    }
    // kAlive: waiting for a neighbour; kCertifying: running a team certificate inside this step
    // (every 100 ms). Either restarts the vehicle's silence clock; one that dies stops sending.
    // kRejoined: a restarted agent took its vehicle back (docs/design/restart.md); it needs this
    // step's measurement again (the one its previous process got, or missed), the same sample.
    if ((status.state != transport::kAlive && status.state != transport::kCertifying && status.state != transport::kRejoined) ||
        !plant_.HasVehicle(status.vehicle))
      continue;
    const auto index = static_cast<size_t>(plant_.index_of(status.vehicle));
    if (status.state == transport::kRejoined && !plant_.vehicle(status.vehicle).lost) {
      if (rejoin_logged_.insert({status.vehicle, status.graph_seq}).second)
        spdlog::info("vehicle {} rejoined (a restarted agent) while the plant is at step {}: it resumes at step {} (last "
                     "command received: step {})", status.vehicle, plant_.step(), status.graph_seq, last_command_step_[index]);
      if (last_measurement_[index].step == plant_.step() && !answered_.count(status.vehicle))
        measurement_writers_[index]->Write(last_measurement_[index]);
    }
    last_answer_[index] = Clock::now();
  }
}

void PlantNode::UpdateStalls(Clock::time_point step_start, Clock::time_point now) {
  uint64_t mask = 0;
  for (size_t i = 0; i < plant_.vehicles().size(); ++i) {
    const VehicleTruth& v = plant_.vehicles()[i];
    if (v.lost || answered_.count(v.id)) continue;
    const auto since = std::max(step_start, last_answer_[i]);
    if (now - since < Seconds(transport::kStallAfterSeconds)) continue;
    mask |= uint64_t{1} << v.id;
    if (!(stalled_mask_ & (uint64_t{1} << v.id))) {
      stall_start_[i] = since;
      stall_step_[i] = plant_.step();
      ++stalls_;
      spdlog::warn("vehicle {} stalled at step {} (t = {:.3f} s): silent for {:.1f} s (lost after {} s)", v.id, plant_.step(),
                   plant_.time(), std::chrono::duration<double>(now - since).count(), scenario_.timing.lost_timeout);
    }
  }
  for (size_t i = 0; i < plant_.vehicles().size(); ++i) {
    const VehicleTruth& v = plant_.vehicles()[i];
    const uint64_t bit = uint64_t{1} << v.id;
    if ((stalled_mask_ & bit) && !(mask & bit))
      spdlog::info("vehicle {} {} after a stall of {:.2f} s from step {}", v.id, v.lost ? "lost" : "back",
                   std::chrono::duration<double>(now - stall_start_[i]).count(), stall_step_[i]);
  }
  if (mask == stalled_mask_) return;
  stalled_mask_ = mask;
  PublishRunStatus(transport::kRunning);  // at once: the monitor records the stall's start and end
}

bool PlantNode::WaitForTeam() {
  const size_t vehicles = plant_.vehicles().size();
  const auto deadline = Clock::now() + Seconds(scenario_.timing.start_timeout);
  auto next_announce = Clock::now();
  while (!runtime::ShutdownRequested()) {
    transport::ParticipantStatus status;
    while (participant_reader_->Take(&status)) {
      if (status.state == transport::kReady) ready_.insert(status.vehicle);
      if (status.state == transport::kFailed) {
        status.reason.back() = '\0';
        const std::string who = status.vehicle == transport::kMonitorId ? "team_monitor"
                                : status.vehicle == kGraphSwitcherParticipantId ? "graph_switcher"
                                                                                : "vehicle " + std::to_string(status.vehicle);
        spdlog::error("{} cannot start: {}; aborting the run", who, status.reason.data());
        failed_.insert(status.vehicle);
      }
    }
    if (!failed_.empty()) return false;
    bool matched = truth_writer_->MatchedReaders() >= 1 &&
                   status_writer_->MatchedReaders() >= static_cast<int>(vehicles) + 1;
    for (const auto& w : measurement_writers_) matched = matched && w->MatchedReaders() >= 1;
    if (exo_tick_writer_) matched = matched && exo_tick_writer_->MatchedReaders() >= 1;
    for (const auto& r : command_readers_) matched = matched && r->MatchedWriters() >= 1;
    // Oracle FDIs read the fault log: a record must not go out before they listen (volatile QoS).
    if (scenario_.fdi.mode == scenario::FdiMode::kOracle)
      matched = matched && fault_applied_writer_->MatchedReaders() >= static_cast<int>(scenario_.FollowerIds().size());
    bool all_ready = ready_.count(transport::kMonitorId) > 0;
    // The switcher publishes the whole schedule before it says ready.
    if (graph_reader_) all_ready = all_ready && ready_.count(kGraphSwitcherParticipantId) > 0 && graph_reader_->MatchedWriters() >= 1;
    for (const auto& v : plant_.vehicles()) all_ready = all_ready && ready_.count(v.id) > 0;
    if (scenario_.exo) all_ready = all_ready && ready_.count(scenario_.exo->id) > 0;
    if (matched && all_ready) return true;
    const auto now = Clock::now();
    if (now > deadline) {
      std::string missing;
      for (const auto& v : plant_.vehicles())
        if (!ready_.count(v.id)) missing += " vehicle " + std::to_string(v.id);
      if (!ready_.count(transport::kMonitorId)) missing += " team_monitor";
      if (graph_reader_ && !ready_.count(kGraphSwitcherParticipantId)) missing += " graph_switcher";
      if (scenario_.exo && !ready_.count(scenario_.exo->id)) missing += " exo node " + std::to_string(scenario_.exo->id);
      spdlog::error("start-up timeout after {} s: not ready:{}{}", scenario_.timing.start_timeout,
                    missing.empty() ? " (none)" : missing, matched ? "" : " (and not every topic is matched)");
      return false;
    }
    HandleFaultCommands();  // commands before the start act from t = 0 or later
    if (now >= next_announce) {
      PublishRunStatus(transport::kWaiting);
      next_announce = now + 200ms;
    }
    participant_->WaitForData(50ms);
  }
  return false;
}

void PlantNode::DrainGraphStates() {
  transport::GraphState g;
  while (graph_reader_ && graph_reader_->Take(&g)) {
    if (g.step_from == transport::kPendingStep) {
      pending_switches_.insert(g.seq);
      continue;
    }
    pending_switches_.erase(g.seq);
    if (g.step_from >= 0) graph_switches_.push_back({g.step_from, g.seq});
  }
}

void PlantNode::HoldForPendingSwitch() {
  DrainGraphStates();
  if (pending_switches_.empty() || scenario_.timing.mode != scenario::TimeMode::kLockstep) return;
  // The switcher gives the switch its step from the step we hold at: no step passes meanwhile.
  const auto until = Clock::now() + kPendingSwitchHold;
  auto next_status = Clock::now();
  while (!pending_switches_.empty() && !runtime::ShutdownRequested()) {
    if (Clock::now() > until) {
      spdlog::warn("sim_plant: operator switch seq {} neither given a step nor withdrawn within {} s; going on",
                   *pending_switches_.begin(), std::chrono::duration<double>(kPendingSwitchHold).count());
      pending_switches_.clear();
      break;
    }
    if (Clock::now() >= next_status) {
      PublishRunStatus(transport::kHeld);
      next_status = Clock::now() + 100ms;
    }
    participant_->WaitForData(5ms);
    DrainGraphStates();
  }
}

int32_t PlantNode::GraphSeqNow() {
  if (!graph_reader_) return 0;
  DrainGraphStates();
  const auto in_force = scenario::GraphInForce(graph_switches_.begin(), graph_switches_.end(), plant_.step(),
                                               [](const scenario::GraphChangeKey& k) { return k; });
  return in_force == graph_switches_.end() ? 0 : in_force->seq;
}

void PlantNode::PublishAppliedFaults(const std::vector<AppliedFault>& applied) {
  for (const AppliedFault& a : applied) {
    spdlog::info("fault applied at t = {:.3f} s: vehicle {} actuator {} {}", a.t, a.fault.vehicle, a.fault.actuator,
                 supervisor_free::ToString(a.fault.type));
    transport::FaultApplied record;
    record.step = a.step;
    record.t = a.t;
    record.vehicle = a.fault.vehicle;
    record.actuator = a.fault.actuator;
    record.type = runtime::FaultCommandCode(a.fault.type);
    record.effectiveness = a.fault.effectiveness;
    record.stuck_value = a.stuck_value;
    record.request_id = a.origin.request_id;
    record.scenario_index = a.origin.scenario_index;
    fault_applied_writer_->Write(record);
    ++faults_applied_[static_cast<size_t>(plant_.index_of(a.fault.vehicle))];
  }
}

void PlantNode::PublishMeasurements() {
  const uint64_t mask = lost_mask();
  const int32_t graph_seq = GraphSeqNow();
  for (size_t i = 0; i < plant_.vehicles().size(); ++i) {
    const VehicleTruth& v = plant_.vehicles()[i];
    if (v.lost) continue;
    transport::Measurement m;
    m.vehicle = v.id;
    m.step = plant_.step();
    m.t = plant_.time();
    m.n = static_cast<int32_t>(v.x.size());
    CopyTo(plant_.Measure(v.id), &m.x);
    m.lost_mask = mask;
    m.faults_applied = faults_applied_[i];
    m.graph_seq = graph_seq;
    m.held_step = held_step_[i];
    m.m = static_cast<int32_t>(v.u_commanded.size());
    CopyTo(v.u_commanded, &m.u_held);
    measurement_writers_[i]->Write(m);
    hops_.Note(runtime::HopTimes::kMeasurementWritten, m.step, m.vehicle);
    last_measurement_[i] = m;
  }
  if (exo_tick_writer_) {
    transport::Measurement tick;  // n = 0: the exo node has no plant, only the step and its time
    tick.vehicle = scenario_.exo->id;
    tick.step = plant_.step();
    tick.t = plant_.time();
    tick.lost_mask = mask;
    exo_tick_writer_->Write(tick);
  }
}

void PlantNode::DrainCommands() {
  transport::Command c;
  for (size_t reader = 0; reader < command_readers_.size(); ++reader) {
    while (command_readers_[reader]->Take(&c)) {
      // Vehicle i's topic carries vehicle i's commands only (in secure mode only vehicle i may write it).
      if (c.vehicle != plant_.vehicles()[reader].id) {
        spdlog::warn("ignored a command for vehicle {} on the command topic of vehicle {}", c.vehicle, plant_.vehicles()[reader].id);
        continue;
      }
      if (c.step != plant_.step()) continue;  // late (realtime) or duplicate: the step has gone
      hops_.Note(runtime::HopTimes::kCommandTaken, c.step, c.vehicle);
      const auto& v = plant_.vehicle(c.vehicle);
      const auto index = static_cast<size_t>(plant_.index_of(c.vehicle));
      if (v.lost) continue;
      last_answer_[index] = Clock::now();
      last_command_step_[index] = c.step;
      answered_.insert(c.vehicle);
      const int m = static_cast<int>(v.u_commanded.size());
      const std::string problem = CommandProblem(c.m, c.u.data(), c.u.size(), m);
      if (!problem.empty()) {
        ++rejected_commands_;
        spdlog::error("rejected the command of vehicle {} at step {}: {} (the previous command is held)", c.vehicle, c.step,
                      problem);
        continue;
      }
      plant_.SetCommand(c.vehicle, Eigen::Map<const Eigen::VectorXd>(c.u.data(), m));
      held_step_[index] = c.step;
    }
  }
}

bool PlantNode::CollectLockstep() {
  // A vehicle is lost when silent for lost_timeout: no command for this step and no kAlive (an
  // agent waiting for a stalled neighbour says it is alive), counted from the step's start.
  const auto step_start = Clock::now();
  const auto timeout = Seconds(scenario_.timing.lost_timeout);
  auto live_all_answered = [&] {
    for (const auto& v : plant_.vehicles())
      if (!v.lost && !answered_.count(v.id)) return false;
    return true;
  };
  DrainCommands();
  // A step that waits (a vehicle stalled, below lost_timeout) still says the run is alive: operator
  // tools find the run by its status, and a stalled team must stay commandable.
  auto next_status = Clock::now() + 100ms;
  while (!live_all_answered()) {
    if (runtime::ShutdownRequested()) return false;
    DrainParticipants();
    const auto now = Clock::now();
    auto next_loss = now + 100ms;
    bool lost_now = false;
    for (size_t i = 0; i < plant_.vehicles().size(); ++i) {
      const VehicleTruth& v = plant_.vehicles()[i];
      if (v.lost || answered_.count(v.id)) continue;
      const auto loss_at = std::max(step_start, last_answer_[i]) + timeout;
      if (now >= loss_at) {
        spdlog::warn("vehicle {} lost at step {} (t = {:.3f} s): silent for {} s", v.id, plant_.step(), plant_.time(),
                     scenario_.timing.lost_timeout);
        plant_.MarkLost(v.id);
        lost_now = true;
      } else {
        next_loss = std::min(next_loss, loss_at);
      }
    }
    UpdateStalls(step_start, now);
    // The vehicles waiting for the lost one learn of it at once, not at the next step.
    if (lost_now || now >= next_status) {
      PublishRunStatus(transport::kRunning);
      next_status = now + 100ms;
    }
    if (live_all_answered()) break;
    // Woken once, when every command still missing could be in, not once per command. A status
    // (kAlive, kRejoined) alone does not wake the plant: it is taken at the next wake, at the
    // latest at next_loss (before any loss is decided) or 100 ms.
    long missing = 0;
    for (const auto& v : plant_.vehicles()) missing += !v.lost && !answered_.count(v.id);
    participant_->WaitForSamples(missing, std::max<std::chrono::nanoseconds>(next_loss - Clock::now(), 1ms));
    DrainCommands();
  }
  UpdateStalls(step_start, Clock::now());
  return true;
}

bool PlantNode::CollectRealtime(Clock::time_point tick_end) {
  DrainCommands();
  while (Clock::now() < tick_end) {
    if (runtime::ShutdownRequested()) return false;
    participant_->WaitForData(tick_end - Clock::now());
    DrainCommands();
  }
  const auto now = Clock::now();
  DrainParticipants();
  UpdateStalls(run_start_, now);  // realtime: silence counts from the last command
  for (size_t i = 0; i < plant_.vehicles().size(); ++i) {
    const VehicleTruth& v = plant_.vehicles()[i];
    if (v.lost || answered_.count(v.id)) continue;
    ++deadline_misses_;  // the previous command is held (zero-order hold): Measurement.held_step says so
    // How old the held command is now (steps since the one it was sent for): a long hold is a long
    // open loop, the figure that tells a loaded machine's stall from a control fault.
    if (const long age = plant_.step() - held_step_[i]; held_step_[i] >= 0 && age > longest_hold_.steps)
      longest_hold_ = {age, v.id, plant_.step()};
    if (now - last_answer_[i] > Seconds(scenario_.timing.lost_timeout)) {
      spdlog::warn("vehicle {} lost at step {} (t = {:.3f} s): no command for {} s", v.id, plant_.step(), plant_.time(),
                   scenario_.timing.lost_timeout);
      plant_.MarkLost(v.id);
    }
  }
  return true;
}

void PlantNode::HandleFaultCommands(const std::string& closed) {
  transport::FaultCommand command;
  while (fault_reader_->Take(&command)) {
    if (const transport::FaultAck* answered = fault_replies_.Find(command.request_id)) {
      fault_ack_writer_->Write(*answered);  // resent: its first answer was not heard; applied once
      continue;
    }
    std::string problem;
    scenario::Fault fault;
    try {
      fault = runtime::FaultOf(command, plant_.time());
    } catch (const runtime::WireError& e) {
      problem = e.what();
      fault.t = command.apply_now ? plant_.time() : command.t_apply;  // echoed in the rejection
    }
    if (problem.empty()) problem = closed.empty() ? FaultProblem(fault, plant_, scenario_.timing.duration) : closed;
    transport::FaultAck ack;
    ack.request_id = command.request_id;
    ack.accepted = problem.empty() ? 1 : 0;
    ack.t_apply = fault.t;
    if (problem.empty()) {
      plant_.ScheduleFault(fault, FaultOrigin{command.request_id, -1});
      spdlog::info("fault command {} accepted: vehicle {} actuator {} {} from t = {:.3f} s", command.request_id, fault.vehicle,
                   fault.actuator, supervisor_free::ToString(fault.type), fault.t);
    } else {
      spdlog::warn("fault command {} rejected: {}", command.request_id, problem);
      transport::SetText(ack.reason, problem);
    }
    fault_replies_.Remember(ack);
    fault_ack_writer_->Write(ack);
  }
}

void PlantNode::PublishTruth(const std::vector<VehicleTruth>& truth) {
  truth_batch_.resize(truth.size());
  for (size_t i = 0; i < truth.size(); ++i) {
    const VehicleTruth& v = truth[i];
    transport::PlantTruth& t = truth_batch_[i];
    t = transport::PlantTruth{};
    t.vehicle = v.id;
    t.step = plant_.step() - 1;  // Advance() has moved on
    t.t = static_cast<double>(t.step) * plant_.control_period();
    t.n = static_cast<int32_t>(v.x.size());
    CopyTo(v.x, &t.x);
    t.m = static_cast<int32_t>(v.u_commanded.size());
    CopyTo(v.u_commanded, &t.u_commanded);
    CopyTo(v.u_applied, &t.u_applied);
    t.command_step = held_step_[static_cast<size_t>(plant_.index_of(v.id))];
  }
  // The truth is for the monitor only: a dead or stalled monitor costs samples, never the mission.
  // One batch per step: the monitor gets one datagram instead of one per vehicle (Cyclone).
  const int dropped = truth_writer_->TryWriteBatch(truth_batch_);
  if (dropped > 0 && (truth_dropped_ += dropped) == dropped)
    spdlog::warn("truth of step {} dropped: the monitor does not take it (dead or stalled?)", plant_.step() - 1);
}

int PlantNode::Run() {
  spdlog::info("sim_plant: {} vehicles, {} steps of {} s, mode {}, waiting for the team", plant_.vehicles().size(), steps_total_,
               plant_.control_period(), scenario::TimeModeName(scenario_.timing.mode));
  StartHeartbeat();
  if (!WaitForTeam()) {
    StopHeartbeat();  // from here on only kAborted goes out
    // A process that failed at start-up may have spoken before the others were discovered: keep
    // announcing the abort (volatile samples reach only matched readers) until everyone left
    // listens, for at most a second, so nobody waits for start_timeout.
    const int everyone = static_cast<int>(plant_.vehicles().size()) + 1 + (graph_reader_ ? 1 : 0) + (scenario_.exo ? 1 : 0);
    const auto until = Clock::now() + 1s;
    transport::ParticipantStatus status;
    do {
      PublishRunStatus(transport::kAborted);
      participant_->WaitForData(100ms);
      while (participant_reader_->Take(&status))
        if (status.state == transport::kFailed) failed_.insert(status.vehicle);
    } while (status_writer_->MatchedReaders() < everyone - static_cast<int>(failed_.size()) && Clock::now() < until &&
             !runtime::ShutdownRequested());
    PublishRunStatus(transport::kAborted);
    status_writer_->WaitForAcknowledgments(2s);
    return exit_code::kFailed;
  }
  run_start_ = Clock::now();
  const runtime::ProcessUsage usage_start = runtime::ProcessUsage::Now();
  for (auto& t : last_answer_) t = run_start_;
  PublishRunStatus(transport::kRunning);
  const bool lockstep = scenario_.timing.mode == scenario::TimeMode::kLockstep;
  const double wall_period = plant_.control_period() / scenario_.timing.warp;
  // lockstep with timing.max_warp: step k+1 starts no earlier than (k+1) dt / max_warp.
  const double min_wall_period =
      lockstep && scenario_.timing.max_warp > 0 ? plant_.control_period() / scenario_.timing.max_warp : 0.0;
  bool completed = true;
  // Where a step's wall time goes, for the benchmark: publishing, waiting for the team, integrating.
  std::chrono::nanoseconds publish_time{0}, wait_time{0}, integrate_time{0};
  auto begin_step = [&] {
    HoldForPendingSwitch();
    HandleFaultCommands();
    PublishAppliedFaults(plant_.ApplyDueFaults());
    answered_.clear();
    PublishMeasurements();
  };
  auto publish_start = Clock::now();
  auto next_status = publish_start + 100ms;
  // Realtime: the team gets at least half a period after each step's measurements, and a plant late
  // on its own schedule slips it instead of integrating a burst nobody could answer
  // (realtime_schedule.h). Under load the burst held every command for up to 116 steps.
  RealtimeSchedule schedule(run_start_, Seconds(wall_period), Seconds(0.5 * wall_period));
  begin_step();
  for (long k = 0; k <= steps_total_; ++k) {
    const auto wait_start = Clock::now();
    publish_time += wait_start - publish_start;
    const bool ok = lockstep ? CollectLockstep() : CollectRealtime(schedule.Next(wait_start));
    if (!ok) {
      completed = false;
      break;
    }
    if (min_wall_period > 0) {
      const auto pace = run_start_ + Seconds(min_wall_period * static_cast<double>(k + 1));
      while (!runtime::ShutdownRequested() && Clock::now() < pace)
        std::this_thread::sleep_for(std::min<std::chrono::nanoseconds>(pace - Clock::now(), 100ms));
    }
    const auto integrate_start = Clock::now();
    const auto truth = plant_.Advance();
    publish_start = Clock::now();
    wait_time += integrate_start - wait_start;
    integrate_time += publish_start - integrate_start;
    // The next step's measurements go out before this step's truth: the truth
    // is only for the monitor, so it stays off the team's critical path.
    if (k < steps_total_) begin_step();
    PublishTruth(truth);
    // The clock for operators' tools (graph_switch schedules a switch a little ahead of it).
    if (publish_start >= next_status) {
      PublishRunStatus(transport::kRunning);
      next_status = publish_start + 100ms;
    }
  }
  const runtime::ProcessUsage usage_used = runtime::ProcessUsage::Now() - usage_start;
  StopHeartbeat();  // the end marker is the last status: no heartbeat after it
  PublishRunStatus(completed ? transport::kFinished : transport::kAborted);
  // A command that came too late still gets an answer, so its operator is not left waiting.
  HandleFaultCommands(completed ? "the mission has ended" : "the mission was aborted");
  truth_writer_->WaitForAcknowledgments(10s);
  // After a restarted agent rejoined, or a vehicle was lost (its process is likely dead), the dead
  // process's RunStatus reader stays matched until its DDS lease expires and never acknowledges: the
  // live readers acknowledge within milliseconds.
  status_writer_->WaitForAcknowledgments(rejoin_logged_.empty() && lost_mask() == 0 ? 10s : 2s);
  fault_ack_writer_->WaitForAcknowledgments(2s);
  const double wall = std::chrono::duration<double>(Clock::now() - run_start_).count();
  spdlog::info("sim_plant: {} after {} steps, {:.2f} s wall, {} deadline misses, {} rejected commands, lost mask {:#x}",
               completed ? "finished" : "aborted", plant_.step(), wall, deadline_misses_, rejected_commands_, lost_mask());
  if (!lockstep && schedule.slipped_steps() > 0)
    spdlog::info("sim_plant: schedule slipped at {} steps, {:.3f} s wall in all (the plant itself was late: each step still "
                 "gave the team half a period to answer)", schedule.slipped_steps(),
                 std::chrono::duration<double>(schedule.slipped()).count());
  if (longest_hold_.steps > 0)
    spdlog::info("sim_plant: longest command hold {} steps ({:.2f} s simulated): vehicle {}, up to step {}", longest_hold_.steps,
                 static_cast<double>(longest_hold_.steps) * scenario_.timing.control_period, longest_hold_.vehicle,
                 longest_hold_.step);
  if (stalls_ > 0) spdlog::warn("sim_plant: {} stall(s) of a vehicle (silent for {} s or more, not lost)", stalls_,
                                transport::kStallAfterSeconds);
  if (truth_dropped_ > 0) spdlog::warn("sim_plant: {} truth samples dropped (no monitor took them)", truth_dropped_);
  const double steps = std::max<double>(1.0, static_cast<double>(plant_.step()));
  auto per_step_us = [steps](std::chrono::nanoseconds t) { return std::chrono::duration<double, std::micro>(t).count() / steps; };
  spdlog::info("sim_plant timing per step: publish {:.1f} us, wait for commands {:.1f} us, integrate {:.1f} us",
               per_step_us(publish_time), per_step_us(wait_time), per_step_us(integrate_time));
  spdlog::info("sim_plant: {}", runtime::PerStepText(usage_used, plant_.step()));
  if (std::string error; !hops_.Write(&error)) spdlog::warn("sim_plant: hop times: {}", error);
  return completed ? exit_code::kOk : exit_code::kFailed;
}

}  // namespace fdir::sim_plant
