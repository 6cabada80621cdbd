// fault_inject: publishes one fault command to the plant of a running team and
// prints the plant's answer.
//
//   fault_inject --vehicle ID --actuator K --type loe|outage|stuck|clear
//                [--effectiveness G] [--value V] [--at T] [--domain N] [--dds fast|cyclone] [--timeout S]
//
// Exit status: 0 accepted, 1 rejected (the reason is printed; nothing changed),
// 2 bad command line, 3 no plant answered within --timeout seconds.
#include <algorithm>
#include <chrono>
#include <cstring>
#include <iostream>
#include <thread>

#include <unistd.h>

#include "fault_request.h"
#include "fdir/runtime/process_options.h"
#include "fdir/transport/participant.h"
#include "fdir/transport/topics.h"

int main(int argc, char** argv) {
  using namespace fdir;
  using Clock = std::chrono::steady_clock;
  try {
    const auto options = runtime::ParseProcessOptions(
        argc, argv, {"vehicle", "actuator", "type", "effectiveness", "value", "at", "timeout"}, {});
    transport::FaultCommand command = tools::ParseFaultRequest(options.extra);
    double timeout_s = 30.0;
    if (options.extra.count("timeout")) {
      char* end = nullptr;
      timeout_s = std::strtod(options.extra.at("timeout").c_str(), &end);
      if (*end != '\0' || !(timeout_s > 0))
        throw runtime::UsageError("--timeout: '" + options.extra.at("timeout") + "' is not a positive number of seconds");
    }
    // Unique enough across operators: process id and wall clock.
    command.request_id = (static_cast<int64_t>(getpid()) << 32) ^ Clock::now().time_since_epoch().count();
    auto participant = transport::CreateParticipant(options.participant);
    auto writer = participant->CreateWriter<transport::FaultCommand>(transport::kFaultCommandTopic);
    auto reader = participant->CreateReader<transport::FaultAck>(transport::kFaultAckTopic);
    const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(timeout_s));
    while (writer->MatchedReaders() < 1 || reader->MatchedWriters() < 1) {
      if (Clock::now() > deadline) {
        std::cerr << "fault_inject: no plant found in DDS domain " << options.participant.domain_id << " within "
                  << timeout_s << " s\n";
        return 3;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    // The plant is there; give a team_monitor a moment to match too, so that the
    // command is recorded in the run's results (volatile topics reach only matched readers).
    const auto grace = std::min(deadline, Clock::now() + std::chrono::seconds(2));
    while (writer->MatchedReaders() < 2 && Clock::now() < grace) std::this_thread::sleep_for(std::chrono::milliseconds(20));
    writer->Write(command);
    transport::FaultAck ack;
    while (Clock::now() < deadline) {
      participant->WaitForData(std::chrono::milliseconds(100));
      while (reader->Take(&ack)) {
        if (ack.request_id != command.request_id) continue;  // another operator's answer
        if (ack.accepted) {
          std::cout << "accepted: " << tools::DescribeFault(command) << " from t = " << ack.t_apply << " s\n";
          return 0;
        }
        std::cout << "rejected: " << tools::DescribeFault(command) << ": " << ack.reason.data() << "\n";
        return 1;
      }
    }
    std::cerr << "fault_inject: the plant did not answer within " << timeout_s << " s\n";
    return 3;
  } catch (const runtime::UsageError& e) {
    std::cerr << "fault_inject: " << e.what()
              << "\nusage: fault_inject --vehicle ID --actuator K --type loe|outage|stuck|clear [--effectiveness G] "
                 "[--value V] [--at T] [--timeout S] [flags]\n"
              << runtime::CommonUsage();
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "fault_inject: " << e.what() << "\n";
    return 2;
  }
}
