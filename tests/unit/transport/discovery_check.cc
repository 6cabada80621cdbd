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

Args ParseArgs(int argc, char** argv) {
  Args args;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string flag = argv[i];
    const std::string value = argv[i + 1];
    if (flag == "--backend") args.backend = ParseBackend(value);
    else if (flag == "--id") args.id = std::stoi(value);
    else if (flag == "--count") args.count = std::stoi(value);
    else if (flag == "--domain") args.domain = std::stoi(value);
    else if (flag == "--timeout") args.timeout_s = std::stod(value);
    else throw std::invalid_argument("unknown flag " + flag);
  }
  if (args.count < 1 || args.id < 0 || args.id >= args.count) {
    throw std::invalid_argument("need 0 <= --id < --count");
  }
  return args;
}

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
  return ok ? 0 : 1;
}

}  // namespace
}  // namespace fdir::transport

int main(int argc, char** argv) {
  try {
    return fdir::transport::Run(fdir::transport::ParseArgs(argc, argv));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "transport_discovery_check: %s\n", e.what());
    return 2;
  }
}
