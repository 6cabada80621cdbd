// The physics of the whole team: every vehicle's linear model integrated
// exactly over each control period, with actuator faults applied on schedule.
// No DDS, no clock: the plant process drives it step by step.
#pragma once

#include <random>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "fdir/scenario/scenario.h"
#include "fdir/sim_plant/actuators.h"
#include "fdir/sim_plant/discretization.h"

namespace fdir::sim_plant {

/// Ground truth of one vehicle over step k: state x(t_k), the command held
/// over [t_k, t_k+1) and what its actuators made of it.
struct VehicleTruth {
  int id = 0;
  Eigen::VectorXd x;            // n
  Eigen::VectorXd u_commanded;  // m
  Eigen::VectorXd u_applied;    // m
  Actuators actuators{0};
  bool lost = false;            // no controller: the plant holds zero command
  Eigen::VectorXd current;      // q, ocean-current disturbance w held over the step
};

/// Where a fault came from: the scenario's list or an operator's FaultCommand.
struct FaultOrigin {
  long request_id = -1;    // FaultCommand.request_id; -1 for a scenario fault
  int scenario_index = -1; // index in scenario.faults; -1 for a commanded fault
};

/// One fault as the plant applied it (the ground-truth fault log).
struct AppliedFault {
  scenario::Fault fault;
  FaultOrigin origin;
  long step = 0;             // first step it acted on
  double t = 0.0;            // t_step
  double stuck_value = 0.0;  // stuck: the value the channel froze at (given, or held)
};

class TeamPlant {
 public:
  explicit TeamPlant(const scenario::Scenario& scenario);

  long step() const { return step_; }
  double time() const { return static_cast<double>(step_) * dt_; }
  double control_period() const { return dt_; }
  const std::vector<VehicleTruth>& vehicles() const { return vehicles_; }
  const VehicleTruth& vehicle(int id) const;
  bool HasVehicle(int id) const { return index_of(id) >= 0; }
  /// Position of vehicle `id` in vehicles() (-1 when there is none).
  int index_of(int id) const;

  /// Schedules a fault to act from the first step with t_k >= fault.t.
  void ScheduleFault(const scenario::Fault& fault, FaultOrigin origin = {});
  /// Applies the faults due at the current step and returns them (in schedule order).
  std::vector<AppliedFault> ApplyDueFaults();

  /// Sets the command vehicle `id` holds over the current step. @param u m.
  void SetCommand(int id, const Eigen::VectorXd& u);
  /// The vehicle's controller is gone: from now on it holds a zero command.
  void MarkLost(int id);

  /// The measurement vehicle `id` gets at the current step: x plus the
  /// scenario's measurement noise (one reproducible stream per vehicle).
  Eigen::VectorXd Measure(int id);

  /// Resolves u_applied from the held commands, x <- Ad x + Bd u_applied for
  /// every vehicle, step <- step + 1. Returns the truth of the step just taken
  /// (x(t_k), commands and applied inputs over [t_k, t_k+1)).
  std::vector<VehicleTruth> Advance();

 private:
  VehicleTruth& mutable_vehicle(int id);

  double dt_;
  long step_ = 0;
  std::vector<VehicleTruth> vehicles_;
  std::vector<DiscreteModel> discrete_;  // per vehicle, same order
  std::vector<Eigen::MatrixXd> disturbance_input_;  // per vehicle, Bd of the current input Bw (n x q)
  scenario::Disturbance disturbance_;
  std::vector<std::mt19937_64> noise_rng_, current_rng_;  // per vehicle
  struct PendingFault {
    scenario::Fault fault;
    FaultOrigin origin;
  };
  std::vector<PendingFault> pending_faults_;  // sorted by t, stable
};

}  // namespace fdir::sim_plant
