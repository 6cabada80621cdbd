// Output-error least squares of a known linear plant with a partly unknown applied input.
//
// Over a window of samples j = 0..N (measurement y_j = x_j + v_j, v_j ~ N(0, diag(noise_std^2))
// white, the command u_j held over [t_j, t_{j+1})):
//   x_{j+1} = Ad x_j + Bd u_applied_j,   u_applied_j = known_j + P_j theta_in,   x_0 = y_0 + dx0
// with known_j (m) and P_j (m x p) given per step. The unknowns theta = [dx0 (n); theta_in (p)]
// enter the predicted measurements linearly, y_j = xk_j + S_j theta + v_j, with
//   xk_0 = y_0,  xk_{j+1} = Ad xk_j + Bd known_j,  S_0 = [I 0],  S_{j+1} = Ad S_j + Bd [0 P_j],
// so the weighted least-squares estimate, its covariance N^-1 and the residual sum of squares
// are exact under the noise model: no errors-in-variables bias from the measurement noise (the
// measured state is never used as a regressor), and the residuals are white. Samples are added
// one by one (O(n p^2) each); a window with a fixed start never has to be recomputed.
#pragma once

#include <Eigen/Dense>

namespace fdi {

class OutputErrorRegression {
 public:
  struct Solution {
    Eigen::VectorXd theta;       // n + p: [dx0; theta_in]
    Eigen::MatrixXd covariance;  // (n + p) x (n + p), N^-1
    double rss = 0.0;            // weighted residual sum of squares (chi^2 with samples*n - n - p dof)
    bool ok = false;             // false when the normal matrix is singular (too few samples)
  };

  /// @param Ad n x n, @param Bd n x m, @param noise_std n, all > 0, @param p number of input parameters.
  OutputErrorRegression(const Eigen::MatrixXd& Ad, const Eigen::MatrixXd& Bd, const Eigen::VectorXd& noise_std, int p);

  /// Starts the window at measurement y0 (n).
  void Start(const Eigen::VectorXd& y0);  // (clears any prior: add priors after Start)
  /// The step [t_j, t_{j+1}): applied input known + P theta_in, then the measurement y (n) at t_{j+1}.
  void Add(const Eigen::VectorXd& known, const Eigen::MatrixXd& P, const Eigen::VectorXd& y);
  /// A Gaussian prior theta_i - theta_j ~ N(mean, variance) (j < 0: theta_i ~ N(mean, variance)),
  /// indices into theta = [dx0; theta_in]: a random-walk parameter sequence is a chain of these.
  void AddPrior(int i, int j, double variance, double mean = 0.0);
  int samples() const { return samples_; }
  Solution Solve() const;

 private:
  void Accumulate(const Eigen::VectorXd& y);
  Eigen::MatrixXd Ad_, Bd_;
  Eigen::VectorXd w_;         // n, 1 / noise_std^2
  int p_;
  Eigen::VectorXd xk_;        // n, known-part prediction
  Eigen::MatrixXd S_;         // n x (n + p), sensitivity
  Eigen::MatrixXd normal_;    // (n + p)^2
  Eigen::VectorXd rhs_;       // n + p
  double yy_ = 0.0;
  int samples_ = 0;
};

}  // namespace fdi
