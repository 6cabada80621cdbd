#include "fdir/runtime/startup_failure.h"

#include <algorithm>
#include <thread>

#include "fdir/transport/text_field.h"
#include "fdir/transport/topics.h"

namespace fdir::runtime {
namespace {

using Clock = std::chrono::steady_clock;

// A writer's match can be one-sided: the reader is matched on the writer's side (MatchedReaders()
// counts it) before its own side has matched the writer, and drops what it gets meanwhile; and the
// first reader matched need not be the one that matters (the monitor's, not the plant's). So the
// report goes out again every 100 ms until `done` says it was heard, or `timeout` passes.
template <typename T, typename Done>
void WriteUntilHeard(transport::Participant& participant, transport::Writer<T>& writer, const T& sample,
                     std::chrono::milliseconds timeout, Done done) {
  const auto deadline = Clock::now() + timeout;
  while (Clock::now() < deadline) {
    if (writer.MatchedReaders() >= 1) writer.Write(sample);
    participant.WaitForData(std::chrono::milliseconds(100));
    if (done()) break;
  }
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
  // Heard once the plant aborts the run (for this failure or another one).
  auto run_reader = participant.CreateReader<transport::RunStatus>(transport::kRunStatusTopic);
  WriteUntilHeard(participant, *writer, status, match_timeout, [&] {
    transport::RunStatus run;
    bool aborted = false;
    while (run_reader->Take(&run)) aborted = aborted || run.state == transport::kAborted;
    return aborted;
  });
}

void ReportPlantFailure(transport::Participant& participant, std::chrono::milliseconds match_timeout) {
  auto writer = participant.CreateWriter<transport::RunStatus>(transport::kRunStatusTopic);
  transport::RunStatus status;
  status.state = transport::kAborted;
  // Nobody answers an abort: it goes out for the whole of match_timeout.
  WriteUntilHeard(participant, *writer, status, match_timeout, [] { return false; });
}

}  // namespace fdir::runtime
