#include "fdir/runtime/process_options.h"

#include <cctype>
#include <memory>

namespace fdir::runtime {
namespace {

// A host name or an IPv4 address as the transport accepts it (transport/src/address.cc): 1..253
// letters, digits, '.', '-'. Whether it resolves is the transport's to say, when it starts.
std::string HostFlag(const std::string& flag, const std::string& text) {
  if (text.empty()) throw UsageError(flag + ": empty value (expected a host name or an IPv4 address)");
  bool ok = text.size() <= 253;
  for (char c : text) ok &= std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '-';
  if (!ok) throw UsageError(flag + ": '" + text + "' is not a host name or an IPv4 address");
  return text;
}

}  // namespace

void AddSharedFlags(CLI::App& app, ProcessOptions* o, unsigned groups) {
  if (groups & kScenarioFlag)
    AddTextFlag(app, "--scenario", &o->scenario_path, "scenario YAML file")->type_name("FILE");
  if (groups & kParticipantFlags) {
    app.add_option_function<std::string>(
           "--dds",
           [o](const std::string& text) {
             try {
               o->participant.backend = transport::ParseBackend(text);
             } catch (const std::invalid_argument& e) {
               throw UsageError(std::string("--dds: ") + e.what());
             }
           },
           "DDS backend of this process (default cyclone)")
        ->type_name("fast|cyclone");
    AddIntFlag(app, "--domain", &o->participant.domain_id, 0, 232, "DDS domain id (default 0)");
    app.add_option_function<std::string>(
           "--run-id",
           [o](const std::string& text) {
             try {
               o->participant.run_id = transport::ParseRunId(text);
             } catch (const std::invalid_argument& e) {
               throw UsageError(std::string("--run-id: ") + e.what());
             }
           },
           "identity of the run (run_scenario chooses one per launch); samples of other runs are ignored")
        ->type_name("HEX");
    app.add_option_function<std::string>(
           "--dds-log",
           [o](const std::string& text) {
             try {
               o->participant.vendor_log = transport::ParseVendorLog(text);
             } catch (const std::invalid_argument& e) {
               throw UsageError(std::string("--dds-log: ") + e.what());
             }
           },
           "how much the DDS vendor itself logs into this process's output: off (default), error, warning, info")
        ->type_name("off|error|warning|info");
    app.add_option_function<std::string>(
           "--naming",
           [o](const std::string& text) {
             try {
               o->participant.naming = transport::ParseNaming(text);
             } catch (const std::invalid_argument& e) {
               throw UsageError(std::string("--naming: ") + e.what());
             }
           },
           "topic and type names on the wire: plain (default: fdir_state_3, fdir_msgs::VehicleState) or ros2 "
           "(rt/fdir_state_3, fdir_msgs::msg::dds_::VehicleState_, what ROS 2 tools expect)")
        ->type_name("plain|ros2");
    app.add_option_function<std::string>(
           "--dds-interface",
           [o](const std::string& text) { o->participant.network.interface_address = HostFlag("--dds-interface", text); },
           "interface address for DDS (default 127.0.0.1: loopback only)")
        ->type_name("ADDR");
    app.add_option_function<std::vector<std::string>>(
           "--dds-peer",
           [o](const std::vector<std::string>& peers) {
             o->participant.network.peers.clear();
             for (const auto& p : peers) o->participant.network.peers.push_back(HostFlag("--dds-peer", p));
           },
           "unicast discovery peer, repeatable (default 127.0.0.1)")
        ->type_name("ADDR")
        ->expected(1)
        ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
    // DDS Security: both flags or neither. CLI11 runs the callbacks in the order the options are
    // defined, so --identity finds the folder of --security already read.
    auto folder = std::make_shared<std::string>();
    CLI::Option* security = app.add_option_function<std::string>(
                                   "--security", [folder](const std::string& text) { *folder = text; },
                                   "DDS Security: the folder launch_scripts/make_security wrote (with --identity)")
                                ->type_name("DIR");
    CLI::Option* identity =
        app.add_option_function<std::string>(
               "--identity",
               [o, folder](const std::string& name) {
                 try {
                   o->participant.security = transport::SecurityFiles(*folder, name);
                 } catch (const std::invalid_argument& e) {
                   throw UsageError(std::string("--security/--identity: ") + e.what());
                 }
               },
               "this process's identity in the --security folder: plant, monitor, switcher, vehicle_<id>, operator")
            ->type_name("NAME");
    security->needs(identity);
    identity->needs(security);
  }
  if (groups & kTimingFlags) {
    app.add_option_function<std::string>(
           "--mode",
           [o](const std::string& text) {
             try {
               o->mode = scenario::ParseTimeMode(text, "--mode");
             } catch (const scenario::ScenarioError& e) {
               throw UsageError(e.what());
             }
           },
           "overrides timing.mode")
        ->type_name("lockstep|realtime");
    AddNumberFlag(app, "--warp", &o->warp, NumberRule::kPositive,
                  "realtime: simulated seconds per wall second (overrides timing.warp)");
    AddNumberFlag(app, "--max-warp", &o->max_warp, NumberRule::kPositive,
                  "lockstep: at most this many simulated seconds per wall second (overrides timing.max_warp)");
  }
  if (groups & kLogFlag)
    AddChoiceFlag(app, "--log-level", &o->log_level, {"trace", "debug", "info", "warn", "error", "off"},
                  "log level (default info)");
}

scenario::Scenario LoadScenarioWithOverrides(const ProcessOptions& options) {
  scenario::Scenario s = scenario::LoadScenario(options.scenario_path);
  if (options.mode) s.timing.mode = *options.mode;
  if (options.warp) s.timing.warp = *options.warp;
  if (options.max_warp) s.timing.max_warp = *options.max_warp;
  try {
    scenario::CheckTiming(s.timing, "timing.");
  } catch (const scenario::ScenarioError& e) {
    throw UsageError(std::string(e.what()) + " (with the --mode/--warp/--max-warp of the command line)");
  }
  return s;
}

}  // namespace fdir::runtime
