#include "fault_request.h"

#include <cmath>

#include "fdir/runtime/process_options.h"
#include "fdir/runtime/wire_codec.h"

namespace fdir::tools {
namespace {

// Non-finite numbers are passed on: the plant rejects them with its reason.
double Number(const std::map<std::string, std::string>& flags, const std::string& flag) {
  return runtime::ParseFlagNumber(flag, flags.at(flag));
}

int Integer(const std::map<std::string, std::string>& flags, const std::string& flag) {
  return runtime::ParseFlagInt(flag, flags.at(flag));
}

}  // namespace

transport::FaultCommand ParseFaultRequest(const std::map<std::string, std::string>& flags) {
  for (const char* required : {"vehicle", "actuator", "type"})
    if (!flags.count(required)) throw runtime::UsageError(std::string("missing required flag --") + required);
  transport::FaultCommand c;
  c.vehicle = Integer(flags, "vehicle");
  c.actuator = Integer(flags, "actuator");
  const std::string& type = flags.at("type");
  const auto parsed = supervisor_free::FaultTypeFromString(type);
  if (!parsed) throw runtime::UsageError("--type: '" + type + "' is not a fault type (expected loe, outage, stuck or clear)");
  c.type = runtime::FaultCommandCode(*parsed);
  if (flags.count("effectiveness")) {
    if (c.type != transport::kFaultLoe) throw runtime::UsageError("--effectiveness: only a loe fault takes an effectiveness");
    c.effectiveness = Number(flags, "effectiveness");
  } else if (c.type == transport::kFaultLoe) {
    throw runtime::UsageError("--effectiveness: a loe fault needs an effectiveness in (0, 1]");
  }
  if (flags.count("value")) {
    if (c.type != transport::kFaultStuck) throw runtime::UsageError("--value: only a stuck fault takes a value");
    c.has_value = 1;
    c.value = Number(flags, "value");
  }
  if (flags.count("at")) {
    c.apply_now = 0;
    c.t_apply = Number(flags, "at");
  }
  return c;
}

std::string DescribeFault(const transport::FaultCommand& c) {
  std::string text = "vehicle " + std::to_string(c.vehicle) + " actuator " + std::to_string(c.actuator) + " " +
                     supervisor_free::ToString(runtime::FaultTypeOfCommandCode(c.type));
  if (c.type == transport::kFaultLoe) text += " effectiveness " + std::to_string(c.effectiveness);
  if (c.has_value) text += " value " + std::to_string(c.value);
  return text;
}

}  // namespace fdir::tools
