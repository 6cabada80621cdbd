// What the two DDS backends' Participants share: a Core (the vendor's
// participant, topics and WakeSignal) held by shared pointer, so that writers
// and readers may outlive the Participant, and the type-erased factories that
// turn a MessageType into the backend's typed endpoint. A backend derives
//   class XParticipant final : public BackendParticipant<XParticipant, XCore, Backend::kX>
// and defines, as public nested templates, TypedWriter<Plain> and
// TypedReader<Plain>, each constructible from (std::shared_ptr<XCore>, topic).
#pragma once

#include <chrono>
#include <memory>
#include <string>

#include "fdir/transport/participant.h"
#include "message_types.h"

namespace fdir::transport::internal {

template <class Derived, class Core, Backend kBackend>
class BackendParticipant : public Participant {
 public:
  explicit BackendParticipant(const ParticipantOptions& options)
      : core_(std::make_shared<Core>(options)), naming_(options.naming) {}

  Backend backend() const override { return kBackend; }
  bool WaitForData(std::chrono::nanoseconds timeout) override { return core_->wake().Wait(timeout); }
  bool WaitForSamples(long samples, std::chrono::nanoseconds timeout) override {
    return core_->wake().Wait(timeout, samples);
  }
  void Wake() override { core_->wake().Wake(); }

 protected:
  std::unique_ptr<ErasedWriter> CreateErasedWriter(MessageType type, const std::string& topic) override {
    return VisitMessageType(type, [&](auto plain) -> std::unique_ptr<ErasedWriter> {
      return std::make_unique<typename Derived::template TypedWriter<typename decltype(plain)::type>>(core_, WireTopicName(naming_, topic));
    });
  }
  std::unique_ptr<ErasedReader> CreateErasedReader(MessageType type, const std::string& topic) override {
    return VisitMessageType(type, [&](auto plain) -> std::unique_ptr<ErasedReader> {
      return std::make_unique<typename Derived::template TypedReader<typename decltype(plain)::type>>(core_, WireTopicName(naming_, topic));
    });
  }

 private:
  std::shared_ptr<Core> core_;
  const Naming naming_;  // topics get their wire names here; the Core names the types
};

}  // namespace fdir::transport::internal
