#include "fdir/runtime/wire_codec.h"

#include <cmath>

namespace fdir::runtime {

using supervisor_free::FaultType;

int32_t FaultCommandCode(FaultType type) {
  switch (type) {
    case FaultType::kLoe: return transport::kFaultLoe;
    case FaultType::kOutage: return transport::kFaultOutage;
    case FaultType::kStuck: return transport::kFaultStuck;
    case FaultType::kNone: return transport::kFaultClear;
  }
  throw WireError("fault type " + std::to_string(static_cast<int>(type)) + " has no wire code");
}

FaultType FaultTypeOfCommandCode(int32_t code) {
  switch (code) {
    case transport::kFaultLoe: return FaultType::kLoe;
    case transport::kFaultOutage: return FaultType::kOutage;
    case transport::kFaultStuck: return FaultType::kStuck;
    case transport::kFaultClear: return FaultType::kNone;
    default: throw WireError("unknown fault type " + std::to_string(code) + " (expected 1 loe, 2 outage, 3 stuck, 4 clear)");
  }
}

int32_t ChannelCode(FaultType type) {
  switch (type) {
    case FaultType::kNone: return transport::kChannelHealthy;
    case FaultType::kLoe: return transport::kChannelLoe;
    case FaultType::kOutage: return transport::kChannelOutage;
    case FaultType::kStuck: return transport::kChannelStuck;
  }
  throw WireError("fault type " + std::to_string(static_cast<int>(type)) + " has no channel code");
}

int32_t ChannelCode(fdi::ChannelState state) {
  switch (state) {
    case fdi::ChannelState::kHealthy: return transport::kChannelHealthy;
    case fdi::ChannelState::kLoe: return transport::kChannelLoe;
    case fdi::ChannelState::kOutage: return transport::kChannelOutage;
    case fdi::ChannelState::kStuck: return transport::kChannelStuck;
    case fdi::ChannelState::kSuspected:
    case fdi::ChannelState::kAmbiguous: return transport::kChannelAmbiguous;
  }
  throw WireError("FDI channel state " + std::to_string(static_cast<int>(state)) + " has no channel code");
}

const char* ChannelName(int32_t code) {
  switch (code) {
    case transport::kChannelHealthy: return "healthy";
    case transport::kChannelLoe: return "loe";
    case transport::kChannelOutage: return "outage";
    case transport::kChannelStuck: return "stuck";
    case transport::kChannelAmbiguous: return "ambiguous";
  }
  throw WireError("unknown FDI channel code " + std::to_string(code));
}

int32_t FdiModeCode(const std::string& name) {
  if (name == "estimator") return transport::kFdiEstimator;
  if (name == "oracle") return transport::kFdiOracle;
  throw WireError("unknown FDI mode '" + name + "' (expected estimator or oracle)");
}

const char* FdiModeName(int32_t code) {
  switch (code) {
    case transport::kFdiEstimator: return "estimator";
    case transport::kFdiOracle: return "oracle";
    default: throw WireError("unknown fdi_mode " + std::to_string(code) + " (expected 0 estimator, 1 oracle)");
  }
}

int32_t DesignModeCode(supervisor_free::ReconfigurationMode mode) {
  return mode == supervisor_free::ReconfigurationMode::kThesis ? transport::kDesignThesis : transport::kDesignLocal;
}

const char* DesignModeName(int32_t code) {
  switch (code) {
    case transport::kDesignHealthy: return "healthy";
    case transport::kDesignThesis: return "thesis";
    case transport::kDesignLocal: return "local";
    default: throw WireError("unknown design_mode " + std::to_string(code) + " (expected 0 healthy, 1 thesis, 2 local)");
  }
}

scenario::Fault FaultOf(const transport::FaultCommand& command, double now) {
  scenario::Fault fault;
  fault.type = FaultTypeOfCommandCode(command.type);
  fault.vehicle = command.vehicle;
  fault.actuator = command.actuator;
  fault.t = command.apply_now ? now : command.t_apply;
  fault.effectiveness = command.effectiveness;
  if (command.has_value) fault.value = command.value;
  return fault;
}

fdi::TrueFault TrueFaultOf(const transport::FaultApplied& record, const scenario::Scenario& scenario) {
  fdi::TrueFault truth;
  truth.t = record.t;
  truth.actuator = record.actuator;
  truth.type = FaultTypeOfCommandCode(record.type);
  truth.effectiveness = record.effectiveness;
  truth.stuck_value = record.stuck_value;
  // A scenario fault may carry its own oracle report delay (faults[].delay).
  if (record.scenario_index >= 0 && record.scenario_index < static_cast<int32_t>(scenario.faults.size()))
    truth.delay = scenario.faults[static_cast<size_t>(record.scenario_index)].delay;
  return truth;
}

transport::FdirStatus FdirHeader(int vehicle, const transport::Measurement& m, int32_t event, int32_t fdi_mode,
                                 int inputs, const LoopInForce& loop) {
  transport::FdirStatus s;
  s.vehicle = vehicle;
  s.step = m.step;
  s.t = m.t;
  s.event = event;
  s.fdi_mode = fdi_mode;
  s.m = inputs;
  for (int k = 0; k < inputs; ++k) {
    s.fault_type[static_cast<size_t>(k)] = transport::kChannelHealthy;
    s.effectiveness[static_cast<size_t>(k)] = 1.0;
    s.confidence[static_cast<size_t>(k)] = 1.0;
  }
  s.t_reconfigured = std::nan("");
  s.n = static_cast<int32_t>(loop.P.rows());
  for (Eigen::Index i = 0; i < loop.P.rows(); ++i)
    for (Eigen::Index j = 0; j < loop.P.cols(); ++j) s.P[static_cast<size_t>(i * loop.P.rows() + j)] = loop.P(i, j);
  for (Eigen::Index i = 0; i < loop.K.rows(); ++i)
    for (Eigen::Index j = 0; j < loop.K.cols(); ++j) s.K[static_cast<size_t>(i * loop.K.cols() + j)] = loop.K(i, j);
  s.certificate = loop.certificate;
  s.design_mode = transport::kDesignHealthy;
  return s;
}

void PackFaults(const fdi::FaultReport& report, transport::FdirStatus* s) {
  for (size_t i = 0; i < report.faults.size(); ++i) {
    const supervisor_free::ActuatorFault& f = report.faults[i];
    const auto k = static_cast<size_t>(f.actuator - 1);
    if (i < report.confidence.size()) s->confidence[k] = report.confidence[i];
    s->fault_type[k] = ChannelCode(f.type);
    s->effectiveness[k] = f.type == FaultType::kLoe ? f.effectiveness : f.type == FaultType::kNone ? 1.0 : 0.0;
    if (f.type == FaultType::kLoe) s->bound[k] = f.bound;
    if (f.type == FaultType::kStuck) s->stuck_value[k] = f.stuck_value;
  }
  // A set no measurement separates: every member is ambiguous, with the set's effectiveness.
  for (const supervisor_free::ActuatorSetFault& f : report.sets)
    for (int actuator : f.actuators) {
      const auto k = static_cast<size_t>(actuator - 1);
      s->fault_type[k] = transport::kChannelAmbiguous;
      s->confidence[k] = f.confidence;
      s->effectiveness[k] = f.effectiveness;
      s->bound[k] = f.bound;
      s->stuck_value[k] = f.stuck_value;
    }
  s->t_fault = report.t_fault;
  s->t_detected = report.t_reported;
}

void PackChannels(const std::vector<fdi::ChannelStatus>& channels, transport::FdirStatus* s) {
  for (int k = 0; k < s->m && k < static_cast<int>(channels.size()); ++k) {
    const fdi::ChannelStatus& c = channels[static_cast<size_t>(k)];
    const auto i = static_cast<size_t>(k);
    s->fault_type[i] = ChannelCode(c.state);
    s->confidence[i] = c.confidence;
    s->effectiveness[i] = c.state == fdi::ChannelState::kLoe ? c.effectiveness : c.state == fdi::ChannelState::kHealthy ? 1.0 : 0.0;
    s->bound[i] = c.bound;
    s->stuck_value[i] = c.stuck_value;
  }
}

NeighbourLoop NeighbourLoopOf(const transport::FdirStatus& s, const Eigen::MatrixXd& B) {
  const auto n = B.rows(), m = B.cols();
  NeighbourLoop loop;
  loop.B_eff = B;
  for (Eigen::Index k = 0; k < m; ++k) loop.B_eff.col(k) *= s.effectiveness[static_cast<size_t>(k)];
  loop.K.resize(m, n);
  for (Eigen::Index i = 0; i < m; ++i)
    for (Eigen::Index j = 0; j < n; ++j) loop.K(i, j) = s.K[static_cast<size_t>(i * n + j)];
  return loop;
}

}  // namespace fdir::runtime
