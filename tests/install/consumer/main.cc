// The healthy consensus design of Theorem 3.1 for the chapter-3 team (Sentry diving model, the
// graph of scenarios/ch3_leader_follower.yaml), called through the installed fdir_team package.
// Prints the method, the certificate and K; exit 0 when the design is certified.
#include <cstdio>

#include <Eigen/Dense>

#include "supervisor_free/healthy_design.h"

int main() {
  namespace sf = fdir::supervisor_free;
  Eigen::MatrixXd A(4, 4), B(4, 2);
  A << -0.51, 0.56, 0, 0.001, 0.22, -0.35, 0, -0.01, 1, 0, 0, 1, 0, 1, 0, 0;
  B << 0.143, 0.118, -0.126, 0.156, 0, 0, 0, 0;
  const Eigen::MatrixXd Q = 100 * Eigen::MatrixXd::Identity(4, 4), R = Eigen::MatrixXd::Identity(2, 2);
  sf::Graph graph;
  graph.leader = 0;
  graph.edges = {{1, 3}, {1, 4}, {1, 6}, {2, 3}, {2, 6}, {3, 4}, {3, 5}, {0, 3}, {0, 6}};
  const sf::HealthyDesign design = sf::DesignHealthy(A, B, Q, R, graph);
  std::printf("method %s certified %d margin %.6g K(0,0) %.6g\n",
              design.method == sf::HealthyMethod::kTheorem31 ? "theorem_3_1" : "are_fallback",
              design.certificate.certified ? 1 : 0, design.certificate.margin, design.K(0, 0));
  return design.certificate.certified ? 0 : 1;
}
