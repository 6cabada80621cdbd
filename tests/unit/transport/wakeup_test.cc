// WaitForData never loses a wake-up: data that arrives while nobody waits makes
// the next call return at once, and a lockstep exchange never stalls.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <iostream>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "fdir/transport/participant.h"
#include "message_samples.h"
#include "test_support.h"

namespace fdir::transport::testing {
namespace {

using std::chrono::milliseconds;
using std::chrono::nanoseconds;
using Clock = std::chrono::steady_clock;

class WakeupTest : public ::testing::TestWithParam<Backend> {
 protected:
  int Domain(int base) const { return base + BackendIndex(GetParam()); }
};

TEST_P(WakeupTest, DataArrivedBetweenCallsIsReportedAtOnce) {
  auto writer_side = MakeParticipant(GetParam(), Domain(domains::kDataBetweenCalls));
  auto reader_side = MakeParticipant(GetParam(), Domain(domains::kDataBetweenCalls));
  auto writer = writer_side->CreateWriter<Command>("between_calls");
  auto reader = reader_side->CreateReader<Command>("between_calls");
  ASSERT_TRUE(WaitForMatch(*writer, *reader));
  reader_side->WaitForData(nanoseconds::zero());  // forget any discovery-time state

  for (int round = 0; round < 3; ++round) {
    SCOPED_TRACE(round);
    for (int i = 0; i <= round; ++i) writer->Write(MakeCommand(i));
    // Delivered (acknowledged) while nobody is waiting...
    ASSERT_TRUE(writer->WaitForAcknowledgments(std::chrono::seconds(10)));
    std::this_thread::sleep_for(milliseconds(50));
    // ...so a zero-timeout wait must already see it.
    EXPECT_TRUE(reader_side->WaitForData(nanoseconds::zero()));
    Command received{};
    for (int i = 0; i <= round; ++i) {
      ASSERT_TRUE(reader->Take(&received));
      EXPECT_EQ(received.step, MakeCommand(i).step);
    }
    EXPECT_FALSE(reader->Take(&received));
    // The wake-up was consumed: nothing new, so the next wait times out.
    EXPECT_FALSE(reader_side->WaitForData(milliseconds(30)));
  }
}

// A reader that leaves samples unread must still be woken by the next one:
// every arrival counts, not only the first after a drain.
TEST_P(WakeupTest, ArrivalWakesEvenWithUnreadSamples) {
  auto writer_side = MakeParticipant(GetParam(), Domain(domains::kUnreadSamples));
  auto reader_side = MakeParticipant(GetParam(), Domain(domains::kUnreadSamples));
  auto writer = writer_side->CreateWriter<Command>("unread");
  auto reader = reader_side->CreateReader<Command>("unread");
  ASSERT_TRUE(WaitForMatch(*writer, *reader));
  reader_side->WaitForData(nanoseconds::zero());

  Command received{};
  for (int i = 0; i < 5; ++i) {
    SCOPED_TRACE(i);
    writer->Write(MakeCommand(i));
    ASSERT_TRUE(writer->WaitForAcknowledgments(std::chrono::seconds(10)));
    std::this_thread::sleep_for(milliseconds(20));
    EXPECT_TRUE(reader_side->WaitForData(nanoseconds::zero()));
    if (i % 2 == 1) {  // take one, only every other time
      ASSERT_TRUE(reader->Take(&received));
    }
    EXPECT_FALSE(reader_side->WaitForData(milliseconds(20)));
  }
  int left = 0;
  while (reader->Take(&received)) ++left;
  EXPECT_EQ(left, 3);
}

// A writer thread with irregular pacing; the reader only ever blocks in
// WaitForData. A lost wake-up shows as a 5 s stall.
TEST_P(WakeupTest, WriterThreadNeverStallsTheReader) {
  auto writer_side = MakeParticipant(GetParam(), Domain(domains::kWriterThread));
  auto reader_side = MakeParticipant(GetParam(), Domain(domains::kWriterThread));
  // A keep-all topic: the reader may fall behind the writer without losing samples.
  auto writer = writer_side->CreateWriter<Telemetry>("writer_thread");
  auto reader = reader_side->CreateReader<Telemetry>("writer_thread");
  ASSERT_TRUE(WaitForMatch(*writer, *reader));

  constexpr int kCount = 3000;
  std::thread producer([&] {
    Telemetry command{};
    for (int i = 0; i < kCount; ++i) {
      command.step = i;
      writer->Write(command);
      if (i % 7 == 0) std::this_thread::sleep_for(std::chrono::microseconds(i % 200));
      if (i % 11 == 0) std::this_thread::yield();
    }
  });
  int next = 0;
  bool in_order = true;
  Telemetry received{};
  while (next < kCount && in_order) {
    if (!reader_side->WaitForData(std::chrono::seconds(5))) break;
    while (reader->Take(&received)) {
      in_order = in_order && received.step == next;
      ++next;
    }
  }
  producer.join();
  EXPECT_TRUE(in_order);
  EXPECT_EQ(next, kCount) << "stalled: a wake-up was lost";
}

// WaitForSamples(n): woken once the n-th sample since the last wait is in, not by the first; a
// sample that arrived before the wait counts (no wake-up lost), and a timeout starts the count anew.
TEST_P(WakeupTest, WaitForSamplesWakesWhenTheLastIsIn) {
  auto writer_side = MakeParticipant(GetParam(), Domain(domains::kWaitForSamples));
  auto reader_side = MakeParticipant(GetParam(), Domain(domains::kWaitForSamples));
  auto writer = writer_side->CreateWriter<Command>("for_samples");
  auto reader = reader_side->CreateReader<Command>("for_samples");
  ASSERT_TRUE(WaitForMatch(*writer, *reader));
  reader_side->WaitForData(nanoseconds::zero());  // forget any discovery-time state
  Command received{};

  // Two of three in before the wait: it times out, and the count starts again.
  writer->Write(MakeCommand(0));
  writer->Write(MakeCommand(1));
  ASSERT_TRUE(writer->WaitForAcknowledgments(std::chrono::seconds(10)));
  std::this_thread::sleep_for(milliseconds(20));
  EXPECT_FALSE(reader_side->WaitForSamples(3, milliseconds(50)));
  int taken = 0;
  while (reader->Take(&received)) ++taken;
  EXPECT_EQ(taken, 2);

  // One in before the wait, the second 150 ms into it: woken by the second, not before.
  writer->Write(MakeCommand(2));
  ASSERT_TRUE(writer->WaitForAcknowledgments(std::chrono::seconds(10)));
  std::this_thread::sleep_for(milliseconds(20));
  std::thread late_writer([&] {
    std::this_thread::sleep_for(milliseconds(150));
    writer->Write(MakeCommand(3));
  });
  const auto start = Clock::now();
  EXPECT_TRUE(reader_side->WaitForSamples(2, std::chrono::seconds(10)));
  const auto waited = Clock::now() - start;
  late_writer.join();
  EXPECT_GE(waited, milliseconds(140));
  EXPECT_LT(waited, std::chrono::seconds(5));
  taken = 0;
  while (reader->Take(&received)) ++taken;
  EXPECT_EQ(taken, 2);

  // Wake() ends a wait for more samples than will ever come.
  std::thread waker([&] {
    std::this_thread::sleep_for(milliseconds(50));
    reader_side->Wake();
  });
  EXPECT_TRUE(reader_side->WaitForSamples(100, std::chrono::seconds(10)));
  waker.join();
}

TEST_P(WakeupTest, WakeFromAnotherThread) {
  auto participant = MakeParticipant(GetParam(), Domain(domains::kWake));
  // Before the wait: the next wait returns at once.
  participant->Wake();
  EXPECT_TRUE(participant->WaitForData(nanoseconds::zero()));
  EXPECT_FALSE(participant->WaitForData(nanoseconds::zero()));
  // During the wait.
  std::thread waker([&] {
    std::this_thread::sleep_for(milliseconds(50));
    participant->Wake();
  });
  const auto start = Clock::now();
  EXPECT_TRUE(participant->WaitForData(std::chrono::seconds(10)));
  EXPECT_LT(Clock::now() - start, std::chrono::seconds(5));
  waker.join();
  // An effectively infinite timeout must not overflow into an immediate return.
  std::thread late_waker([&] {
    std::this_thread::sleep_for(milliseconds(50));
    participant->Wake();
  });
  const auto start_forever = Clock::now();
  EXPECT_TRUE(participant->WaitForData(nanoseconds::max()));
  EXPECT_GE(Clock::now() - start_forever, milliseconds(40));
  late_waker.join();
}

TEST_P(WakeupTest, TimesOutWithoutData) {
  auto participant = MakeParticipant(GetParam(), Domain(domains::kTimeout));
  auto reader = participant->CreateReader<Command>("silence");
  const auto start = Clock::now();
  EXPECT_FALSE(participant->WaitForData(milliseconds(100)));
  EXPECT_GE(Clock::now() - start, milliseconds(95));
}

INSTANTIATE_TEST_SUITE_P(Backends, WakeupTest,
                         ::testing::Values(Backend::kFastDds, Backend::kCyclone),
                         [](const ::testing::TestParamInfo<Backend>& info) {
                           return BackendName(info.param);
                         });

// The lockstep pattern of the simulation: strictly alternating ping and pong,
// each side blocking in WaitForData. Also prints the in-process round trip.
class LockstepTest : public ::testing::TestWithParam<BackendPair> {};

TEST_P(LockstepTest, PingPongNeverStalls) {
  const int domain = domains::kLockstepPingPong + GetParam().index;
  auto ping_side = MakeParticipant(GetParam().first, domain);
  auto pong_side = MakeParticipant(GetParam().second, domain);
  auto ping_writer = ping_side->CreateWriter<Command>("ping");
  auto ping_reader = pong_side->CreateReader<Command>("ping");
  auto pong_writer = pong_side->CreateWriter<Command>("pong");
  auto pong_reader = ping_side->CreateReader<Command>("pong");
  ASSERT_TRUE(WaitForMatch(*ping_writer, *ping_reader));
  ASSERT_TRUE(WaitForMatch(*pong_writer, *pong_reader));

  constexpr int kRounds = 2000;
  std::atomic<bool> pong_ok{true};
  std::thread ponger([&] {
    Command command{};
    for (int i = 0; i < kRounds; ++i) {
      if (!ReceiveOne(*pong_side, *ping_reader, &command, std::chrono::seconds(5)) ||
          command.step != i) {
        pong_ok = false;
        return;
      }
      pong_writer->Write(command);
    }
  });
  std::vector<double> round_trip_us;
  round_trip_us.reserve(kRounds);
  Command command = MakeCommand(0);
  int completed = 0;
  for (; completed < kRounds; ++completed) {
    command.step = completed;
    const auto start = Clock::now();
    ping_writer->Write(command);
    Command echoed{};
    if (!ReceiveOne(*ping_side, *pong_reader, &echoed, std::chrono::seconds(5)) ||
        echoed.step != completed) {
      break;
    }
    round_trip_us.push_back(std::chrono::duration<double, std::micro>(Clock::now() - start).count());
  }
  ponger.join();
  ASSERT_EQ(completed, kRounds) << "stalled or out of order";
  EXPECT_TRUE(pong_ok);
  std::sort(round_trip_us.begin(), round_trip_us.end());
  const double median = round_trip_us[round_trip_us.size() / 2];
  const double p99 = round_trip_us[round_trip_us.size() * 99 / 100];
  std::cout << "in-process round trip " << PairName(GetParam().first, GetParam().second)
            << ": median " << median << " us, p99 " << p99 << " us\n";
  RecordProperty("median_round_trip_us", static_cast<int>(median));
}

INSTANTIATE_TEST_SUITE_P(Pairs, LockstepTest, ::testing::ValuesIn(kAllPairs),
                         [](const ::testing::TestParamInfo<BackendPair>& info) {
                           return PairName(info.param.first, info.param.second);
                         });

}  // namespace
}  // namespace fdir::transport::testing
