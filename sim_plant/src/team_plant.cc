#include "fdir/sim_plant/team_plant.h"

#include "fdir/sim_plant/fault_validation.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace fdir::sim_plant {

TeamPlant::TeamPlant(const scenario::Scenario& scenario)
    : dt_(scenario.timing.control_period), disturbance_(scenario.disturbance) {
  for (const auto& v : scenario.vehicles) {
    const scenario::Model& model = scenario.models.at(v.model);
    // Separate seeded streams per vehicle and purpose: the numbers do not depend
    // on how many vehicles there are or which ones are lost.
    noise_rng_.emplace_back(disturbance_.seed * 1000003u + static_cast<uint64_t>(v.id) * 2u);
    current_rng_.emplace_back(disturbance_.seed * 1000003u + static_cast<uint64_t>(v.id) * 2u + 1u);
    VehicleTruth truth;
    truth.id = v.id;
    truth.x = v.x0;
    truth.u_commanded = Eigen::VectorXd::Zero(model.m());
    truth.u_applied = Eigen::VectorXd::Zero(model.m());
    truth.actuators = Actuators(model.m());
    truth.actuators.SetLimits(model.u_max);
    truth.current = Eigen::VectorXd::Zero(model.Bw.cols());
    vehicles_.push_back(truth);
    // One exact discretisation of [B Bw]: the current is held over a step like the input.
    Eigen::MatrixXd inputs(model.n(), model.m() + model.Bw.cols());
    inputs << model.B, model.Bw;
    const DiscreteModel d = DiscretizeZeroOrderHold(model.A, inputs, dt_);
    discrete_.push_back({d.Ad, d.Bd.leftCols(model.m())});
    disturbance_input_.push_back(d.Bd.rightCols(model.Bw.cols()));
  }
  for (size_t i = 0; i < scenario.faults.size(); ++i) {
    const scenario::Fault& f = scenario.faults[i];
    const std::string problem = FaultProblem(f, *this);
    if (!problem.empty()) throw std::invalid_argument("scenario fault rejected: " + problem);
    ScheduleFault(f, FaultOrigin{-1, static_cast<int>(i)});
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

void TeamPlant::ScheduleFault(const scenario::Fault& fault, FaultOrigin origin) {
  const auto at = std::upper_bound(pending_faults_.begin(), pending_faults_.end(), fault.t,
                                   [](double t, const PendingFault& p) { return t < p.fault.t; });
  pending_faults_.insert(at, PendingFault{fault, origin});
}

std::vector<AppliedFault> TeamPlant::ApplyDueFaults() {
  std::vector<AppliedFault> applied;
  // A fault at t acts from the first step t_k >= t; the tolerance absorbs t = k*dt round-off.
  const double now = time() + 1e-9 * dt_;
  while (!pending_faults_.empty() && pending_faults_.front().fault.t <= now) {
    const PendingFault due = pending_faults_.front();
    const scenario::Fault& f = due.fault;
    pending_faults_.erase(pending_faults_.begin());
    VehicleTruth& v = mutable_vehicle(f.vehicle);
    const int k = f.actuator - 1;
    switch (f.type) {
      case scenario::FaultType::kLoe: v.actuators.SetLossOfEffectiveness(k, f.effectiveness); break;
      case scenario::FaultType::kOutage: v.actuators.SetOutage(k); break;
      case scenario::FaultType::kStuck: v.actuators.SetStuck(k, f.value, v.u_applied(k)); break;
      case scenario::FaultType::kNone: v.actuators.Clear(k); break;
    }
    applied.push_back({f, due.origin, step_, time(), v.actuators.channel(k).stuck_value});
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

Eigen::VectorXd TeamPlant::Measure(int id) {
  const int i = index_of(id);
  const VehicleTruth& v = vehicle(id);
  if (disturbance_.measurement_noise_std.size() == 0 || disturbance_.measurement_noise_std.maxCoeff() == 0) return v.x;
  std::normal_distribution<double> normal(0.0, 1.0);
  Eigen::VectorXd y = v.x;
  for (Eigen::Index k = 0; k < y.size(); ++k)
    y(k) += disturbance_.measurement_noise_std(k) * normal(noise_rng_[static_cast<size_t>(i)]);
  return y;
}

std::vector<VehicleTruth> TeamPlant::Advance() {
  for (auto& v : vehicles_) v.u_applied = v.actuators.Apply(v.u_commanded);
  std::vector<VehicleTruth> taken = vehicles_;
  std::normal_distribution<double> normal(0.0, 1.0);
  const double step_std = std::sqrt(disturbance_.current_intensity * dt_);
  for (size_t i = 0; i < vehicles_.size(); ++i) {
    VehicleTruth& v = vehicles_[i];
    v.x = discrete_[i].Ad * v.x + discrete_[i].Bd * v.u_applied + disturbance_input_[i] * v.current;
    // Random walk: w(k+1) = w(k) + sqrt(q dt) N(0, 1) per channel.
    if (step_std > 0)
      for (Eigen::Index k = 0; k < v.current.size(); ++k) v.current(k) += step_std * normal(current_rng_[i]);
  }
  ++step_;
  return taken;
}

}  // namespace fdir::sim_plant
