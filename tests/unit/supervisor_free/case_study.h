// Case-study data of docs/design/ch3.md §9 with the correction a(2,2) = -0.35 (docs/design/ch3.md §0).
#pragma once

#include <Eigen/Dense>

#include "supervisor_free/graph.h"

namespace fdir::supervisor_free::testing {

inline Eigen::MatrixXd CaseA() {
  Eigen::MatrixXd A(4, 4);
  A << -0.51, 0.56, 0, 0.001,
       0.22, -0.35, 0, -0.01,
       1, 0, 0, 1,
       0, 1, 0, 0;
  return A;
}

inline Eigen::MatrixXd CaseB() {
  Eigen::MatrixXd B(4, 2);
  B << 0.143, 0.118,
       -0.126, 0.156,
       0, 0,
       0, 0;
  return B;
}

/// Fig. 3.1 topology [CHOICE]: follower edges {1-3,1-4,1-6,2-3,2-6,3-4,3-5}, leader 0 pinned to {3,6}.
inline Graph CaseGraphLF() {
  Graph g;
  g.leader = 0;
  g.undirected = true;
  g.edges = {{1, 3}, {1, 4}, {1, 6}, {2, 3}, {2, 6}, {3, 4}, {3, 5}, {0, 3}, {0, 6}};
  return g;
}

inline Graph CaseGraphLL() { return WithoutLeader(CaseGraphLF()); }

}  // namespace fdir::supervisor_free::testing
