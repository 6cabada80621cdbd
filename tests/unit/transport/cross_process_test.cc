// The network path between processes (no intra-process shortcut): every field
// of every type through a transport_echo child, for all four backend pairs,
// plus a ping-pong whose round trip (two hops) is printed.
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <iostream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "fdir/transport/participant.h"
#include "message_samples.h"
#include "test_support.h"

extern char** environ;

namespace fdir::transport::testing {
namespace {

// Runs transport_echo with a pipe on its stdin; closing the pipe ends it.
class EchoProcess {
 public:
  EchoProcess(Backend backend, int domain_id) {
    int fds[2];
    if (pipe(fds) != 0) return;
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_adddup2(&actions, fds[0], STDIN_FILENO);
    posix_spawn_file_actions_addclose(&actions, fds[1]);
    const std::string path = FDIR_TRANSPORT_ECHO_PATH;
    const std::string backend_arg = BackendName(backend);
    const std::string domain_arg = std::to_string(domain_id);
    char* argv[] = {const_cast<char*>(path.c_str()), const_cast<char*>(backend_arg.c_str()),
                    const_cast<char*>(domain_arg.c_str()), nullptr};
    if (posix_spawn(&pid_, path.c_str(), &actions, nullptr, argv, environ) != 0) pid_ = -1;
    posix_spawn_file_actions_destroy(&actions);
    close(fds[0]);
    stdin_ = fds[1];
  }
  ~EchoProcess() {
    if (stdin_ >= 0) close(stdin_);
    if (pid_ <= 0) return;
    // Give it time to shut down cleanly, then make sure it is gone.
    for (int i = 0; i < 100; ++i) {
      if (waitpid(pid_, nullptr, WNOHANG) == pid_) return;
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    kill(pid_, SIGKILL);
    waitpid(pid_, nullptr, 0);
  }
  bool started() const { return pid_ > 0; }

 private:
  pid_t pid_ = -1;
  int stdin_ = -1;
};

// first: this process, second: the transport_echo child.
class CrossProcessTest : public ::testing::TestWithParam<BackendPair> {
 protected:
  void SetUp() override {
    const int domain = domains::kCrossProcess + GetParam().index;
    echo_ = std::make_unique<EchoProcess>(GetParam().second, domain);
    ASSERT_TRUE(echo_->started());
    local_ = MakeParticipant(GetParam().first, domain);
  }

  template <typename T>
  void ExpectEchoed(const std::string& name) {
    SCOPED_TRACE(name);
    auto writer = local_->CreateWriter<T>("echo_in_" + name);
    auto reader = local_->CreateReader<T>("echo_out_" + name);
    ASSERT_TRUE(WaitForMatch(*writer, *reader)) << "echo process not discovered";
    ASSERT_TRUE(Probe(*writer, *reader));
    for (int seed = 1; seed <= 3; ++seed) writer->Write(Make<T>(seed));
    for (int seed = 1; seed <= 3; ++seed) {
      T received{};
      ASSERT_TRUE(ReceiveOne(*local_, *reader, &received)) << "sample " << seed;
      ExpectSame(Make<T>(seed), received);
    }
  }

  // Our reader seeing the echo's writer does not mean that writer sees our
  // reader yet (volatile: it would not send to us). Probe until one sample
  // comes back, then drop the probes.
  template <typename T>
  bool Probe(Writer<T>& writer, Reader<T>& reader) {
    const auto deadline = std::chrono::steady_clock::now() + kMatchTimeout;
    T sample{};
    while (std::chrono::steady_clock::now() < deadline) {
      writer.Write(T{});
      if (ReceiveOne(*local_, reader, &sample, std::chrono::milliseconds(100))) {
        writer.WaitForAcknowledgments(std::chrono::seconds(1));
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
        while (reader.Take(&sample)) {
        }
        return true;
      }
    }
    return false;
  }

  std::unique_ptr<EchoProcess> echo_;
  std::unique_ptr<Participant> local_;
};

TEST_P(CrossProcessTest, EveryTypeAndPingPong) {
  ExpectEchoed<Measurement>("measurement");
  ExpectEchoed<VehicleState>("vehicle_state");
  ExpectEchoed<PlantTruth>("plant_truth");
  ExpectEchoed<Telemetry>("telemetry");
  ExpectEchoed<ParticipantStatus>("participant_status");
  ExpectEchoed<RunStatus>("run_status");
  ExpectEchoed<FdirStatus>("fdir_status");
  ExpectEchoed<FaultCommand>("fault_command");
  ExpectEchoed<FaultAck>("fault_ack");
  ExpectEchoed<FaultApplied>("fault_applied");
  ExpectEchoed<GraphState>("graph_state");
  ExpectEchoed<NeighbourSet>("neighbour_set");
  ExpectEchoed<GraphSwitchCommand>("graph_switch_command");
  ExpectEchoed<GraphSwitchAck>("graph_switch_ack");
  ExpectEchoed<TeamCertChunk>("team_cert");
  ExpectEchoed<Command>("command");

  // Ping-pong over the command channel: one write, wait, take per round.
  auto writer = local_->CreateWriter<Command>("echo_in_command");
  auto reader = local_->CreateReader<Command>("echo_out_command");
  ASSERT_TRUE(WaitForMatch(*writer, *reader));
  ASSERT_TRUE(Probe(*writer, *reader));
  constexpr int kRounds = 2000;
  std::vector<double> round_trip_us;
  Command command = MakeCommand(0);
  for (int i = 0; i < kRounds; ++i) {
    command.step = i;
    const auto start = std::chrono::steady_clock::now();
    writer->Write(command);
    Command echoed{};
    ASSERT_TRUE(ReceiveOne(*local_, *reader, &echoed, std::chrono::seconds(5))) << "round " << i;
    ASSERT_EQ(echoed.step, i);
    round_trip_us.push_back(
        std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count());
  }
  std::sort(round_trip_us.begin(), round_trip_us.end());
  const double median = round_trip_us[round_trip_us.size() / 2];
  const double p99 = round_trip_us[round_trip_us.size() * 99 / 100];
  std::cout << "cross-process round trip " << BackendName(GetParam().first) << " -> "
            << BackendName(GetParam().second) << " -> " << BackendName(GetParam().first)
            << ": median " << median << " us, p99 " << p99 << " us\n";
  RecordProperty("median_round_trip_us", static_cast<int>(median));
}

INSTANTIATE_TEST_SUITE_P(Pairs, CrossProcessTest, ::testing::ValuesIn(kAllPairs),
                         [](const ::testing::TestParamInfo<BackendPair>& info) {
                           return BackendName(info.param.first) + "_with_" +
                                  BackendName(info.param.second) + "_echo";
                         });

}  // namespace
}  // namespace fdir::transport::testing
