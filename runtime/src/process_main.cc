#include "fdir/runtime/process_main.h"

#include <iostream>

#include <spdlog/spdlog.h>

#include "fdir/runtime/shutdown.h"
#include "fdir/runtime/startup_failure.h"

namespace fdir::runtime {

int RunProcessMain(int argc, char** argv, const std::string& name, const std::string& usage,
                   const std::vector<std::string>& extra_flags, const std::vector<std::string>& required,
                   const std::function<int(const ProcessContext&)>& body) {
  try {
    const ProcessOptions options = ParseProcessOptions(argc, argv, extra_flags, required);
    spdlog::set_level(spdlog::level::from_str(options.log_level));
    const auto vehicle = options.extra.find("vehicle");
    spdlog::set_pattern("[%H:%M:%S.%e] [" + name + (vehicle == options.extra.end() ? "" : " " + vehicle->second) + "] [%l] %v");
    const scenario::Scenario scenario = LoadScenarioWithOverrides(options);
    auto participant = transport::CreateParticipant(options.participant);
    InstallShutdownHandlers(participant.get());
    return body({options, scenario, *participant});
  } catch (const StartupFailure& e) {
    std::cerr << name << ": " << e.what() << "\n";
    return 1;
  } catch (const UsageError& e) {
    std::cerr << name << ": " << e.what() << "\nusage: " << usage << "\n" << CommonUsage();
    return 2;
  } catch (const std::exception& e) {
    std::cerr << name << ": " << e.what() << "\n";
    return 2;
  }
}

}  // namespace fdir::runtime
