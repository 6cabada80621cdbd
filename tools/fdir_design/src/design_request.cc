#include "fdir/design_tool/design_request.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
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

// Whole-token, finite number; std::strtod alone accepts "nan", "inf" and trailing garbage.
double ParseNumber(const std::string& text, const std::string& field) {
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size() || errno == ERANGE)
    throw RequestError(field, "expected a number, got '" + text + "'");
  if (!std::isfinite(v)) throw RequestError(field, "must be a finite number, got '" + text + "'");
  return v;
}

int ParseInteger(const std::string& text, const std::string& field, const std::string& what) {
  errno = 0;
  char* end = nullptr;
  const long v = std::strtol(text.c_str(), &end, 10);
  if (text.empty() || end != text.c_str() + text.size() || errno == ERANGE || v < -2147483647L ||
      v > 2147483647L)
    throw RequestError(field, "expected " + what + " (an integer), got '" + text + "'");
  return static_cast<int>(v);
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
  f.actuator = ParseInteger(kv["actuator"], where + ": actuator", "an actuator number");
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
    f.effectiveness = ParseNumber(kv["effectiveness"], where + ": effectiveness");
    if (!(f.effectiveness > 0.0 && f.effectiveness <= 1.0))
      throw RequestError(where + ": effectiveness", "must lie in (0, 1], got " + kv["effectiveness"] +
                                                        (f.effectiveness <= 0.0 ? " (use type=outage for a lost actuator)" : ""));
    f.bound = 0.0;
    if (kv.count("bound")) {
      f.bound = ParseNumber(kv["bound"], where + ": bound");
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
    f.stuck_value = ParseNumber(kv["value"], where + ": value");
  }
  return f;
}

DesignRequest ParseDesignArgs(const std::vector<std::string>& args) {
  DesignRequest r;
  bool& mode_given = r.mode_given;
  std::vector<std::string> positional;
  for (size_t i = 0; i < args.size(); ++i) {
    std::string arg = args[i];
    std::optional<std::string> inline_value;
    if (arg.rfind("--", 0) == 0) {
      const auto eq = arg.find('=');
      if (eq != std::string::npos) {
        inline_value = arg.substr(eq + 1);
        arg = arg.substr(0, eq);
      }
    }
    auto value = [&](const std::string& what) -> std::string {
      if (inline_value) return *inline_value;
      if (i + 1 >= args.size()) throw RequestError(arg, "missing value (expected " + what + ")");
      return args[++i];
    };
    auto no_value = [&]() {
      if (inline_value) throw RequestError(arg, "takes no value, got '" + *inline_value + "'");
    };
    if (arg == "--help" || arg == "-h") {
      no_value();
      r.help = true;
    } else if (arg == "--json") {
      no_value();
      r.json = true;
    } else if (arg == "--ch5-offline") {
      no_value();
      r.ch5_offline = true;
    } else if (arg == "--analyse") {
      no_value();
      r.analyse = true;
    } else if (arg == "--if-stale") {
      no_value();
      r.if_stale = true;
    } else if (arg == "--u0-max") {
      const std::string v = value("sup |u_0| of the leader (rad)");
      try {
        r.u0_max = std::stod(v);
      } catch (const std::exception&) {
        throw RequestError("--u0-max", "not a number: '" + v + "'");
      }
      if (!std::isfinite(*r.u0_max) || *r.u0_max < 0) throw RequestError("--u0-max", "must be finite and >= 0, got " + v);
    } else if (arg == "--out") {
      r.out_path = value("a file for the chapter-5 design");
    } else if (arg == "--vehicle") {
      const std::string v = value("a vehicle id");
      if (r.vehicle) throw RequestError("--vehicle", "given twice (" + std::to_string(*r.vehicle) + " and " + v + ")");
      r.vehicle = ParseInteger(v, "--vehicle", "a vehicle id");
    } else if (arg == "--fault") {
      const std::string spec = value("a fault, e.g. 'actuator=2,type=outage'");
      r.faults.push_back(ParseFaultSpec(spec));
      r.fault_specs.push_back(spec);
    } else if (arg == "--mode") {
      const std::string m = value("thesis or local");
      if (mode_given) throw RequestError("--mode", "given twice");
      mode_given = true;
      if (m == "thesis") {
        r.mode = ReconfigurationMode::kThesis;
      } else if (m == "local") {
        r.mode = ReconfigurationMode::kLocal;
      } else {
        throw RequestError("--mode", "unknown mode '" + m + "' (expected thesis or local)");
      }
    } else if (arg.size() > 1 && arg[0] == '-') {
      throw RequestError("option", "unknown option '" + args[i] + "' (see --help)");
    } else {
      positional.push_back(arg);
    }
  }
  if (r.help) return r;
  if (positional.empty()) throw RequestError("SCENARIO", "missing scenario file (fdir_design SCENARIO.yaml ...)");
  if (positional.size() > 1)
    throw RequestError("SCENARIO", "one scenario file expected, got '" + positional[0] + "' and '" + positional[1] + "'");
  r.scenario_path = positional[0];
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
