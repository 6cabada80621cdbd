// The transport boundary: one small publish / subscribe / wait interface with a
// Fast DDS 2.9 and a Cyclone DDS 0.10 implementation, chosen at run time.
//
// Usage (the same for every process):
//   auto p = CreateParticipant({.backend = ParseBackend("cyclone"), .domain_id = 7});
//   auto w = p->CreateWriter<Command>(CommandTopic(3));
//   auto r = p->CreateReader<Measurement>(MeasurementTopic(3));
//   while (p->WaitForData(100ms)) { Measurement m; while (r->Take(&m)) { ... } }
//
// QoS is fixed for the whole project: reliable, volatile, keep-all except the
// lockstep stream topics (keep-last) and the vehicle states (transient-local,
// keep-last 1: transport/src/message_types.h). Topics are
// keyless; the vehicle id travels as a field. Discovery is unicast on
// 127.0.0.1 only unless NetworkOptions opens other interfaces.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "fdir/transport/messages.h"

namespace fdir::transport {

enum class Backend { kFastDds, kCyclone };

/// "fast" | "cyclone" -> Backend. @throws std::invalid_argument naming the value.
Backend ParseBackend(const std::string& name);
std::string BackendName(Backend backend);

struct NetworkOptions {
  // Interface the participant binds to and sends from. "127.0.0.1" keeps every
  // packet on loopback (the default for runs, tests and CI).
  std::string interface_address = "127.0.0.1";
  // Unicast discovery peers (hosts); loopback by default.
  std::vector<std::string> peers = {"127.0.0.1"};
  // Participants per host that unicast discovery reaches (port range probed).
  int max_participants_per_host = 100;
};

/// DDS Security (OMG DDS Security 1.1 builtin plugins: PKI-DH authentication, Permissions access
/// control, AES-GCM-GMAC crypto), the same files for both vendors. All empty: plain DDS. Paths are
/// absolute or relative to the working directory (SecurityFiles makes them absolute).
struct SecurityOptions {
  std::string identity_ca;           // PEM certificate of the identity CA
  std::string identity_certificate;  // PEM certificate of this participant, signed by identity_ca
  std::string private_key;           // PEM private key of identity_certificate
  std::string permissions_ca;        // PEM certificate that signed governance and permissions
  std::string governance;            // S/MIME-signed governance XML
  std::string permissions;           // S/MIME-signed permissions XML (grants by subject name)
  bool enabled() const { return !identity_certificate.empty(); }
};

/// The files launch_scripts/make_security writes in `folder` for `identity` (plant, monitor,
/// switcher, vehicle_<id>, operator, guest): ca.pem, <identity>.pem, <identity>.key, governance.p7s,
/// permissions.p7s. @throws std::invalid_argument naming a missing file or a bad identity name.
SecurityOptions SecurityFiles(const std::string& folder, const std::string& identity);

/// The identity of one run of a team (run_id of every message): chosen at launch by run_scenario,
/// shared by every process of the run. 0 is "no identity" (processes started by hand without
/// --run-id, which hear each other and nobody else); kAnyRun is only a reader's wildcard.
using RunId = uint64_t;
inline constexpr RunId kNoRun = 0;
inline constexpr RunId kAnyRun = ~RunId{0};
/// A run id as the command lines and logs write it: 16 lower-case hex digits.
std::string RunIdText(RunId id);
/// 1..16 hex digits, not 0 and not kAnyRun. @throws std::invalid_argument naming the text.
RunId ParseRunId(const std::string& text);

/// How much the vendor itself logs (to the process's stderr, hence its log file).
enum class VendorLog { kOff, kError, kWarning, kInfo };
/// "off" | "error" | "warning" | "info" -> VendorLog. @throws std::invalid_argument naming the value.
VendorLog ParseVendorLog(const std::string& name);

/// The names topics and types carry on the wire. kPlain: "fdir_state_3", "fdir_msgs::VehicleState".
/// kRos2: what a ROS 2 node (rmw_fastrtps, rmw_cyclonedds) expects of the fdir_msgs package:
/// "rt/fdir_state_3", "fdir_msgs::msg::dds_::VehicleState_". A team uses one naming throughout
/// (a reader hears only writers of the same naming).
enum class Naming { kPlain, kRos2 };
/// "plain" | "ros2" -> Naming. @throws std::invalid_argument naming the value.
Naming ParseNaming(const std::string& name);
/// The topic's name on the wire: `topic` itself, or "rt/" + topic.
std::string WireTopicName(Naming naming, const std::string& topic);
/// The type's name on the wire from its IDL name "fdir_msgs::VehicleState": itself, or
/// "fdir_msgs::msg::dds_::VehicleState_". @throws std::invalid_argument on a name without "::".
std::string WireTypeName(Naming naming, const std::string& idl_name);

struct ParticipantOptions {
  Backend backend = Backend::kCyclone;
  int domain_id = 0;  // 0..232 (RTPS port formula)
  // Every sample written is stamped with run_id; every sample of another run is dropped by the
  // readers, and counted (Participant::ForeignSamples): two teams can share a domain.
  RunId run_id = kNoRun;
  NetworkOptions network;
  SecurityOptions security;  // plain DDS unless enabled()
  // The participant's name as DDS tools show it (process and vehicle: "auv_agent_3").
  std::string name = "fdir_transport";
  VendorLog vendor_log = VendorLog::kOff;
  Naming naming = Naming::kPlain;
  // The vendor's own configuration applies on top of the built-in one: Cyclone DDS merges
  // $CYCLONEDDS_URI after it; Fast DDS starts from its default profile ($FASTRTPS_DEFAULT_PROFILES_FILE,
  // else ./DEFAULT_FASTRTPS_PROFILES.xml) and the built-in network and security settings go over it.
  // A malformed file or URI makes CreateParticipant throw with the vendor's reason.
};

template <typename T>
class Writer {
 public:
  virtual ~Writer() = default;
  virtual void Write(const T& sample) = 0;
  /// Write for topics only observers read (truth and telemetry for the monitor): false, and the
  /// sample dropped, when a matched reader has not taken up samples within the blocking time
  /// (a dead reader until its lease expires), so that an observer is never on the team's
  /// critical path. Other failures throw as Write does.
  virtual bool TryWrite(const T& sample) = 0;
  /// TryWrite of each sample in order, handed to the network together: Cyclone DDS packs them
  /// into as few datagrams per reader as fit (its write batching), Fast DDS sends them one by one.
  /// Returns how many were dropped (as TryWrite). For an observer's burst of samples per step
  /// (the plant's truth of every vehicle: one datagram instead of one per vehicle).
  virtual int TryWriteBatch(std::span<const T> samples) = 0;
  /// Number of readers discovered and matched on this topic.
  virtual int MatchedReaders() const = 0;
  /// Blocks until every matched reader acknowledged all samples (or timeout).
  virtual bool WaitForAcknowledgments(std::chrono::milliseconds timeout) = 0;
};

template <typename T>
class Reader {
 public:
  virtual ~Reader() = default;
  /// Takes the oldest unread sample; false when there is none.
  virtual bool Take(T* sample) = 0;
  virtual int MatchedWriters() const = 0;
};

/// Message types the transport carries. Each has a specialization of the
/// Create* templates, defined once in participant.cc.
enum class MessageType {
  kMeasurement, kVehicleState, kCommand, kPlantTruth, kTelemetry,
  kParticipantStatus, kRunStatus, kFdirStatus, kFaultCommand, kFaultAck,
  kFaultApplied, kGraphState, kNeighbourSet, kGraphSwitchCommand, kGraphSwitchAck,
  kTeamCertChunk,
};
template <typename T> struct MessageTypeOf;  // MessageTypeOf<Command>::value == kCommand
template <MessageType V> struct MessageTypeConstant { static constexpr MessageType value = V; };
template <> struct MessageTypeOf<Measurement> : MessageTypeConstant<MessageType::kMeasurement> {};
template <> struct MessageTypeOf<VehicleState> : MessageTypeConstant<MessageType::kVehicleState> {};
template <> struct MessageTypeOf<Command> : MessageTypeConstant<MessageType::kCommand> {};
template <> struct MessageTypeOf<PlantTruth> : MessageTypeConstant<MessageType::kPlantTruth> {};
template <> struct MessageTypeOf<Telemetry> : MessageTypeConstant<MessageType::kTelemetry> {};
template <> struct MessageTypeOf<ParticipantStatus> : MessageTypeConstant<MessageType::kParticipantStatus> {};
template <> struct MessageTypeOf<RunStatus> : MessageTypeConstant<MessageType::kRunStatus> {};
template <> struct MessageTypeOf<FdirStatus> : MessageTypeConstant<MessageType::kFdirStatus> {};
template <> struct MessageTypeOf<FaultCommand> : MessageTypeConstant<MessageType::kFaultCommand> {};
template <> struct MessageTypeOf<FaultAck> : MessageTypeConstant<MessageType::kFaultAck> {};
template <> struct MessageTypeOf<FaultApplied> : MessageTypeConstant<MessageType::kFaultApplied> {};
template <> struct MessageTypeOf<GraphState> : MessageTypeConstant<MessageType::kGraphState> {};
template <> struct MessageTypeOf<NeighbourSet> : MessageTypeConstant<MessageType::kNeighbourSet> {};
template <> struct MessageTypeOf<GraphSwitchCommand> : MessageTypeConstant<MessageType::kGraphSwitchCommand> {};
template <> struct MessageTypeOf<GraphSwitchAck> : MessageTypeConstant<MessageType::kGraphSwitchAck> {};
template <> struct MessageTypeOf<TeamCertChunk> : MessageTypeConstant<MessageType::kTeamCertChunk> {};

class Participant {
 public:
  virtual ~Participant() = default;
  virtual Backend backend() const = 0;

  template <typename T>
  std::unique_ptr<Writer<T>> CreateWriter(const std::string& topic);
  template <typename T>
  std::unique_ptr<Reader<T>> CreateReader(const std::string& topic);

  /// Blocks until any reader of this participant received data since the
  /// previous call returned, or until timeout; false on timeout. No wake-up is
  /// lost: data that arrives between two calls makes the next one return at once.
  virtual bool WaitForData(std::chrono::nanoseconds timeout) = 0;
  /// WaitForData for a caller that knows how many samples it still needs (the plant: one command
  /// per vehicle that has not answered): blocks until `samples` samples (>= 1, on any reader) have
  /// arrived since the previous WaitForData or WaitForSamples returned, Wake(), or timeout (false).
  /// The receive threads wake this thread once, when the last one is in, not once per sample.
  /// A sample counts even if it was taken after that return, so the caller may wake early (and
  /// asks again), never late; other topics' samples count too, a caller that must react to one of
  /// them at once asks for 1.
  virtual bool WaitForSamples(long samples, std::chrono::nanoseconds timeout) = 0;
  /// Makes a pending or the next WaitForData return true (e.g. from a signal handler thread).
  virtual void Wake() = 0;

  /// The run this participant belongs to (ParticipantOptions::run_id).
  RunId run_id() const { return run_->id.load(); }
  /// Joins another run from now on: later writes carry `id`, readers keep only its samples.
  /// kAnyRun makes the readers keep every run's samples (an operator tool finding the run of a
  /// domain, runtime/operator_request.h); a writer then stamps kAnyRun, which no run accepts.
  void SetRunId(RunId id) { run_->id.store(id); }
  /// Samples of another run this participant's readers have dropped so far.
  int64_t ForeignSamples() const { return run_->foreign.load(); }

 protected:
  // Type-erased hooks each backend implements; `sample` points to the plain struct.
  class ErasedWriter {
   public:
    virtual ~ErasedWriter() = default;
    virtual void Write(const void* sample) = 0;
    virtual bool TryWrite(const void* sample) = 0;  // false: timed out (a lagging or dead reader)
    // TryWrite that may leave the sample in the writer's send buffer until Flush (Cyclone's write
    // batching); a backend without batching sends it at once.
    virtual bool TryWriteHeld(const void* sample) = 0;
    virtual void Flush() = 0;  // sends what TryWriteHeld left in the buffer
    virtual int MatchedReaders() const = 0;
    virtual bool WaitForAcknowledgments(std::chrono::milliseconds timeout) = 0;
  };
  class ErasedReader {
   public:
    virtual ~ErasedReader() = default;
    virtual bool Take(void* sample) = 0;
    virtual int MatchedWriters() const = 0;
  };
  virtual std::unique_ptr<ErasedWriter> CreateErasedWriter(MessageType type, const std::string& topic) = 0;
  virtual std::unique_ptr<ErasedReader> CreateErasedReader(MessageType type, const std::string& topic) = 0;

 private:
  // Shared with the typed writers and readers, which may outlive a moved-from handle.
  struct RunFilter {
    std::atomic<RunId> id{kNoRun};
    std::atomic<int64_t> foreign{0};
  };
  std::shared_ptr<RunFilter> run_ = std::make_shared<RunFilter>();
};

/// @throws std::runtime_error naming the backend, domain and cause when DDS refuses.
std::unique_ptr<Participant> CreateParticipant(const ParticipantOptions& options);

}  // namespace fdir::transport
