// fault_inject: publishes one fault command to the plant of a running team and
// prints the plant's answer.
//
//   fault_inject --vehicle ID --actuator K --type loe|outage|stuck|clear
//                [--effectiveness G] [--value V] [--at T] [--domain N] [--dds fast|cyclone] [--timeout S]
//
// Exit status: 0 accepted, 1 rejected (the reason is printed; nothing changed),
// 2 bad command line, 3 no plant answered within --timeout seconds.
#include <chrono>
#include <iostream>

#include "fault_request.h"
#include "fdir/runtime/operator_request.h"
#include "fdir/runtime/process_options.h"
#include "fdir/transport/participant.h"
#include "fdir/transport/topics.h"

int main(int argc, char** argv) {
  using namespace fdir;
  try {
    const auto options = runtime::ParseProcessOptions(
        argc, argv, {"vehicle", "actuator", "type", "effectiveness", "value", "at", "timeout"}, {});
    transport::FaultCommand command = tools::ParseFaultRequest(options.extra);
    double timeout_s = 30.0;
    if (options.extra.count("timeout")) {
      timeout_s = runtime::ParseFlagNumber("timeout", options.extra.at("timeout"));
      if (!(timeout_s > 0)) throw runtime::UsageError("--timeout: must be a positive number of seconds");
    }
    command.request_id = runtime::NewRequestId();
    auto participant = transport::CreateParticipant(options.participant);
    const runtime::RequestTiming timing{std::chrono::duration<double>(timeout_s), std::chrono::seconds(2),
                                        std::chrono::duration<double>(timeout_s)};
    transport::FaultAck ack;
    switch (runtime::SendRequest(*participant, transport::kFaultCommandTopic, transport::kFaultAckTopic, command, timing, &ack)) {
      case runtime::RequestOutcome::kNoServer:
        std::cerr << "fault_inject: no plant found in DDS domain " << options.participant.domain_id << " within "
                  << timeout_s << " s\n";
        return 3;
      case runtime::RequestOutcome::kNoAnswer:
        std::cerr << "fault_inject: the plant did not answer within " << timeout_s << " s\n";
        return 3;
      case runtime::RequestOutcome::kAnswered:
        break;
    }
    if (ack.accepted) {
      std::cout << "accepted: " << tools::DescribeFault(command) << " from t = " << ack.t_apply << " s\n";
      return 0;
    }
    std::cout << "rejected: " << tools::DescribeFault(command) << ": " << ack.reason.data() << "\n";
    return 1;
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
