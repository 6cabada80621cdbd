// Subscriptions that follow the graph (issue 17), two figures:
//  1. Discovery: how long a reader created at run time takes to be matched with an existing
//     writer on loopback, both sides (reader->MatchedWriters and writer->MatchedReaders), for
//     Cyclone -> Cyclone, Fast -> Fast and the two mixed pairs; and how long the writer takes to
//     see a destroyed reader go. This is what the subscription lead (scenario::kSubscriptionLead)
//     must cover.
//  2. Traffic: state samples delivered per control step under the subscription rule the agents
//     apply (leader + NeighbourSetTracker::InNeighboursAround(k, lead - 1) of every follower), for
//     a switching scenario and a generated 32-vehicle switching team, against the graph's edge
//     count and the all-to-all subscription every follower had before (leader + every follower).
//
// Usage: subscription_bench [SCENARIO.yaml] [--domain N] [--repeats R]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "fdir/agent/neighbour_set_tracker.h"
#include "fdir/graph_switcher/graph_schedule.h"
#include "fdir/runtime/cli.h"
#include "fdir/scenario/graph_in_force.h"
#include "fdir/scenario/scenario.h"
#include "fdir/transport/participant.h"
#include "fdir/transport/topics.h"

namespace {

using namespace fdir;
using Clock = std::chrono::steady_clock;

transport::ParticipantOptions OptionsFor(transport::Backend backend, int domain) {
  transport::ParticipantOptions options;  // loopback, no security: the defaults
  options.backend = backend;
  options.domain_id = domain;
  return options;
}

double Ms(Clock::duration d) { return std::chrono::duration<double, std::milli>(d).count(); }

std::pair<double, double> MedianMax(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return {v[v.size() / 2], v.back()};
}

/// The writer side of a cross-process measurement: a participant with one VehicleState writer,
/// alive until its parent closes stdin.
int WriterProcess(transport::Backend backend, int domain) {
  auto p = transport::CreateParticipant(OptionsFor(backend, domain));
  auto writer = p->CreateWriter<transport::VehicleState>(transport::StateTopic(2));
  char c;
  while (read(STDIN_FILENO, &c, 1) > 0) {
  }
  return 0;
}

/// Another process holds the writer (as between two vehicles): time from CreateReader to the
/// reader's MatchedWriters() >= 1, which is what AgentNode::AwaitMatched waits for.
void CrossProcessMatch(const char* self, transport::Backend writer_backend, transport::Backend reader_backend, int domain,
                       int repeats) {
  int fds[2];
  if (pipe(fds) != 0) return;
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, fds[0], STDIN_FILENO);
  posix_spawn_file_actions_addclose(&actions, fds[1]);
  const std::string backend = transport::BackendName(writer_backend), dom = std::to_string(domain);
  std::vector<char*> args = {const_cast<char*>(self), const_cast<char*>("--writer"), const_cast<char*>(backend.c_str()),
                             const_cast<char*>("--domain"), const_cast<char*>(dom.c_str()), nullptr};
  pid_t child = 0;
  if (posix_spawn(&child, self, &actions, nullptr, args.data(), environ) != 0) return;
  close(fds[0]);
  {
    auto rp = transport::CreateParticipant(OptionsFor(reader_backend, domain));
    {  // first discovery of the other participant (once per pair of vehicles, before the run)
      auto warm = rp->CreateReader<transport::VehicleState>(transport::StateTopic(2));
      const auto start = Clock::now();
      while (warm->MatchedWriters() < 1 && Clock::now() - start < std::chrono::seconds(20))
        std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
    std::vector<double> match;
    for (int r = 0; r < repeats; ++r) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
      const auto start = Clock::now();
      auto reader = rp->CreateReader<transport::VehicleState>(transport::StateTopic(2));
      while (reader->MatchedWriters() < 1 && Clock::now() - start < std::chrono::seconds(10))
        std::this_thread::sleep_for(std::chrono::microseconds(100));
      match.push_back(Ms(Clock::now() - start));
    }
    const auto [med, max] = MedianMax(match);
    std::printf("  writer %-7s reader %-7s (two processes)  new reader matched: median %6.2f ms, max %6.2f ms (%d repeats)\n",
                backend.c_str(), transport::BackendName(reader_backend).c_str(), med, max, repeats);
  }
  close(fds[1]);
  int status = 0;
  waitpid(child, &status, 0);
  posix_spawn_file_actions_destroy(&actions);
}

/// One process, two participants: both sides of the match, and whether the writer sees a
/// destroyed reader go (within 2 s).
void InProcessMatch(transport::Backend writer_backend, transport::Backend reader_backend, int domain, int repeats) {
  auto wp = transport::CreateParticipant(OptionsFor(writer_backend, domain));
  auto rp = transport::CreateParticipant(OptionsFor(reader_backend, domain));
  auto writer = wp->CreateWriter<transport::VehicleState>(transport::StateTopic(1));
  std::vector<double> match;
  int stale = 0;
  for (int r = 0; r < repeats; ++r) {
    const int before = writer->MatchedReaders();
    const auto start = Clock::now();
    auto reader = rp->CreateReader<transport::VehicleState>(transport::StateTopic(1));
    while (reader->MatchedWriters() < 1 || writer->MatchedReaders() <= before) {
      if (Clock::now() - start > std::chrono::seconds(10)) break;
      std::this_thread::sleep_for(std::chrono::microseconds(100));
    }
    match.push_back(Ms(Clock::now() - start));
    reader.reset();
    const auto gone = Clock::now();
    while (writer->MatchedReaders() > before && Clock::now() - gone < std::chrono::seconds(2))
      std::this_thread::sleep_for(std::chrono::microseconds(200));
    if (writer->MatchedReaders() > before) ++stale;
  }
  const auto [med, max] = MedianMax(match);
  std::printf("  writer %-7s reader %-7s (one process)    new reader matched, both sides: median %6.2f ms, max %6.2f ms; "
              "destroyed readers the writer still counts after 2 s: %d of %d\n",
              transport::BackendName(writer_backend).c_str(), transport::BackendName(reader_backend).c_str(), med, max,
              stale, repeats);
}

void Traffic(const scenario::Scenario& s, const std::string& label) {
  const auto switches = graph_switcher::ScheduledSwitches(s);
  const auto followers = s.FollowerIds();
  const long lead = scenario::SubscriptionLeadSteps(s.timing.control_period);
  std::vector<agent::NeighbourSetTracker> trackers;
  for (int id : followers) trackers.emplace_back(id);
  for (const auto& change : switches) {
    const auto sets = graph_switcher::MakeNeighbourSets(s, change);
    for (size_t i = 0; i < sets.size(); ++i) trackers[i].Add(sets[i]);
  }
  const long steps = s.timing.Steps() + 1;
  const double leader = s.LeaderId() ? 1.0 : 0.0;
  double delivered = 0.0, edges = 0.0;
  for (long k = 0; k < steps; ++k) {
    for (const auto& t : trackers) delivered += leader + static_cast<double>(t.InNeighboursAround(k, lead - 1).size());
    const auto in_force = graph_switcher::InForce(switches, k);
    edges += static_cast<double>(s.topology.graphs[static_cast<size_t>(switches[static_cast<size_t>(*in_force)].graph)].edges.size());
  }
  const double n = static_cast<double>(followers.size());
  std::printf("  %-34s %3zu vehicles, %5ld steps: %7.2f state samples per step (edges of the graph in force: %6.2f); "
              "all-to-all before: %6.0f\n",
              label.c_str(), followers.size() + (s.LeaderId() ? 1 : 0), steps, delivered / static_cast<double>(steps),
              edges / static_cast<double>(steps), n * (n - 1.0 + leader));
}

/// A leader and 31 followers (the chapter-5 model), three directed graphs switched every 100 s:
/// each follower listens to the two before it on a ring (stride 1, 2 or 3), the leader pins one.
std::string Team32(const std::string& ch5_text) {
  std::ostringstream y;
  const std::string head = ch5_text.substr(0, ch5_text.find("vehicles:"));
  y << head << "vehicles:\n  - {id: 0, role: leader, model: sentry_diving_ch5, x0: [0, 0, 0, 0]}\n";
  for (int i = 1; i <= 31; ++i) y << "  - {id: " << i << ", model: sentry_diving_ch5, x0: [0, 0, " << (i % 7) - 3 << ", 0]}\n";
  const std::string rest = ch5_text.substr(ch5_text.find("leader:\n"));
  y << rest.substr(0, rest.find("topology:")) << "topology:\n  directed: true\n  graphs:\n";
  for (int g = 1; g <= 3; ++g) {
    y << "    G" << g << ": {edges: [[0, " << g << "]";
    for (int i = 1; i <= 31; ++i)
      for (int back : {g, 2 * g}) {
        const int from = ((i - 1 - back) % 31 + 31) % 31 + 1;
        y << ", [" << from << ", " << i << "]";
      }
    y << "]}\n";
  }
  y << "  schedule: [[0, G1], [100, G2], [200, G3]]\n  period: 300\n";
  const std::string design = rest.substr(rest.find("design:"));
  y << design;
  return y.str();
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"subscription_bench: match latency of a reader created at run time, and state samples per step under a "
               "switching topology"};
  fdir::runtime::ConfigureApp(app, "subscription_bench");
  std::string path = std::string(FDIR_SCENARIO_DIR) + "/ch5_switching.yaml";
  int domain = 90, repeats = 20;
  std::string writer;
  app.add_option("scenario", path, "switching scenario to count (default scenarios/ch5_switching.yaml)");
  fdir::runtime::AddIntFlag(app, "--domain", &domain, 0, 232, "DDS domain id (default 90)");
  fdir::runtime::AddIntFlag(app, "--repeats", &repeats, 1, 1000, "readers created per vendor pair (default 20)");
  fdir::runtime::AddChoiceFlag(app, "--writer", &writer, {"fast", "cyclone"}, "internal: the writer process of a pair");
  if (const auto status = fdir::runtime::ParseCommandLine(app, argc, argv)) return *status;
  if (!writer.empty()) return WriterProcess(fdir::transport::ParseBackend(writer), domain);
  std::printf("subscription lead: %.3f s\n1. discovery of a reader created at run time, loopback, domain %d:\n",
              fdir::scenario::kSubscriptionLead, domain);
  using fdir::transport::Backend;
  const std::vector<std::pair<Backend, Backend>> pairs = {{Backend::kCyclone, Backend::kCyclone}, {Backend::kFastDds, Backend::kFastDds},
                                                          {Backend::kCyclone, Backend::kFastDds}, {Backend::kFastDds, Backend::kCyclone}};
  for (auto [w, r] : pairs) CrossProcessMatch("/proc/self/exe", w, r, domain, repeats);
  for (auto [w, r] : pairs) InProcessMatch(w, r, domain, repeats);
  std::printf("2. state samples per step under the subscription rule:\n");
  const auto shipped = fdir::scenario::LoadScenario(path);
  Traffic(shipped, shipped.name);
  std::ifstream f(std::string(FDIR_SCENARIO_DIR) + "/ch5_switching.yaml");
  std::stringstream text;
  text << f.rdbuf();
  const auto team = fdir::scenario::ParseScenario(Team32(text.str()), "32-vehicle team");
  Traffic(team, "32-vehicle switching team (generated)");
  return 0;
}
