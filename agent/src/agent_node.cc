#include "fdir/agent/agent_node.h"

#include <algorithm>

#include <spdlog/spdlog.h>

#include "design_store/scenario_inputs.h"
#include "fdir/agent/gain_designer.h"
#include "supervisor_free/quadratic_switching.h"
#include "fdir/runtime/conversions.h"
#include "fdir/runtime/shutdown.h"
#include "fdir/scenario/graph_checks.h"
#include "fdir/transport/topics.h"
#include "supervisor_free/graph.h"

namespace fdir::agent {
namespace {

using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;
using runtime::CopyTo;
using runtime::Seconds;
using runtime::ToVector;

// The sensor noise the FDI sets its thresholds from: the plant's where it has
// some, never below the default Sentry sensor suite (for a 4-state model) or a
// small floor, so that a noiseless simulation does not make it hair-triggered.
Eigen::VectorXd SensorNoiseStd(const scenario::Scenario& scenario, int n) {
  Eigen::VectorXd floor = n == static_cast<int>(fdi::DefaultNoiseStd().size()) ? fdi::DefaultNoiseStd()
                                                                                : Eigen::VectorXd::Constant(n, 1e-3);
  const Eigen::VectorXd& plant = scenario.disturbance.measurement_noise_std;
  if (plant.size() == n) floor = floor.cwiseMax(plant);
  return floor;
}

int32_t ChannelStateId(fdi::ChannelState state) {
  switch (state) {
    case fdi::ChannelState::kHealthy: return transport::kChannelHealthy;
    case fdi::ChannelState::kLoe: return transport::kChannelLoe;
    case fdi::ChannelState::kOutage: return transport::kChannelOutage;
    case fdi::ChannelState::kStuck: return transport::kChannelStuck;
    case fdi::ChannelState::kSuspected:
    case fdi::ChannelState::kAmbiguous: return transport::kChannelAmbiguous;
  }
  return transport::kChannelAmbiguous;
}

}  // namespace

NeighbourhoodView NeighbourhoodOf(const scenario::Scenario& scenario, int vehicle_id) {
  NeighbourhoodView view;
  view.self = vehicle_id;
  view.leader = scenario.LeaderId();
  const supervisor_free::Graph graph = scenario::GraphOf(scenario);
  if (view.leader && vehicle_id == *view.leader) {
    // The leader listens to no one; every follower takes its u_0 (k_i0 u_0, ch3.md §2).
    view.listeners = static_cast<int>(scenario.FollowerIds().size());
    return view;
  }
  const supervisor_free::LocalRows rows = supervisor_free::LocalRowsOf(graph, vehicle_id);
  view.pinned = rows.pinning > 0;
  view.in_neighbours = rows.neighbours;
  if (scenario.topology.Switching()) {
    // Any follower may become an in-neighbour: listen to all, use those of the set in force.
    for (int other : scenario.FollowerIds())
      if (other != vehicle_id) view.sources.push_back(other);
    if (view.leader) view.sources.insert(view.sources.begin(), *view.leader);
    view.listeners = static_cast<int>(scenario.FollowerIds().size()) - 1;
    return view;
  }
  view.sources = view.in_neighbours;
  if (view.leader) view.sources.insert(view.sources.begin(), *view.leader);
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
      switching_(scenario.topology.Switching()),
      n_(scenario.ModelOf(vehicle_id).n()),
      m_(scenario.ModelOf(vehicle_id).m()),
      is_leader_(view_.leader && *view_.leader == vehicle_id) {
  if (is_leader_) {
    leader_.emplace(DesignLeaderGain(scenario), scenario.ModelOf(id_).C, *scenario.reference);
    spdlog::info("vehicle {} (leader): tracking gain designed, {} listeners", id_, view_.listeners);
  } else if (scenario.design.ch5) {
    SetUpSwitchedControl();
  } else {
    designer_.emplace(scenario, id_);
    follower_.emplace(designer_->gains());
    certificate_ = designer_->certificate();
    spdlog::info("vehicle {}: healthy gain by {} in {:.2f} ms, certificate max Re eig = {:.5f}; pinned {}, {} in-neighbours, {} listeners",
                 id_, designer_->healthy_method(), designer_->healthy().solve_ms, certificate_, view_.pinned,
                 view_.in_neighbours.size(), view_.listeners);
  }
  if (!is_leader_ && scenario.fdi.mode == scenario::FdiMode::kOracle) {
    // The oracle reads the plant's fault log, so faults injected with fault_inject reach it too.
    oracle_.emplace(scenario.fdi.delay, scenario.fdi.severity_error);
    fault_log_reader_ = participant_->CreateReader<transport::FaultApplied>(transport::kFaultAppliedTopic);
  }
  if (!is_leader_ && scenario.fdi.mode == scenario::FdiMode::kEstimator) {
    const scenario::Model& model = scenario.ModelOf(id_);
    estimator_.emplace(model.A, model.B, model.Bw, scenario.timing.control_period, SensorNoiseStd(scenario, n_));
  }
  if (switching_ && !is_leader_) {
    neighbour_sets_.emplace(id_);
    neighbour_set_reader_ = participant_->CreateReader<transport::NeighbourSet>(transport::NeighbourSetTopic(id_));
  }
  measurement_reader_ = participant_->CreateReader<transport::Measurement>(transport::MeasurementTopic(id_));
  run_reader_ = participant_->CreateReader<transport::RunStatus>(transport::kRunStatusTopic);
  for (int source : view_.sources)
    state_readers_[source] = participant_->CreateReader<transport::VehicleState>(transport::StateTopic(source));
  if (view_.listeners > 0) state_writer_ = participant_->CreateWriter<transport::VehicleState>(transport::StateTopic(id_));
  if (!is_leader_) {
    fdir_writer_ = participant_->CreateWriter<transport::FdirStatus>(transport::FdirStatusTopic(id_));
    // Every follower it may hear (under switching: all), for their later designs (ch3.md §7).
    for (int j : view_.sources)
      if (j != view_.leader)
        fdir_readers_[j] = participant_->CreateReader<transport::FdirStatus>(transport::FdirStatusTopic(j));
  }
  command_writer_ = participant_->CreateWriter<transport::Command>(transport::CommandTopic(id_));
  telemetry_writer_ = participant_->CreateWriter<transport::Telemetry>(transport::kTelemetryTopic);
  status_writer_ = participant_->CreateWriter<transport::ParticipantStatus>(transport::kParticipantStatusTopic);
}

void AgentNode::SetUpSwitchedControl() {
  const scenario::Model& model = scenario_.ModelOf(id_);
  const std::string path = design_store::Ch5DesignPath(scenario_);
  const design_store::StoredCh5Design stored = design_store::Load(path, design_store::Ch5InputsOf(scenario_));
  if (!stored.certificate.certified)
    throw std::runtime_error("the chapter-5 design in " + path + " is not certified for every graph; refusing it");
  const auto it = std::find(stored.follower_ids.begin(), stored.follower_ids.end(), id_);
  if (it == stored.follower_ids.end()) throw std::runtime_error(path + " has no gain for vehicle " + std::to_string(id_));
  const Eigen::MatrixXd& K2 = stored.K2[static_cast<size_t>(it - stored.follower_ids.begin())];
  lambda_bar_ = stored.lambda_bar;
  const auto h1 = supervisor_free::DesignHealthyLocalGain(model.A, model.B, scenario_.design.Q, lambda_bar_);
  healthy_local_gain_ = h1.K;
  switched_.emplace(model.A, model.B, scenario_.design.ch5->F, K2, h1.K, scenario_.timing.control_period,
                    scenario_.VehicleById(id_).x0);
  certificate_ = h1.closed_loop_eigenvalues.real().maxCoeff();
  spdlog::info("vehicle {}: chapter-5 {} design loaded from {} (hash {}), K_1^h by H1 (lambda_bar {:.4f}, max Re eig {:.4f})",
               id_, stored.method, path, stored.input_hash, lambda_bar_, certificate_);
}

supervisor_free::ReconfigurationResult AgentNode::ReconfigureSwitched(const fdi::FaultReport& report) {
  supervisor_free::LocalRedesignOptions options;
  options.epsilon1 = scenario_.design.ch5->epsilon1;
  options.Q2 = scenario_.design.ch5->Q2;
  const auto design = switched_->ReconfigureFromReport(report.faults, scenario_.design.Q, lambda_bar_, options);
  supervisor_free::ReconfigurationResult result;
  result.status = design.status;
  result.solve_ms = design.solve_us / 1000.0;
  result.certificate.margin = design.worst_max_real;
  result.mode_used = supervisor_free::ReconfigurationMode::kLocal;
  result.message = design.reason;
  if (design.certified()) certificate_ = design.worst_max_real;
  return result;
}

supervisor_free::ReconfigurationResult AgentNode::Reconfigure(const transport::Measurement& m, const fdi::FaultReport& report,
                                                              const std::string& fdi_mode) {
  if (is_leader_) throw std::logic_error("the leader does not reconfigure");
  const auto preferred = scenario_.design.reconfiguration == scenario::ReconfigurationMode::kThesis
                             ? supervisor_free::ReconfigurationMode::kThesis
                             : supervisor_free::ReconfigurationMode::kLocal;
  auto result = switched_ ? ReconfigureSwitched(report) : designer_->Reconfigure(report.faults, preferred);
  ReconfigurationEvent event;
  event.t_fault = report.t_fault;
  event.t_detected = report.t_reported;
  event.solve_ms = result.solve_ms;
  event.fdi_mode = fdi_mode;
  event.certificate = result.certificate.margin;
  if (result.status == supervisor_free::DesignStatus::kCertified) {
    if (designer_) {
      follower_->SetGains(designer_->gains());
      certificate_ = designer_->certificate();
    }
    event.t_reconfigured = report.t_reported;  // applied to the command of this very step
    event.design_mode = supervisor_free::ToString(result.mode_used);
    event.status = "certified";
    spdlog::info("vehicle {}: reconfigured at t = {:.3f} s ({} mode, {:.3f} ms), certificate max Re eig = {:.5f}", id_,
                 report.t_reported, event.design_mode, result.solve_ms, result.certificate.margin);
  } else {
    event.t_reconfigured = std::nan("");
    event.design_mode = "none";
    event.status = "uncertified";
    spdlog::error("vehicle {}: no certified gain for the reported faults at t = {:.3f} s; keeping the current gain ({})", id_,
                  report.t_reported, result.message);
  }
  reconfigurations_.push_back(event);
  PublishFdir(m, report, result, fdi_mode);
  return result;
}

transport::FdirStatus AgentNode::FdirStatusBase(const transport::Measurement& m, int32_t event, int32_t fdi_mode) const {
  transport::FdirStatus s;
  s.vehicle = id_;
  s.step = m.step;
  s.t = m.t;
  s.event = event;
  s.fdi_mode = fdi_mode;
  s.m = m_;
  for (int k = 0; k < m_; ++k) {
    s.fault_type[static_cast<size_t>(k)] = transport::kChannelHealthy;
    s.effectiveness[static_cast<size_t>(k)] = 1.0;
    s.confidence[static_cast<size_t>(k)] = 1.0;
  }
  s.t_reconfigured = std::nan("");
  // The gain in force and its Lyapunov matrix (a neighbour's later design uses them, ch3.md §7).
  // Chapter 5: the local layer's K_1 on all m columns and P (augmented, n + p, once reconfigured).
  Eigen::MatrixXd P, K;
  if (designer_) {
    P = designer_->lyapunov();
    K = designer_->gains().K;
  } else if (switched_->design()) {
    const supervisor_free::LocalRedesign& d = *switched_->design();
    P = d.P;
    K = Eigen::MatrixXd::Zero(m_, d.K.cols());
    for (size_t r = 0; r < d.working.size(); ++r) K.row(d.working[r]) = d.K.row(static_cast<Eigen::Index>(r));
  } else {
    P = Eigen::MatrixXd::Zero(n_, n_);
    K = healthy_local_gain_;
  }
  s.n = static_cast<int32_t>(P.rows());
  for (Eigen::Index i = 0; i < P.rows(); ++i)
    for (Eigen::Index j = 0; j < P.cols(); ++j) s.P[static_cast<size_t>(i * P.rows() + j)] = P(i, j);
  for (Eigen::Index i = 0; i < K.rows(); ++i)
    for (Eigen::Index j = 0; j < K.cols(); ++j) s.K[static_cast<size_t>(i * K.cols() + j)] = K(i, j);
  s.certificate = certificate_;
  s.design_mode = transport::kDesignHealthy;
  return s;
}

void AgentNode::WriteFdir(const transport::FdirStatus& status) {
  fdir_writer_->Write(status);
  ++fdir_reports_published_;
}

void AgentNode::PublishFdir(const transport::Measurement& m, const fdi::FaultReport& report,
                            const supervisor_free::ReconfigurationResult& result, const std::string& fdi_mode) {
  const bool certified = result.status == supervisor_free::DesignStatus::kCertified;
  transport::FdirStatus s = FdirStatusBase(m, certified ? transport::kFdirReconfigured : transport::kFdirUncertified,
                                           fdi_mode == "oracle" ? transport::kFdiOracle : transport::kFdiEstimator);
  for (size_t i = 0; i < report.faults.size(); ++i) {
    const auto& f = report.faults[i];
    const auto k = static_cast<size_t>(f.actuator - 1);
    if (i < report.confidence.size()) s.confidence[k] = report.confidence[i];
    switch (f.type) {
      case supervisor_free::FaultType::kLoe:
        s.fault_type[k] = transport::kChannelLoe;
        s.effectiveness[k] = f.effectiveness;
        s.bound[k] = f.bound;
        break;
      case supervisor_free::FaultType::kOutage:
        s.fault_type[k] = transport::kChannelOutage;
        s.effectiveness[k] = 0.0;
        break;
      case supervisor_free::FaultType::kStuck:
        s.fault_type[k] = transport::kChannelStuck;
        s.effectiveness[k] = 0.0;
        s.stuck_value[k] = f.stuck_value;
        break;
    }
  }
  s.t_fault = report.t_fault;
  s.t_detected = report.t_reported;
  s.t_reconfigured = certified ? report.t_reported : std::nan("");
  s.solve_ms = result.solve_ms;
  if (certified)
    s.design_mode = result.mode_used == supervisor_free::ReconfigurationMode::kThesis ? transport::kDesignThesis
                                                                                      : transport::kDesignLocal;
  s.certified = certified ? 1 : 0;
  WriteFdir(s);
}

void AgentNode::PublishFdiEvent(const transport::Measurement& m, const fdi::FdiEvent& event) {
  const int32_t kind = event.kind == fdi::FdiEvent::Kind::kDetected ? transport::kFdirDetected
                       : event.kind == fdi::FdiEvent::Kind::kCleared ? transport::kFdirCleared
                                                                     : transport::kFdirIsolated;
  transport::FdirStatus s = FdirStatusBase(m, kind, transport::kFdiEstimator);
  const auto& channels = estimator_->status();
  for (int k = 0; k < m_ && k < static_cast<int>(channels.size()); ++k) {
    const fdi::ChannelStatus& c = channels[static_cast<size_t>(k)];
    const auto i = static_cast<size_t>(k);
    s.fault_type[i] = ChannelStateId(c.state);
    s.confidence[i] = c.confidence;
    s.effectiveness[i] = c.state == fdi::ChannelState::kLoe ? c.effectiveness
                         : c.state == fdi::ChannelState::kHealthy ? 1.0 : 0.0;
    s.bound[i] = c.bound;
    s.stuck_value[i] = c.stuck_value;
  }
  s.t_fault = event.status.t_fault_start;
  s.t_detected = event.status.t_detected;
  s.certified = 1;  // the gain in force is still the certified one
  WriteFdir(s);
  spdlog::info("vehicle {}: FDI {} actuator {} at t = {:.3f} s ({}, confidence {:.2f})", id_, fdi::ToString(event.kind),
               event.actuator, event.t, fdi::ToString(event.status.state), event.status.confidence);
}

void AgentNode::RunEstimator(const transport::Measurement& m) {
  estimator_->Observe(m.t, ToVector(m.x, n_), sent_command_);
  for (const fdi::FdiEvent& event : estimator_->TakeEvents())
    if (event.kind != fdi::FdiEvent::Kind::kClassified) PublishFdiEvent(m, event);
  if (const auto report = estimator_->Update()) Reconfigure(m, *report, "estimator");
}

void AgentNode::DrainFdir() {
  transport::FdirStatus s;
  for (auto& [source, reader] : fdir_readers_)
    while (reader->Take(&s))
      if (s.vehicle == source && s.n > 0 && s.n <= transport::kMaxStates && s.m == m_) fdir_inbox_[source].push_back(s);
}

bool AgentNode::FdirComplete(long step) const {
  for (const auto& [source, reader] : fdir_readers_) {
    if (dropped_.count(source)) continue;
    const auto box = inbox_.find(source);
    if (box == inbox_.end()) continue;
    const auto state = box->second.find(step);
    if (state == box->second.end()) continue;
    const auto pending = fdir_inbox_.find(source);
    const size_t have = fdir_applied_.count(source) ? fdir_applied_.at(source) : 0;
    if (have + (pending == fdir_inbox_.end() ? 0 : pending->second.size()) < static_cast<size_t>(state->second.fdir_reports))
      return false;
  }
  return true;
}

void AgentNode::ApplyNeighbourFdir() {
  const Eigen::MatrixXd& B = scenario_.ModelOf(id_).B;
  for (auto& [source, box] : fdir_inbox_) {
    for (const transport::FdirStatus& s : box) {
      ++fdir_applied_[source];
      // Detection and isolation reports are news, not a new loop: only a certified gain changes it.
      // Chapter-5 redesigns are purely local (R1): nothing for a neighbour to apply.
      if (s.event != transport::kFdirReconfigured || !designer_ || s.n != n_) continue;
      // The neighbour's actuators as it estimates them, and the gain it now applies.
      Eigen::MatrixXd B_eff = B;
      for (int k = 0; k < m_; ++k) B_eff.col(k) *= s.effectiveness[static_cast<size_t>(k)];
      Eigen::MatrixXd K(m_, n_);
      for (int i = 0; i < m_; ++i)
        for (int j = 0; j < n_; ++j) K(i, j) = s.K[static_cast<size_t>(i * n_ + j)];
      designer_->UpdateNeighbour(source, B_eff, K, Eigen::VectorXd());
      spdlog::info("vehicle {}: neighbour {} reports a reconfigured loop (t = {:.3f} s); later designs use it", id_, source, s.t);
    }
    box.clear();
  }
}

void AgentNode::DrainFaultLog() {
  transport::FaultApplied record;
  while (fault_log_reader_->Take(&record))
    if (record.vehicle == id_) fault_log_.push_back(record);
}

bool AgentNode::FaultLogComplete(const transport::Measurement& m) const {
  return fault_log_taken_ + static_cast<int32_t>(fault_log_.size()) >= m.faults_applied;
}

void AgentNode::RunOracle(const transport::Measurement& m) {
  // The records the plant published up to this step (Measurement.faults_applied
  // counts them), in the order it applied them.
  while (!fault_log_.empty() && fault_log_taken_ < m.faults_applied) {
    const transport::FaultApplied record = fault_log_.front();
    fault_log_.pop_front();
    ++fault_log_taken_;
    fdi::TrueFault truth;
    truth.t = record.t;
    truth.actuator = record.actuator;
    truth.type = record.type == transport::kFaultLoe      ? fdi::TrueFault::Type::kLoe
                 : record.type == transport::kFaultOutage ? fdi::TrueFault::Type::kOutage
                 : record.type == transport::kFaultStuck  ? fdi::TrueFault::Type::kStuck
                                                          : fdi::TrueFault::Type::kClear;
    truth.effectiveness = record.effectiveness;
    truth.stuck_value = record.stuck_value;
    // A scenario fault may carry its own report delay (faults[].delay, scenarios E and F).
    if (record.scenario_index >= 0 && record.scenario_index < static_cast<int32_t>(scenario_.faults.size()))
      truth.delay = scenario_.faults[static_cast<size_t>(record.scenario_index)].delay;
    oracle_->OnTrueFault(truth);
  }
  if (const auto report = oracle_->Update(m.t)) Reconfigure(m, *report, "oracle");
}

void AgentNode::DrainNeighbourSets() {
  transport::NeighbourSet set;
  while (neighbour_set_reader_->Take(&set)) neighbour_sets_->Add(set);
}

bool AgentNode::UseNeighbourSet(int32_t seq) {
  if (seq == graph_seq_ && neighbour_sets_->InForce()) return true;
  const NeighbourSet* set = neighbour_sets_->For(seq);
  if (!set) return false;
  view_.in_neighbours = set->in_neighbours;
  view_.pinned = set->pinned;
  graph_seq_ = seq;
  std::string list;
  for (int j : set->in_neighbours) list.append(" ").append(std::to_string(j));
  spdlog::info("vehicle {}: graph {} in force from t = {:.3f} s: in-neighbours{}{}", id_, seq, set->t_switch,
               list.empty() ? " none" : list, set->pinned ? ", pinned" : "");
  return true;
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
  return command_writer_->MatchedReaders() >= 1 && telemetry_writer_->MatchedReaders() >= 1 &&
         status_writer_->MatchedReaders() >= 1;
}

bool AgentNode::Handshake() {
  auto next_announce = Clock::now();
  while (!runtime::ShutdownRequested()) {
    transport::RunStatus run;
    while (run_reader_->Take(&run)) {
      if (run.state == transport::kRunning) return true;
      if (run.state == transport::kAborted || run.state == transport::kFinished) return false;
    }
    DrainStates();  // a fast neighbour may already be at step 0
    if (Clock::now() >= next_announce && Ready()) {
      transport::ParticipantStatus status;
      status.vehicle = id_;
      status.state = transport::kReady;
      status.certificate = certificate_;
      status_writer_->Write(status);
      next_announce = Clock::now() + 100ms;
    }
    participant_->WaitForData(20ms);
  }
  return false;
}

void AgentNode::DrainStates() {
  transport::VehicleState s;
  for (auto& [source, reader] : state_readers_) {
    while (reader->Take(&s)) {
      if (s.vehicle != source) continue;
      inbox_[source][s.step] = s;
      newest_[source] = s;
    }
  }
}

bool AgentNode::NeighboursComplete(long step) const {
  for (int source : view_.sources) {
    if (dropped_.count(source)) continue;
    const auto it = inbox_.find(source);
    if (it == inbox_.end() || !it->second.count(step)) return false;
  }
  return true;
}

void AgentNode::PublishState(const transport::Measurement& m, const std::optional<Eigen::VectorXd>& u0) {
  if (!state_writer_) return;
  transport::VehicleState s;
  s.vehicle = id_;
  s.step = m.step;
  s.t = m.t;
  s.n = n_;
  // Chapter 5: a follower shares its virtual state xbar_i, never its real one (ch5.md §1.3).
  if (switched_) {
    CopyTo(switched_->virtual_state(), &s.x);
  } else {
    s.x = m.x;
  }
  if (u0) {
    s.m = m_;
    CopyTo(*u0, &s.u0);
  }
  s.fdir_reports = fdir_reports_published_;
  state_writer_->Write(s);
}

void AgentNode::ComputeAndPublish(const transport::Measurement& m) {
  const Eigen::VectorXd x = ToVector(m.x, n_);
  const bool lockstep = scenario_.timing.mode == scenario::TimeMode::kLockstep;
  ControlOutput out;
  if (leader_) {
    out = leader_->Compute(x, m.t);
  } else {
    // The state of step k of each source (lockstep) or the newest one (realtime).
    auto state_of = [&](int source) -> const transport::VehicleState* {
      if (dropped_.count(source)) return nullptr;
      if (lockstep) {
        const auto& box = inbox_[source];
        const auto it = box.find(m.step);
        return it == box.end() ? nullptr : &it->second;
      }
      const auto it = newest_.find(source);
      return it == newest_.end() ? nullptr : &it->second;
    };
    std::optional<Eigen::VectorXd> x_leader, u0;
    if (view_.leader) {
      if (const auto* s = state_of(*view_.leader)) {
        if (view_.pinned) x_leader = ToVector(s->x, n_);
        u0 = Eigen::Map<const Eigen::VectorXd>(s->u0.data(), m_);
      }
    }
    std::vector<Eigen::VectorXd> neighbours;
    for (int j : view_.in_neighbours)
      if (const auto* s = state_of(j)) neighbours.push_back(ToVector(s->x, n_));
    if (switched_) {
      // Telemetry carries the virtual consensus error; the monitor evaluates the real one from the truth.
      const SwitchedStep step = switched_->Step(x, neighbours, x_leader);
      out.e = step.e_virtual;
      out.u = step.u;
      out.u_feedback = step.u;
    } else {
      out = follower_->Compute(x, x_leader, neighbours, u0);
    }
  }
  if (estimator_) {
    // A small bounded dither on suspected channels tells LOE from stuck sooner (fdi/estimator_fdi.h).
    const Eigen::VectorXd probe = estimator_->ProbingSignal(m.t);
    out.u += probe;
    out.u_feedback += probe;
    sent_command_ = out.u;
  }
  transport::Command c;
  c.vehicle = id_;
  c.step = m.step;
  c.m = m_;
  CopyTo(out.u, &c.u);
  command_writer_->Write(c);
  transport::Telemetry t;
  t.vehicle = id_;
  t.step = m.step;
  t.t = m.t;
  t.n = n_;
  CopyTo(out.e, &t.e);
  t.m = m_;
  CopyTo(out.u, &t.u);
  CopyTo(out.u_feedback, &t.u_feedback);
  telemetry_writer_->Write(t);
  // Old inbox entries are never needed again.
  for (auto& [source, box] : inbox_) box.erase(box.begin(), box.lower_bound(m.step));
}

int AgentNode::Run() {
  if (!Handshake()) {
    spdlog::error("vehicle {}: the run did not start (aborted or interrupted)", id_);
    return 1;
  }
  const bool lockstep = scenario_.timing.mode == scenario::TimeMode::kLockstep;
  const auto neighbour_timeout = lockstep ? Seconds(scenario_.timing.lost_timeout / 2.0)
                                          : Seconds(0.5 * scenario_.timing.control_period / scenario_.timing.warp);
  while (exit_code_ < 0) {
    if (runtime::ShutdownRequested()) return 1;
    transport::RunStatus run;
    while (run_reader_->Take(&run)) {
      if (run.state == transport::kFinished) exit_code_ = 0;
      if (run.state == transport::kAborted) exit_code_ = 1;
    }
    transport::Measurement m;
    while (measurement_reader_->Take(&m)) pending_.push_back(m);
    // In realtime a backlog is stale: act on the newest measurement only.
    while (!lockstep && pending_.size() > 1) pending_.pop_front();
    DrainStates();
    while (!pending_.empty()) {
      const transport::Measurement& current = pending_.front();
      if (current.lost_mask & (uint64_t{1} << id_)) {
        spdlog::error("vehicle {}: the plant declared this vehicle lost; stopping", id_);
        return 4;
      }
      for (int source : view_.sources)
        if ((current.lost_mask & (uint64_t{1} << source)) && dropped_.insert(source).second)
          spdlog::warn("vehicle {}: neighbour {} was declared lost by the plant; dropped", id_, source);
      if (state_published_step_ < current.step) {
        std::optional<Eigen::VectorXd> u0;
        if (leader_) u0 = leader_->Compute(ToVector(current.x, n_), current.t).u;
        PublishState(current, u0);
        state_published_step_ = current.step;
        waiting_since_ = Clock::now();
      }
      if (!is_leader_) DrainFdir();
      if (fault_log_reader_) DrainFaultLog();
      if (neighbour_set_reader_) DrainNeighbourSets();
      const bool graph_known = !neighbour_set_reader_ || UseNeighbourSet(current.graph_seq);
      if (!graph_known || !NeighboursComplete(current.step) || (!is_leader_ && !FdirComplete(current.step)) ||
          (fault_log_reader_ && !FaultLogComplete(current))) {
        if (Clock::now() - *waiting_since_ < neighbour_timeout) break;  // wait for more data
        if (!graph_known)
          spdlog::warn("vehicle {}: no neighbour set for graph {} at step {}; keeping graph {}", id_, current.graph_seq,
                       current.step, graph_seq_);
        if (lockstep) {
          for (int source : view_.sources)
            if (!dropped_.count(source) && !inbox_[source].count(current.step)) {
              spdlog::warn("vehicle {}: no state from neighbour {} for step {} within {:.2f} s; dropped", id_, source,
                           current.step, scenario_.timing.lost_timeout / 2.0);
              dropped_.insert(source);
            }
        }
      }
      neighbour_wait_ += Clock::now() - *waiting_since_;
      const auto compute_start = Clock::now();
      if (!is_leader_) ApplyNeighbourFdir();
      if (oracle_) RunOracle(current);
      if (estimator_) RunEstimator(current);
      ComputeAndPublish(current);
      compute_time_ += Clock::now() - compute_start;
      ++steps_computed_;
      pending_.pop_front();
    }
    if (exit_code_ >= 0) break;
    const auto wait = pending_.empty() ? std::chrono::nanoseconds(100ms)
                                       : std::max<std::chrono::nanoseconds>(neighbour_timeout - (Clock::now() - *waiting_since_), 0ns);
    participant_->WaitForData(wait);
  }
  command_writer_->WaitForAcknowledgments(5s);
  if (fdir_writer_) fdir_writer_->WaitForAcknowledgments(5s);
  telemetry_writer_->WaitForAcknowledgments(5s);
  const double steps = std::max<double>(1.0, static_cast<double>(steps_computed_));
  spdlog::info("vehicle {}: run {}; timing per step: wait for neighbours {:.1f} us, control and publish {:.1f} us", id_,
               exit_code_ == 0 ? "finished" : "aborted",
               std::chrono::duration<double, std::micro>(neighbour_wait_).count() / steps,
               std::chrono::duration<double, std::micro>(compute_time_).count() / steps);
  return exit_code_;
}

}  // namespace fdir::agent
