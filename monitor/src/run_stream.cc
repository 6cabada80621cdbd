#include "fdir/monitor/run_stream.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "fdir/runtime/wire_codec.h"
#include "fdir/transport/text_field.h"

namespace fdir::monitor {
namespace {

using nlohmann::json;

std::string NameOf(const transport::GraphName& name) { return std::string(name.data(), strnlen(name.data(), name.size())); }

template <size_t N>
json Array(const std::array<double, N>& a, int count) {
  json out = json::array();
  for (int i = 0; i < count && i < static_cast<int>(N); ++i) out.push_back(a[static_cast<size_t>(i)]);
  return out;
}

template <typename T, size_t N>
void ReadArray(const json& j, const char* key, std::array<T, N>* a) {
  if (!j.contains(key)) return;
  const json& v = j.at(key);
  for (size_t i = 0; i < v.size() && i < N; ++i) (*a)[i] = v[i].is_null() ? std::nan("") : v[i].get<T>();
}

const char* EventName(int32_t event) {
  switch (event) {
    case transport::kFdirDetected: return "detection";
    case transport::kFdirIsolated: return "isolation";
    case transport::kFdirReconfigured: return "reconfiguration";
    case transport::kFdirUncertified: return "uncertified";
    case transport::kFdirCleared: return "cleared";
  }
  throw runtime::WireError("unknown FDIR event " + std::to_string(event));
}

int32_t EventCode(const std::string& name) {
  for (int32_t e = transport::kFdirDetected; e <= transport::kFdirCleared; ++e)
    if (name == EventName(e)) return e;
  return 0;
}

// A double in a CSV cell as the batch writer wrote it (17 significant digits, nan spelt "nan").
double ParseCell(const std::string& cell) {
  if (cell == "nan" || cell == "-nan") return std::nan("");
  size_t used = 0;
  const double v = std::stod(cell, &used);
  if (used != cell.size()) throw std::invalid_argument("'" + cell + "' is not a number");
  return v;
}

std::vector<std::string> SplitCsv(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream in(line);
  std::string cell;
  while (std::getline(in, cell, ',')) cells.push_back(cell);
  if (!line.empty() && line.back() == ',') cells.emplace_back();
  return cells;
}

}  // namespace

// --- events.jsonl ----------------------------------------------------------------------------

EventLog::EventLog(const std::string& path, bool append) : out_(path, append ? std::ios::app : std::ios::trunc) {
  if (!out_) throw std::runtime_error("cannot write " + path);
}

void EventLog::Line(const json& j) { out_ << j.dump() << '\n'; }
void EventLog::Flush() { out_.flush(); }

void EventLog::Fault(const transport::FaultApplied& a) {
  const auto type = runtime::FaultTypeOfCommandCode(a.type);
  json j = {{"event", "fault"}, {"step", a.step}, {"t", a.t}, {"vehicle", a.vehicle}, {"actuator", a.actuator},
            {"type", supervisor_free::ToString(type)},
            {"source", a.scenario_index >= 0 ? "scenario" : "fault_inject"}};
  if (type == supervisor_free::FaultType::kLoe) j["effectiveness"] = a.effectiveness;
  if (type == supervisor_free::FaultType::kStuck) j["value"] = a.stuck_value;
  j["request_id"] = a.request_id;
  j["scenario_index"] = a.scenario_index;
  Line(j);
}

void EventLog::FaultCommand(const transport::FaultCommand& c, const transport::FaultAck& ack) {
  json j = {{"event", "fault_command"}, {"step", nullptr}, {"t", ack.t_apply}, {"request_id", c.request_id},
            {"vehicle", c.vehicle}, {"actuator", c.actuator}, {"type", c.type}, {"effectiveness", c.effectiveness},
            {"has_value", c.has_value}, {"value", c.value}, {"apply_now", c.apply_now}, {"t_apply", c.t_apply},
            {"accepted", ack.accepted != 0}};
  if (!ack.accepted) j["reason"] = std::string(ack.reason.data(), strnlen(ack.reason.data(), ack.reason.size()));
  Line(j);
}

void EventLog::Fdir(const transport::FdirStatus& r) {
  json channels = json::array();
  for (int k = 0; k < r.m && k < transport::kMaxInputs; ++k) channels.push_back(runtime::ChannelName(r.fault_type[static_cast<size_t>(k)]));
  json j = {{"event", EventName(r.event)}, {"step", r.step}, {"t", r.t}, {"vehicle", r.vehicle},
            {"fdi_mode", runtime::FdiModeName(r.fdi_mode)}, {"channels", channels},
            {"effectiveness", Array(r.effectiveness, r.m)}, {"bound", Array(r.bound, r.m)},
            {"stuck_value", Array(r.stuck_value, r.m)}, {"confidence", Array(r.confidence, r.m)},
            {"t_fault", r.t_fault}, {"t_detected", r.t_detected},
            {"t_reconfigured", std::isfinite(r.t_reconfigured) ? json(r.t_reconfigured) : json()},
            {"solve_ms", r.solve_ms}, {"design_mode", runtime::DesignModeName(r.design_mode)},
            {"certified", r.certified != 0}, {"certificate", r.certificate}, {"m", r.m}, {"n", r.n}};
  // The gain in force and its Lyapunov matrix (what a resumed monitor needs for the team check).
  const int kn = std::min(r.m * r.n, transport::kMaxInputs * transport::kMaxStates);
  json K = json::array(), P = json::array();
  for (int i = 0; i < kn; ++i) K.push_back(r.K[static_cast<size_t>(i)]);
  for (int i = 0; i < std::min(r.n * r.n, transport::kMaxStates * transport::kMaxStates); ++i) P.push_back(r.P[static_cast<size_t>(i)]);
  j["K"] = K;
  j["P"] = P;
  if (r.team_state != transport::kTeamNone)
    j["team"] = {{"state", r.team_state}, {"margin", std::isfinite(r.team_margin) ? json(r.team_margin) : json()},
                 {"evaluations", r.team_evaluations},
                 {"reason", std::string(r.team_reason.data(), strnlen(r.team_reason.data(), r.team_reason.size()))}};
  if (r.stuck_choice != transport::kStuckNotEvaluated)
    j["stuck"] = {{"choice", r.stuck_choice},
                  {"compensated", std::isfinite(r.steady_rate_compensated) ? json(r.steady_rate_compensated) : json()},
                  {"uncompensated", std::isfinite(r.steady_rate_uncompensated) ? json(r.steady_rate_uncompensated) : json()}};
  j["probe"] = {{"energy", r.probe_energy}, {"seconds", r.probe_time}, {"peak", r.probe_peak}, {"probes", r.probes}};
  j["fault_type"] = json::array();
  for (int k = 0; k < r.m && k < transport::kMaxInputs; ++k) j["fault_type"].push_back(r.fault_type[static_cast<size_t>(k)]);
  Line(j);
}

void EventLog::Graph(const transport::GraphState& g) {
  json edges = json::array();
  for (int k = 0; k < g.edge_count && k < transport::kMaxGraphEdges; ++k)
    edges.push_back({g.edge_from[static_cast<size_t>(k)], g.edge_to[static_cast<size_t>(k)]});
  Line({{"event", "graph_switch"}, {"step", g.step_from}, {"t", g.t_switch}, {"seq", g.seq}, {"graph", NameOf(g.name)},
        {"graph_index", g.graph_index}, {"directed", g.directed != 0}, {"edges", edges}});
}

void EventLog::Loss(int vehicle, long step, double t) {
  Line({{"event", "loss"}, {"step", step}, {"t", t}, {"vehicle", vehicle}});
}

void EventLog::Gap(const StepGap& gap, double dt) {
  Line({{"event", "steps_missing"}, {"step", gap.first}, {"t", static_cast<double>(gap.first) * dt}, {"first", gap.first},
        {"last", gap.last}});
}

void EventLog::Note(const std::string& name, long step, double t, const json& fields) {
  json j = {{"event", name}, {"step", step}, {"t", t}};
  for (const auto& [key, value] : fields.items()) j[key] = value;
  Line(j);
}

ResumedEvents LoadEvents(const std::string& path, RunRecord* record) {
  ResumedEvents out;
  std::ifstream in(path);
  if (!in) return out;
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (line.empty()) continue;
    const json j = json::parse(line, nullptr, /*allow_exceptions=*/false);
    if (j.is_discarded()) {
      if (in.peek() == EOF) break;  // the last line, cut short by the kill
      throw std::runtime_error(path + ":" + std::to_string(number) + ": not a JSON event");
    }
    try {
      const std::string event = j.at("event").get<std::string>();
      if (event == "fault") {
        transport::FaultApplied a;
        a.step = j.at("step").get<int64_t>();
        a.t = j.at("t").get<double>();
        a.vehicle = j.at("vehicle").get<int32_t>();
        a.actuator = j.at("actuator").get<int32_t>();
        const std::string type = j.at("type").get<std::string>();
        const auto parsed = supervisor_free::FaultTypeFromString(type);
        if (!parsed) throw std::invalid_argument("unknown fault type '" + type + "'");
        a.type = runtime::FaultCommandCode(*parsed);
        a.effectiveness = j.value("effectiveness", 1.0);
        a.stuck_value = j.value("value", 0.0);
        a.request_id = j.at("request_id").get<int64_t>();
        a.scenario_index = j.at("scenario_index").get<int32_t>();
        record->Add(a);
      } else if (event == "fault_command") {
        transport::FaultCommand c;
        c.request_id = j.at("request_id").get<int64_t>();
        c.vehicle = j.at("vehicle").get<int32_t>();
        c.actuator = j.at("actuator").get<int32_t>();
        c.type = j.at("type").get<int32_t>();
        c.effectiveness = j.at("effectiveness").get<double>();
        c.has_value = j.at("has_value").get<int32_t>();
        c.value = j.at("value").get<double>();
        c.apply_now = j.at("apply_now").get<int32_t>();
        c.t_apply = j.at("t_apply").get<double>();
        transport::FaultAck ack;
        ack.request_id = c.request_id;
        ack.accepted = j.at("accepted").get<bool>() ? 1 : 0;
        ack.t_apply = j.at("t").get<double>();
        record->Add(c);
        record->Add(ack);
      } else if (const int32_t code = EventCode(event)) {
        transport::FdirStatus r;
        r.event = code;
        r.vehicle = j.at("vehicle").get<int32_t>();
        r.step = j.at("step").get<int64_t>();
        r.t = j.at("t").get<double>();
        r.fdi_mode = runtime::FdiModeCode(j.at("fdi_mode").get<std::string>());
        r.m = j.at("m").get<int32_t>();
        r.n = j.at("n").get<int32_t>();
        ReadArray(j, "fault_type", &r.fault_type);
        ReadArray(j, "effectiveness", &r.effectiveness);
        ReadArray(j, "bound", &r.bound);
        ReadArray(j, "stuck_value", &r.stuck_value);
        ReadArray(j, "confidence", &r.confidence);
        ReadArray(j, "K", &r.K);
        ReadArray(j, "P", &r.P);
        r.t_fault = j.at("t_fault").get<double>();
        r.t_detected = j.at("t_detected").get<double>();
        r.t_reconfigured = j.at("t_reconfigured").is_null() ? std::nan("") : j.at("t_reconfigured").get<double>();
        r.solve_ms = j.at("solve_ms").get<double>();
        const std::string mode = j.at("design_mode").get<std::string>();
        for (int32_t d = transport::kDesignHealthy; d <= transport::kDesignLocal; ++d)
          if (mode == runtime::DesignModeName(d)) r.design_mode = d;
        r.certified = j.at("certified").get<bool>() ? 1 : 0;
        r.certificate = j.at("certificate").get<double>();
        if (j.contains("team")) {
          const json& t = j.at("team");
          r.team_state = t.at("state").get<int32_t>();
          r.team_margin = t.at("margin").is_null() ? std::nan("") : t.at("margin").get<double>();
          r.team_evaluations = t.at("evaluations").get<int32_t>();
          transport::SetText(r.team_reason, t.at("reason").get<std::string>());
        }
        if (j.contains("stuck")) {
          const json& t = j.at("stuck");
          auto rate = [](const json& x) { return x.is_null() ? std::nan("") : x.get<double>(); };
          r.stuck_choice = t.at("choice").get<int32_t>();
          r.steady_rate_compensated = rate(t.at("compensated"));
          r.steady_rate_uncompensated = rate(t.at("uncompensated"));
        }
        if (j.contains("probe")) {
          const json& p = j.at("probe");
          r.probe_energy = p.at("energy").get<double>();
          r.probe_time = p.at("seconds").get<double>();
          r.probe_peak = p.at("peak").get<double>();
          r.probes = p.at("probes").get<int32_t>();
        }
        record->Add(r);
      } else if (event == "graph_switch") {
        transport::GraphState g;
        g.seq = j.at("seq").get<int32_t>();
        g.graph_index = j.at("graph_index").get<int32_t>();
        transport::SetText(g.name, j.at("graph").get<std::string>());
        g.step_from = j.at("step").get<int64_t>();
        g.t_switch = j.at("t").get<double>();
        g.directed = j.at("directed").get<bool>() ? 1 : 0;
        for (const json& e : j.at("edges")) {
          if (g.edge_count >= transport::kMaxGraphEdges) break;
          g.edge_from[static_cast<size_t>(g.edge_count)] = e.at(0).get<int32_t>();
          g.edge_to[static_cast<size_t>(g.edge_count)] = e.at(1).get<int32_t>();
          ++g.edge_count;
        }
        record->Add(g);
      } else if (event == "loss") {
        out.lost_mask |= uint64_t{1} << j.at("vehicle").get<int>();
      } else if (event == "monitor_resume") {
        ++out.monitor_restarts;
      } else if (event == "steps_missing") {
        out.gaps.push_back({j.at("first").get<long>(), j.at("last").get<long>()});
      }
    } catch (const std::exception& e) {
      throw std::runtime_error(path + ":" + std::to_string(number) + ": cannot read the event: " + e.what());
    }
  }
  return out;
}

// --- trajectory.csv ------------------------------------------------------------------------------

TrajectoryStream::TrajectoryStream(RunRecord* record, const std::string& path, bool resume) : record_(record), path_(path) {
  const auto& s = record->scenario();
  for (int id : s.VehicleIds()) {
    n_ = std::max(n_, s.ModelOf(id).n());
    m_ = std::max(m_, s.ModelOf(id).m());
    ne_ = std::max(ne_, ErrorSizeOf(s, id));
    fault_state_[id].assign(static_cast<size_t>(s.ModelOf(id).m()), "healthy");
    fdi_state_[id].assign(static_cast<size_t>(s.ModelOf(id).m()), "healthy");
  }
  std::ostringstream header;
  header << "t,id";
  for (int i = 1; i <= n_; ++i) header << ",x" << i;
  for (int i = 1; i <= m_; ++i) header << ",u" << i;
  for (int i = 1; i <= ne_; ++i) header << ",e" << i;
  for (int i = 1; i <= m_; ++i) header << ",u_applied" << i;
  for (int i = 1; i <= m_; ++i) header << ",u_feedback" << i;
  for (int i = 1; i <= m_; ++i) header << ",fault" << i;
  for (int i = 1; i <= m_; ++i) header << ",fdi" << i;

  std::uintmax_t keep = 0;  // bytes of whole steps on resume
  if (resume && std::filesystem::exists(path)) {
    std::ifstream in(path);
    std::string line;
    if (!std::getline(in, line) || line != header.str())
      throw std::runtime_error(path + ": not a trajectory of this scenario written by this version (header differs)");
    keep = line.size() + 1;
    const std::vector<int> ids = s.VehicleIds();
    const double dt = s.timing.control_period;
    std::vector<std::vector<std::string>> group;  // the rows of one step
    std::uintmax_t offset = keep;
    int number = 1;
    while (std::getline(in, line)) {
      ++number;
      if (in.eof()) break;  // no newline: cut short by the kill
      offset += line.size() + 1;
      group.push_back(SplitCsv(line));
      if (group.size() < ids.size()) continue;
      try {
        const long k = std::lround(ParseCell(group[0][0]) / dt);
        for (size_t v = 0; v < ids.size(); ++v) {
          const auto& c = group[v];
          const int id = ids[v];
          const int ni = s.ModelOf(id).n(), mi = s.ModelOf(id).m(), ei = ErrorSizeOf(s, id);
          if (c.size() != static_cast<size_t>(2 + n_ + m_ + ne_ + 4 * m_) || std::stoi(c[1]) != id)
            throw std::invalid_argument("expected the row of vehicle " + std::to_string(id));
          transport::PlantTruth truth;
          truth.vehicle = id;
          truth.step = k;
          truth.t = ParseCell(c[0]);
          truth.n = ni;
          truth.m = mi;
          transport::Telemetry tel;
          tel.vehicle = id;
          tel.step = k;
          tel.t = truth.t;
          tel.n = ei;
          tel.m = mi;
          size_t col = 2;
          for (int i = 0; i < n_; ++i, ++col) if (i < ni) truth.x[static_cast<size_t>(i)] = ParseCell(c[col]);
          for (int i = 0; i < m_; ++i, ++col) if (i < mi) truth.u_commanded[static_cast<size_t>(i)] = ParseCell(c[col]);
          bool has_telemetry = true;
          for (int i = 0; i < ne_; ++i, ++col)
            if (i < ei) {
              tel.e[static_cast<size_t>(i)] = ParseCell(c[col]);
              has_telemetry = has_telemetry && !std::isnan(tel.e[static_cast<size_t>(i)]);
            }
          for (int i = 0; i < m_; ++i, ++col) if (i < mi) truth.u_applied[static_cast<size_t>(i)] = ParseCell(c[col]);
          for (int i = 0; i < m_; ++i, ++col) if (i < mi) tel.u_feedback[static_cast<size_t>(i)] = ParseCell(c[col]);
          record->Add(truth);
          if (has_telemetry) record->Add(tel);
        }
        // The fault and FDI columns of later rows follow from the events already loaded.
        next_ = k + 1;
        ++written_;
      } catch (const std::exception& e) {
        throw std::runtime_error(path + ":" + std::to_string(number) + ": cannot read the row: " + e.what());
      }
      keep = offset;
      group.clear();
    }
    in.close();
    std::filesystem::resize_file(path, keep);
    out_.open(path, std::ios::app);
  } else {
    out_.open(path, std::ios::trunc);
    if (out_) out_ << header.str() << "\n";
  }
  if (!out_) throw std::runtime_error("cannot write " + path);
  out_.precision(17);
}

std::vector<StepGap> TrajectoryStream::Advance(uint64_t lost_mask, bool final) {
  // New faults and reports, kept per vehicle in step order (each vehicle's come in order).
  const auto& faults = record_->applied_faults();
  for (; faults_seen_ < faults.size(); ++faults_seen_) pending_faults_[faults[faults_seen_].vehicle].push_back(faults[faults_seen_]);
  const auto& reports = record_->fdir_reports();
  for (; reports_seen_ < reports.size(); ++reports_seen_) pending_reports_[reports[reports_seen_].vehicle].push_back(reports[reports_seen_]);
  for (auto& [id, list] : pending_faults_)
    std::stable_sort(list.begin(), list.end(), [](const auto& a, const auto& b) { return a.step < b.step; });
  for (auto& [id, list] : pending_reports_)
    std::stable_sort(list.begin(), list.end(), [](const auto& a, const auto& b) { return a.step < b.step; });

  const auto& s = record_->scenario();
  const long end = static_cast<long>(record_->steps(s.VehicleIds().front()).size());
  std::vector<StepGap> gaps;
  for (; next_ < end; ++next_) {
    bool truth_lost = false, ready = true, any_truth = false;
    for (int id : s.VehicleIds()) {
      const StepRecord& r = record_->steps(id)[static_cast<size_t>(next_)];
      any_truth = any_truth || r.has_truth;
      if (!r.has_truth) {
        if (record_->latest_truth_step(id) > next_ || final) truth_lost = true;
        else ready = false;
        continue;
      }
      const bool lost = lost_mask & (uint64_t{1} << id);
      if (!r.has_telemetry && !lost && !final && record_->latest_telemetry_step(id) <= next_) ready = false;
    }
    if (truth_lost) {
      if (final && !any_truth) {
        // Past the last step anyone heard: the end of the recording, not a gap, unless later steps were heard.
        bool later = false;
        for (int id : s.VehicleIds()) later = later || record_->latest_truth_step(id) > next_;
        if (!later) break;
      }
      if (!gaps.empty() && gaps.back().last == next_ - 1) gaps.back().last = next_;
      else gaps.push_back({next_, next_});
      continue;
    }
    if (!ready) break;
    WriteStep(next_);
  }
  out_.flush();
  if (!out_) throw std::runtime_error("cannot write " + path_);
  return gaps;
}

namespace {

// What `out << v` writes at the stream's precision 17 (printf "%.17g"), through std::to_chars:
// the same characters (both round correctly, "C" locale, nan and inf alike) without glibc
// printf's multi-precision digit loop, which was most of the monitor's own CPU per step.
void PutReal(std::ostream& out, double v) {
  char text[32];
  const std::to_chars_result written = std::to_chars(text, text + sizeof text, v, std::chars_format::general, 17);
  out.write(text, written.ptr - text);
}

}  // namespace

void TrajectoryStream::WriteStep(long k) {
  const auto& s = record_->scenario();
  for (int id : s.VehicleIds()) {
    // The fault and FDI state in force at step k (the latest record of a step <= k).
    auto& faults = pending_faults_[id];
    size_t used = 0;
    for (; used < faults.size() && faults[used].step <= k; ++used) {
      const auto& a = faults[used];
      auto& state = fault_state_[id];
      if (a.actuator >= 1 && a.actuator <= static_cast<int>(state.size()))
        state[static_cast<size_t>(a.actuator - 1)] = runtime::ChannelName(runtime::ChannelCode(runtime::FaultTypeOfCommandCode(a.type)));
    }
    faults.erase(faults.begin(), faults.begin() + static_cast<long>(used));
    auto& reports = pending_reports_[id];
    used = 0;
    for (; used < reports.size() && reports[used].step <= k; ++used) {
      auto& state = fdi_state_[id];
      for (int j = 0; j < static_cast<int>(state.size()) && j < reports[used].m; ++j)
        state[static_cast<size_t>(j)] = runtime::ChannelName(reports[used].fault_type[static_cast<size_t>(j)]);
    }
    reports.erase(reports.begin(), reports.begin() + static_cast<long>(used));

    const StepRecord& r = record_->steps(id)[static_cast<size_t>(k)];
    const int ni = s.ModelOf(id).n(), mi = s.ModelOf(id).m(), ei = ErrorSizeOf(s, id);
    PutReal(out_, r.truth.t);
    out_ << ',' << id;
    auto reals = [&](int width, int used, auto value) {
      for (int i = 0; i < width; ++i) {
        out_ << ',';
        if (i < used) PutReal(out_, value(static_cast<size_t>(i)));
      }
    };
    reals(n_, ni, [&](size_t i) { return r.truth.x[i]; });
    reals(m_, mi, [&](size_t i) { return r.truth.u_commanded[i]; });
    // e is what the agent reported; nan once its agent is gone.
    reals(ne_, ei, [&](size_t i) { return r.has_telemetry ? r.telemetry.e[i] : NAN; });
    reals(m_, mi, [&](size_t i) { return r.truth.u_applied[i]; });
    reals(m_, mi, [&](size_t i) { return r.has_telemetry ? r.telemetry.u_feedback[i] : NAN; });
    for (int i = 0; i < m_; ++i) i < mi ? out_ << ',' << fault_state_[id][static_cast<size_t>(i)] : out_ << ',';
    for (int i = 0; i < m_; ++i) i < mi ? out_ << ',' << fdi_state_[id][static_cast<size_t>(i)] : out_ << ',';
    out_ << '\n';
  }
  ++written_;
}

}  // namespace fdir::monitor
