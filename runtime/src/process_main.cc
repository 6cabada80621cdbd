#include "fdir/runtime/process_main.h"

#include <iostream>

#include <spdlog/spdlog.h>

#include "fdir/runtime/exit_codes.h"
#include "fdir/runtime/shutdown.h"
#include "fdir/runtime/startup_failure.h"

namespace fdir::runtime {

int ExitStatusOf(const std::exception& e) {
  if (dynamic_cast<const UsageError*>(&e) || dynamic_cast<const scenario::ScenarioError*>(&e)) return exit_code::kBadInput;
  return exit_code::kFailed;
}

int RunProcessMain(int argc, char** argv, const ProcessSpec& spec, const std::function<int(const ProcessContext&)>& body) {
  ProcessOptions options;
  CLI::App app{spec.description};
  ConfigureApp(app, spec.name, spec.footer);
  AddSharedFlags(app, &options, kProcessFlags);
  app.get_option("--scenario")->required();
  spec.add_flags(app);
  bool check_flags = false;
  AddSwitch(app, "--check-flags",
            &check_flags, "check the command line and the scenario with its overrides, then exit 0 (run_scenario does, before it starts anyone)");
  if (const auto status = ParseCommandLine(app, argc, argv)) return *status;
  try {
    spdlog::set_level(spdlog::level::from_str(options.log_level));
    const std::string tag = spec.log_tag();
    spdlog::set_pattern("[%H:%M:%S.%e] [" + spec.name + (tag.empty() ? "" : " " + tag) + "] [%l] %v");
    const scenario::Scenario scenario = LoadScenarioWithOverrides(options);
    if (check_flags) return exit_code::kOk;
    // DDS tools tell the processes apart by their participants' names: auv_agent_3, sim_plant, team_monitor.
    options.participant.name = spec.name + (tag.empty() ? "" : "_" + tag);
    auto participant = transport::CreateParticipant(options.participant);
    InstallShutdownHandlers(participant.get());
    if (participant->run_id() != transport::kNoRun)
      spdlog::debug("run {} on DDS domain {}", transport::RunIdText(participant->run_id()), options.participant.domain_id);
    const int status = body({options, scenario, *participant});
    // Another team on the domain is harmless (its samples never reach this process), but it is said.
    if (const int64_t foreign = participant->ForeignSamples())
      spdlog::warn("ignored {} samples of another run on DDS domain {}", foreign, options.participant.domain_id);
    return status;
  } catch (const std::exception& e) {
    const int status = ExitStatusOf(e);
    const bool says_why = status == exit_code::kBadInput || dynamic_cast<const StartupFailure*>(&e);
    std::cerr << spec.name << ": " << (says_why ? "" : "failed: ") << e.what() << "\n";
    return status;
  }
}

}  // namespace fdir::runtime
