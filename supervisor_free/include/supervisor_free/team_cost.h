// The team cost of the thesis (eqs. 3.3, 3.6), integrated from sampled data:
//   J_i = 1/2 int_0^T (e_i' Q e_i + u_i' R u_i) dt,   J = sum_i J_i,
// with u_i the commanded feedback part (docs/design/ch3.md §4) and the trapezoid rule on
// the control grid.
#pragma once

#include <vector>

#include <Eigen/Dense>

namespace fdir::supervisor_free {

/// 1/2 (e'Qe + u'Ru). @param e n, @param u m, @param Q n x n, @param R m x m.
template <typename E, typename U>
double StageCost(const E& e, const U& u, const Eigen::MatrixXd& Q, const Eigen::MatrixXd& R) {
  return 0.5 * (e.dot(Q * e) + u.dot(R * u));
}

/// Trapezoid rule over samples f(0), f(dt), ..., f((K-1) dt).
inline double TrapezoidIntegral(const std::vector<double>& samples, double dt) {
  if (samples.size() < 2) return 0.0;
  double sum = 0.5 * (samples.front() + samples.back());
  for (size_t k = 1; k + 1 < samples.size(); ++k) sum += samples[k];
  return sum * dt;
}

}  // namespace fdir::supervisor_free
