// domain_runs: listens on a DDS domain and prints the runs of a team it hears, as JSON:
//   {"domain": 7, "runs": ["8a5c19e077d34b21"]}
// run_scenario asks it before it starts a run, so that a second team on a domain in use is
// refused with the reason (or, with --domain auto, a silent domain is chosen).
//
//   domain_runs [--domain N] [--dds fast|cyclone] [--listen S] [--dds-interface ADDR] [--dds-peer ADDR]...
//
// Exit status (exit_codes.h): 0 listened (runs may be empty), 2 bad command line, 1 DDS failed.
#include <chrono>
#include <iostream>

#include "fdir/runtime/exit_codes.h"
#include "fdir/runtime/operator_request.h"
#include "fdir/runtime/process_main.h"
#include "fdir/runtime/process_options.h"
#include "fdir/transport/participant.h"

int main(int argc, char** argv) {
  using namespace fdir;
  CLI::App app{"domain_runs: prints the runs of a team heard on a DDS domain, as JSON"};
  runtime::ConfigureApp(app, "domain_runs", "Exit status: 0 listened (the list may be empty), 1 DDS failed, 2 bad command line.");
  runtime::ProcessOptions options;
  runtime::AddSharedFlags(app, &options, runtime::kParticipantFlags);
  // A plant announces its run every 100-200 ms; discovery on a loaded host takes up to about 1 s.
  double listen_s = 1.5;
  runtime::AddNumberFlag(app, "--listen", &listen_s, runtime::NumberRule::kPositive,
                         "seconds to listen for a run (default 1.5; at most 60)");
  if (const auto status = runtime::ParseCommandLine(app, argc, argv)) return *status;
  if (listen_s > 60) {
    std::cerr << "domain_runs: --listen: at most 60 s, got " << listen_s << "\n";
    return exit_code::kBadInput;
  }
  try {
    options.participant.name = "domain_runs";
    auto participant = transport::CreateParticipant(options.participant);
    const auto listen = std::chrono::duration<double>(listen_s);
    const auto runs = runtime::RunsOnDomain(*participant, listen, listen);
    std::cout << "{\"domain\": " << options.participant.domain_id << ", \"runs\": [";
    for (size_t i = 0; i < runs.size(); ++i) std::cout << (i ? ", " : "") << '"' << transport::RunIdText(runs[i]) << '"';
    std::cout << "]}\n";
    return exit_code::kOk;
  } catch (const std::exception& e) {
    std::cerr << "domain_runs: " << e.what() << "\n";
    return runtime::ExitStatusOf(e);
  }
}
