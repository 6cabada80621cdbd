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
#include <thread>

#include <unistd.h>

#include "fdir/runtime/process_options.h"
#include "fdir/transport/participant.h"
#include "fdir/transport/topics.h"
#include "graph_switch_request.h"

int main(int argc, char** argv) {
  using namespace fdir;
  using Clock = std::chrono::steady_clock;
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
    command.request_id = (static_cast<int64_t>(getpid()) << 32) ^ Clock::now().time_since_epoch().count();
    auto participant = transport::CreateParticipant(options.participant);
    auto writer = participant->CreateWriter<transport::GraphSwitchCommand>(transport::kGraphSwitchCommandTopic);
    auto reader = participant->CreateReader<transport::GraphSwitchAck>(transport::kGraphSwitchAckTopic);
    const auto found_by = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(timeout_s));
    while (writer->MatchedReaders() < 1 || reader->MatchedWriters() < 1) {
      if (Clock::now() > found_by) {
        std::cerr << "graph_switch: no graph_switcher found in DDS domain " << options.participant.domain_id << " within "
                  << timeout_s << " s\n";
        return 3;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    // The switcher is there; give a team_monitor a moment to match too, so that
    // the request is on record (volatile topics reach only matched readers).
    const auto grace = Clock::now() + std::chrono::seconds(1);
    while (writer->MatchedReaders() < 2 && Clock::now() < grace) std::this_thread::sleep_for(std::chrono::milliseconds(20));
    writer->Write(command);
    const auto deadline = Clock::now() + std::chrono::seconds(3);
    transport::GraphSwitchAck ack;
    while (Clock::now() < deadline) {
      participant->WaitForData(std::chrono::milliseconds(100));
      while (reader->Take(&ack)) {
        if (ack.request_id != command.request_id) continue;  // another operator's answer
        if (ack.accepted) {
          std::cout << "accepted: " << tools::DescribeGraphSwitch(command) << ": seq " << ack.seq << " from t = " << ack.t_apply
                    << " s\n";
          return 0;
        }
        std::cout << "rejected: " << tools::DescribeGraphSwitch(command) << ": " << ack.reason.data() << "\n";
        return 1;
      }
    }
    std::cerr << "graph_switch: the graph_switcher did not answer within 3 s\n";
    return 3;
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
