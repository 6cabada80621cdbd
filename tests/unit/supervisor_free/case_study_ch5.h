// Case-study data of docs/design/ch5.md §5 (Sentry diving subsystem, Figure 5.1 graphs as chosen in §5.3).
#pragma once

#include <vector>

#include <Eigen/Dense>

#include "supervisor_free/graph.h"

namespace fdir::supervisor_free::testing {

inline Eigen::MatrixXd Ch5A() {
  Eigen::MatrixXd A(4, 4);
  A << -0.61, 0.68, 0, 0.001,
       0.27, -0.43, 0, -0.01,
       1.00, 0, 0, 1.00,
       0, 1.00, 0, 0;
  return A;
}

inline Eigen::MatrixXd Ch5B() {
  Eigen::MatrixXd B(4, 2);
  B << 0.205, 0.17,
       -0.18, 0.22,
       0, 0,
       0, 0;
  return B;
}

inline Eigen::MatrixXd Ch5F() {
  Eigen::MatrixXd F(1, 4);
  F << 0, 0, 1, 0;
  return F;
}

inline Graph DirectedGraph(std::vector<Edge> edges) {
  Graph g;
  g.leader = 0;
  g.undirected = false;
  g.edges = std::move(edges);
  return g;
}

/// G1, G2, G3 of docs/design/ch5.md §5.3 (edge j->i: i receives from j).
inline std::vector<Graph> Ch5Graphs() {
  return {DirectedGraph({{0, 1}, {1, 2}, {2, 3}, {3, 4}, {4, 5}, {5, 6}, {6, 1}, {0, 4}}),
          DirectedGraph({{0, 2}, {2, 1}, {1, 3}, {2, 3}, {3, 5}, {5, 4}, {4, 6}, {6, 5}}),
          DirectedGraph({{0, 1}, {0, 6}, {1, 2}, {2, 1}, {6, 5}, {5, 4}, {4, 3}, {3, 2}})};
}

/// Follower states x_i(0) = [0, 0, z_i, theta_i] stacked (N n = 24); leader x_0(0) = 0.
inline Eigen::VectorXd Ch5InitialStates() {
  const double z[6] = {8, -6, 12, -10, 4, -3}, th[6] = {0.05, -0.05, 0, 0.02, -0.02, 0};
  Eigen::VectorXd x = Eigen::VectorXd::Zero(24);
  for (int i = 0; i < 6; ++i) {
    x(4 * i + 2) = z[i];
    x(4 * i + 3) = th[i];
  }
  return x;
}

}  // namespace fdir::supervisor_free::testing
