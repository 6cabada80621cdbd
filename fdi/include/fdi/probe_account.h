// What a dither (the FDI's excitation, ProbingSignal) cost: one account, kept by the FDI for the
// dither it asks for and by the agent for the dither it added to its commands (docs/design/fdi.md §5.2).
#pragma once

#include <algorithm>

#include <Eigen/Dense>

namespace fdi {

/// Running totals of a dither d (m entries, input units) held over steps of length dt, one Add per step:
///   energy  = sum |d|^2 dt  (input units^2 s; with R = I the dither's direct share of the LQR cost J),
///   seconds = sum of dt over the steps with d != 0,
///   peak    = max over steps and channels of |d_k|,
///   probes  = onsets: the (step, channel) pairs where d_k is non-zero and was zero (or absent) the
///             step before; a channel dithered without a break counts once.
struct ProbeAccount {
  double energy = 0.0;
  double seconds = 0.0;
  double peak = 0.0;
  int probes = 0;

  /// Adds the dither `d` held for `dt` seconds (dt >= 0; the caller's sampling interval).
  void Add(const Eigen::VectorXd& d, double dt) {
    energy += d.squaredNorm() * dt;
    if (d.squaredNorm() > 0) seconds += dt;
    if (d.size()) peak = std::max(peak, d.cwiseAbs().maxCoeff());
    for (Eigen::Index k = 0; k < d.size(); ++k)
      if (d(k) != 0.0 && (k >= last_.size() || last_(k) == 0.0)) ++probes;
    last_ = d;
  }

 private:
  Eigen::VectorXd last_;  // the previous step's dither (for the onsets)
};

}  // namespace fdi
