// Case-study data of thesis section 4.3 (docs/design/ch4.md §7): the speed-heading subsystem of the
// Sentry AUV with four thrusters, the five-follower topology chosen for Fig. 4.3, and the faults of
// scenarios 1-3.
#pragma once

#include <vector>

#include <Eigen/Dense>

#include "supervisor_free/faults.h"
#include "supervisor_free/graph.h"
#include "supervisor_free/hinf_consensus.h"

namespace fdir::supervisor_free::testing {

/// x = [surge u, sway v, yaw rate r, yaw psi], h = [fore port, fore stbd, aft port, aft stbd].
inline HinfModel SentrySpeedHeading() {
  HinfModel m;
  m.A.resize(4, 4);
  m.A << -0.0401, 0, 0, 0,
         0, -0.709, -0.648, 0,
         0, -1.770, 1.414, 0,
         0, 0, 1.00, 0;
  m.B.resize(4, 4);
  m.B << 0.44, 0.44, 0.44, 0.44,
         0.06, -0.06, 0.06, -0.06,
         0.49, -0.49, 0.49, -0.49,
         0, 0, 0, 0;
  m.B *= 1e-3;
  m.C = Eigen::RowVector4d(1, 0, 0, 0);
  m.Bw = Eigen::Vector4d(0.023, 0.017, 0.03, 0);
  return m;
}

/// Leader 0; N_1 = {0}, N_2 = {0, 1}, N_3 = {1, 4}, N_4 = {2, 3}, N_5 = {4} (directed).
inline Graph Ch4Graph() {
  Graph g;
  g.leader = 0;
  g.undirected = false;
  g.edges = {{0, 1}, {0, 2}, {1, 2}, {1, 3}, {4, 3}, {2, 4}, {3, 4}, {4, 5}};
  return g;
}

/// Scenario 1/2 faults: agent 1 outage of h_fs (2); agent 2 h_fp (1) LOE 0.7 and h_fs (2) stuck at 1.
inline std::vector<ActuatorFault> Agent1Faults() { return {{2, FaultType::kOutage, 1.0, 0.0, 0.0}}; }
inline std::vector<ActuatorFault> Agent2Faults(double gamma = 0.7, double stuck = 1.0) {
  return {{1, FaultType::kLoe, gamma, 0.0, 0.0}, {2, FaultType::kStuck, 1.0, 0.0, stuck}};
}

}  // namespace fdir::supervisor_free::testing
