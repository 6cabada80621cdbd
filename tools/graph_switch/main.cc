// graph_switch: asks the graph_switcher of a running team to put one of the
// scenario's named graphs in force and prints its answer.
//
//   graph_switch --graph NAME [--at T] [--domain N] [--dds fast|cyclone] [--scenario FILE] [--timeout S]
//
// --scenario (optional) checks the name against topology.graphs before anything is sent.
// Exit status: 0 accepted (the seq and the time it acts from are printed), 1 rejected (the
// reason is printed; nothing changed), 2 bad command line, 3 no graph_switcher answered
// (discovery within --timeout seconds, default 10, then 3 s for the answer).
#include <chrono>
#include <iostream>

#include "fdir/runtime/operator_request.h"
#include "fdir/runtime/process_options.h"
#include "fdir/transport/participant.h"
#include "fdir/transport/topics.h"
#include "graph_switch_request.h"

int main(int argc, char** argv) {
  using namespace fdir;
  try {
    const auto options = runtime::ParseProcessOptions(argc, argv, {"graph", "at", "timeout"}, {});
    transport::GraphSwitchCommand command = tools::ParseGraphSwitchRequest(options.extra);
    if (!options.scenario_path.empty()) {
      const auto scenario = scenario::LoadScenario(options.scenario_path);
      const std::string name = options.extra.at("graph");
      if (!scenario.topology.GraphIndex(name)) {
        std::string known;
        for (const auto& g : scenario.GraphNames()) known += (known.empty() ? "" : ", ") + g;
        std::cout << "rejected: " << tools::DescribeGraphSwitch(command) << ": unknown graph '" << name
                  << "'; known: " << (known.empty() ? "(none)" : known) << " (checked against " << options.scenario_path << ")\n";
        return 1;
      }
    }
    double timeout_s = 10.0;
    if (options.extra.count("timeout")) {
      timeout_s = runtime::ParseFlagNumber("timeout", options.extra.at("timeout"));
      if (!(timeout_s > 0)) throw runtime::UsageError("--timeout: must be a positive number of seconds");
    }
    command.request_id = runtime::NewRequestId();
    auto participant = transport::CreateParticipant(options.participant);
    const runtime::RequestTiming timing{std::chrono::duration<double>(timeout_s), std::chrono::seconds(1), std::chrono::seconds(3)};
    transport::GraphSwitchAck ack;
    switch (runtime::SendRequest(*participant, transport::kGraphSwitchCommandTopic, transport::kGraphSwitchAckTopic, command,
                                 timing, &ack)) {
      case runtime::RequestOutcome::kNoServer:
        std::cerr << "graph_switch: no graph_switcher found in DDS domain " << options.participant.domain_id << " within "
                  << timeout_s << " s\n";
        return 3;
      case runtime::RequestOutcome::kNoAnswer:
        std::cerr << "graph_switch: the graph_switcher did not answer within 3 s\n";
        return 3;
      case runtime::RequestOutcome::kAnswered:
        break;
    }
    if (ack.accepted) {
      std::cout << "accepted: " << tools::DescribeGraphSwitch(command) << ": seq " << ack.seq << " from t = " << ack.t_apply
                << " s\n";
      return 0;
    }
    std::cout << "rejected: " << tools::DescribeGraphSwitch(command) << ": " << ack.reason.data() << "\n";
    return 1;
  } catch (const runtime::UsageError& e) {
    std::cerr << "graph_switch: " << e.what()
              << "\nusage: graph_switch --graph NAME [--at T] [--timeout S] [flags]\n"
              << runtime::CommonUsage();
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "graph_switch: " << e.what() << "\n";
    return 2;
  }
}
