#include "topic_catalogue.h"

#include <cstring>

#include <nlohmann/json.hpp>

#include "fdir/transport/topics.h"

namespace fdir::transport {
// JSON of every message struct, field for field as in messages.h (and the IDL).
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(Measurement, vehicle, step, t, n, x, lost_mask, faults_applied, graph_seq,
                                   held_step, m, u_held, run_id)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(VehicleState, vehicle, step, t, n, x, m, u0, fdir_reports, run_id)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(Command, vehicle, step, m, u, run_id)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(PlantTruth, vehicle, step, t, n, x, m, u_commanded, u_applied, run_id)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(Telemetry, vehicle, step, t, n, e, m, u, u_feedback, probe_energy, probe_time,
                                   probe_peak, probes, run_id)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(ParticipantStatus, vehicle, state, certificate, reason, run_id)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(RunStatus, state, step, steps_total, t, lost_mask, deadline_misses, wall_seconds,
                                   stalled_mask, run_id)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(FdirStatus, vehicle, step, t, event, fdi_mode, m, fault_type, effectiveness, bound,
                                   stuck_value, confidence, t_fault, t_detected, t_reconfigured, solve_ms, n, P, K,
                                   certificate, design_mode, certified, team_margin, team_state,
                                   team_evaluations, team_reason, stuck_choice,
                                   steady_rate_compensated, steady_rate_uncompensated, probe_energy, probe_time,
                                   probe_peak, probes, run_id)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(FaultCommand, request_id, vehicle, actuator, type, effectiveness, has_value, value,
                                   apply_now, t_apply, run_id)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(FaultAck, request_id, accepted, t_apply, reason, run_id)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(FaultApplied, step, t, vehicle, actuator, type, effectiveness, stuck_value, request_id,
                                   scenario_index, run_id)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(GraphState, seq, graph_index, name, step_from, t_switch, directed, edge_count,
                                   edge_from, edge_to, run_id)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(NeighbourSet, vehicle, seq, step_from, t_switch, pinned, count, in_neighbours, run_id)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(GraphSwitchCommand, request_id, graph, apply_now, t_apply, run_id)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(GraphSwitchAck, request_id, accepted, t_apply, seq, reason, run_id)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(TeamCertChunk, vehicle, to, session, kind, phase, step, commit_step, proposer, seq, length,
                                   offset, count, data, run_id)
}  // namespace fdir::transport

namespace fdir::tools {
namespace {

using transport::MessageType;
using nlohmann::json;

struct Pattern {
  const char* prefix;  // the name, or the prefix of a per-vehicle name
  bool per_vehicle;
  const char* type_name;
  MessageType type;
};

// The one list of the project's topics (topics.h): team-wide first, then per vehicle.
const Pattern kPatterns[] = {
    {transport::kRunStatusTopic, false, "fdir_msgs::RunStatus", MessageType::kRunStatus},
    {transport::kParticipantStatusTopic, false, "fdir_msgs::ParticipantStatus", MessageType::kParticipantStatus},
    {transport::kPlantTruthTopic, false, "fdir_msgs::PlantTruth", MessageType::kPlantTruth},
    {transport::kTelemetryTopic, false, "fdir_msgs::Telemetry", MessageType::kTelemetry},
    {transport::kFaultCommandTopic, false, "fdir_msgs::FaultCommand", MessageType::kFaultCommand},
    {transport::kFaultAckTopic, false, "fdir_msgs::FaultAck", MessageType::kFaultAck},
    {transport::kFaultAppliedTopic, false, "fdir_msgs::FaultApplied", MessageType::kFaultApplied},
    {transport::kGraphStateTopic, false, "fdir_msgs::GraphState", MessageType::kGraphState},
    {transport::kGraphSwitchCommandTopic, false, "fdir_msgs::GraphSwitchCommand", MessageType::kGraphSwitchCommand},
    {transport::kGraphSwitchAckTopic, false, "fdir_msgs::GraphSwitchAck", MessageType::kGraphSwitchAck},
    {"fdir_measurement_", true, "fdir_msgs::Measurement", MessageType::kMeasurement},
    {"fdir_command_", true, "fdir_msgs::Command", MessageType::kCommand},
    {"fdir_state_", true, "fdir_msgs::VehicleState", MessageType::kVehicleState},
    {"fdir_fdir_status_", true, "fdir_msgs::FdirStatus", MessageType::kFdirStatus},
    {"fdir_neighbours_", true, "fdir_msgs::NeighbourSet", MessageType::kNeighbourSet},
    {"fdir_team_cert_", true, "fdir_msgs::TeamCertChunk", MessageType::kTeamCertChunk},
};

// Fixed arrays cut to their used length, char arrays as text, so that a sample reads as it means.
void Tidy(json* j) {
  auto cut = [&](const char* key, long length) {
    if (j->contains(key) && (*j)[key].is_array() && length >= 0 && static_cast<size_t>(length) < (*j)[key].size())
      (*j)[key].erase((*j)[key].begin() + length, (*j)[key].end());
  };
  const long n = j->value("n", -1L), m = j->value("m", -1L);
  for (const char* key : {"x", "e"}) cut(key, n);
  for (const char* key : {"u", "u0", "u_held", "u_commanded", "u_applied", "u_feedback", "fault_type", "effectiveness", "bound",
                          "stuck_value", "confidence"})
    cut(key, m);
  if (n >= 0 && m >= 0) cut("K", m * n);
  if (n >= 0) cut("P", n * n);
  cut("edge_from", j->value("edge_count", -1L));
  cut("edge_to", j->value("edge_count", -1L));
  cut("in_neighbours", j->value("count", -1L));
  cut("data", j->value("count", -1L));
  // The run as command lines, run.json and logs write it (16 hex digits).
  if (j->contains("run_id") && (*j)["run_id"].is_number_unsigned())
    (*j)["run_id"] = transport::RunIdText((*j)["run_id"].get<transport::RunId>());
  for (const char* key : {"reason", "name", "graph", "team_reason"}) {
    if (!j->contains(key) || !(*j)[key].is_array()) continue;
    std::string text;
    for (const json& c : (*j)[key]) {
      const int v = c.get<int>();
      if (v == 0) break;
      text += static_cast<char>(v);
    }
    (*j)[key] = text;
  }
}

}  // namespace

std::vector<TopicInfo> KnownTopics(int max_vehicle) {
  std::vector<TopicInfo> out;
  for (const Pattern& p : kPatterns)
    if (!p.per_vehicle) out.push_back({p.prefix, p.type_name, p.type});
  for (int id = 0; id <= max_vehicle; ++id)
    for (const Pattern& p : kPatterns)
      if (p.per_vehicle) out.push_back({p.prefix + std::to_string(id), p.type_name, p.type});
  return out;
}

const TopicInfo* FindTopic(const std::vector<TopicInfo>& topics, const std::string& name) {
  for (const TopicInfo& t : topics)
    if (t.name == name) return &t;
  return nullptr;
}

std::string KnownTopicNames() {
  std::string out;
  for (const Pattern& p : kPatterns) out += (out.empty() ? "" : ", ") + std::string(p.prefix) + (p.per_vehicle ? "<id>" : "");
  return out;
}

struct AnyReader::Impl {
  std::function<bool(json*)> take;  // false when nothing waits
  std::function<int()> matched;
};

AnyReader::AnyReader(transport::Participant& participant, const TopicInfo& topic) : impl_(std::make_unique<Impl>()) {
  auto make = [&](auto type_tag) {
    using T = typename decltype(type_tag)::type;
    std::shared_ptr<transport::Reader<T>> reader = participant.CreateReader<T>(topic.name);
    impl_->take = [reader](json* out) {
      T sample;
      if (!reader->Take(&sample)) return false;
      if (out) {
        *out = sample;
        Tidy(out);
      }
      return true;
    };
    impl_->matched = [reader] { return reader->MatchedWriters(); };
  };
  switch (topic.type) {
    case MessageType::kMeasurement: make(std::type_identity<transport::Measurement>{}); break;
    case MessageType::kVehicleState: make(std::type_identity<transport::VehicleState>{}); break;
    case MessageType::kCommand: make(std::type_identity<transport::Command>{}); break;
    case MessageType::kPlantTruth: make(std::type_identity<transport::PlantTruth>{}); break;
    case MessageType::kTelemetry: make(std::type_identity<transport::Telemetry>{}); break;
    case MessageType::kParticipantStatus: make(std::type_identity<transport::ParticipantStatus>{}); break;
    case MessageType::kRunStatus: make(std::type_identity<transport::RunStatus>{}); break;
    case MessageType::kFdirStatus: make(std::type_identity<transport::FdirStatus>{}); break;
    case MessageType::kFaultCommand: make(std::type_identity<transport::FaultCommand>{}); break;
    case MessageType::kFaultAck: make(std::type_identity<transport::FaultAck>{}); break;
    case MessageType::kFaultApplied: make(std::type_identity<transport::FaultApplied>{}); break;
    case MessageType::kGraphState: make(std::type_identity<transport::GraphState>{}); break;
    case MessageType::kNeighbourSet: make(std::type_identity<transport::NeighbourSet>{}); break;
    case MessageType::kGraphSwitchCommand: make(std::type_identity<transport::GraphSwitchCommand>{}); break;
    case MessageType::kGraphSwitchAck: make(std::type_identity<transport::GraphSwitchAck>{}); break;
    case MessageType::kTeamCertChunk: make(std::type_identity<transport::TeamCertChunk>{}); break;
  }
}

AnyReader::~AnyReader() = default;

std::string AnyReader::Take() {
  json j;
  return impl_->take(&j) ? j.dump() : std::string();
}

long AnyReader::Drain() {
  long count = 0;
  while (impl_->take(nullptr)) ++count;
  return count;
}

int AnyReader::MatchedWriters() const { return impl_->matched(); }

}  // namespace fdir::tools
