// Backend-independent part of the transport: names, option checks, dispatch to
// a backend, and the typed Writer<T>/Reader<T> wrappers over the type-erased
// hooks each backend implements.
#include <filesystem>
#include "fdir/transport/participant.h"

#include <stdexcept>
#include <string>
#include <utility>

#include "backends.h"

namespace fdir::transport {

Backend ParseBackend(const std::string& name) {
  if (name == "fast") return Backend::kFastDds;
  if (name == "cyclone") return Backend::kCyclone;
  throw std::invalid_argument("unknown DDS backend '" + name + "' (expected fast or cyclone)");
}

std::string BackendName(Backend backend) {
  switch (backend) {
    case Backend::kFastDds: return "fast";
    case Backend::kCyclone: return "cyclone";
  }
  return "unknown(" + std::to_string(static_cast<int>(backend)) + ")";
}

namespace {

// RTPS well-known ports: 7400 + 250 * domain + offset (<= 11) + 2 * index.
// Both vendors refuse domains whose ports leave the 16-bit range.
constexpr int kMaxDomainId = 232;

void ValidateOptions(const ParticipantOptions& options) {
  const std::string where = BackendName(options.backend) + " participant on domain " +
                            std::to_string(options.domain_id) + ": ";
  if (options.domain_id < 0 || options.domain_id > kMaxDomainId) {
    throw std::invalid_argument(where + "domain id must be in 0.." + std::to_string(kMaxDomainId));
  }
  const int per_host = options.network.max_participants_per_host;
  const int last_port = 7400 + 250 * options.domain_id + 11 + 2 * (per_host - 1);
  if (per_host < 1 || last_port > 65535) {
    throw std::invalid_argument(where + "max_participants_per_host " + std::to_string(per_host) +
                                " is out of range for this domain");
  }
}

}  // namespace

std::string RunIdText(RunId id) {
  static const char* const kHex = "0123456789abcdef";
  std::string text(16, '0');
  for (int i = 15; i >= 0; --i, id >>= 4) text[static_cast<size_t>(i)] = kHex[id & 0xf];
  return text;
}

RunId ParseRunId(const std::string& text) {
  if (text.empty() || text.size() > 16 || text.find_first_not_of("0123456789abcdefABCDEF") != std::string::npos)
    throw std::invalid_argument("run id '" + text + "': expected 1..16 hex digits");
  const RunId id = std::stoull(text, nullptr, 16);
  if (id == kNoRun || id == kAnyRun)
    throw std::invalid_argument("run id '" + text + "' is reserved (0: no run identity, ffffffffffffffff: any run)");
  return id;
}

SecurityOptions SecurityFiles(const std::string& folder, const std::string& identity) {
  if (identity.empty() || identity.find_first_not_of("abcdefghijklmnopqrstuvwxyz0123456789_") != std::string::npos)
    throw std::invalid_argument("security identity '" + identity + "': expected [a-z0-9_]+ (plant, vehicle_3, operator...)");
  const std::filesystem::path dir = std::filesystem::absolute(folder);
  auto file = [&](const std::string& name) {
    const std::filesystem::path p = dir / name;
    if (!std::filesystem::is_regular_file(p))
      throw std::invalid_argument("security folder " + dir.string() + ": no file " + name +
                                  " (create the folder with launch_scripts/make_security)");
    return p.string();
  };
  SecurityOptions s;
  s.identity_ca = file("ca.pem");
  s.permissions_ca = s.identity_ca;
  s.identity_certificate = file(identity + ".pem");
  s.private_key = file(identity + ".key");
  s.governance = file("governance.p7s");
  s.permissions = file("permissions.p7s");
  return s;
}

VendorLog ParseVendorLog(const std::string& name) {
  if (name == "off") return VendorLog::kOff;
  if (name == "error") return VendorLog::kError;
  if (name == "warning") return VendorLog::kWarning;
  if (name == "info") return VendorLog::kInfo;
  throw std::invalid_argument("unknown DDS log level '" + name + "' (expected off, error, warning or info)");
}

Naming ParseNaming(const std::string& name) {
  if (name == "plain") return Naming::kPlain;
  if (name == "ros2") return Naming::kRos2;
  throw std::invalid_argument("unknown naming '" + name + "' (expected plain or ros2)");
}

std::string WireTopicName(Naming naming, const std::string& topic) {
  return naming == Naming::kRos2 ? "rt/" + topic : topic;
}

std::string WireTypeName(Naming naming, const std::string& idl_name) {
  const size_t cut = idl_name.rfind("::");
  if (cut == std::string::npos || cut == 0)
    throw std::invalid_argument("type name '" + idl_name + "': expected package::Type");
  if (naming == Naming::kPlain) return idl_name;
  // rosidl's DDS IDL puts a package's messages in <package>::msg::dds_ and appends '_' to each type.
  return idl_name.substr(0, cut) + "::msg::dds_::" + idl_name.substr(cut + 2) + "_";
}

std::unique_ptr<Participant> CreateParticipant(const ParticipantOptions& options) {
  ValidateOptions(options);
  std::unique_ptr<Participant> participant;
  switch (options.backend) {
    case Backend::kFastDds: participant = internal::CreateFastParticipant(options); break;
    case Backend::kCyclone: participant = internal::CreateCycloneParticipant(options); break;
  }
  if (participant) {
    participant->SetRunId(options.run_id);
    return participant;
  }
  throw std::invalid_argument("unknown DDS backend " + BackendName(options.backend));
}

// The typed wrappers are local classes: they may name the protected
// ErasedWriter/ErasedReader exactly as these member functions may.
template <typename T>
std::unique_ptr<Writer<T>> Participant::CreateWriter(const std::string& topic) {
  class TypedWriter final : public Writer<T> {
   public:
    TypedWriter(std::unique_ptr<ErasedWriter> impl, std::shared_ptr<RunFilter> run)
        : impl_(std::move(impl)), run_(std::move(run)) {}
    void Write(const T& sample) override {
      T stamped = sample;
      stamped.run_id = run_->id.load();
      impl_->Write(&stamped);
    }
    bool TryWrite(const T& sample) override {
      T stamped = sample;
      stamped.run_id = run_->id.load();
      return impl_->TryWrite(&stamped);
    }
    int TryWriteBatch(std::span<const T> samples) override {
      int dropped = 0;
      for (const T& sample : samples) {
        T stamped = sample;
        stamped.run_id = run_->id.load();
        if (!impl_->TryWriteHeld(&stamped)) ++dropped;
      }
      impl_->Flush();
      return dropped;
    }
    int MatchedReaders() const override { return impl_->MatchedReaders(); }
    bool WaitForAcknowledgments(std::chrono::milliseconds timeout) override {
      return impl_->WaitForAcknowledgments(timeout);
    }

   private:
    std::unique_ptr<ErasedWriter> impl_;
    std::shared_ptr<RunFilter> run_;
  };
  return std::make_unique<TypedWriter>(CreateErasedWriter(MessageTypeOf<T>::value, topic), run_);
}

template <typename T>
std::unique_ptr<Reader<T>> Participant::CreateReader(const std::string& topic) {
  class TypedReader final : public Reader<T> {
   public:
    TypedReader(std::unique_ptr<ErasedReader> impl, std::shared_ptr<RunFilter> run)
        : impl_(std::move(impl)), run_(std::move(run)) {}
    // Another run's samples are dropped here, below every process: no node ever sees them.
    bool Take(T* sample) override {
      while (impl_->Take(sample)) {
        const RunId mine = run_->id.load();
        if (mine == kAnyRun || sample->run_id == mine) return true;
        run_->foreign.fetch_add(1);
      }
      return false;
    }
    int MatchedWriters() const override { return impl_->MatchedWriters(); }

   private:
    std::unique_ptr<ErasedReader> impl_;
    std::shared_ptr<RunFilter> run_;
  };
  return std::make_unique<TypedReader>(CreateErasedReader(MessageTypeOf<T>::value, topic), run_);
}

#define FDIR_TRANSPORT_INSTANTIATE(T)                                                        \
  template std::unique_ptr<Writer<T>> Participant::CreateWriter<T>(const std::string&); \
  template std::unique_ptr<Reader<T>> Participant::CreateReader<T>(const std::string&);
FDIR_TRANSPORT_INSTANTIATE(Measurement)
FDIR_TRANSPORT_INSTANTIATE(VehicleState)
FDIR_TRANSPORT_INSTANTIATE(Command)
FDIR_TRANSPORT_INSTANTIATE(PlantTruth)
FDIR_TRANSPORT_INSTANTIATE(Telemetry)
FDIR_TRANSPORT_INSTANTIATE(ParticipantStatus)
FDIR_TRANSPORT_INSTANTIATE(RunStatus)
FDIR_TRANSPORT_INSTANTIATE(FdirStatus)
FDIR_TRANSPORT_INSTANTIATE(FaultCommand)
FDIR_TRANSPORT_INSTANTIATE(FaultAck)
FDIR_TRANSPORT_INSTANTIATE(FaultApplied)
FDIR_TRANSPORT_INSTANTIATE(GraphState)
FDIR_TRANSPORT_INSTANTIATE(NeighbourSet)
FDIR_TRANSPORT_INSTANTIATE(GraphSwitchCommand)
FDIR_TRANSPORT_INSTANTIATE(GraphSwitchAck)
FDIR_TRANSPORT_INSTANTIATE(TeamCertChunk)
#undef FDIR_TRANSPORT_INSTANTIATE

}  // namespace fdir::transport
