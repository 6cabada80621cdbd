// graph_switch: asks the graph_switcher of a running team to put one of the
// scenario's named graphs in force and prints its answer.
//
//   graph_switch --graph NAME [--at T] [--scenario FILE] [--timeout S]
//                [--domain N] [--dds fast|cyclone] [--dds-interface ADDR] [--dds-peer ADDR]...
//
// --scenario (optional) checks the name against topology.graphs before anything is sent.
// Exit status (exit_codes.h): 0 accepted (the seq and the time it acts from are printed), 1
// rejected (the reason is printed; nothing changed), 2 bad command line, 3 "no switcher": no
// graph_switcher answered (discovery within --timeout seconds, default 10, then 3 s for the answer;
// a killed switcher is silent: at most --timeout + 4.5 s in all).
#include <chrono>
#include <iostream>

#include "fdir/runtime/exit_codes.h"
#include "fdir/runtime/operator_request.h"
#include "fdir/runtime/process_main.h"
#include "fdir/runtime/process_options.h"
#include "fdir/transport/participant.h"
#include "fdir/transport/topics.h"
#include "graph_switch_request.h"

int main(int argc, char** argv) {
  using namespace fdir;
  CLI::App app{"graph_switch: asks the graph_switcher of a running team to put one of the scenario's graphs in force"};
  runtime::ConfigureApp(app, "graph_switch",
                        "Exit status: 0 accepted, 1 rejected (the reason is printed; nothing changed), 2 bad command line,\n"
                        "3 no switcher: no graph_switcher answered (discovery within --timeout seconds, then 3 s for the answer).");
  runtime::ProcessOptions options;
  runtime::AddSharedFlags(app, &options, runtime::kParticipantFlags | runtime::kScenarioFlag);
  app.get_option("--scenario")->description("optional: check the graph name against its topology.graphs first");
  std::string graph;
  std::optional<double> at;
  double timeout_s = 10.0;
  // Not AddTextFlag: an empty or too long name gets MakeGraphSwitchCommand's message.
  app.add_option("--graph", graph, "name of the graph to put in force")->type_name("NAME")->required();
  runtime::AddNumberFlag(app, "--at", &at, runtime::NumberRule::kUnchecked, "mission time it acts from (s); default now");
  runtime::AddNumberFlag(app, "--timeout", &timeout_s, runtime::NumberRule::kPositive,
                         "seconds to find the graph_switcher (default 10)");
  if (const auto status = runtime::ParseCommandLine(app, argc, argv)) return *status;
  try {
    transport::GraphSwitchCommand command = tools::MakeGraphSwitchCommand(graph, at);
    if (!options.scenario_path.empty()) {
      const auto scenario = scenario::LoadScenario(options.scenario_path);
      if (!scenario.topology.GraphIndex(graph)) {
        std::string known;
        for (const auto& g : scenario.GraphNames()) known += (known.empty() ? "" : ", ") + g;
        std::cout << "rejected: " << tools::DescribeGraphSwitch(command) << ": unknown graph '" << graph
                  << "'; known: " << (known.empty() ? "(none)" : known) << " (checked against " << options.scenario_path << ")\n";
        return exit_code::kRejected;
      }
    }
    command.request_id = runtime::NewRequestId();
    options.participant.name = "graph_switch";
    auto participant = transport::CreateParticipant(options.participant);
    if (options.participant.run_id == transport::kNoRun)
      runtime::JoinTheRunOfDomain(*participant, options.participant.domain_id, std::chrono::duration<double>(timeout_s));
    const runtime::RequestTiming timing{std::chrono::duration<double>(timeout_s), std::chrono::seconds(1), std::chrono::seconds(3)};
    transport::GraphSwitchAck ack;
    switch (runtime::SendRequest(*participant, transport::kGraphSwitchCommandTopic, transport::kGraphSwitchAckTopic, command,
                                 timing, &ack)) {
      case runtime::RequestOutcome::kNoServer:
        std::cerr << "graph_switch: no switcher: no graph_switcher found in DDS domain " << options.participant.domain_id
                  << " within " << timeout_s << " s; nothing was switched\n";
        return exit_code::kNoAnswer;
      case runtime::RequestOutcome::kNoAnswer:
        // A killed switcher stays matched until the DDS lease runs out: it is found, and is silent.
        std::cerr << "graph_switch: no switcher: the graph_switcher did not answer within 3 s (dead or stopped?); "
                     "nothing was switched\n";
        return exit_code::kNoAnswer;
      case runtime::RequestOutcome::kAnswered:
        break;
    }
    if (ack.accepted) {
      std::cout << "accepted: " << tools::DescribeGraphSwitch(command) << ": seq " << ack.seq << " from t = " << ack.t_apply
                << " s\n";
      return exit_code::kOk;
    }
    std::cout << "rejected: " << tools::DescribeGraphSwitch(command) << ": " << ack.reason.data() << "\n";
    return exit_code::kRejected;
  } catch (const std::exception& e) {
    std::cerr << "graph_switch: " << e.what() << "\n";
    return runtime::ExitStatusOf(e);
  }
}
