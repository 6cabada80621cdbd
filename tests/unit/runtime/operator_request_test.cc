// The operator's request/reply over DDS (runtime/operator_request.h): a server's memory of its
// replies, and the resend that recovers an answer the operator did not hear. DDS domains 198
// (Fast DDS) and 199 (Cyclone): see tests/unit/transport/test_support.h.
#include <atomic>
#include <chrono>
#include <map>
#include <thread>

#include <gtest/gtest.h>

#include "fdir/runtime/operator_request.h"
#include "fdir/transport/participant.h"
#include "fdir/transport/topics.h"

namespace fdir::runtime {
namespace {

using namespace std::chrono_literals;

transport::FaultAck AckOf(int64_t id, bool accepted) {
  transport::FaultAck ack;
  ack.request_id = id;
  ack.accepted = accepted ? 1 : 0;
  return ack;
}

TEST(ReplyCache, AnswersARepeatedRequestWithItsFirstReply) {
  ReplyCache<transport::FaultAck> cache;
  EXPECT_EQ(cache.Find(7), nullptr);
  cache.Remember(AckOf(7, true));
  cache.Remember(AckOf(7, false));  // a second answer to the same id does not replace the first
  ASSERT_NE(cache.Find(7), nullptr);
  EXPECT_EQ(cache.Find(7)->accepted, 1);
  EXPECT_EQ(cache.Find(8), nullptr);
}

TEST(ReplyCache, KeepsTheNewestReplies) {
  ReplyCache<transport::FaultAck> cache;
  const int64_t n = static_cast<int64_t>(ReplyCache<transport::FaultAck>::kCapacity);
  for (int64_t id = 1; id <= n + 3; ++id) cache.Remember(AckOf(id, true));
  for (int64_t id = 1; id <= 3; ++id) EXPECT_EQ(cache.Find(id), nullptr) << id;
  for (int64_t id = 4; id <= n + 3; ++id) EXPECT_NE(cache.Find(id), nullptr) << id;
}

// A server that ignores the first copy of every request (as if its answer had gone to a reader
// its writer had not matched yet) and answers later copies from its ReplyCache.
class ForgetfulServer {
 public:
  ForgetfulServer(transport::Backend backend, int domain) {
    transport::ParticipantOptions options;
    options.backend = backend;
    options.domain_id = domain;
    options.run_id = kRun;
    participant_ = transport::CreateParticipant(options);
    reader_ = participant_->CreateReader<transport::FaultCommand>(transport::kFaultCommandTopic);
    writer_ = participant_->CreateWriter<transport::FaultAck>(transport::kFaultAckTopic);
    thread_ = std::thread([this] { Serve(); });
  }
  ~ForgetfulServer() { Stop(); }
  void Stop() {
    stop_ = true;
    if (thread_.joinable()) thread_.join();
  }
  int copies(int64_t id) const { return copies_.count(id) ? copies_.at(id) : 0; }  // after Stop()
  int acted() const { return acted_; }
  static constexpr transport::RunId kRun = 0x5e4d'0001;

 private:
  void Serve() {
    while (!stop_) {
      participant_->WaitForData(20ms);
      transport::FaultCommand command;
      while (reader_->Take(&command)) {
        if (++copies_[command.request_id] == 1) continue;
        if (const auto* answered = replies_.Find(command.request_id)) {
          writer_->Write(*answered);
          continue;
        }
        ++acted_;
        const auto ack = AckOf(command.request_id, true);
        replies_.Remember(ack);
        writer_->Write(ack);
      }
    }
  }
  std::unique_ptr<transport::Participant> participant_;
  std::unique_ptr<transport::Reader<transport::FaultCommand>> reader_;
  std::unique_ptr<transport::Writer<transport::FaultAck>> writer_;
  ReplyCache<transport::FaultAck> replies_;
  std::map<int64_t, int> copies_;  // touched by the server's thread only until it is joined
  std::atomic<int> acted_{0};
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

class SendRequestTest : public ::testing::TestWithParam<transport::Backend> {};

TEST_P(SendRequestTest, ResendsUntilTheServerAnswers) {
  const int domain = GetParam() == transport::Backend::kFastDds ? 198 : 199;
  auto server = std::make_unique<ForgetfulServer>(GetParam(), domain);
  transport::ParticipantOptions options;
  options.backend = GetParam();
  options.domain_id = domain;
  options.run_id = ForgetfulServer::kRun;
  auto client = transport::CreateParticipant(options);

  transport::FaultCommand request;
  request.request_id = 41;
  transport::FaultAck reply;
  // Without a resend inside the answer time, the first copy's silence is final: no answer.
  EXPECT_EQ(SendRequest(*client, transport::kFaultCommandTopic, transport::kFaultAckTopic, request,
                        RequestTiming{20s, 0s, 1s, 100s}, &reply),
            RequestOutcome::kNoAnswer);
  // With it, the second copy is answered, once.
  request.request_id = 42;
  ASSERT_EQ(SendRequest(*client, transport::kFaultCommandTopic, transport::kFaultAckTopic, request,
                        RequestTiming{20s, 0s, 20s, 200ms}, &reply),
            RequestOutcome::kAnswered);
  EXPECT_EQ(reply.request_id, 42);
  EXPECT_EQ(reply.accepted, 1);
  server->Stop();  // its counts are final
  EXPECT_LE(server->copies(41), 1);  // 0: even that copy came before the server had matched the client
  EXPECT_GE(server->copies(42), 2);
  EXPECT_EQ(server->acted(), 1);  // request 42 acted on once, however many copies came
}

INSTANTIATE_TEST_SUITE_P(Backends, SendRequestTest,
                         ::testing::Values(transport::Backend::kFastDds, transport::Backend::kCyclone),
                         [](const auto& info) { return transport::BackendName(info.param); });

}  // namespace
}  // namespace fdir::runtime
