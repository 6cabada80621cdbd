// One operator request over DDS, as the command-line tools (fault_inject,
// graph_switch) make it: find the server, write the request, wait for the
// reply that carries the same request_id (other operators' replies are skipped).
//
// A request reaches only the readers its writer has matched when it is written.
// So the request goes out only once the server is matched, and, within a short
// grace, a second reader too (the team_monitor), so that the request is on
// record in the run's results.
//
// Matching is not symmetric: our reader can be matched to the server's reply
// writer before that writer has matched our reader, and a volatile writer sends
// to nobody it has not matched; a reader matched on the writer's side only
// drops what it gets. So a request unanswered after `resend` goes out again
// with the same request_id, and a server answers a request id it has answered
// before with that first answer (ReplyCache) and never acts on it twice. The
// request topics are transient-local (transport/src/message_types.h): a reader
// that matches the request's writer late gets it from the writer's history, and
// the operator stays until every matched reader has acknowledged it.
#pragma once

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <deque>
#include <map>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <unistd.h>

#include "fdir/runtime/cli.h"
#include "fdir/transport/participant.h"
#include "fdir/transport/topics.h"

namespace fdir::runtime {

enum class RequestOutcome { kAnswered, kNoServer, kNoAnswer };

struct RequestTiming {
  std::chrono::duration<double> find{10.0};          // for the server to be matched
  std::chrono::duration<double> monitor_grace{2.0};  // then for a second reader (the monitor)
  std::chrono::duration<double> answer{3.0};         // then for the reply
  std::chrono::duration<double> resend{1.0};         // the request again, while no reply came
};

/// A server's memory of the replies it gave, by request_id: a repeated request (the operator's
/// resend) gets the first reply again. Holds the newest kCapacity replies.
template <class Reply>
class ReplyCache {
 public:
  static constexpr size_t kCapacity = 256;
  const Reply* Find(int64_t request_id) const {
    const auto it = replies_.find(request_id);
    return it == replies_.end() ? nullptr : &it->second;
  }
  void Remember(const Reply& reply) {
    if (!replies_.emplace(reply.request_id, reply).second) return;
    order_.push_back(reply.request_id);
    if (order_.size() > kCapacity) {
      replies_.erase(order_.front());
      order_.pop_front();
    }
  }

 private:
  std::map<int64_t, Reply> replies_;
  std::deque<int64_t> order_;
};

/// Unique enough across operators on one host: process id and clock.
inline int64_t NewRequestId() {
  return (static_cast<int64_t>(getpid()) << 32) ^ std::chrono::steady_clock::now().time_since_epoch().count();
}

/// The runs heard on the participant's domain: the plant's RunStatus (every 100-200 ms from
/// start-up to the end), the processes' ParticipantStatus and the agents' Telemetry (every step).
/// Listens until `find` for the first, then `listen` longer for others. The participant keeps
/// every run's samples meanwhile and gets its own run id back afterwards.
inline std::vector<transport::RunId> RunsOnDomain(transport::Participant& participant, std::chrono::duration<double> find,
                                                  std::chrono::duration<double> listen = std::chrono::milliseconds(500)) {
  using Clock = std::chrono::steady_clock;
  const transport::RunId own = participant.run_id();
  participant.SetRunId(transport::kAnyRun);
  auto status_reader = participant.CreateReader<transport::RunStatus>(transport::kRunStatusTopic);
  auto participant_reader = participant.CreateReader<transport::ParticipantStatus>(transport::kParticipantStatusTopic);
  auto telemetry_reader = participant.CreateReader<transport::Telemetry>(transport::kTelemetryTopic);
  std::vector<transport::RunId> runs;
  auto until = Clock::now() + std::chrono::duration_cast<Clock::duration>(find);
  auto heard = [&](transport::RunId id) {
    if (std::find(runs.begin(), runs.end(), id) != runs.end()) return;
    if (runs.empty()) until = std::min(until, Clock::now() + std::chrono::duration_cast<Clock::duration>(listen));
    runs.push_back(id);
  };
  while (Clock::now() < until) {
    participant.WaitForData(std::chrono::milliseconds(50));
    transport::RunStatus status;
    while (status_reader->Take(&status)) heard(status.run_id);
    transport::ParticipantStatus hello;
    while (participant_reader->Take(&hello)) heard(hello.run_id);
    transport::Telemetry telemetry;
    while (telemetry_reader->Take(&telemetry)) heard(telemetry.run_id);
  }
  participant.SetRunId(own);
  return runs;
}

/// An operator tool without --run-id joins the one run on its domain (none heard: it keeps its own,
/// and finds no server). @throws UsageError naming the run ids when several teams share the domain.
inline void JoinTheRunOfDomain(transport::Participant& participant, int domain, std::chrono::duration<double> find) {
  const auto runs = RunsOnDomain(participant, find);
  if (runs.size() == 1) participant.SetRunId(runs.front());
  if (runs.size() <= 1) return;
  std::string list;
  for (const auto id : runs) list += (list.empty() ? "" : ", ") + transport::RunIdText(id);
  throw UsageError("DDS domain " + std::to_string(domain) + " has " + std::to_string(runs.size()) +
                           " runs (" + list + "): say which with --run-id");
}

/// Sends `request` (its request_id already set) and fills `reply` with the answer.
template <class Request, class Reply>
RequestOutcome SendRequest(transport::Participant& participant, const std::string& request_topic,
                           const std::string& reply_topic, const Request& request, const RequestTiming& timing,
                           Reply* reply) {
  using Clock = std::chrono::steady_clock;
  auto after = [](std::chrono::duration<double> d) { return Clock::now() + std::chrono::duration_cast<Clock::duration>(d); };
  auto writer = participant.CreateWriter<Request>(request_topic);
  auto reader = participant.CreateReader<Reply>(reply_topic);
  const auto found_by = after(timing.find);
  while (writer->MatchedReaders() < 1 || reader->MatchedWriters() < 1) {
    if (Clock::now() > found_by) return RequestOutcome::kNoServer;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  const auto grace = after(timing.monitor_grace);
  while (writer->MatchedReaders() < 2 && Clock::now() < grace) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  writer->Write(request);
  const auto deadline = after(timing.answer);
  auto resend_at = after(timing.resend);
  while (Clock::now() < deadline) {
    participant.WaitForData(std::chrono::milliseconds(100));
    while (reader->Take(reply)) {
      if (reply->request_id != request.request_id) continue;
      // The monitor may match the request's writer only now: it is served from the writer's
      // history (transient-local) while this process lives, so stay until it has acknowledged.
      writer->WaitForAcknowledgments(std::chrono::duration_cast<std::chrono::milliseconds>(timing.monitor_grace));
      return RequestOutcome::kAnswered;
    }
    if (Clock::now() >= resend_at) {
      writer->Write(request);
      resend_at = after(timing.resend);
    }
  }
  return RequestOutcome::kNoAnswer;
}

}  // namespace fdir::runtime
