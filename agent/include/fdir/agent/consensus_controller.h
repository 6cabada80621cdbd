// The control laws an agent runs each step (thesis eqs. 2.4, 3.8-3.9).
//
// Follower i:  e_i = g_i0 (x_i - x_0) + sum_{j in N_i} (x_i - x_j)       (consensus error, n)
//              u_i = K_i e_i + FF_i u_0 + ubar_i                          (m)
// healthy: K_i = K, FF_i = k_i0 I = I (L22 K0 + L21 = 0 gives k_i0 = 1), ubar_i = 0;
// a reconfigured agent swaps in (K_i^r, FF_i, ubar_i) from supervisor_free.
// Leaderless agents use the same law with g_i0 = 0 and no u_0.
//
// Leader:      u_0 = K_L (x_0 - x_ref(t)),  x_ref = C^+ r(t)
// tracks the scenario's piecewise-linear output reference r(t); exact for
// outputs that are integrators (the Sentry depth: A x_ref = 0).
#pragma once

#include <optional>
#include <vector>

#include <Eigen/Dense>

#include "fdir/scenario/scenario.h"

namespace fdir::agent {

struct ControlOutput {
  Eigen::VectorXd e;           // n, consensus error (leader: reference-tracking error)
  Eigen::VectorXd u;           // m, full command
  Eigen::VectorXd u_feedback;  // m, K e: the part the team cost J weighs
};

/// The gains a follower applies; swapped atomically on reconfiguration.
struct FollowerGains {
  Eigen::MatrixXd K;            // m x n
  Eigen::MatrixXd feedforward;  // m x m, multiplies u_0
  Eigen::VectorXd bias;         // m, stuck compensation ubar_i
};

class FollowerController {
 public:
  explicit FollowerController(FollowerGains gains) : gains_(std::move(gains)) {}

  const FollowerGains& gains() const { return gains_; }
  void SetGains(FollowerGains gains) { gains_ = std::move(gains); }

  /// @param x_self n, @param x_leader n when pinned (else nullopt),
  /// @param x_neighbours states of the in-neighbours used this step,
  /// @param u0 m, the leader input (nullopt for a leaderless team).
  ControlOutput Compute(const Eigen::VectorXd& x_self, const std::optional<Eigen::VectorXd>& x_leader,
                        const std::vector<Eigen::VectorXd>& x_neighbours,
                        const std::optional<Eigen::VectorXd>& u0) const;

 private:
  FollowerGains gains_;
};

class LeaderController {
 public:
  /// @param K_L m x n, @param C p x n (output map), @param reference r(t), p outputs.
  LeaderController(Eigen::MatrixXd K_L, const Eigen::MatrixXd& C, scenario::Reference reference);

  ControlOutput Compute(const Eigen::VectorXd& x0, double t) const;
  Eigen::VectorXd StateReference(double t) const;  // x_ref = C^+ r(t)

 private:
  Eigen::MatrixXd K_L_;
  Eigen::MatrixXd C_pinv_;  // n x p
  scenario::Reference reference_;
};

}  // namespace fdir::agent
