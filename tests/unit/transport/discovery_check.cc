// transport_discovery_check --backend fast|cyclone --id K --count N
//                           [--domain D] [--timeout S]
//
// One of N processes (any mix of backends, each with a distinct id 0..N-1)
// launched together on one host. Each publishes its id on one topic and
// listens to everyone's; it reports when it has heard all N (itself included),
// then stays until every process says it has heard all N too (and its last
// announcement is acknowledged), so that nobody leaves before the slowest one
// discovered it. Exit status 0 when all N were
// heard within the timeout. run_discovery_check.sh launches a whole team.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <vector>

#include "fdir/runtime/cli.h"
#include "fdir/runtime/exit_codes.h"
#include "fdir/transport/participant.h"

namespace fdir::transport {
namespace {

using Clock = std::chrono::steady_clock;

struct Args {
  Backend backend = Backend::kCyclone;
  int id = 0;
  int count = 2;
  int domain = 180;
  double timeout_s = 60.0;
};

int Run(const Args& args) {
  const auto start = Clock::now();
  const Clock::time_point deadline =
      start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(args.timeout_s));
  ParticipantOptions options;
  options.backend = args.backend;
  options.domain_id = args.domain;
  auto participant = CreateParticipant(options);
  auto writer = participant->CreateWriter<ParticipantStatus>("discovery_check");
  auto reader = participant->CreateReader<ParticipantStatus>("discovery_check");

  std::vector<bool> heard(args.count, false), done(args.count, false);
  int heard_count = 0, done_count = 0;
  double discovered_after = -1.0;
  int peak_readers = 0, peak_writers = 0;  // endpoints matched on the topic, self included
  // Announce periodically: a late joiner gets the next announcement (volatile).
  constexpr auto kPeriod = std::chrono::milliseconds(250);
  auto next_announce = Clock::now();
  bool acknowledged = false;
  while (Clock::now() < deadline) {
    if (Clock::now() >= next_announce) {
      ParticipantStatus status;
      status.vehicle = args.id;
      status.state = heard_count == args.count ? kDone : kStarting;
      status.certificate = static_cast<double>(args.backend);
      writer->Write(status);
      next_announce += kPeriod;
    }
    participant->WaitForData(next_announce - Clock::now());
    peak_readers = std::max(peak_readers, writer->MatchedReaders());
    peak_writers = std::max(peak_writers, reader->MatchedWriters());
    ParticipantStatus status;
    while (reader->Take(&status)) {
      if (status.vehicle < 0 || status.vehicle >= args.count) continue;
      if (!heard[status.vehicle]) {
        heard[status.vehicle] = true;
        ++heard_count;
      }
      if (status.state == kDone && !done[status.vehicle]) {
        done[status.vehicle] = true;
        ++done_count;
      }
    }
    if (heard_count == args.count && discovered_after < 0) {
      discovered_after = std::chrono::duration<double>(Clock::now() - start).count();
    }
    // Everyone has heard everyone. Leave once every reader acknowledged our
    // last announcement, so that nobody still waits for our kDone.
    if (done_count == args.count) {
      ParticipantStatus last;
      last.vehicle = args.id;
      last.state = kDone;
      last.certificate = static_cast<double>(args.backend);
      writer->Write(last);
      // Fast DDS 2.9 drops a departed Cyclone reader only when its lease (10 s)
      // expires, so a Fast writer may wait here in vain: do not wait that long.
      acknowledged = writer->WaitForAcknowledgments(std::chrono::seconds(3));
      break;
    }
  }
  std::string missing;
  for (int i = 0; i < args.count; ++i) {
    if (heard[i]) continue;
    if (!missing.empty()) missing += ',';
    missing += std::to_string(i);
  }
  const bool ok = heard_count == args.count;
  std::printf(
      "discovery_check id=%d backend=%s heard=%d/%d done=%d/%d discovered_after=%.2fs "
      "peak_matched_readers=%d peak_matched_writers=%d acknowledged=%s missing=[%s] result=%s\n",
      args.id, BackendName(args.backend).c_str(), heard_count, args.count, done_count, args.count,
      discovered_after, peak_readers, peak_writers, acknowledged ? "yes" : "no", missing.c_str(),
      ok ? "OK" : "FAIL");
  return ok ? exit_code::kOk : exit_code::kFailed;
}

}  // namespace
}  // namespace fdir::transport

int main(int argc, char** argv) {
  using namespace fdir;
  CLI::App app{"transport_discovery_check: one of N processes that must all discover each other"};
  runtime::ConfigureApp(app, "transport_discovery_check",
                        "Exit status: 0 all N heard within the timeout, 1 some missing or a failure, 2 bad command line.");
  transport::Args args;
  app.add_option_function<std::string>(
         "--backend",
         [&args](const std::string& text) {
           try {
             args.backend = transport::ParseBackend(text);
           } catch (const std::invalid_argument& e) {
             throw runtime::UsageError(std::string("--backend: ") + e.what());
           }
         },
         "fast|cyclone (default cyclone)")
      ->type_name("fast|cyclone");
  runtime::AddIntFlag(app, "--count", &args.count, 1, 1000, "number of processes N (default 2)");
  runtime::AddIntFlag(app, "--id", &args.id, 0, 999, "this process's id, 0..N-1 (default 0)");
  runtime::AddIntFlag(app, "--domain", &args.domain, 0, 232, "DDS domain id (default 180)");
  runtime::AddNumberFlag(app, "--timeout", &args.timeout_s, runtime::NumberRule::kPositive, "seconds (default 60)");
  if (const auto status = runtime::ParseCommandLine(app, argc, argv)) return *status;
  if (args.id >= args.count) {
    std::fprintf(stderr, "transport_discovery_check: --id: %d is not below --count %d\n", args.id, args.count);
    return exit_code::kBadInput;
  }
  try {
    return transport::Run(args);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "transport_discovery_check: %s\n", e.what());
    return exit_code::kFailed;
  }
}
