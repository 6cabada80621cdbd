// Every field of every message type survives Fast->Fast, Cyclone->Cyclone,
// Fast->Cyclone and Cyclone->Fast (two participants in this process, one
// domain), and a burst arrives complete and in order.
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "fdir/transport/participant.h"
#include "message_samples.h"
#include "test_support.h"

namespace fdir::transport::testing {
namespace {

class RoundTripTest : public ::testing::TestWithParam<BackendPair> {
 protected:
  void Connect(int base_domain) {
    const int domain = base_domain + GetParam().index;
    writer_side_ = MakeParticipant(GetParam().first, domain);
    reader_side_ = MakeParticipant(GetParam().second, domain);
  }

  // Writes three distinct samples of T and expects them back, field by field, in order.
  template <typename T>
  void ExpectRoundTrip(const std::string& topic) {
    SCOPED_TRACE(topic);
    auto writer = writer_side_->CreateWriter<T>(topic);
    auto reader = reader_side_->CreateReader<T>(topic);
    ASSERT_TRUE(WaitForMatch(*writer, *reader)) << "no match on " << topic;
    for (int seed = 1; seed <= 3; ++seed) writer->Write(Make<T>(seed));
    for (int seed = 1; seed <= 3; ++seed) {
      T received{};
      ASSERT_TRUE(ReceiveOne(*reader_side_, *reader, &received)) << "sample " << seed;
      ExpectSame(Make<T>(seed), received);
    }
    T extra{};
    EXPECT_FALSE(reader->Take(&extra));
  }

  std::unique_ptr<Participant> writer_side_;
  std::unique_ptr<Participant> reader_side_;
};

TEST_P(RoundTripTest, EveryFieldOfEveryType) {
  Connect(domains::kRoundTrip);
  ExpectRoundTrip<Measurement>("rt_measurement");
  ExpectRoundTrip<VehicleState>("rt_vehicle_state");
  ExpectRoundTrip<Command>("rt_command");
  ExpectRoundTrip<PlantTruth>("rt_plant_truth");
  ExpectRoundTrip<Telemetry>("rt_telemetry");
  ExpectRoundTrip<ParticipantStatus>("rt_participant_status");
  ExpectRoundTrip<RunStatus>("rt_run_status");
  ExpectRoundTrip<FdirStatus>("rt_fdir_status");
  ExpectRoundTrip<FaultCommand>("rt_fault_command");
  ExpectRoundTrip<FaultAck>("rt_fault_ack");
  ExpectRoundTrip<FaultApplied>("rt_fault_applied");
  ExpectRoundTrip<GraphState>("rt_graph_state");
  ExpectRoundTrip<NeighbourSet>("rt_neighbour_set");
  ExpectRoundTrip<GraphSwitchCommand>("rt_graph_switch_command");
  ExpectRoundTrip<GraphSwitchAck>("rt_graph_switch_ack");
  ExpectRoundTrip<TeamCertChunk>("rt_team_cert");
}

// TryWriteBatch (the plant's truth of every vehicle per step): every sample arrives, in order,
// field by field, also a batch larger than one datagram (Cyclone packs a batch into as few as
// fit), and the writes before and after it are not held back by it.
TEST_P(RoundTripTest, BatchArrivesCompleteAndInOrder) {
  Connect(domains::kBatch);
  auto writer = writer_side_->CreateWriter<PlantTruth>("batch");
  auto reader = reader_side_->CreateReader<PlantTruth>("batch");
  ASSERT_TRUE(WaitForMatch(*writer, *reader));
  int expected = 0;
  for (int size : {1, 7, 64, 200}) {  // 200 truths: several datagrams
    SCOPED_TRACE(size);
    std::vector<PlantTruth> batch;
    for (int i = 0; i < size; ++i) batch.push_back(Make<PlantTruth>(expected + i));
    EXPECT_EQ(writer->TryWriteBatch(batch), 0);
    writer->Write(Make<PlantTruth>(expected + size));  // a plain write after the batch
    for (int i = 0; i <= size; ++i) {
      PlantTruth received{};
      ASSERT_TRUE(ReceiveOne(*reader_side_, *reader, &received)) << "sample " << i;
      ExpectSame(Make<PlantTruth>(expected + i), received);
    }
    expected += size + 1;
  }
  PlantTruth extra{};
  EXPECT_FALSE(reader->Take(&extra));
  EXPECT_EQ(writer->TryWriteBatch({}), 0);  // an empty batch sends nothing, and is no error
  EXPECT_FALSE(reader_side_->WaitForData(std::chrono::milliseconds(50)) && reader->Take(&extra));
}

// Keep-all history (the record topics, here Telemetry): a burst far beyond any
// default history depth is neither dropped nor reordered.
TEST_P(RoundTripTest, BurstArrivesCompleteAndInOrder) {
  Connect(domains::kBurst);
  auto writer = writer_side_->CreateWriter<Telemetry>("burst");
  auto reader = reader_side_->CreateReader<Telemetry>("burst");
  ASSERT_TRUE(WaitForMatch(*writer, *reader));
  constexpr int kCount = 5000;
  for (int i = 0; i < kCount; ++i) {
    Telemetry sample{};
    sample.step = i;
    sample.u = MakeCommand(i).u;
    writer->Write(sample);
  }
  for (int i = 0; i < kCount; ++i) {
    Telemetry received{};
    ASSERT_TRUE(ReceiveOne(*reader_side_, *reader, &received)) << "lost sample " << i;
    ASSERT_EQ(received.step, i);
    ASSERT_EQ(received.u, MakeCommand(i).u);
  }
  EXPECT_TRUE(writer->WaitForAcknowledgments(std::chrono::seconds(10)));
}

// Two teams on one domain: a reader keeps only its own run's samples and counts the others; the
// writer stamps its run whatever the sample said; an operator's kAnyRun reader hears both.
TEST_P(RoundTripTest, AnotherRunsSamplesAreDroppedAndCounted) {
  Connect(domains::kRunFilter);
  constexpr RunId kOtherRun = 0x77;
  auto other_side = MakeParticipant(GetParam().second, domains::kRunFilter + GetParam().index);
  other_side->SetRunId(kOtherRun);
  auto any_side = MakeParticipant(GetParam().second, domains::kRunFilter + GetParam().index);
  any_side->SetRunId(kAnyRun);
  auto writer = writer_side_->CreateWriter<Command>("run_filter");
  auto mine = reader_side_->CreateReader<Command>("run_filter");
  auto other = other_side->CreateReader<Command>("run_filter");
  auto any = any_side->CreateReader<Command>("run_filter");
  ASSERT_TRUE(WaitForMatch(*writer, *mine, 3));
  ASSERT_TRUE(WaitForMatch(*writer, *other, 3));
  ASSERT_TRUE(WaitForMatch(*writer, *any, 3));
  for (int seed = 1; seed <= 3; ++seed) {
    Command c = Make<Command>(seed);
    c.run_id = kOtherRun;  // a forged stamp is overwritten by the writer's run
    writer->Write(c);
  }
  for (int seed = 1; seed <= 3; ++seed) {
    Command received{};
    ASSERT_TRUE(ReceiveOne(*reader_side_, *mine, &received)) << "sample " << seed;
    ExpectSame(Make<Command>(seed), received);
    ASSERT_TRUE(ReceiveOne(*any_side, *any, &received)) << "sample " << seed;
    EXPECT_EQ(received.run_id, kSampleRun);
  }
  EXPECT_TRUE(writer->WaitForAcknowledgments(std::chrono::seconds(10)));
  Command none{};
  EXPECT_FALSE(other->Take(&none));
  EXPECT_EQ(other_side->ForeignSamples(), 3);
  EXPECT_EQ(reader_side_->ForeignSamples(), 0);
}

INSTANTIATE_TEST_SUITE_P(Pairs, RoundTripTest, ::testing::ValuesIn(kAllPairs),
                         [](const ::testing::TestParamInfo<BackendPair>& info) {
                           return PairName(info.param.first, info.param.second);
                         });

// Cyclone shares one domain object per process: participants with identical
// options share it, different options are refused rather than silently ignored.
TEST(CycloneDomainSharing, SameOptionsShareDifferentOptionsThrow) {
  auto first = MakeParticipant(Backend::kCyclone, domains::kSharedDomain);
  auto second = MakeParticipant(Backend::kCyclone, domains::kSharedDomain);
  ParticipantOptions other;
  other.backend = Backend::kCyclone;
  other.domain_id = domains::kSharedDomain;
  other.network.max_participants_per_host = 50;
  EXPECT_THROW(CreateParticipant(other), std::runtime_error);
  // Once every participant is gone the domain may be created anew.
  first.reset();
  second.reset();
  EXPECT_NO_THROW(CreateParticipant(other));
}

}  // namespace
}  // namespace fdir::transport::testing
