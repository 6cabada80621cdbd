#include "fdir/agent/fault_monitor.h"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "fdi/oracle_fdi.h"
#include "fdi/set_estimator_fdi.h"
#include "supervisor_free/actuator_sets.h"
#include "fdir/runtime/conversions.h"
#include "fdir/runtime/wire_codec.h"

namespace fdir::agent {
namespace {

// The sensor noise the FDI sets its thresholds from: the plant's where it has
// some, never below the default Sentry sensor suite (for a 4-state model) or a
// small floor, so that a noiseless simulation does not make it hair-triggered.
Eigen::VectorXd SensorNoiseStd(const scenario::Scenario& scenario, int n) {
  Eigen::VectorXd floor = n == static_cast<int>(fdi::DefaultNoiseStd().size()) ? fdi::DefaultNoiseStd()
                                                                                : Eigen::VectorXd::Constant(n, 1e-3);
  const Eigen::VectorXd& plant = scenario.disturbance.measurement_noise_std;
  if (plant.size() == n) floor = floor.cwiseMax(plant);
  return floor;
}

// One step of an estimator FDI (plain or set) on what the plant applied, not on what this agent
// sent: in realtime a late command is not applied (the plant holds the previous one), and taking
// the sent one for it looks like a fault. Lockstep: the plant holds exactly the command sent, bit
// for bit. Before the first command arrives the plant holds zero and says so (held_step -1,
// u_held 0): in realtime with slow links that is several measurements, not only the first (which
// the FDI ignores anyway).
template <class Fdi>
FaultMonitorOutput ObserveApplied(Fdi& fdi, const transport::Measurement& m, const Eigen::VectorXd& x) {
  if (m.m < 0 || m.m > transport::kMaxInputs)
    throw std::invalid_argument("Measurement.m: " + std::to_string(m.m) + " inputs held (0 to " +
                                std::to_string(transport::kMaxInputs) + ")");
  FaultMonitorOutput out;
  fdi.Observe(m.t, x, runtime::ToVector(m.u_held, m.m));
  for (const fdi::FdiEvent& event : fdi.TakeEvents())
    if (event.kind != fdi::FdiEvent::Kind::kClassified) out.news.push_back(event);
  if (!out.news.empty()) out.channels = fdi.status();
  out.report = fdi.Update();
  out.gaps = fdi.TakeDataGaps();
  return out;
}

class EstimatorMonitor final : public FaultMonitor {
 public:
  EstimatorMonitor(const scenario::Scenario& scenario, int vehicle_id)
      : fdi_(scenario.ModelOf(vehicle_id).A, scenario.ModelOf(vehicle_id).B, scenario.ModelOf(vehicle_id).Bw,
             scenario.timing.control_period, SensorNoiseStd(scenario, scenario.ModelOf(vehicle_id).n()),
             scenario.fdi.excitation ? fdi::WithExcitationOnSuspicion(fdi::EstimatorFdiConfig{}) : fdi::EstimatorFdiConfig{}) {}

  const char* mode() const override { return "estimator"; }
  bool NeedsFaultLog() const override { return false; }

  FaultMonitorOutput Observe(const transport::Measurement& m, const Eigen::VectorXd& x,
                             const std::vector<transport::FaultApplied>&) override {
    return ObserveApplied(fdi_, m, x);
  }

  // A small bounded dither on suspected channels tells LOE from stuck sooner (fdi/estimator_fdi.h).
  Eigen::VectorXd Probe(double t, int) const override { return fdi_.ProbingSignal(t); }

 private:
  fdi::EstimatorFdi fdi_;
};

// The same on a model with identical columns of B (the chapter-4 Sentry): faults on such a set
// are reported as the set with its combined effect (fdi/set_estimator_fdi.h).
class SetEstimatorMonitor final : public FaultMonitor {
 public:
  SetEstimatorMonitor(const scenario::Scenario& scenario, int vehicle_id)
      : fdi_(scenario.ModelOf(vehicle_id).A, scenario.ModelOf(vehicle_id).B, scenario.ModelOf(vehicle_id).Bw,
             scenario.timing.control_period, SpeedHeadingNoiseStd(scenario, scenario.ModelOf(vehicle_id).n()), Config(), kThrustUnit) {}

  const char* mode() const override { return "estimator"; }
  bool NeedsFaultLog() const override { return false; }

  FaultMonitorOutput Observe(const transport::Measurement& m, const Eigen::VectorXd& x,
                             const std::vector<transport::FaultApplied>&) override {
    return ObserveApplied(fdi_, m, x);
  }

  // The chapter-4 thrust commands are O(10-50) (cruise 22.8 per thruster at 1 m/s): the FDI's
  // defaults in rad (stuck_min 0.05, dither at most 0.15) are read in units of 10, i.e. a frozen
  // value below 0.5 counts as an outage and the dither is at most 1.5 per set (0.75 per thruster).
  static constexpr double kThrustUnit = 10.0;
  // A constant command cannot tell "one thruster out" (a = 1/2, c = 0) from "one stuck near its
  // command" (a = 1/2, c != 0): the dither must move the set's command by a few per cent of the
  // cruise thrust, 5 per set (2.5 per thruster) at most, and only while a set is undecided.
  static fdi::EstimatorFdiConfig Config() {
    fdi::EstimatorFdiConfig c;
    c.probe_amplitude_max = 0.5;
    c.probe_max_time = 30.0;
    return c;
  }
  // The chapter-4 state is [surge, sway, yaw rate, heading], not the depth model's [w, q, z, theta]:
  // its sensor floor is DVL surge and sway 0.005 m/s, gyro yaw rate 0.0005 rad/s, heading 0.001 rad
  // (the depth model's floor would read the yaw rate as a 0.01 m depth sensor and the sway as a gyro).
  static Eigen::VectorXd SpeedHeadingNoiseStd(const scenario::Scenario& scenario, int n) {
    if (n != 4) return SensorNoiseStd(scenario, n);
    Eigen::VectorXd floor = (Eigen::VectorXd(4) << 0.005, 0.005, 0.0005, 0.001).finished();
    const Eigen::VectorXd& plant = scenario.disturbance.measurement_noise_std;
    if (plant.size() == n) floor = floor.cwiseMax(plant);
    return floor;
  }

  Eigen::VectorXd Probe(double t, int) const override { return fdi_.ProbingSignal(t); }

 private:
  fdi::SetEstimatorFdi fdi_;
};

// True when the vehicle's B has identical columns (a set no measurement separates).
bool HasActuatorSets(const scenario::Scenario& scenario, int vehicle_id) {
  try {
    return supervisor_free::HasIndistinguishableActuators(supervisor_free::IndistinguishableSets(scenario.ModelOf(vehicle_id).B));
  } catch (const std::exception&) {
    return false;  // parallel, unequal columns: the plain estimator refuses the model with its reason
  }
}

class OracleMonitor final : public FaultMonitor {
 public:
  explicit OracleMonitor(const scenario::Scenario& scenario)
      : scenario_(scenario), oracle_(scenario.fdi.delay, scenario.fdi.severity_error) {}

  const char* mode() const override { return "oracle"; }
  bool NeedsFaultLog() const override { return true; }

  FaultMonitorOutput Observe(const transport::Measurement& m, const Eigen::VectorXd&,
                             const std::vector<transport::FaultApplied>& records) override {
    // The records arrive in the order the plant applied them.
    for (const transport::FaultApplied& record : records) oracle_.OnTrueFault(runtime::TrueFaultOf(record, scenario_));
    FaultMonitorOutput out;
    out.report = oracle_.Update(m.t);
    return out;
  }

 private:
  const scenario::Scenario& scenario_;
  fdi::OracleFdi oracle_;
};

}  // namespace

void Append(FaultMonitorOutput* into, FaultMonitorOutput&& later) {
  into->news.insert(into->news.end(), later.news.begin(), later.news.end());
  if (!later.channels.empty()) into->channels = std::move(later.channels);
  if (later.report) into->report = std::move(later.report);
  into->gaps.insert(into->gaps.end(), later.gaps.begin(), later.gaps.end());
}

FaultMonitorOutput SkippedMeasurements::ObserveThrough(FaultMonitor& monitor, const transport::Measurement& m,
                                                       const Eigen::VectorXd& x) {
  if (monitor.NeedsFaultLog())
    throw std::invalid_argument(std::string("SkippedMeasurements: the ") + monitor.mode() +
                                " monitor needs the plant's fault log with each step; only an estimator takes skipped steps");
  FaultMonitorOutput found;
  std::sort(skipped_.begin(), skipped_.end(), [](const auto& a, const auto& b) { return a.step < b.step; });
  long last = -1;
  for (const transport::Measurement& skipped : skipped_) {
    if (skipped.step >= m.step || skipped.step == last) continue;
    last = skipped.step;
    Append(&found, monitor.Observe(skipped, runtime::ToVector(skipped.x, static_cast<int>(x.size())), {}));
  }
  skipped_.clear();
  Append(&found, monitor.Observe(m, x, {}));
  return found;
}

std::unique_ptr<FaultMonitor> MakeFaultMonitor(const scenario::Scenario& scenario, int vehicle_id) {
  switch (scenario.fdi.mode) {
    case scenario::FdiMode::kEstimator:
      if (HasActuatorSets(scenario, vehicle_id)) return std::make_unique<SetEstimatorMonitor>(scenario, vehicle_id);
      return std::make_unique<EstimatorMonitor>(scenario, vehicle_id);
    case scenario::FdiMode::kOracle: return std::make_unique<OracleMonitor>(scenario);
  }
  throw std::invalid_argument("fdi.mode: unknown value " + std::to_string(static_cast<int>(scenario.fdi.mode)));
}

}  // namespace fdir::agent
