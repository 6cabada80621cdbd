#include "fdir/design_tool/design_request.h"

#include <limits>
#include <map>
#include <sstream>

namespace fdir::design_tool {
namespace {

using supervisor_free::ActuatorFault;
using supervisor_free::FaultType;
using supervisor_free::ReconfigurationMode;

std::string Trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t");
  return s.substr(b, e - b + 1);
}

std::string Join(const std::vector<int>& ids) {
  std::ostringstream s;
  for (size_t i = 0; i < ids.size(); ++i) s << (i ? ", " : "") << ids[i];
  return s.str();
}

}  // namespace

ActuatorFault ParseFaultSpec(const std::string& spec) {
  const std::string where = "--fault '" + spec + "'";
  static const char* kKeys = "actuator, type, effectiveness, bound, value";
  std::map<std::string, std::string> kv;
  std::stringstream items(spec);
  std::string item;
  int count = 0;
  while (std::getline(items, item, ',')) {
    ++count;
    item = Trim(item);
    if (item.empty()) throw RequestError(where, "empty item " + std::to_string(count) + " (expected key=value)");
    const auto eq = item.find('=');
    const std::string key = Trim(item.substr(0, eq));
    if (key.empty()) throw RequestError(where, "item '" + item + "' has no key (expected key=value)");
    if (key != "actuator" && key != "type" && key != "effectiveness" && key != "bound" && key != "value")
      throw RequestError(where + ": " + key, "unknown key '" + key + "' (expected " + kKeys + ")");
    if (eq == std::string::npos || Trim(item.substr(eq + 1)).empty())
      throw RequestError(where + ": " + key, "missing value (write " + key + "=VALUE)");
    if (kv.count(key)) throw RequestError(where + ": " + key, "given twice");
    kv[key] = Trim(item.substr(eq + 1));
  }
  if (count == 0) throw RequestError(where, "empty fault (expected e.g. 'actuator=2,type=outage')");
  if (spec.back() == ',') throw RequestError(where, "trailing ',' (expected key=value after it)");

  ActuatorFault f;
  if (!kv.count("actuator")) throw RequestError(where + ": actuator", "missing (required, 1-based channel)");
  f.actuator = runtime::ParseIntFlag(where + ": actuator", kv["actuator"], std::numeric_limits<int>::min(),
                                     std::numeric_limits<int>::max());
  if (f.actuator < 1)
    throw RequestError(where + ": actuator", "actuator " + kv["actuator"] + " is not >= 1 (channels are 1-based)");
  if (!kv.count("type")) throw RequestError(where + ": type", "missing (required: loe, outage or stuck)");
  const std::string& type = kv["type"];
  const auto parsed = supervisor_free::FaultTypeFromString(type);
  if (!parsed || *parsed == FaultType::kNone)
    throw RequestError(where + ": type", "unknown fault type '" + type + "' (expected loe, outage or stuck)");
  f.type = *parsed;
  // Keys that belong to another type are errors, not silently ignored.
  for (const auto& [key, owner] : std::map<std::string, std::string>{
           {"effectiveness", "loe"}, {"bound", "loe"}, {"value", "stuck"}})
    if (kv.count(key) && type != owner)
      throw RequestError(where + ": " + key, key + "=" + kv[key] + " applies only to type=" + owner +
                                                  ", not to type=" + type);

  if (f.type == FaultType::kLoe) {
    if (!kv.count("effectiveness"))
      throw RequestError(where + ": effectiveness", "missing (required for type=loe: Gamma_hat in (0, 1])");
    f.effectiveness = runtime::ParseNumberFlag(where + ": effectiveness", kv["effectiveness"], runtime::NumberRule::kFinite);
    if (!(f.effectiveness > 0.0 && f.effectiveness <= 1.0))
      throw RequestError(where + ": effectiveness", "must lie in (0, 1], got " + kv["effectiveness"] +
                                                        (f.effectiveness <= 0.0 ? " (use type=outage for a lost actuator)" : ""));
    f.bound = 0.0;
    if (kv.count("bound")) {
      f.bound = runtime::ParseNumberFlag(where + ": bound", kv["bound"], runtime::NumberRule::kFinite);
      if (!(f.bound >= 0.0)) throw RequestError(where + ": bound", "must be >= 0, got " + kv["bound"]);
    }
    if (f.effectiveness - 2.0 * f.bound < 0.0) {
      std::ostringstream s;
      s.precision(17);
      s << "effectiveness - 2*bound = " << kv["effectiveness"] << " - 2*" << kv["bound"] << " = "
        << (f.effectiveness - 2.0 * f.bound)
        << " < 0: Theorem 3.2 needs Gamma_hat - 2 xi_M >= 0 (F_tilde would be indefinite)";
      throw RequestError(where + ": bound", s.str());
    }
  } else if (f.type == FaultType::kStuck) {
    if (!kv.count("value"))
      throw RequestError(where + ": value", "missing (required for type=stuck: the stuck command, rad)");
    f.stuck_value = runtime::ParseNumberFlag(where + ": value", kv["value"], runtime::NumberRule::kFinite);
  }
  return f;
}

DesignRequest ParseDesignArgs(const std::vector<std::string>& args) {
  DesignRequest r;
  CLI::App app{"fdir_design: the design library as a command-line tool"};
  runtime::ConfigureApp(app, "fdir_design");
  // --help and --version are plain switches here: RunDesignTool prints Usage() and the version.
  app.set_help_flag();
  app.set_version_flag();
  runtime::AddSwitch(app, "-h,--help", &r.help, "print the usage and exit");
  runtime::AddSwitch(app, "--version", &r.version, "print the version and exit");
  runtime::AddSwitch(app, "--json", &r.json, "one JSON object on stdout");
  runtime::AddSwitch(app, "--ch5-offline", &r.ch5_offline, "the chapter-5 off-line switching design");
  runtime::AddSwitch(app, "--if-stale", &r.if_stale, "with --ch5-offline: keep an up-to-date file");
  runtime::AddSwitch(app, "--analyse", &r.analyse, "ch4_hinf: also the Cases I-V for --vehicle");
  runtime::AddNumberFlag(app, "--u0-max", &r.u0_max, runtime::NumberRule::kNonNegative, "sup |u_0| of the leader (rad)");
  runtime::AddTextFlag(app, "--out", &r.out_path, "file for the chapter-5 design");
  runtime::AddIntFlag(app, "--vehicle", &r.vehicle, 0, runtime::kMaxVehicleId, "the faulty vehicle");
  app.add_option_function<std::vector<std::string>>(
         "--fault",
         [&r](const std::vector<std::string>& specs) {
           for (const auto& spec : specs) {
             r.faults.push_back(ParseFaultSpec(spec));
             r.fault_specs.push_back(spec);
           }
         },
         "one actuator fault, repeatable")
      ->type_name("SPEC")
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  app.add_option_function<std::string>(
      "--mode",
      [&r](const std::string& m) {
        r.mode_given = true;
        if (m == "thesis") {
          r.mode = ReconfigurationMode::kThesis;
        } else if (m == "local") {
          r.mode = ReconfigurationMode::kLocal;
        } else {
          throw RequestError("--mode", "unknown mode '" + m + "' (expected thesis or local)");
        }
      },
      "preferred reconfiguration mode");
  std::vector<std::string> positional;
  app.add_option("SCENARIO", positional, "scenario YAML");
  std::vector<std::string> reversed(args.rbegin(), args.rend());  // CLI11 takes the vector in reverse
  try {
    app.parse(reversed);
  } catch (const CLI::ParseError& e) {
    throw runtime::UsageError(e.what());  // names the flag: "--fault: 1 required SPEC missing"
  }
  if (r.help || r.version) return r;
  if (positional.empty()) throw RequestError("SCENARIO", "missing scenario file (fdir_design SCENARIO.yaml ...)");
  if (positional.size() > 1)
    throw RequestError("SCENARIO", "one scenario file expected, got '" + positional[0] + "' and '" + positional[1] + "'");
  r.scenario_path = positional[0];
  if (r.scenario_path.empty()) throw RequestError("SCENARIO", "empty file name");
  if (!r.faults.empty() && !r.vehicle)
    throw RequestError("--vehicle", "missing: --fault needs --vehicle ID (the faulty follower)");
  if (r.analyse && !r.vehicle) throw RequestError("--vehicle", "missing: --analyse needs --vehicle ID (the faulty follower)");
  return r;
}

void ValidateRequest(const DesignRequest& r, const scenario::Scenario& s) {
  if (!r.vehicle) return;
  const int id = *r.vehicle;
  const auto followers = s.FollowerIds();
  if (!s.HasVehicle(id))
    throw RequestError("--vehicle", "no vehicle " + std::to_string(id) + " in scenario '" + s.name +
                                        "' (followers: " + Join(followers) + ")");
  if (s.LeaderId() && *s.LeaderId() == id)
    throw RequestError("--vehicle", "vehicle " + std::to_string(id) +
                                        " is the leader, which is not reconfigured by chapter 3 (followers: " +
                                        Join(followers) + ")");
  const int m = s.ModelOf(id).m();
  std::map<int, std::string> used;
  for (size_t k = 0; k < r.faults.size(); ++k) {
    const int a = r.faults[k].actuator;
    const std::string where = "--fault '" + r.fault_specs[k] + "': actuator";
    if (a < 1 || a > m)
      throw RequestError(where, "actuator " + std::to_string(a) + " is outside 1.." + std::to_string(m) +
                                    " (vehicle " + std::to_string(id) + " has " + std::to_string(m) + " actuators)");
    if (used.count(a))
      throw RequestError(where, "actuator " + std::to_string(a) + " already has a fault ('" + used[a] +
                                    "'); concurrent faults must be on different actuators");
    used[a] = r.fault_specs[k];
  }
}

std::string Usage() {
  return "usage: fdir_design SCENARIO.yaml [--vehicle ID] [--fault SPEC]... [--mode thesis|local] [--json]\n"
         "       fdir_design --help | --version\n"
         "\n"
         "Without --fault: the healthy team design (Theorem 3.1, certified; ARE fallback otherwise).\n"
         "With --fault (needs --vehicle, a follower): the reconfiguration of that vehicle after the\n"
         "fault(s); several --fault flags are concurrent faults on different actuators.\n"
         "  SPEC  actuator=K,type=outage\n"
         "        actuator=K,type=loe,effectiveness=G[,bound=XI]   G in (0,1], XI >= 0, G - 2 XI >= 0\n"
         "        actuator=K,type=stuck,value=U                    U: the stuck command (rad)\n"
         "  --mode  preferred reconfiguration mode (default: the scenario's design.reconfiguration, local;\n"
         "          the other one is tried next;\n"
         "          ignored without --fault)\n"
         "  --json  one JSON object: P, K, feedforward, stuck_compensation, stuck_residual,\n"
         "          certificate, mode, status, solve_ms (and more)\n"
         "\n"
         "fdir_design SCENARIO.yaml --ch5-offline [--out FILE] [--if-stale] [--json]\n"
         "  chapter 5 (design.method ch5_switched): the off-line K_2 for every graph of the scenario\n"
         "  (design.ch5.k2: quad = Lemma 5.3, hull = Algorithm 5.1 with M matrices), certified, stored\n"
         "  with a hash of its inputs in FILE (default: the scenario's design file); agents load it and\n"
         "  refuse a stale one. --if-stale: keep a file that is up to date. --u0-max U: also the\n"
         "  a-priori bound J1 of the virtual layer (ch5.md §4) over the mission for sup |u_0| <= U.\n"
         "\n"
         "fdir_design SCENARIO.yaml --vehicle ID [--fault SPEC]... [--analyse] [--json]   (design.method ch4_hinf)\n"
         "  chapter 4: the healthy design H1-H8 (refused when timing.control_period exceeds the sampled-data\n"
         "  limit it prints), the vehicle's re-design R1-R10 for SPEC (default: its faults in the scenario as\n"
         "  the FDI reports them, design.ch4.estimates applied) and with --analyse the Cases I-V: recovery\n"
         "  rate, matching, stuck/estimate offset, max tolerable LOE error (sigma_max), max recovery delay\n"
         "  (design.ch4.envelope), and the stable range of Gamma_hat from a sweep 0.05..1.\n"
         "design.method ch6_output_regulation: without --fault the healthy team design (P1, P2, mu, team\n"
         "  certificate, sampled loop at timing.control_period); with --vehicle ID --fault SPEC... the\n"
         "  vehicle's on-line re-design, certified with its neighbours (no --mode).\n"
         "Exit status: 0 certified, 1 design error, 2 bad arguments or scenario, 3 uncertified.\n";
}

}  // namespace fdir::design_tool
