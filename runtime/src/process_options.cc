#include "fdir/runtime/process_options.h"

#include <algorithm>
#include <cmath>
#include <set>

namespace fdir::runtime {
namespace {

const std::set<std::string> kCommonFlags = {"scenario", "dds", "domain", "mode", "warp", "max-warp",
                                            "dds-interface", "dds-peer", "log-level", "security", "identity"};

double ParseDouble(const std::string& flag, const std::string& value) {
  const double x = ParseFlagNumber(flag, value);
  if (!std::isfinite(x)) throw UsageError("--" + flag + ": '" + value + "' is not a finite number");
  return x;
}

}  // namespace

double ParseFlagNumber(const std::string& flag, const std::string& value) {
  size_t used = 0;
  double x = 0;
  try {
    x = std::stod(value, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != value.size()) throw UsageError("--" + flag + ": '" + value + "' is not a number");
  return x;
}

int ParseFlagInt(const std::string& flag, const std::string& value) {
  const double x = ParseFlagNumber(flag, value);
  if (!std::isfinite(x) || x != std::floor(x) || std::fabs(x) > 1e9)
    throw UsageError("--" + flag + ": '" + value + "' is not an integer");
  return static_cast<int>(x);
}

ProcessOptions ParseProcessOptions(int argc, char** argv, const std::vector<std::string>& extra_flags,
                                   const std::vector<std::string>& required) {
  ProcessOptions options;
  bool peers_given = false;
  std::optional<std::string> security_folder, identity;
  std::set<std::string> seen;
  for (int i = 1; i < argc; ++i) {
    std::string arg = argv[i];
    if (arg.rfind("--", 0) != 0) throw UsageError("unexpected argument '" + arg + "' (flags start with --)");
    std::string flag = arg.substr(2), value;
    const size_t eq = flag.find('=');
    if (eq != std::string::npos) {
      value = flag.substr(eq + 1);
      flag = flag.substr(0, eq);
    } else {
      if (i + 1 >= argc) throw UsageError("--" + flag + " needs a value");
      value = argv[++i];
    }
    const bool extra = std::find(extra_flags.begin(), extra_flags.end(), flag) != extra_flags.end();
    if (!kCommonFlags.count(flag) && !extra) throw UsageError("unknown flag --" + flag);
    seen.insert(flag);
    if (flag == "scenario") options.scenario_path = value;
    else if (flag == "dds") {
      try {
        options.participant.backend = transport::ParseBackend(value);
      } catch (const std::invalid_argument& e) {
        throw UsageError(std::string("--dds: ") + e.what());
      }
    } else if (flag == "domain") {
      options.participant.domain_id = ParseFlagInt(flag, value);
      if (options.participant.domain_id < 0 || options.participant.domain_id > 232)
        throw UsageError("--domain: " + value + " is outside 0..232 (the RTPS port formula)");
    } else if (flag == "mode") {
      try {
        options.mode = scenario::ParseTimeMode(value, "--mode");
      } catch (const scenario::ScenarioError& e) {
        throw UsageError(e.what());
      }
    } else if (flag == "warp") {
      options.warp = ParseDouble(flag, value);
      if (*options.warp <= 0) throw UsageError("--warp: must be > 0, got " + value);
    } else if (flag == "max-warp") {
      options.max_warp = ParseDouble(flag, value);
      if (!(*options.max_warp > 0)) throw UsageError("--max-warp: must be > 0, got " + value);
    } else if (flag == "dds-interface") {
      options.participant.network.interface_address = value;
    } else if (flag == "dds-peer") {
      if (!peers_given) options.participant.network.peers.clear();
      peers_given = true;
      options.participant.network.peers.push_back(value);
    } else if (flag == "security") {
      security_folder = value;
    } else if (flag == "identity") {
      identity = value;
    } else if (flag == "log-level") {
      static const std::set<std::string> kLevels = {"trace", "debug", "info", "warn", "error", "off"};
      if (!kLevels.count(value)) throw UsageError("--log-level: '" + value + "' (expected trace|debug|info|warn|error|off)");
      options.log_level = value;
    } else {
      options.extra[flag] = value;
    }
  }
  for (const auto& r : required)
    if (!seen.count(r)) throw UsageError("missing required flag --" + r);
  if (security_folder.has_value() != identity.has_value())
    throw UsageError(security_folder ? "--security needs --identity NAME (plant, monitor, switcher, vehicle_<id>, operator)"
                                     : "--identity is used only with --security DIR");
  if (security_folder) {
    try {
      options.participant.security = transport::SecurityFiles(*security_folder, *identity);
    } catch (const std::invalid_argument& e) {
      throw UsageError(std::string("--security: ") + e.what());
    }
  }
  return options;
}

scenario::Scenario LoadScenarioWithOverrides(const ProcessOptions& options) {
  scenario::Scenario s = scenario::LoadScenario(options.scenario_path);
  if (options.mode) s.timing.mode = *options.mode;
  if (options.warp) s.timing.warp = *options.warp;
  if (options.max_warp) s.timing.max_warp = *options.max_warp;
  return s;
}

int ExtraInt(const ProcessOptions& options, const std::string& flag) {
  const auto it = options.extra.find(flag);
  if (it == options.extra.end()) throw UsageError("missing required flag --" + flag);
  return ParseFlagInt(flag, it->second);
}

std::string CommonUsage() {
  return "  --scenario FILE        scenario YAML (scenario-format.md)\n"
         "  --dds fast|cyclone     DDS backend of this process (default cyclone)\n"
         "  --domain N             DDS domain id, 0..232 (default 0)\n"
         "  --mode lockstep|realtime   overrides timing.mode\n"
         "  --warp W               realtime: simulated seconds per wall second (overrides timing.warp)\n"
         "  --max-warp W           lockstep: at most W simulated seconds per wall second (overrides timing.max_warp)\n"
         "  --dds-interface ADDR   interface address for DDS (default 127.0.0.1: loopback only)\n"
         "  --dds-peer ADDR        unicast discovery peer, repeatable (default 127.0.0.1)\n"
         "  --log-level LEVEL      trace|debug|info|warn|error|off (default info)\n"
         "  --security DIR         DDS Security: the folder launch_scripts/make_security wrote (with --identity)\n"
         "  --identity NAME        this process's identity in DIR: plant, monitor, switcher, vehicle_<id>, operator\n";
}

}  // namespace fdir::runtime
