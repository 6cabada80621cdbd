#include "fdir/sim_plant/team_plant.h"

#include "fdir/sim_plant/fault_validation.h"

#include <algorithm>
#include <stdexcept>

namespace fdir::sim_plant {

TeamPlant::TeamPlant(const scenario::Scenario& scenario) : dt_(scenario.timing.control_period) {
  for (const auto& v : scenario.vehicles) {
    const scenario::Model& model = scenario.models.at(v.model);
    VehicleTruth truth;
    truth.id = v.id;
    truth.x = v.x0;
    truth.u_commanded = Eigen::VectorXd::Zero(model.m());
    truth.u_applied = Eigen::VectorXd::Zero(model.m());
    truth.actuators = Actuators(model.m());
    vehicles_.push_back(truth);
    discrete_.push_back(DiscretizeZeroOrderHold(model.A, model.B, dt_));
  }
  for (const auto& f : scenario.faults) {
    const std::string problem = FaultProblem(f, *this);
    if (!problem.empty()) throw std::invalid_argument("scenario fault rejected: " + problem);
    ScheduleFault(f);
  }
}

int TeamPlant::index_of(int id) const {
  for (size_t i = 0; i < vehicles_.size(); ++i)
    if (vehicles_[i].id == id) return static_cast<int>(i);
  return -1;
}

const VehicleTruth& TeamPlant::vehicle(int id) const {
  const int i = index_of(id);
  if (i < 0) throw std::out_of_range("plant has no vehicle " + std::to_string(id));
  return vehicles_[static_cast<size_t>(i)];
}

VehicleTruth& TeamPlant::mutable_vehicle(int id) { return const_cast<VehicleTruth&>(vehicle(id)); }

void TeamPlant::ScheduleFault(const scenario::Fault& fault) {
  const auto at = std::upper_bound(pending_faults_.begin(), pending_faults_.end(), fault.t,
                                   [](double t, const scenario::Fault& f) { return t < f.t; });
  pending_faults_.insert(at, fault);
}

std::vector<AppliedFault> TeamPlant::ApplyDueFaults() {
  std::vector<AppliedFault> applied;
  // A fault at t acts from the first step t_k >= t; the tolerance absorbs t = k*dt round-off.
  const double now = time() + 1e-9 * dt_;
  while (!pending_faults_.empty() && pending_faults_.front().t <= now) {
    const scenario::Fault f = pending_faults_.front();
    pending_faults_.erase(pending_faults_.begin());
    VehicleTruth& v = mutable_vehicle(f.vehicle);
    const int k = f.actuator - 1;
    switch (f.type) {
      case scenario::FaultType::kLoe: v.actuators.SetLossOfEffectiveness(k, f.effectiveness); break;
      case scenario::FaultType::kOutage: v.actuators.SetOutage(k); break;
      case scenario::FaultType::kStuck: v.actuators.SetStuck(k, f.value, v.u_applied(k)); break;
      case scenario::FaultType::kClear: v.actuators.Clear(k); break;
    }
    applied.push_back({f, step_, time()});
  }
  return applied;
}

void TeamPlant::SetCommand(int id, const Eigen::VectorXd& u) {
  VehicleTruth& v = mutable_vehicle(id);
  if (u.size() != v.u_commanded.size()) throw std::invalid_argument("command for vehicle " + std::to_string(id) + " has the wrong size");
  if (v.lost) return;
  v.u_commanded = u;
}

void TeamPlant::MarkLost(int id) {
  VehicleTruth& v = mutable_vehicle(id);
  v.lost = true;
  v.u_commanded.setZero();
}

std::vector<VehicleTruth> TeamPlant::Advance() {
  for (auto& v : vehicles_) v.u_applied = v.actuators.Apply(v.u_commanded);
  std::vector<VehicleTruth> taken = vehicles_;
  for (size_t i = 0; i < vehicles_.size(); ++i) {
    VehicleTruth& v = vehicles_[i];
    v.x = discrete_[i].Ad * v.x + discrete_[i].Bd * v.u_applied;
  }
  ++step_;
  return taken;
}

}  // namespace fdir::sim_plant
