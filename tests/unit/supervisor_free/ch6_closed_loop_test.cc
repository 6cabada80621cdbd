// A pure-C++ closed-loop simulation of the chapter-6 case-study team (no DDS): every vehicle runs
// its sampled controller (exact over the control period), exchanges y_i and yhat_i, and the faulty
// vehicles reconfigure on line from their fault report; the plants integrate exactly (ZOH).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include <unsupported/Eigen/MatrixFunctions>

#include "case_study_ch6.h"
#include "supervisor_free/output_regulation.h"
#include "supervisor_free/zero_order_hold.h"

namespace fdir::supervisor_free {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;
using Faults = std::vector<std::vector<ActuatorFault>>;

constexpr double kKappa = 0.1156;
constexpr double kPeriod = 0.02;  // s; scenario C's reconfigured loop diverges at 0.05 s

struct SimulationRun {
  double initial_error = 0.0;       ///< max_i |e_i| at t = 0
  double error_before_fault = 0.0;  ///< max_i |e_i| over [t_f - 5, t_f)
  double peak_after_fault = 0.0;    ///< max_i |e_i| over [t_f, T]
  double final_error = 0.0;         ///< max_i |e_i| over [T - 10, T]
  bool all_reconfigured = true;
};

// Faults hit the plants at t_f; when `reconfigure`, the faulty vehicles re-design at t_f + delta.
SimulationRun Simulate(const Faults& faults, double t_f, double delta, double T, bool reconfigure) {
  const RegulationTeam team = testing::Ch6Team();
  const int N = team.size();
  const std::vector<RegulationWeights> w(static_cast<size_t>(N), testing::Ch6Weights());
  TeamRegulationDesign design = DesignTeamRegulation(team, Faults(static_cast<size_t>(N)), w, testing::Ch6Options(kKappa));
  EXPECT_TRUE(design.ok()) << design.reason;
  auto sample = [&](const RegulationController& c) {
    auto s = DiscretizeRegulationController(c, kPeriod);
    EXPECT_EQ(s.status, RegulationStatus::kOk) << s.reason;
    return s;
  };
  auto plant = [&](int i, const std::vector<ActuatorFault>& f) {
    std::string why;
    const TruePlantInput in = MakeTruePlantInput(team.vehicles[static_cast<size_t>(i)], f, &why);
    EXPECT_TRUE(why.empty()) << why;
    MatrixXd Bin(in.B_eff.rows(), in.B_eff.cols() + 1);
    Bin << in.B_eff, in.stuck_input;
    return DiscretizeZeroOrderHold(team.vehicles[static_cast<size_t>(i)].A, Bin, kPeriod);
  };
  std::vector<SampledRegulationController> ctrl;
  std::vector<ZeroOrderHold> plants;
  std::vector<VectorXd> x, xc;
  const double depth0[6] = {2, -1, 3, -2, 1, -3};
  for (int i = 0; i < N; ++i) {
    ctrl.push_back(sample(design.controllers[static_cast<size_t>(i)]));
    plants.push_back(plant(i, {}));
    x.push_back(VectorXd::Zero(4));
    x.back()(2) = depth0[i];
    xc.push_back(VectorXd::Zero(6));
  }
  const MatrixXd Sd = (team.exo.S * kPeriod).exp();
  VectorXd omega(2);
  omega << 0.0, 0.1;
  SimulationRun run;
  const long steps = std::lround(T / kPeriod), k_f = std::lround(t_f / kPeriod), k_r = std::lround((t_f + delta) / kPeriod);
  for (long k = 0; k <= steps; ++k) {
    const double t = k * kPeriod;
    if (k == k_f)
      for (int i = 0; i < N; ++i)
        if (!faults[static_cast<size_t>(i)].empty()) plants[static_cast<size_t>(i)] = plant(i, faults[static_cast<size_t>(i)]);
    if (k == k_r && reconfigure)
      for (int i = 0; i < N; ++i) {
        if (faults[static_cast<size_t>(i)].empty()) continue;
        const auto r = ReconfigureRegulationVehicle(team, design, i, faults[static_cast<size_t>(i)], w[static_cast<size_t>(i)],
                                                    testing::Ch6Options(kKappa), kPeriod);
        run.all_reconfigured &= r.ok();
        EXPECT_TRUE(r.ok()) << r.reason;
        if (!r.ok()) continue;
        design.designs[static_cast<size_t>(i)] = r.design;  // neighbours keep theirs; x_c keeps its value
        design.controllers[static_cast<size_t>(i)] = r.controller;
        ctrl[static_cast<size_t>(i)] = sample(r.controller);
      }
    // Exchange: y_j and yhat_j = C_j x_cj^1 at the sample instant.
    std::vector<VectorXd> y, yhat;
    for (int i = 0; i < N; ++i) {
      y.push_back(team.vehicles[static_cast<size_t>(i)].C * x[static_cast<size_t>(i)]);
      yhat.push_back(ctrl[static_cast<size_t>(i)].Chat * xc[static_cast<size_t>(i)]);
    }
    double err = 0.0;
    std::vector<VectorXd> u;
    for (int i = 0; i < N; ++i) {
      VectorXd e = -team.pinning(i) * team.exo.R * omega, s = VectorXd::Zero(1);
      for (int j = 0; j < N; ++j) {
        e += team.LL(i, j) * y[static_cast<size_t>(j)];
        if (j != i) s -= team.LL(i, j) * yhat[static_cast<size_t>(j)];
      }
      err = std::max(err, e.cwiseAbs().maxCoeff());
      u.push_back(StepRegulationController(ctrl[static_cast<size_t>(i)], xc[static_cast<size_t>(i)], e, s));
    }
    for (int i = 0; i < N; ++i) {
      VectorXd in(u[static_cast<size_t>(i)].size() + 1);
      in << u[static_cast<size_t>(i)], 1.0;
      x[static_cast<size_t>(i)] = plants[static_cast<size_t>(i)].Ad * x[static_cast<size_t>(i)] + plants[static_cast<size_t>(i)].Bd * in;
    }
    omega = Sd * omega;
    if (k == 0) run.initial_error = err;
    if (t >= t_f - 5 && t < t_f) run.error_before_fault = std::max(run.error_before_fault, err);
    if (t >= t_f) run.peak_after_fault = std::max(run.peak_after_fault, err);
    if (t >= T - 10) run.final_error = std::max(run.final_error, err);
  }
  return run;
}

TEST(Ch6ClosedLoop, HealthyTeamRegulatesItsOutputsToTheRamp) {
  const SimulationRun r = Simulate(Faults(6), 1e9, 0.0, 500.0, false);
  EXPECT_GT(r.initial_error, 1.0);
  EXPECT_LT(r.final_error, 1e-4 * r.initial_error);  // measured 7.5e-7 of 15
}

TEST(Ch6ClosedLoop, StuckFaultsRecoverAfterTheOnLineReconfiguration) {
  Faults f(6);
  ActuatorFault stuck{2, FaultType::kStuck};
  stuck.stuck_value = 5.0;
  f[3] = {stuck};
  f[4] = {stuck};
  const SimulationRun r = Simulate(f, 50.0, 6.0, 500.0, true);
  EXPECT_TRUE(r.all_reconfigured);
  EXPECT_GT(r.peak_after_fault, r.error_before_fault);  // the fault shows in the error
  EXPECT_LT(r.final_error, 1e-3 * r.peak_after_fault);  // the internal model removes it (2.2e-4)
  EXPECT_LT(r.final_error, 0.2);
}

TEST(Ch6ClosedLoop, WithoutReconfigurationTheFaultyTeamDiverges) {
  Faults f(6);
  f[1] = {{2, FaultType::kOutage}};
  f[4] = {{1, FaultType::kLoe, 0.6}, {2, FaultType::kLoe, 0.7}};
  const SimulationRun healed = Simulate(f, 50.0, 3.0, 300.0, true);
  const SimulationRun broken = Simulate(f, 50.0, 3.0, 100.0, false);
  EXPECT_TRUE(healed.all_reconfigured);
  EXPECT_LT(healed.final_error, 1e-3 * healed.peak_after_fault);  // measured 2.6e-4
  EXPECT_GT(broken.final_error, 1e3 * broken.error_before_fault);
}

}  // namespace
}  // namespace fdir::supervisor_free
