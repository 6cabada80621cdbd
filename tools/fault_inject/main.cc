// fault_inject: publishes one fault command to the plant of a running team and
// prints the plant's answer.
//
//   fault_inject --vehicle ID --actuator K --type loe|outage|stuck|clear
//                [--effectiveness G] [--value V] [--at T] [--timeout S]
//                [--domain N] [--dds fast|cyclone] [--dds-interface ADDR] [--dds-peer ADDR]...
//
// Exit status (exit_codes.h): 0 accepted, 1 rejected (the reason is printed; nothing changed),
// 2 bad command line, 3 no plant answered within --timeout seconds.
#include <chrono>
#include <iostream>

#include "fault_request.h"
#include "fdir/runtime/exit_codes.h"
#include "fdir/runtime/operator_request.h"
#include "fdir/runtime/process_main.h"
#include "fdir/runtime/process_options.h"
#include "fdir/transport/participant.h"
#include "fdir/transport/topics.h"

int main(int argc, char** argv) {
  using namespace fdir;
  CLI::App app{"fault_inject: publishes one fault command to the plant of a running team and prints its answer"};
  runtime::ConfigureApp(app, "fault_inject",
                        "Exit status: 0 accepted, 1 rejected (the reason is printed; nothing changed), 2 bad command line,\n"
                        "3 no plant answered within --timeout seconds.");
  runtime::ProcessOptions options;
  runtime::AddSharedFlags(app, &options, runtime::kParticipantFlags);
  tools::FaultRequestFlags flags;
  tools::AddFaultRequestFlags(app, &flags);
  double timeout_s = 30.0;
  runtime::AddNumberFlag(app, "--timeout", &timeout_s, runtime::NumberRule::kPositive,
                         "seconds to find the plant, then to wait for its answer (default 30)");
  if (const auto status = runtime::ParseCommandLine(app, argc, argv)) return *status;
  try {
    transport::FaultCommand command = tools::MakeFaultCommand(flags);
    command.request_id = runtime::NewRequestId();
    options.participant.name = "fault_inject";
    auto participant = transport::CreateParticipant(options.participant);
    if (options.participant.run_id == transport::kNoRun)
      runtime::JoinTheRunOfDomain(*participant, options.participant.domain_id, std::chrono::duration<double>(timeout_s));
    const runtime::RequestTiming timing{std::chrono::duration<double>(timeout_s), std::chrono::seconds(2),
                                        std::chrono::duration<double>(timeout_s)};
    transport::FaultAck ack;
    switch (runtime::SendRequest(*participant, transport::kFaultCommandTopic, transport::kFaultAckTopic, command, timing, &ack)) {
      case runtime::RequestOutcome::kNoServer:
        std::cerr << "fault_inject: no plant found in DDS domain " << options.participant.domain_id << " within "
                  << timeout_s << " s\n";
        return exit_code::kNoAnswer;
      case runtime::RequestOutcome::kNoAnswer:
        std::cerr << "fault_inject: the plant did not answer within " << timeout_s << " s\n";
        return exit_code::kNoAnswer;
      case runtime::RequestOutcome::kAnswered:
        break;
    }
    if (ack.accepted) {
      std::cout << "accepted: " << tools::DescribeFault(command) << " from t = " << ack.t_apply << " s\n";
      return exit_code::kOk;
    }
    std::cout << "rejected: " << tools::DescribeFault(command) << ": " << ack.reason.data() << "\n";
    return exit_code::kRejected;
  } catch (const std::exception& e) {
    std::cerr << "fault_inject: " << e.what() << "\n";
    return runtime::ExitStatusOf(e);
  }
}
