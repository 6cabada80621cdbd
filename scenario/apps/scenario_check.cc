// scenario_check FILE: validates a scenario and prints what a launcher needs
// (name, vehicle ids, leader, mode, the named graphs of a switching topology, the exo node's id) as one JSON line; exit 2 with the error
// naming the field otherwise.
#include <iostream>

#include <nlohmann/json.hpp>

#include "fdir/runtime/cli.h"
#include "fdir/runtime/exit_codes.h"
#include "fdir/scenario/scenario.h"

int main(int argc, char** argv) {
  using namespace fdir;
  CLI::App app{"scenario_check: validates a scenario and prints what a launcher needs as one JSON line"};
  runtime::ConfigureApp(app, "scenario_check", "Exit status: 0 valid, 2 invalid (the error names the field) or bad command line.");
  std::string path;
  app.add_option("SCENARIO", path, "scenario YAML")->required();
  if (const auto status = runtime::ParseCommandLine(app, argc, argv)) return *status;
  try {
    const auto s = fdir::scenario::LoadScenario(path);
    std::cout << "{\"name\": \"" << s.name << "\", \"vehicles\": [";
    for (size_t i = 0; i < s.vehicles.size(); ++i) std::cout << (i ? ", " : "") << s.vehicles[i].id;
    std::cout << "], \"leader\": " << (s.LeaderId() ? std::to_string(*s.LeaderId()) : "null") << ", \"mode\": \""
              << fdir::scenario::TimeModeName(s.timing.mode) << "\", \"duration\": " << s.timing.duration
              << ", \"warp\": " << s.timing.warp << ", \"max_warp\": " << s.timing.max_warp << ", \"start_timeout\": " << s.timing.start_timeout
              << ", \"lost_timeout\": " << s.timing.lost_timeout << ", \"graphs\": [";
    // Graph names are [A-Za-z0-9_.-] (checked by the loader): no JSON escaping needed.
    const auto names = s.GraphNames();
    for (size_t i = 0; i < names.size(); ++i) std::cout << (i ? ", " : "") << '"' << names[i] << '"';
    std::cout << "], \"graph_switches\": " << s.Switches(s.timing.duration).size() << ", \"method\": \""
              << s.design.method << "\", \"security_folder\": "
              << (s.security ? nlohmann::json(s.security->folder).dump() : std::string("null"))
              << ", \"exo\": " << (s.exo ? std::to_string(s.exo->id) : std::string("null")) << "}\n";
    return exit_code::kOk;
  } catch (const scenario::ScenarioError& e) {
    std::cerr << "invalid scenario: " << e.what() << "\n";
    return exit_code::kBadInput;
  } catch (const std::exception& e) {
    std::cerr << "scenario_check: failed: " << e.what() << "\n";
    return exit_code::kFailed;
  }
}
