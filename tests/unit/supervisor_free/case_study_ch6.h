// Case-study data of thesis section 6.3 (docs/design/ch6.md): two Sentry diving models, the ramp
// exo-system, the directed graph of the printed Laplacian with the exo node pinned to vehicle 1,
// and the weights / P2 parameters chosen in docs/design/ch6.md (the thesis gives none).
#pragma once

#include <vector>

#include <Eigen/Dense>

#include "supervisor_free/graph.h"
#include "supervisor_free/output_regulation.h"

namespace fdir::supervisor_free::testing {

inline RegulatedVehicle Ch6OddVehicle() {
  RegulatedVehicle v;
  v.A.resize(4, 4);
  v.A << -0.509, 0.566, 0, 0.001,
         0.225, -0.355, 0, -0.0105,
         1.00, 0, 0, 1.00,
         0, 1.00, 0, 0;
  v.B.resize(4, 2);
  v.B << 0.146, 0.120,
         -0.128, 0.160,
         0, 0,
         0, 0;
  v.C = Eigen::RowVector4d(0, 0, 1, 0);
  return v;
}

inline RegulatedVehicle Ch6EvenVehicle() {
  RegulatedVehicle v;
  v.A.resize(4, 4);
  v.A << -0.464, 0.442, 0, 0.0012,
         0.213, -0.337, 0, -0.0134,
         1.00, 0, 0, 1.00,
         0, 1.00, 0, 0;
  v.B.resize(4, 2);
  v.B << 0.134, 0.110,
         -0.117, 0.1460,
         0, 0,
         0, 0;
  v.C = Eigen::RowVector4d(0, 0, 1, 0);
  return v;
}

inline ExoSystem Ch6Ramp() {
  ExoSystem exo;
  exo.S.resize(2, 2);
  exo.S << 0, 1, 0, 0;
  exo.R.resize(1, 2);
  exo.R << 1, 0;
  return exo;
}

/// Rows of the printed L: vehicle i receives from j where L(i, j) = -1; exo node 0 -> vehicle 1.
inline Graph Ch6Graph() {
  Graph g;
  g.undirected = false;
  g.leader = 0;
  g.edges = {{5, 1}, {1, 2}, {4, 2}, {2, 3}, {4, 3}, {2, 4}, {5, 4}, {4, 5}, {6, 5},
             {1, 6}, {3, 6}, {5, 6}, {0, 1}};
  return g;
}

inline std::vector<RegulatedVehicle> Ch6Vehicles() {
  std::vector<RegulatedVehicle> v;
  for (int i = 1; i <= 6; ++i) v.push_back(i % 2 ? Ch6OddVehicle() : Ch6EvenVehicle());
  return v;
}

inline RegulationWeights Ch6Weights() {
  RegulationWeights w;
  w.Q = Eigen::MatrixXd::Identity(1, 1);
  w.R = 0.01 * Eigen::MatrixXd::Identity(2, 2);
  w.q = 0.01;
  return w;
}

inline RegulationOptions Ch6Options(double kappa) {
  RegulationOptions o;
  o.eta1 = 1.01;
  o.cost_scale = 1e-4;
  o.kappa = kappa;
  return o;
}

inline RegulationTeam Ch6Team() { return MakeRegulationTeam(Ch6Graph(), Ch6Vehicles(), Ch6Ramp()).team; }

}  // namespace fdir::supervisor_free::testing
