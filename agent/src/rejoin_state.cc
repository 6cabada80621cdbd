#include "fdir/agent/rejoin_state.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <type_traits>
#include <utility>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

namespace fdir::agent {
namespace {

constexpr char kMagic[8] = {'F', 'D', 'I', 'R', 'J', 'R', 'N', '1'};
constexpr uint32_t kJournalVersion = 3;  // 2: a team adoption carries its commit step; 3: the followed topology
constexpr int kStateVersion = 1;
constexpr const char* kStateFormat = "fdir-agent-state";
constexpr int kMaxDimension = 256;     // rows, columns or length of a journaled matrix/vector
constexpr uint32_t kMaxRecordBytes = 64u << 20;

static_assert(std::is_trivially_copyable_v<transport::Measurement> && std::is_trivially_copyable_v<transport::FdirStatus> &&
              std::is_trivially_copyable_v<transport::FaultApplied> && std::is_trivially_copyable_v<transport::Command> &&
              std::is_trivially_copyable_v<transport::Telemetry>,
              "journaled messages are written as their bytes");

/// The journal's header: the build's message layout is part of it (a journal is for this build).
struct Header {
  char magic[8];
  uint32_t version;
  int32_t vehicle;
  uint64_t run_id;
  int32_t n, m;
  uint32_t sizes[5];
};

Header HeaderOf(const RejoinIdentity& who) {
  Header h{};
  std::memcpy(h.magic, kMagic, sizeof kMagic);
  h.version = kJournalVersion;
  h.vehicle = who.vehicle;
  h.run_id = who.run_id;
  h.n = who.n;
  h.m = who.m;
  h.sizes[0] = sizeof(transport::Measurement);
  h.sizes[1] = sizeof(transport::FdirStatus);
  h.sizes[2] = sizeof(transport::FaultApplied);
  h.sizes[3] = sizeof(transport::Command);
  h.sizes[4] = sizeof(transport::Telemetry);
  return h;
}

uint32_t Fnv1a(const std::string& bytes) {
  uint32_t h = 2166136261u;
  for (unsigned char c : bytes) h = (h ^ c) * 16777619u;
  return h;
}

class Out {
 public:
  template <class T>
  void Raw(const T& value) {
    static_assert(std::is_trivially_copyable_v<T>);
    bytes_.append(reinterpret_cast<const char*>(&value), sizeof(T));
  }
  void Vector(const Eigen::VectorXd& v) {
    Raw(static_cast<int32_t>(v.size()));
    bytes_.append(reinterpret_cast<const char*>(v.data()), sizeof(double) * static_cast<size_t>(v.size()));
  }
  void Matrix(const Eigen::MatrixXd& a) {
    Raw(static_cast<int32_t>(a.rows()));
    Raw(static_cast<int32_t>(a.cols()));
    bytes_.append(reinterpret_cast<const char*>(a.data()), sizeof(double) * static_cast<size_t>(a.size()));
  }
  template <class T>
  void List(const std::vector<T>& items) {
    Raw(static_cast<uint32_t>(items.size()));
    for (const T& item : items) Raw(item);
  }
  std::string& bytes() { return bytes_; }

 private:
  std::string bytes_;
};

class In {
 public:
  In(const std::string& bytes, std::string where) : bytes_(bytes), where_(std::move(where)) {}
  template <class T>
  T Raw(const char* what) {
    static_assert(std::is_trivially_copyable_v<T>);
    Need(sizeof(T), what);
    T value;
    std::memcpy(&value, bytes_.data() + at_, sizeof(T));
    at_ += sizeof(T);
    return value;
  }
  int32_t Dimension(const char* what) {
    const auto d = Raw<int32_t>(what);
    if (d < 0 || d > kMaxDimension) Fail(fmt::format("{} has size {} (0 to {})", what, d, kMaxDimension));
    return d;
  }
  Eigen::VectorXd Vector(const char* what) {
    Eigen::VectorXd v(Dimension(what));
    Need(sizeof(double) * static_cast<size_t>(v.size()), what);
    std::memcpy(v.data(), bytes_.data() + at_, sizeof(double) * static_cast<size_t>(v.size()));
    at_ += sizeof(double) * static_cast<size_t>(v.size());
    return v;
  }
  Eigen::MatrixXd Matrix(const char* what) {
    const int32_t rows = Dimension(what), cols = Dimension(what);
    Eigen::MatrixXd a(rows, cols);
    Need(sizeof(double) * static_cast<size_t>(a.size()), what);
    std::memcpy(a.data(), bytes_.data() + at_, sizeof(double) * static_cast<size_t>(a.size()));
    at_ += sizeof(double) * static_cast<size_t>(a.size());
    return a;
  }
  template <class T>
  std::vector<T> List(const char* what) {
    const auto count = Raw<uint32_t>(what);
    if (count > kMaxRecordBytes / sizeof(T)) Fail(fmt::format("{}: {} entries", what, count));
    std::vector<T> items;
    for (uint32_t k = 0; k < count; ++k) items.push_back(Raw<T>(what));
    return items;
  }
  bool done() const { return at_ == bytes_.size(); }
  [[noreturn]] void Fail(const std::string& why) const { throw RejoinError(where_ + ": " + why); }

 private:
  void Need(size_t count, const char* what) const {
    if (bytes_.size() - at_ < count) Fail(fmt::format("record ends inside {}", what));
  }
  const std::string& bytes_;
  std::string where_;
  size_t at_ = 0;
};

void EncodeIds(Out& out, const std::vector<int>& ids) {
  std::vector<int32_t> wire(ids.begin(), ids.end());
  out.List(wire);
}

std::vector<int> DecodeIds(In& in, const char* what) {
  std::vector<int> ids;
  for (int32_t id : in.List<int32_t>(what)) {
    if (id < 0 || id >= transport::kMaxVehicles) in.Fail(fmt::format("{}: vehicle {} (0 to {})", what, id, transport::kMaxVehicles - 1));
    ids.push_back(id);
  }
  if (ids.size() > static_cast<size_t>(transport::kMaxVehicles)) in.Fail(fmt::format("{}: {} vehicles", what, ids.size()));
  return ids;
}

void EncodeSets(Out& out, const std::vector<NeighbourSet>& sets) {
  out.Raw(static_cast<uint32_t>(sets.size()));
  for (const NeighbourSet& set : sets) {
    out.Raw(static_cast<int32_t>(set.seq));
    out.Raw(static_cast<int64_t>(set.step_from));
    out.Raw(set.t_switch);
    out.Raw(static_cast<uint8_t>(set.pinned ? 1 : 0));
    EncodeIds(out, set.in_neighbours);
  }
}

std::vector<NeighbourSet> DecodeSets(In& in, const char* what) {
  const auto count = in.Raw<uint32_t>(what);
  if (count > 4096) in.Fail(fmt::format("{}: {} neighbour sets", what, count));
  std::vector<NeighbourSet> sets;
  for (uint32_t k = 0; k < count; ++k) {
    NeighbourSet set;
    set.seq = in.Raw<int32_t>("neighbour set seq");
    set.step_from = static_cast<long>(in.Raw<int64_t>("neighbour set step_from"));
    set.t_switch = in.Raw<double>("neighbour set t_switch");
    set.pinned = in.Raw<uint8_t>("neighbour set pinned") != 0;
    set.in_neighbours = DecodeIds(in, "neighbour set in-neighbours");
    sets.push_back(std::move(set));
  }
  return sets;
}

void EncodeFollowed(Out& out, const FollowedTopology& f) {
  EncodeSets(out, f.inbox.sets);
  EncodeSets(out, f.inbox.pending);
  out.Raw(static_cast<int32_t>(f.inbox.in_force));
  out.Raw(static_cast<int32_t>(f.inbox.neighbourhood.graph_seq));
  out.Raw(static_cast<uint8_t>(f.inbox.neighbourhood.pinned ? 1 : 0));
  EncodeIds(out, f.inbox.neighbourhood.in_neighbours);
  EncodeIds(out, f.inbox.states);
  EncodeIds(out, f.inbox.fdir);
  out.Raw(static_cast<uint32_t>(f.inbox.fdir_from.size()));
  for (const auto& [source, step, base] : f.inbox.fdir_from) {
    out.Raw(static_cast<int32_t>(source));
    out.Raw(static_cast<int64_t>(step));
    out.Raw(base);
  }
  out.Raw(static_cast<uint32_t>(f.inbox.fdir_taken.size()));
  for (const auto& [source, taken] : f.inbox.fdir_taken) {
    out.Raw(static_cast<int32_t>(source));
    out.Raw(taken);
  }
  out.Raw(static_cast<uint32_t>(f.reader_from_step.size()));
  for (const auto& [source, step] : f.reader_from_step) {
    out.Raw(static_cast<int32_t>(source));
    out.Raw(static_cast<int64_t>(step));
  }
}

FollowedTopology DecodeFollowed(In& in) {
  FollowedTopology f;
  f.inbox.sets = DecodeSets(in, "followed neighbour sets");
  f.inbox.pending = DecodeSets(in, "followed pending sets");
  f.inbox.in_force = in.Raw<int32_t>("followed set in force");
  f.inbox.neighbourhood.graph_seq = in.Raw<int32_t>("followed graph seq");
  f.inbox.neighbourhood.pinned = in.Raw<uint8_t>("followed pinned") != 0;
  f.inbox.neighbourhood.in_neighbours = DecodeIds(in, "followed in-neighbours");
  f.inbox.states = DecodeIds(in, "followed state sources");
  f.inbox.fdir = DecodeIds(in, "followed report sources");
  auto source = [&](const char* what) {
    const auto id = in.Raw<int32_t>(what);
    if (id < 0 || id >= transport::kMaxVehicles) in.Fail(fmt::format("{}: vehicle {}", what, id));
    return static_cast<int>(id);
  };
  auto count = [&](const char* what) {
    const auto n = in.Raw<uint32_t>(what);
    if (n > static_cast<uint32_t>(transport::kMaxVehicles)) in.Fail(fmt::format("{}: {} entries", what, n));
    return n;
  };
  for (uint32_t k = 0, n = count("followed report counts"); k < n; ++k) {
    const int id = source("followed report count source");
    const auto step = static_cast<long>(in.Raw<int64_t>("followed report count step"));
    f.inbox.fdir_from.emplace_back(id, step, in.Raw<int32_t>("followed report count base"));
  }
  for (uint32_t k = 0, n = count("followed reports taken"); k < n; ++k) {
    const int id = source("followed reports taken source");
    f.inbox.fdir_taken.emplace_back(id, in.Raw<int32_t>("followed reports taken"));
  }
  for (uint32_t k = 0, n = count("followed readers"); k < n; ++k) {
    const int id = source("followed reader source");
    f.reader_from_step.emplace_back(id, static_cast<long>(in.Raw<int64_t>("followed reader step")));
  }
  return f;
}

std::string Encode(const JournalStep& s) {
  Out out;
  out.Raw(s.measurement);
  out.List(s.neighbour_reports);
  out.List(s.fault_records);
  out.Raw(static_cast<uint32_t>(s.adoptions.size()));
  for (const TeamAdoption& a : s.adoptions) {
    out.Raw(static_cast<uint8_t>(a.certified ? 1 : 0));
    out.Matrix(a.K);
    out.Matrix(a.FF);
    out.Matrix(a.P);
    out.Matrix(a.B_eff);
    out.Vector(a.ubar);
    out.Raw(a.margin);
    out.Raw(a.mode);
    out.Raw(a.team_code);
    out.Raw(a.team_margin);
    out.Raw(a.commit_step);
  }
  out.Raw(static_cast<uint8_t>(s.followed ? 1 : 0));
  if (s.followed) EncodeFollowed(out, *s.followed);
  out.Raw(s.input.t);
  out.Vector(s.input.x);
  out.Raw(static_cast<uint8_t>(s.input.x_leader ? 1 : 0));
  if (s.input.x_leader) out.Vector(*s.input.x_leader);
  out.Raw(static_cast<uint8_t>(s.input.u0 ? 1 : 0));
  if (s.input.u0) out.Vector(*s.input.u0);
  out.Raw(static_cast<uint32_t>(s.input.neighbours.size()));
  for (const Eigen::VectorXd& v : s.input.neighbours) out.Vector(v);
  out.Raw(s.command);
  out.Raw(s.telemetry);
  out.Raw(s.fdir_reports);
  out.Raw(s.wall_unix_ns);
  return std::move(out.bytes());
}

JournalStep Decode(In& in) {
  JournalStep s;
  s.measurement = in.Raw<transport::Measurement>("measurement");
  s.neighbour_reports = in.List<transport::FdirStatus>("neighbour reports");
  s.fault_records = in.List<transport::FaultApplied>("fault-log records");
  const auto adoptions = in.Raw<uint32_t>("team adoptions");
  if (adoptions > 64) in.Fail(fmt::format("{} team adoptions in one step", adoptions));
  for (uint32_t k = 0; k < adoptions; ++k) {
    TeamAdoption a;
    a.certified = in.Raw<uint8_t>("team adoption") != 0;
    a.K = in.Matrix("adopted K");
    a.FF = in.Matrix("adopted FF");
    a.P = in.Matrix("adopted P");
    a.B_eff = in.Matrix("adopted B_eff");
    a.ubar = in.Vector("adopted ubar");
    a.margin = in.Raw<double>("adopted margin");
    a.mode = in.Raw<int32_t>("adopted mode");
    a.team_code = in.Raw<int32_t>("team decision code");
    a.team_margin = in.Raw<double>("team margin");
    a.commit_step = in.Raw<int64_t>("team commit step");
    s.adoptions.push_back(std::move(a));
  }
  if (in.Raw<uint8_t>("followed topology")) s.followed = DecodeFollowed(in);
  s.input.t = in.Raw<double>("law input t");
  s.input.x = in.Vector("law input x");
  if (in.Raw<uint8_t>("law input x_leader")) s.input.x_leader = in.Vector("law input x_leader");
  if (in.Raw<uint8_t>("law input u0")) s.input.u0 = in.Vector("law input u0");
  const auto neighbours = in.Raw<uint32_t>("law input neighbours");
  if (neighbours > static_cast<uint32_t>(transport::kMaxVehicles)) in.Fail(fmt::format("{} neighbour states", neighbours));
  for (uint32_t k = 0; k < neighbours; ++k) s.input.neighbours.push_back(in.Vector("law input neighbour"));
  s.command = in.Raw<transport::Command>("command");
  s.telemetry = in.Raw<transport::Telemetry>("telemetry");
  s.fdir_reports = in.Raw<int32_t>("fdir_reports");
  s.wall_unix_ns = in.Raw<int64_t>("wall time");
  if (!in.done()) in.Fail("bytes after the record's last field");
  return s;
}

std::string Hex(uint64_t v) { return fmt::format("{:016x}", v); }

[[noreturn]] void Refuse(const std::string& path, const std::string& why) {
  throw RejoinError("agent state file " + path + ": " + why);
}

void CheckIdentity(const std::string& path, const RejoinIdentity& got, const RejoinIdentity& want) {
  if (got.vehicle != want.vehicle)
    Refuse(path, fmt::format("vehicle {} (this agent is vehicle {})", got.vehicle, want.vehicle));
  if (got.run_id != want.run_id)
    Refuse(path, fmt::format("run_id {} is another run (this run is {})", Hex(got.run_id), Hex(want.run_id)));
  if (got.n != want.n || got.m != want.m)
    Refuse(path, fmt::format("model dimensions n = {}, m = {} (the scenario's vehicle has n = {}, m = {})", got.n, got.m,
                             want.n, want.m));
}

}  // namespace

std::string JournalPath(const std::string& out_dir, int vehicle) {
  return out_dir + "/agent_state/vehicle_" + std::to_string(vehicle) + ".journal";
}
std::string StatePath(const std::string& out_dir, int vehicle) {
  return out_dir + "/agent_state/vehicle_" + std::to_string(vehicle) + ".state";
}

TeamAdoption TeamAdoption::Of(const supervisor_free::ReconfigurationResult& r) {
  TeamAdoption a;
  a.certified = r.status == supervisor_free::DesignStatus::kCertified;
  a.K = r.K;
  a.FF = r.FF;
  a.P = r.P;
  a.B_eff = r.B_eff;
  a.ubar = r.ubar;
  a.margin = r.certificate.margin;
  a.mode = static_cast<int32_t>(r.mode_used);
  return a;
}

supervisor_free::ReconfigurationResult TeamAdoption::ToResult() const {
  supervisor_free::ReconfigurationResult r;
  r.status = certified ? supervisor_free::DesignStatus::kCertified : supervisor_free::DesignStatus::kUncertified;
  r.K = K;
  r.FF = FF;
  r.P = P;
  r.B_eff = B_eff;
  r.ubar = ubar;
  r.certificate.margin = margin;
  r.certificate.certified = certified;
  r.mode_used = static_cast<supervisor_free::ReconfigurationMode>(mode);
  return r;
}

StepJournal::StepJournal(std::string path, const RejoinIdentity& who) : path_(std::move(path)) {
  std::error_code ec;
  std::filesystem::create_directories(std::filesystem::path(path_).parent_path(), ec);
  fd_ = ::open(path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0) throw RejoinError("agent journal " + path_ + ": cannot create: " + std::strerror(errno));
  const Header h = HeaderOf(who);
  if (::write(fd_, &h, sizeof h) != static_cast<ssize_t>(sizeof h))
    throw RejoinError("agent journal " + path_ + ": cannot write its header: " + std::strerror(errno));
  bytes_ = sizeof h;
}

StepJournal::StepJournal(std::string path, long bytes) : path_(std::move(path)), bytes_(bytes) {
  fd_ = ::open(path_.c_str(), O_WRONLY | O_CLOEXEC);
  // A torn record after the whole ones is cut off, so the next record follows the last whole one.
  if (fd_ < 0 || ::ftruncate(fd_, bytes) != 0 || ::lseek(fd_, bytes, SEEK_SET) != bytes)
    throw RejoinError("agent journal " + path_ + ": cannot continue it: " + std::strerror(errno));
}

StepJournal::~StepJournal() {
  if (fd_ >= 0) ::close(fd_);
}

void StepJournal::Append(const JournalStep& step) {
  const std::string payload = Encode(step);
  std::string record;
  record.reserve(payload.size() + 8);
  const auto length = static_cast<uint32_t>(payload.size());
  const uint32_t sum = Fnv1a(payload);
  record.append(reinterpret_cast<const char*>(&length), sizeof length);
  record.append(reinterpret_cast<const char*>(&sum), sizeof sum);
  record += payload;
  // One write: the kernel has the whole record (it survives the process) or none of it.
  const ssize_t written = ::write(fd_, record.data(), record.size());
  if (written != static_cast<ssize_t>(record.size()))
    throw RejoinError(fmt::format("agent journal {}: short write ({} of {} bytes): {}", path_, written, record.size(),
                                  std::strerror(errno)));
  bytes_ += static_cast<long>(record.size());
  ++records_;
}

JournalContents ReadJournal(const std::string& path, const RejoinIdentity& who) {
  std::ifstream file(path, std::ios::binary);
  if (!file) throw RejoinError("agent journal " + path + ": cannot be read (no such file, or not readable)");
  std::ostringstream buffer;
  buffer << file.rdbuf();
  const std::string bytes = buffer.str();
  auto refuse = [&](const std::string& why) -> void { throw RejoinError("agent journal " + path + ": " + why); };
  Header h{};
  if (bytes.size() < sizeof h) refuse(fmt::format("{} bytes, shorter than its header", bytes.size()));
  std::memcpy(&h, bytes.data(), sizeof h);
  if (std::memcmp(h.magic, kMagic, sizeof kMagic) != 0) refuse("not an agent journal (bad magic)");
  if (h.version != kJournalVersion) refuse(fmt::format("format version {} (this build reads {})", h.version, kJournalVersion));
  const Header want = HeaderOf(who);
  if (std::memcmp(h.sizes, want.sizes, sizeof h.sizes) != 0) refuse("written by a build with other message layouts");
  try {
    CheckIdentity(path, {h.vehicle, h.run_id, h.n, h.m}, who);
  } catch (const RejoinError& e) {
    refuse(std::string(e.what()).substr(std::string("agent state file " + path + ": ").size()));
  }
  JournalContents out;
  size_t at = sizeof h;
  long index = 0;
  while (at < bytes.size()) {
    uint32_t length = 0, sum = 0;
    if (bytes.size() - at < 8 || (std::memcpy(&length, bytes.data() + at, 4), std::memcpy(&sum, bytes.data() + at + 4, 4),
                                  bytes.size() - at - 8 < length)) {
      out.torn_bytes = static_cast<long>(bytes.size() - at);  // the process died inside its last write
      break;
    }
    if (length > kMaxRecordBytes) refuse(fmt::format("record {} claims {} bytes", index, length));
    const std::string payload = bytes.substr(at + 8, length);
    if (Fnv1a(payload) != sum) {
      if (at + 8 + length == bytes.size()) {  // a last record written in part: dropped
        out.torn_bytes = static_cast<long>(bytes.size() - at);
        break;
      }
      refuse(fmt::format("record {} (byte {}) is corrupt (checksum)", index, at));
    }
    In in(payload, fmt::format("agent journal {}: record {}", path, index));
    JournalStep s = Decode(in);
    const transport::Measurement& m = s.measurement;
    if (m.vehicle != who.vehicle || m.n != who.n)
      in.Fail(fmt::format("measurement of vehicle {} with n = {} (want vehicle {}, n = {})", m.vehicle, m.n, who.vehicle, who.n));
    if (!std::isfinite(m.t) || !std::isfinite(s.input.t)) in.Fail("non-finite time");
    if (!out.steps.empty() && m.step <= out.steps.back().measurement.step)
      in.Fail(fmt::format("step {} after step {}", m.step, out.steps.back().measurement.step));
    if (s.command.vehicle != who.vehicle || s.command.step != m.step || s.command.m != who.m)
      in.Fail(fmt::format("command of vehicle {} step {} (m = {}) in the record of step {}", s.command.vehicle, s.command.step,
                          s.command.m, m.step));
    for (int k = 0; k < who.m; ++k)
      if (!std::isfinite(s.command.u[static_cast<size_t>(k)])) in.Fail(fmt::format("command u[{}] is not finite", k));
    out.steps.push_back(std::move(s));
    at += 8 + length;
    ++index;
  }
  out.bytes = static_cast<long>(at);
  return out;
}

void WriteCheckpoint(const std::string& path, const AgentCheckpoint& c) {
  nlohmann::json j;
  j["format"] = kStateFormat;
  j["version"] = kStateVersion;
  j["vehicle"] = c.who.vehicle;
  j["run_id"] = Hex(c.who.run_id);
  j["n"] = c.who.n;
  j["m"] = c.who.m;
  j["step"] = c.step;
  j["journal_records"] = c.records;
  j["fdir_reports"] = c.fdir_reports;
  j["lost_mask"] = c.lost_mask;
  nlohmann::json K = nlohmann::json::array();
  for (Eigen::Index r = 0; r < c.K.rows(); ++r) {
    nlohmann::json row = nlohmann::json::array();
    for (Eigen::Index k = 0; k < c.K.cols(); ++k) row.push_back(c.K(r, k));
    K.push_back(row);
  }
  j["gain"] = {{"K", K}, {"certificate", c.certificate}};
  if (c.last_report) {
    const transport::FdirStatus& s = *c.last_report;
    nlohmann::json channels = nlohmann::json::array();
    for (int k = 0; k < s.m; ++k)
      channels.push_back({{"fault_type", s.fault_type[static_cast<size_t>(k)]},
                          {"effectiveness", s.effectiveness[static_cast<size_t>(k)]}});
    j["last_report"] = {{"event", s.event},       {"step", s.step},
                        {"t", s.t},               {"certified", s.certified},
                        {"design_mode", s.design_mode}, {"team_state", s.team_state},
                        {"team_margin", std::isfinite(s.team_margin) ? nlohmann::json(s.team_margin) : nlohmann::json()},
                        {"channels", channels}};
  } else {
    j["last_report"] = nullptr;
  }
  const std::string tmp = path + ".tmp";
  const std::string text = j.dump(1) + "\n";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw RejoinError("agent state file " + tmp + ": cannot create: " + std::strerror(errno));
  const bool written = ::write(fd, text.data(), text.size()) == static_cast<ssize_t>(text.size()) && ::fsync(fd) == 0;
  ::close(fd);
  if (!written || std::rename(tmp.c_str(), path.c_str()) != 0)
    throw RejoinError("agent state file " + path + ": cannot write it: " + std::strerror(errno));
  // The rename is durable once the folder is.
  const std::string folder = std::filesystem::path(path).parent_path().string();
  if (const int dir = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC); dir >= 0) {
    ::fsync(dir);
    ::close(dir);
  }
}

CheckpointWriter::CheckpointWriter(std::string path) : path_(std::move(path)), thread_([this] { Loop(); }) {}

CheckpointWriter::~CheckpointWriter() {
  {
    const std::lock_guard lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  thread_.join();
}

void CheckpointWriter::Submit(AgentCheckpoint checkpoint) {
  {
    const std::lock_guard lock(mutex_);
    pending_ = std::move(checkpoint);
  }
  wake_.notify_all();
}

std::string CheckpointWriter::TakeError() {
  const std::lock_guard lock(mutex_);
  return std::exchange(error_, std::string());
}

void CheckpointWriter::Loop() {
  std::unique_lock lock(mutex_);
  while (true) {
    wake_.wait(lock, [&] { return stop_ || pending_.has_value(); });
    if (!pending_) return;  // stopping, nothing left to write
    const AgentCheckpoint c = std::move(*pending_);
    pending_.reset();
    lock.unlock();
    std::string problem;
    try {
      WriteCheckpoint(path_, c);
    } catch (const RejoinError& e) {
      problem = e.what();
    }
    lock.lock();
    if (!problem.empty()) error_ = problem;
  }
}

AgentCheckpoint ReadCheckpoint(const std::string& path, const RejoinIdentity& who) {
  std::ifstream file(path);
  if (!file) Refuse(path, "cannot be read (no such file, or not readable): was the run started with persistence (run_scenario --persist or --restart)?");
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(file);
  } catch (const std::exception& e) {
    Refuse(path, std::string("not valid JSON (") + e.what() + ")");
  }
  auto field = [&](const nlohmann::json& at, const char* name) -> const nlohmann::json& {
    if (!at.is_object() || !at.contains(name)) Refuse(path, std::string("no field '") + name + "'");
    return at.at(name);
  };
  auto integer = [&](const nlohmann::json& at, const char* name) -> int64_t {
    const nlohmann::json& v = field(at, name);
    if (!v.is_number_integer()) Refuse(path, std::string("field '") + name + "' is not an integer: " + v.dump());
    return v.get<int64_t>();
  };
  auto number = [&](const nlohmann::json& at, const char* name) -> double {
    const nlohmann::json& v = field(at, name);
    if (!v.is_number() || !std::isfinite(v.get<double>()))
      Refuse(path, std::string("field '") + name + "' is not a finite number: " + v.dump());
    return v.get<double>();
  };
  if (field(j, "format") != kStateFormat) Refuse(path, "field 'format' is " + field(j, "format").dump() + ", not \"" + kStateFormat + "\"");
  if (integer(j, "version") != kStateVersion)
    Refuse(path, fmt::format("format version {} (this build reads {})", integer(j, "version"), kStateVersion));
  AgentCheckpoint c;
  const nlohmann::json& run = field(j, "run_id");
  uint64_t run_id = 0;
  if (!run.is_string() || run.get<std::string>().size() != 16 ||
      run.get<std::string>().find_first_not_of("0123456789abcdef") != std::string::npos)
    Refuse(path, "field 'run_id' is not 16 hex digits: " + run.dump());
  run_id = std::stoull(run.get<std::string>(), nullptr, 16);
  c.who = {static_cast<int>(integer(j, "vehicle")), run_id, static_cast<int>(integer(j, "n")), static_cast<int>(integer(j, "m"))};
  CheckIdentity(path, c.who, who);
  c.step = static_cast<long>(integer(j, "step"));
  c.records = static_cast<long>(integer(j, "journal_records"));
  if (c.step < 0 || c.records < 1) Refuse(path, fmt::format("step {} with {} journal records", c.step, c.records));
  c.fdir_reports = static_cast<int32_t>(integer(j, "fdir_reports"));
  if (c.fdir_reports < 0) Refuse(path, fmt::format("field 'fdir_reports' is {}", c.fdir_reports));
  const nlohmann::json& lost = field(j, "lost_mask");
  if (!lost.is_number_unsigned() && !(lost.is_number_integer() && lost.get<int64_t>() >= 0))
    Refuse(path, "field 'lost_mask' is not an unsigned integer: " + lost.dump());
  c.lost_mask = lost.get<uint64_t>();
  const nlohmann::json& gain = field(j, "gain");
  const nlohmann::json& K = field(gain, "K");
  if (!K.is_array() || K.size() > static_cast<size_t>(kMaxDimension)) Refuse(path, "field 'gain.K' is not a list of rows");
  const size_t cols = K.empty() ? 0 : K[0].size();
  c.K.resize(static_cast<Eigen::Index>(K.size()), static_cast<Eigen::Index>(cols));
  for (size_t r = 0; r < K.size(); ++r) {
    if (!K[r].is_array() || K[r].size() != cols) Refuse(path, fmt::format("gain.K row {} has not {} entries", r, cols));
    for (size_t k = 0; k < cols; ++k) {
      if (!K[r][k].is_number() || !std::isfinite(K[r][k].get<double>()))
        Refuse(path, fmt::format("gain.K[{}][{}] is not a finite number: {}", r, k, K[r][k].dump()));
      c.K(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(k)) = K[r][k].get<double>();
    }
  }
  c.certificate = number(gain, "certificate");
  const nlohmann::json& report = field(j, "last_report");
  if (!report.is_null()) {
    transport::FdirStatus s;
    s.vehicle = who.vehicle;
    s.event = static_cast<int32_t>(integer(report, "event"));
    s.step = integer(report, "step");
    s.t = number(report, "t");
    s.certified = static_cast<int32_t>(integer(report, "certified"));
    s.design_mode = static_cast<int32_t>(integer(report, "design_mode"));
    s.team_state = static_cast<int32_t>(integer(report, "team_state"));
    const nlohmann::json& margin = field(report, "team_margin");
    s.team_margin = margin.is_null() ? std::nan("") : number(report, "team_margin");
    const nlohmann::json& channels = field(report, "channels");
    if (!channels.is_array() || channels.size() != static_cast<size_t>(who.m))
      Refuse(path, fmt::format("last_report.channels has not {} entries", who.m));
    s.m = who.m;
    for (size_t k = 0; k < channels.size(); ++k) {
      s.fault_type[k] = static_cast<int32_t>(integer(channels[k], "fault_type"));
      s.effectiveness[k] = number(channels[k], "effectiveness");
    }
    c.last_report = s;
  }
  return c;
}

}  // namespace fdir::agent
