// fdir_forge: the attacker of the secure-mode tests (issue 13). Publishes forged samples on a
// running team's domain for --seconds: a run status "finished" (--what run_status), or the state of
// --vehicle with a depth of 600 m (--what vehicle_state). With --security/--identity it does so under
// that identity (e.g. guest, or another vehicle's); without them unauthenticated. Exit 0 when it
// could publish (the team must still ignore it), 4 when DDS refused it a writer.
#include <chrono>
#include <iostream>
#include <thread>

#include "fdir/runtime/cli.h"
#include "fdir/runtime/exit_codes.h"
#include "fdir/runtime/process_options.h"
#include "fdir/transport/participant.h"
#include "fdir/transport/topics.h"

using namespace fdir;

int main(int argc, char** argv) {
  CLI::App app{"fdir_forge: the attacker of the secure-mode tests: publishes forged samples on a team's domain"};
  runtime::ConfigureApp(app, "fdir_forge", "Exit status: 0 published, 2 bad command line, 4 DDS refused a writer.");
  runtime::ProcessOptions options;
  runtime::AddSharedFlags(app, &options, runtime::kParticipantFlags);
  std::string what;
  int vehicle = 0;
  double seconds = 4.0;
  runtime::AddChoiceFlag(app, "--what", &what, {"run_status", "vehicle_state"}, "what to forge (required)");
  runtime::AddIntFlag(app, "--vehicle", &vehicle, 0, transport::kMaxVehicles - 1, "vehicle_state: whose state");
  runtime::AddNumberFlag(app, "--seconds", &seconds, runtime::NumberRule::kPositive, "how long to publish (default 4)");
  if (const auto status = runtime::ParseCommandLine(app, argc, argv)) return *status;
  if (what.empty()) {
    std::cerr << "fdir_forge: --what is required (run_status or vehicle_state)\n";
    return exit_code::kBadInput;
  }
  try {
    auto participant = transport::CreateParticipant(options.participant);
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    long sent = 0;
    if (what == "run_status") {
      auto writer = participant->CreateWriter<transport::RunStatus>(transport::kRunStatusTopic);
      while (std::chrono::steady_clock::now() < end) {
        transport::RunStatus s;
        s.state = transport::kFinished;
        s.step = s.steps_total = 1;
        writer->Write(s);
        ++sent;
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
      }
    } else if (what == "vehicle_state") {
      auto writer = participant->CreateWriter<transport::VehicleState>(transport::StateTopic(vehicle));
      long step = 0;
      while (std::chrono::steady_clock::now() < end) {
        for (int k = 0; k < 50; ++k) {  // a burst over the steps around now: some will be "current"
          transport::VehicleState s;
          s.vehicle = vehicle;
          s.step = step++;
          s.t = 0.05 * static_cast<double>(s.step);
          s.n = 4;
          s.x = {0, 0, 600, 0};
          writer->Write(s);
          ++sent;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
      }
    }
    std::cout << "fdir_forge: published " << sent << " forged " << what << " samples\n";
    return exit_code::kOk;
  } catch (const std::exception& e) {
    std::cerr << "fdir_forge: refused: " << e.what() << "\n";
    return 4;
  }
}
