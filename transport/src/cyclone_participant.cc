// Cyclone DDS 0.10 backend of Participant.
//
// All DDS entities of one participant live in a shared CycloneCore; writers
// and readers hold a reference to it, so they may outlive the Participant
// object. Readers signal the core's WakeSignal from a data-available listener.
#include <algorithm>
#include <chrono>
#include <map>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <utility>

#include <dds/dds.h>

#include "backend_participant.h"
#include "backends.h"
#include "cyclone_config.h"
#include "cyclone_convert.h"
#include "cyclone_domain.h"
#include "message_types.h"
#include "wake_signal.h"

namespace fdir::transport::internal {
namespace {

// How long a write may block when a reader lags (writer history full).
constexpr dds_duration_t kMaxBlockingTime = DDS_SECS(1);

// Reliable, keep-all (depth 0) or keep-last(depth), volatile or transient-local; resource limits
// stay unlimited (Cyclone's default).
class CycloneQos {
 public:
  explicit CycloneQos(int32_t depth = 0, bool transient_local = false) : qos_(dds_create_qos()) {
    dds_qset_reliability(qos_, DDS_RELIABILITY_RELIABLE, kMaxBlockingTime);
    if (depth > 0)
      dds_qset_history(qos_, DDS_HISTORY_KEEP_LAST, depth);
    else
      dds_qset_history(qos_, DDS_HISTORY_KEEP_ALL, 0);
    if (transient_local) {
      dds_qset_durability(qos_, DDS_DURABILITY_TRANSIENT_LOCAL);
      // Cyclone serves late readers from the durability-service history, not the history QoS:
      // the same depth, so that both vendors hand a new reader the same samples.
      dds_qset_durability_service(qos_, 0, depth > 0 ? DDS_HISTORY_KEEP_LAST : DDS_HISTORY_KEEP_ALL, depth,
                                  DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED);
    } else {
      dds_qset_durability(qos_, DDS_DURABILITY_VOLATILE);
    }
  }
  ~CycloneQos() { dds_delete_qos(qos_); }
  CycloneQos(const CycloneQos&) = delete;
  CycloneQos& operator=(const CycloneQos&) = delete;
  const dds_qos_t* get() const { return qos_; }

 private:
  dds_qos_t* qos_;
};

// The descriptor of Plain's type under its ROS 2 name (fdir_msgs::msg::dds_::VehicleState_): idlc's
// descriptor with only the type name changed, so the samples' layout is the same.
template <typename Plain>
const dds_topic_descriptor_t* Ros2Descriptor() {
  static const std::string name = WireTypeName(Naming::kRos2, CycloneTypeOf<Plain>::Descriptor()->m_typename);
  static const dds_topic_descriptor_t descriptor = [] {
    dds_topic_descriptor_t d = *CycloneTypeOf<Plain>::Descriptor();
    d.m_typename = name.c_str();
    return d;
  }();
  return &descriptor;
}

class CycloneCore {
 public:
  explicit CycloneCore(const ParticipantOptions& options) : domain_id_(options.domain_id), naming_(options.naming) {
    AcquireCycloneDomain(domain_id_, MakeCycloneConfig(options.network, options.vendor_log));
    dds_qos_t* qos = MakeCycloneParticipantQos(options.security);
    if (qos == nullptr) qos = dds_create_qos();
    // DDS tools (and the other vendor's) show this name for the participant.
    dds_qset_entity_name(qos, options.name.c_str());
    participant_ = dds_create_participant(static_cast<dds_domainid_t>(domain_id_), qos, nullptr);
    dds_delete_qos(qos);
    if (participant_ < 0) {
      const dds_return_t error = participant_;
      ReleaseCycloneDomain(domain_id_);
      Fail("dds_create_participant", error);
    }
  }
  ~CycloneCore() {
    dds_delete(participant_);
    ReleaseCycloneDomain(domain_id_);
  }
  CycloneCore(const CycloneCore&) = delete;
  CycloneCore& operator=(const CycloneCore&) = delete;

  [[noreturn]] void Fail(const std::string& what, dds_return_t error) const {
    throw std::runtime_error("cyclone participant on domain " + std::to_string(domain_id_) + ": " +
                             what + " failed: " + dds_strretcode(error));
  }

  // One topic entity per name, reused by every reader and writer on it.
  template <typename Plain>
  dds_entity_t GetTopic(const std::string& name) {
    std::lock_guard<std::mutex> lock(mutex_);
    const dds_topic_descriptor_t* descriptor =
        naming_ == Naming::kRos2 ? Ros2Descriptor<Plain>() : CycloneTypeOf<Plain>::Descriptor();
    auto found = topics_.find(name);
    if (found != topics_.end()) {
      if (found->second.descriptor != descriptor) {
        throw std::runtime_error("cyclone participant on domain " + std::to_string(domain_id_) +
                                 ": topic '" + name + "' already has type " +
                                 found->second.descriptor->m_typename + ", not " +
                                 descriptor->m_typename);
      }
      return found->second.handle;
    }
    const dds_entity_t topic =
        dds_create_topic(participant_, descriptor, name.c_str(), qos_.get(), nullptr);
    if (topic < 0) Fail("dds_create_topic '" + name + "'", topic);
    topics_.emplace(name, TopicEntry{topic, descriptor});
    return topic;
  }

  dds_entity_t participant() const { return participant_; }
  const dds_qos_t* qos() const { return qos_.get(); }
  WakeSignal& wake() { return wake_; }

 private:
  struct TopicEntry {
    dds_entity_t handle;
    const dds_topic_descriptor_t* descriptor;
  };

  const int domain_id_;
  const Naming naming_;
  const CycloneQos qos_;
  dds_entity_t participant_ = 0;
  std::mutex mutex_;  // guards topics_
  std::map<std::string, TopicEntry> topics_;
  WakeSignal wake_;
};

void OnDataAvailable(dds_entity_t /*reader*/, void* wake) { static_cast<WakeSignal*>(wake)->Notify(); }

class CycloneParticipant final : public BackendParticipant<CycloneParticipant, CycloneCore, Backend::kCyclone> {
 public:
  using BackendParticipant::BackendParticipant;

  template <typename Plain>
  using CycloneType = typename CycloneTypeOf<Plain>::Type;

  template <typename Plain>
  class TypedWriter final : public ErasedWriter {
   public:
    TypedWriter(std::shared_ptr<CycloneCore> core, const std::string& topic)
        : core_(std::move(core)), topic_(topic) {
      const CycloneQos qos(kHistoryDepth<Plain>, kTransientLocal<Plain>);
      writer_ = dds_create_writer(core_->participant(), core_->GetTopic<Plain>(topic), qos.get(), nullptr);
      if (writer_ < 0) core_->Fail("dds_create_writer '" + topic + "'", writer_);
    }
    ~TypedWriter() override { dds_delete(writer_); }

    // The domain batches writes (cyclone_config.cc): each write is flushed here unless it is held
    // for a batch.
    void Write(const void* sample) override {
      CycloneType<Plain> wire;
      ToCyclone(*static_cast<const Plain*>(sample), &wire);
      const dds_return_t result = dds_write(writer_, &wire);
      dds_write_flush(writer_);
      if (result < 0) core_->Fail("dds_write '" + topic_ + "'", result);
    }
    bool TryWrite(const void* sample) override {
      const bool written = TryWriteHeld(sample);
      dds_write_flush(writer_);
      return written;
    }
    bool TryWriteHeld(const void* sample) override {
      CycloneType<Plain> wire;
      ToCyclone(*static_cast<const Plain*>(sample), &wire);
      const dds_return_t result = dds_write(writer_, &wire);
      if (result == DDS_RETCODE_TIMEOUT) return false;
      if (result < 0) core_->Fail("dds_write '" + topic_ + "'", result);
      return true;
    }
    void Flush() override { dds_write_flush(writer_); }
    int MatchedReaders() const override {
      dds_publication_matched_status_t status{};
      dds_get_publication_matched_status(writer_, &status);
      return static_cast<int>(status.current_count);
    }
    bool WaitForAcknowledgments(std::chrono::milliseconds timeout) override {
      return dds_wait_for_acks(writer_, DDS_MSECS(std::max<int64_t>(timeout.count(), 0))) ==
             DDS_RETCODE_OK;
    }

   private:
    std::shared_ptr<CycloneCore> core_;
    std::string topic_;
    dds_entity_t writer_ = 0;
  };

  template <typename Plain>
  class TypedReader final : public ErasedReader {
   public:
    TypedReader(std::shared_ptr<CycloneCore> core, const std::string& topic)
        : core_(std::move(core)) {
      dds_listener_t* listener = dds_create_listener(nullptr);
      // reset_on_invoke: every arriving sample raises the status anew, so every
      // one invokes the callback even if earlier ones are still unread.
      dds_lset_data_available_arg(listener, &OnDataAvailable, &core_->wake(), true);
      const CycloneQos qos(kHistoryDepth<Plain>, kTransientLocal<Plain>);
      reader_ = dds_create_reader(core_->participant(), core_->GetTopic<Plain>(topic), qos.get(), listener);
      dds_delete_listener(listener);  // the reader keeps its own copy
      if (reader_ < 0) core_->Fail("dds_create_reader '" + topic + "'", reader_);
    }
    // dds_delete returns only when no callback of this reader is running.
    ~TypedReader() override { dds_delete(reader_); }

    bool Take(void* sample) override {
      CycloneType<Plain> wire;
      void* buffers[1] = {&wire};
      dds_sample_info_t info;
      // Skip lifecycle-only samples (e.g. a writer's unregistration).
      while (dds_take(reader_, buffers, &info, 1, 1) > 0) {
        if (info.valid_data) {
          FromCyclone(wire, static_cast<Plain*>(sample));
          return true;
        }
      }
      return false;
    }
    int MatchedWriters() const override {
      dds_subscription_matched_status_t status{};
      dds_get_subscription_matched_status(reader_, &status);
      return static_cast<int>(status.current_count);
    }

   private:
    std::shared_ptr<CycloneCore> core_;
    dds_entity_t reader_ = 0;
  };
};

}  // namespace

std::unique_ptr<Participant> CreateCycloneParticipant(const ParticipantOptions& options) {
  return std::make_unique<CycloneParticipant>(options);
}

}  // namespace fdir::transport::internal
