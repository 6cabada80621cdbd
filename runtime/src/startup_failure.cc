#include "fdir/runtime/startup_failure.h"

#include <algorithm>
#include <thread>

#include "fdir/transport/text_field.h"
#include "fdir/transport/topics.h"

namespace fdir::runtime {
namespace {

using Clock = std::chrono::steady_clock;

template <typename T>
void WriteWhenMatched(transport::Writer<T>& writer, const T& sample, std::chrono::milliseconds match_timeout) {
  const auto deadline = Clock::now() + match_timeout;
  while (writer.MatchedReaders() < 1 && Clock::now() < deadline) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  writer.Write(sample);
  writer.WaitForAcknowledgments(std::chrono::seconds(1));
}

}  // namespace

void ReportStartupFailure(transport::Participant& participant, int32_t id, const std::string& reason,
                          std::chrono::milliseconds match_timeout) {
  auto writer = participant.CreateWriter<transport::ParticipantStatus>(transport::kParticipantStatusTopic);
  transport::ParticipantStatus status;
  status.vehicle = id;
  status.state = transport::kFailed;
  transport::SetText(status.reason, reason);
  WriteWhenMatched(*writer, status, match_timeout);
}

void ReportPlantFailure(transport::Participant& participant, std::chrono::milliseconds match_timeout) {
  auto writer = participant.CreateWriter<transport::RunStatus>(transport::kRunStatusTopic);
  transport::RunStatus status;
  status.state = transport::kAborted;
  WriteWhenMatched(*writer, status, match_timeout);
}

}  // namespace fdir::runtime
