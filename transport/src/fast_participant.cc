// Fast DDS 2.9 backend of Participant.
//
// All DDS entities of one participant live in a shared FastCore; writers and
// readers hold a reference to it, so they may outlive the Participant object
// without dangling. Readers signal the core's WakeSignal from their listener.
#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <map>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <utility>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/log/Log.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include "backend_participant.h"
#include "backends.h"
#include "fast_convert.h"
#include "fast_qos.h"
#include "message_types.h"
#include "wake_signal.h"

namespace fdir::transport::internal {
namespace {

namespace dds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;

class FastCore {
 public:
  explicit FastCore(const ParticipantOptions& options) : domain_id_(options.domain_id), naming_(options.naming) {
    // Fast DDS logs to stdout (the process's log); it says only errors unless --dds-log asks for more.
    dds::Log::SetVerbosity(options.vendor_log == VendorLog::kInfo      ? dds::Log::Kind::Info
                           : options.vendor_log == VendorLog::kWarning ? dds::Log::Kind::Warning
                                                                       : dds::Log::Kind::Error);
    auto* factory = dds::DomainParticipantFactory::get_instance();
    // The user's XML profiles: the participant starts from their default profile, the built-in
    // network and security settings go over it. load_profiles() does not report a bad file, so the
    // file of FASTRTPS_DEFAULT_PROFILES_FILE is loaded explicitly to refuse it with Fast DDS's reason.
    // Fast DDS keeps the profiles process-wide: they are read once, for the first participant.
    static const std::string profile_error = [factory] {
      factory->load_profiles();
      const char* file = std::getenv("FASTRTPS_DEFAULT_PROFILES_FILE");
      if (file == nullptr || *file == '\0' || factory->load_XML_profiles_file(file) == ReturnCode_t::RETCODE_OK)
        return std::string();
      dds::Log::Flush();
      return std::string("Fast DDS refused the XML profiles of FASTRTPS_DEFAULT_PROFILES_FILE='") + file + "' (its reason is above)";
    }();
    if (!profile_error.empty()) Fail(profile_error);
    dds::DomainParticipantQos base;
    factory->get_default_participant_qos(base);
    dds::DomainParticipantQos qos = MakeFastParticipantQos(base, options.network, options.security);
    qos.name(options.name);
    participant_ = factory->create_participant(options.domain_id, qos);
    if (participant_ == nullptr) Fail("DDS refused to create the DomainParticipant");
    publisher_ = participant_->create_publisher(dds::PUBLISHER_QOS_DEFAULT);
    subscriber_ = participant_->create_subscriber(dds::SUBSCRIBER_QOS_DEFAULT);
    if (publisher_ == nullptr || subscriber_ == nullptr) {
      Destroy();
      Fail("DDS refused to create the publisher/subscriber");
    }
  }
  ~FastCore() { Destroy(); }
  FastCore(const FastCore&) = delete;
  FastCore& operator=(const FastCore&) = delete;

  [[noreturn]] void Fail(const std::string& cause) const {
    throw std::runtime_error("fast participant on domain " + std::to_string(domain_id_) + ": " +
                             cause);
  }

  // One Topic per name and participant (Fast DDS refuses a second one).
  template <typename Plain>
  dds::Topic* GetTopic(const std::string& name) {
    dds::TypeSupport type(new typename FastTypeOf<Plain>::PubSubType());
    type->setName(WireTypeName(naming_, type.get_type_name()).c_str());
    const std::string type_name = type.get_type_name();
    auto found = topics_.find(name);
    if (found != topics_.end()) {
      if (found->second->get_type_name() != type_name) {
        Fail("topic '" + name + "' already has type " + found->second->get_type_name() +
             ", not " + type_name);
      }
      return found->second;
    }
    if (participant_->find_type(type_name).empty() &&
        type.register_type(participant_) != ReturnCode_t::RETCODE_OK) {
      Fail("cannot register type " + type_name);
    }
    dds::Topic* topic = participant_->create_topic(name, type_name, dds::TOPIC_QOS_DEFAULT);
    if (topic == nullptr) Fail("cannot create topic '" + name + "'");
    topics_.emplace(name, topic);
    return topic;
  }

  std::mutex& mutex() { return mutex_; }
  dds::Publisher* publisher() { return publisher_; }
  dds::Subscriber* subscriber() { return subscriber_; }
  WakeSignal& wake() { return wake_; }

 private:
  void Destroy() {
    if (participant_ == nullptr) return;
    participant_->delete_contained_entities();
    dds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
    participant_ = nullptr;
  }

  const int domain_id_;
  const Naming naming_;
  std::mutex mutex_;  // guards entity creation/deletion and topics_
  dds::DomainParticipant* participant_ = nullptr;
  dds::Publisher* publisher_ = nullptr;
  dds::Subscriber* subscriber_ = nullptr;
  std::map<std::string, dds::Topic*> topics_;
  WakeSignal wake_;
};

class WakeListener final : public dds::DataReaderListener {
 public:
  explicit WakeListener(WakeSignal* wake) : wake_(wake) {}
  void on_data_available(dds::DataReader* /*reader*/) override { wake_->Notify(); }

 private:
  WakeSignal* wake_;
};

eprosima::fastrtps::Duration_t ToFastDuration(std::chrono::milliseconds timeout) {
  const auto ms = std::max<int64_t>(timeout.count(), 0);
  return eprosima::fastrtps::Duration_t(static_cast<int32_t>(ms / 1000),
                                        static_cast<uint32_t>(ms % 1000) * 1'000'000u);
}

class FastParticipant final : public BackendParticipant<FastParticipant, FastCore, Backend::kFastDds> {
 public:
  using BackendParticipant::BackendParticipant;

  template <typename Plain>
  class TypedWriter final : public ErasedWriter {
   public:
    TypedWriter(std::shared_ptr<FastCore> core, const std::string& topic) : core_(std::move(core)) {
      std::lock_guard<std::mutex> lock(core_->mutex());
      writer_ = core_->publisher()->create_datawriter(core_->GetTopic<Plain>(topic),
                                                      MakeFastWriterQos(kHistoryDepth<Plain>, kTransientLocal<Plain>), nullptr,
                                                      dds::StatusMask::none());
      if (writer_ == nullptr) core_->Fail("cannot create a writer on '" + topic + "'");
    }
    ~TypedWriter() override {
      std::lock_guard<std::mutex> lock(core_->mutex());
      core_->publisher()->delete_datawriter(writer_);
    }

    void Write(const void* sample) override {
      FastType<Plain> wire;
      ToFast(*static_cast<const Plain*>(sample), &wire);
      if (!writer_->write(&wire)) {
        core_->Fail("write on '" + writer_->get_topic()->get_name() + "' failed");
      }
    }
    bool TryWrite(const void* sample) override {
      FastType<Plain> wire;
      ToFast(*static_cast<const Plain*>(sample), &wire);
      const ReturnCode_t result = writer_->write(&wire, eprosima::fastrtps::rtps::c_InstanceHandle_Unknown);
      if (result == ReturnCode_t::RETCODE_TIMEOUT) return false;
      if (result != ReturnCode_t::RETCODE_OK)
        core_->Fail("write on '" + writer_->get_topic()->get_name() + "' failed (return code " +
                    std::to_string(result()) + ")");
      return true;
    }
    // Fast DDS 2.9 sends each write of a synchronous writer at once: no batching.
    bool TryWriteHeld(const void* sample) override { return TryWrite(sample); }
    void Flush() override {}
    int MatchedReaders() const override {
      dds::PublicationMatchedStatus status;
      writer_->get_publication_matched_status(status);
      return status.current_count;
    }
    bool WaitForAcknowledgments(std::chrono::milliseconds timeout) override {
      return writer_->wait_for_acknowledgments(ToFastDuration(timeout)) ==
             ReturnCode_t::RETCODE_OK;
    }

   private:
    std::shared_ptr<FastCore> core_;
    dds::DataWriter* writer_ = nullptr;
  };

  template <typename Plain>
  class TypedReader final : public ErasedReader {
   public:
    TypedReader(std::shared_ptr<FastCore> core, const std::string& topic)
        : core_(std::move(core)), listener_(&core_->wake()) {
      std::lock_guard<std::mutex> lock(core_->mutex());
      reader_ = core_->subscriber()->create_datareader(core_->GetTopic<Plain>(topic),
                                                       MakeFastReaderQos(kHistoryDepth<Plain>, kTransientLocal<Plain>), &listener_,
                                                       dds::StatusMask::data_available());
      if (reader_ == nullptr) core_->Fail("cannot create a reader on '" + topic + "'");
    }
    ~TypedReader() override {
      std::lock_guard<std::mutex> lock(core_->mutex());
      reader_->set_listener(nullptr);  // before listener_ goes away
      core_->subscriber()->delete_datareader(reader_);
    }

    bool Take(void* sample) override {
      FastType<Plain> wire;
      dds::SampleInfo info;
      // Skip lifecycle-only samples (e.g. a writer's unregistration).
      while (reader_->take_next_sample(&wire, &info) == ReturnCode_t::RETCODE_OK) {
        if (info.valid_data) {
          FromFast(wire, static_cast<Plain*>(sample));
          return true;
        }
      }
      return false;
    }
    int MatchedWriters() const override {
      dds::SubscriptionMatchedStatus status;
      reader_->get_subscription_matched_status(status);
      return status.current_count;
    }

   private:
    std::shared_ptr<FastCore> core_;
    WakeListener listener_;
    dds::DataReader* reader_ = nullptr;
  };
};

}  // namespace

std::unique_ptr<Participant> CreateFastParticipant(const ParticipantOptions& options) {
  return std::make_unique<FastParticipant>(options);
}

}  // namespace fdir::transport::internal
