#include "fault_request.h"

#include "fdir/runtime/cli.h"
#include "fdir/runtime/process_options.h"
#include "fdir/runtime/wire_codec.h"

namespace fdir::tools {

void AddFaultRequestFlags(CLI::App& app, FaultRequestFlags* f) {
  using runtime::NumberRule;
  runtime::AddIntFlag(app, "--vehicle", &f->vehicle, 0, runtime::kMaxVehicleId, "the faulty vehicle's id")->required();
  // The plant checks the actuator against the vehicle's model; here only that it is a channel number.
  runtime::AddIntFlag(app, "--actuator", &f->actuator, 1, transport::kMaxInputs, "actuator channel, 1-based (thesis numbering)")->required();
  runtime::AddChoiceFlag(app, "--type", &f->type, {"loe", "outage", "stuck", "clear"}, "fault type")->required();
  runtime::AddNumberFlag(app, "--effectiveness", &f->effectiveness, NumberRule::kUnchecked,
                         "loe: remaining effectiveness in (0, 1]");
  runtime::AddNumberFlag(app, "--value", &f->value, NumberRule::kUnchecked, "stuck: the stuck command (rad); default: held");
  runtime::AddNumberFlag(app, "--at", &f->at, NumberRule::kUnchecked, "mission time the fault acts from (s); default now");
}

transport::FaultCommand MakeFaultCommand(const FaultRequestFlags& f) {
  transport::FaultCommand c;
  c.vehicle = f.vehicle;
  c.actuator = f.actuator;
  const auto parsed = supervisor_free::FaultTypeFromString(f.type);
  if (!parsed) throw runtime::UsageError("--type: '" + f.type + "' is not a fault type (expected loe, outage, stuck or clear)");
  c.type = runtime::FaultCommandCode(*parsed);
  if (f.effectiveness) {
    if (c.type != transport::kFaultLoe) throw runtime::UsageError("--effectiveness: only a loe fault takes an effectiveness");
    c.effectiveness = *f.effectiveness;
  } else if (c.type == transport::kFaultLoe) {
    throw runtime::UsageError("--effectiveness: a loe fault needs an effectiveness in (0, 1]");
  }
  if (f.value) {
    if (c.type != transport::kFaultStuck) throw runtime::UsageError("--value: only a stuck fault takes a value");
    c.has_value = 1;
    c.value = *f.value;
  }
  if (f.at) {
    c.apply_now = 0;
    c.t_apply = *f.at;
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
