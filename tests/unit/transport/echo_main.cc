// transport_echo <fast|cyclone> <domain_id>
//
// Helper process of the cross-process tests: republishes every sample of every
// message type from topic echo_in_<type> to echo_out_<type>. Exits when its
// standard input closes (the parent test finished or died).
#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <exception>
#include <memory>
#include <string>
#include <thread>
#include <tuple>

#include "fdir/runtime/cli.h"
#include "fdir/runtime/exit_codes.h"
#include "fdir/transport/participant.h"
#include "message_samples.h"

namespace fdir::transport {
namespace {

template <typename T>
class Channel {
 public:
  Channel(Participant& participant, const std::string& name)
      : reader_(participant.CreateReader<T>("echo_in_" + name)),
        writer_(participant.CreateWriter<T>("echo_out_" + name)) {}
  void Pump() {
    T sample{};
    while (reader_->Take(&sample)) writer_->Write(sample);
  }

 private:
  std::unique_ptr<Reader<T>> reader_;
  std::unique_ptr<Writer<T>> writer_;
};

int Run(Backend backend, int domain_id) {
  ParticipantOptions options;
  options.backend = backend;
  options.domain_id = domain_id;
  options.run_id = testing::kSampleRun;
  auto participant = CreateParticipant(options);
  std::tuple channels{
      Channel<Measurement>(*participant, "measurement"),
      Channel<VehicleState>(*participant, "vehicle_state"),
      Channel<Command>(*participant, "command"),
      Channel<PlantTruth>(*participant, "plant_truth"),
      Channel<Telemetry>(*participant, "telemetry"),
      Channel<ParticipantStatus>(*participant, "participant_status"),
      Channel<RunStatus>(*participant, "run_status"),
      Channel<FdirStatus>(*participant, "fdir_status"),
      Channel<FaultCommand>(*participant, "fault_command"),
      Channel<FaultAck>(*participant, "fault_ack"),
      Channel<FaultApplied>(*participant, "fault_applied"),
      Channel<GraphState>(*participant, "graph_state"),
      Channel<NeighbourSet>(*participant, "neighbour_set"),
      Channel<GraphSwitchCommand>(*participant, "graph_switch_command"),
      Channel<GraphSwitchAck>(*participant, "graph_switch_ack"),
      Channel<TeamCertChunk>(*participant, "team_cert"),
  };
  std::atomic<bool> stop{false};
  std::thread stdin_watch([&] {
    char buffer[64];
    while (read(STDIN_FILENO, buffer, sizeof buffer) > 0) {
    }
    stop = true;
    participant->Wake();
  });
  while (!stop) {
    participant->WaitForData(std::chrono::seconds(1));
    std::apply([](auto&... channel) { (channel.Pump(), ...); }, channels);
  }
  stdin_watch.join();
  return exit_code::kOk;
}

}  // namespace
}  // namespace fdir::transport

int main(int argc, char** argv) {
  using namespace fdir;
  CLI::App app{"transport_echo: republishes every sample of every message type (helper of the cross-process tests)"};
  runtime::ConfigureApp(app, "transport_echo", "Exits when its standard input closes.");
  transport::Backend backend = transport::Backend::kCyclone;
  int domain = 0;
  app.add_option_function<std::string>(
         "BACKEND",
         [&backend](const std::string& text) {
           try {
             backend = transport::ParseBackend(text);
           } catch (const std::invalid_argument& e) {
             throw runtime::UsageError(std::string("BACKEND: ") + e.what());
           }
         },
         "fast|cyclone")
      ->required();
  app.add_option_function<std::string>(
         "DOMAIN", [&domain](const std::string& text) { domain = runtime::ParseIntFlag("DOMAIN", text, 0, 232); },
         "DDS domain id")
      ->required();
  if (const auto status = runtime::ParseCommandLine(app, argc, argv)) return *status;
  try {
    return transport::Run(backend, domain);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "transport_echo: %s\n", e.what());
    return exit_code::kFailed;
  }
}
