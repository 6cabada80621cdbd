// fdir_topic: look inside a running team over the project's own transport (either vendor), as
// `ros2 topic` or MOOS's uXMS do:
//
//   fdir_topic list [--vehicles N] [--wait S] [--json]     topics with a live writer, their types
//   fdir_topic echo TOPIC [--count N] [--json]              every sample, as JSON
//   fdir_topic hz TOPIC [--window S] [--count N] [--json]   samples per second
//   common: --dds fast|cyclone --domain N [--dds-interface ADDR] [--dds-peer ADDR]... [--timeout S]
//
// Exit status: 0 done (or stopped by Ctrl-C), 2 bad command line or unknown topic (the known ones
// are listed), 3 no writer of TOPIC appeared within --timeout seconds (default 10).
#include <chrono>
#include <iostream>
#include <optional>

#include <nlohmann/json.hpp>

#include "fdir/runtime/cli.h"
#include "fdir/runtime/exit_codes.h"
#include "fdir/runtime/process_main.h"
#include "fdir/runtime/process_options.h"
#include "fdir/runtime/shutdown.h"
#include "topic_catalogue.h"

namespace {

using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;
using fdir::tools::AnyReader;

double Seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }

// Waits until `reader` has a writer; false after `timeout` (or on Ctrl-C).
bool AwaitWriter(fdir::transport::Participant& p, const AnyReader& reader, double timeout) {
  const auto until = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(timeout));
  while (reader.MatchedWriters() == 0) {
    if (Clock::now() >= until || fdir::runtime::ShutdownRequested()) return false;
    p.WaitForData(50ms);
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace fdir;
  CLI::App app{"fdir_topic: list, echo and time the topics of a running team (list | echo TOPIC | hz TOPIC)"};
  runtime::ConfigureApp(app, "fdir_topic",
                        "Examples (a team running in DDS domain 7):\n"
                        "  fdir_topic list --domain 7\n"
                        "  fdir_topic echo fdir_fdir_status_3 --domain 7 --json\n"
                        "  fdir_topic hz fdir_plant_truth --domain 7 --dds fast --count 5\n"
                        "  fdir_topic echo /fdir_state_1 --domain 7 --naming ros2   (a team started with --naming ros2)\n"
                        "Exit status: 0 done (or Ctrl-C), 2 bad command line or unknown topic (the known ones are listed),\n"
                        "3 no writer of the topic within --timeout seconds.");
  runtime::ProcessOptions options;
  runtime::AddSharedFlags(app, &options, runtime::kParticipantFlags);
  std::string command, topic_name;
  app.add_option("command", command, "list | echo | hz")->required()->check(CLI::IsMember({"list", "echo", "hz"}));
  app.add_option("topic", topic_name, "the topic of echo and hz (fdir_topic list shows them)");
  bool json_out = false;
  int vehicles = 15, count = 0;
  double wait = 2.0, window = 1.0, timeout = 10.0;
  runtime::AddSwitch(app, "--json", &json_out, "one JSON object per line");
  runtime::AddIntFlag(app, "--vehicles", &vehicles, 0, transport::kMaxVehicles - 1,
                      "list: probe the per-vehicle topics of ids 0..N (default 15)");
  runtime::AddNumberFlag(app, "--wait", &wait, runtime::NumberRule::kPositive, "list: seconds to discover writers (default 2)");
  runtime::AddNumberFlag(app, "--window", &window, runtime::NumberRule::kPositive, "hz: seconds per report (default 1)");
  runtime::AddIntFlag(app, "--count", &count, 0, 1000000000, "echo: samples, hz: reports, then exit (default 0: until Ctrl-C)");
  runtime::AddNumberFlag(app, "--timeout", &timeout, runtime::NumberRule::kPositive,
                         "echo, hz: seconds to wait for a writer of the topic (default 10)");
  if (const auto status = runtime::ParseCommandLine(app, argc, argv)) return *status;
  try {
    const auto all = tools::KnownTopics(transport::kMaxVehicles - 1);
    // A ROS 2 user may give the name as ros2 topic list shows it (/fdir_state_3) or as DDS does (rt/fdir_state_3).
    for (const char* prefix : {"rt/", "/"})
      if (options.participant.naming == transport::Naming::kRos2 && topic_name.rfind(prefix, 0) == 0)
        topic_name.erase(0, std::char_traits<char>::length(prefix));
    if (command != "list") {
      if (topic_name.empty()) throw runtime::UsageError(command + ": which topic? (fdir_topic list shows them)");
      if (!tools::FindTopic(all, topic_name))
        throw runtime::UsageError(command + ": unknown topic '" + topic_name + "'; the known topics are " + tools::KnownTopicNames() +
                                  " (<id> 0.." + std::to_string(transport::kMaxVehicles - 1) + ")");
    } else if (!topic_name.empty()) {
      throw runtime::UsageError("list takes no topic (got '" + topic_name + "')");
    }
    options.participant.name = "fdir_topic";
    auto participant = transport::CreateParticipant(options.participant);
    participant->SetRunId(transport::kAnyRun);  // an observer: every run of the domain is shown
    runtime::InstallShutdownHandlers(participant.get());

    if (command == "list") {
      const auto topics = tools::KnownTopics(vehicles);
      std::vector<std::unique_ptr<AnyReader>> readers;
      for (const auto& t : topics) readers.push_back(std::make_unique<AnyReader>(*participant, t));
      std::vector<long> samples(topics.size(), 0);
      const auto start = Clock::now();
      while (Seconds(Clock::now() - start) < wait && !runtime::ShutdownRequested()) {
        participant->WaitForData(50ms);
        for (size_t i = 0; i < readers.size(); ++i) samples[i] += readers[i]->Drain();
      }
      const double seconds = Seconds(Clock::now() - start);
      nlohmann::json list = nlohmann::json::array();
      for (size_t i = 0; i < topics.size(); ++i) {
        const int writers = readers[i]->MatchedWriters();
        if (writers == 0) continue;
        // The names on the wire (--naming ros2: rt/fdir_state_3, fdir_msgs::msg::dds_::VehicleState_).
        const std::string wire_topic = transport::WireTopicName(options.participant.naming, topics[i].name);
        const std::string wire_type = transport::WireTypeName(options.participant.naming, topics[i].type_name);
        if (json_out) {
          list.push_back({{"topic", wire_topic}, {"type", wire_type}, {"writers", writers}, {"rate_hz", samples[i] / seconds}});
        } else {
          std::printf("%-28s %-30s writers %d  %.1f Hz\n", wire_topic.c_str(), wire_type.c_str(), writers, samples[i] / seconds);
        }
      }
      if (json_out) std::cout << list.dump() << "\n";
      else if (list.empty() && std::none_of(readers.begin(), readers.end(), [](const auto& r) { return r->MatchedWriters() > 0; }))
        std::cout << "(no writer on any fdir topic in DDS domain " << options.participant.domain_id << " within " << wait << " s)\n";
      return exit_code::kOk;
    }

    const tools::TopicInfo& topic = *tools::FindTopic(all, topic_name);
    AnyReader reader(*participant, topic);
    if (!AwaitWriter(*participant, reader, timeout)) {
      if (runtime::ShutdownRequested()) return exit_code::kOk;
      std::cerr << "fdir_topic: no writer of " << topic.name << " in DDS domain " << options.participant.domain_id << " within "
                << timeout << " s\n";
      return exit_code::kNoAnswer;
    }
    if (command == "echo") {
      int printed = 0;
      while (!runtime::ShutdownRequested() && (count == 0 || printed < count)) {
        participant->WaitForData(100ms);
        for (std::string s = reader.Take(); !s.empty() && (count == 0 || printed < count); s = reader.Take(), ++printed) {
          if (json_out) std::cout << s << "\n";
          else std::cout << nlohmann::json::parse(s).dump(2) << "\n---\n";
        }
        std::cout.flush();
      }
      return exit_code::kOk;
    }
    // hz
    long total = 0;
    int reports = 0;
    auto window_start = Clock::now();
    long in_window = 0;
    while (!runtime::ShutdownRequested() && (count == 0 || reports < count)) {
      participant->WaitForData(20ms);
      in_window += reader.Drain();
      const double elapsed = Seconds(Clock::now() - window_start);
      if (elapsed < window) continue;
      total += in_window;
      ++reports;
      if (json_out)
        std::cout << nlohmann::json{{"topic", topic.name}, {"rate_hz", in_window / elapsed}, {"samples", in_window},
                                    {"window_s", elapsed}, {"total", total}, {"writers", reader.MatchedWriters()}}.dump()
                  << "\n";
      else
        std::printf("%s: %.1f Hz (%ld samples in %.2f s, %ld in all, %d writers)\n", topic.name.c_str(), in_window / elapsed,
                    in_window, elapsed, total, reader.MatchedWriters());
      std::cout.flush();
      in_window = 0;
      window_start = Clock::now();
    }
    return exit_code::kOk;
  } catch (const std::exception& e) {
    std::cerr << "fdir_topic: " << e.what() << "\n";
    return runtime::ExitStatusOf(e);
  }
}
