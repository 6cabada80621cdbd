#include "supervisor_free/switching_bounds.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "linalg.h"
#include "supervisor_free/design_error.h"

namespace fdir::supervisor_free {

using Eigen::MatrixXd;
using Eigen::VectorXd;

namespace {

std::pair<double, double> EigRange(const MatrixXd& P) {
  const Eigen::SelfAdjointEigenSolver<MatrixXd> es(internal::Symmetrize(P), Eigen::EigenvaluesOnly);
  return {es.eigenvalues().minCoeff(), es.eigenvalues().maxCoeff()};
}

void CheckBoundArgs(double u0M, double horizon, const char* where) {
  if (!(u0M >= 0.0) || !(horizon >= 0.0) || !std::isfinite(u0M) || !std::isfinite(horizon))
    throw DesignError(std::string(where) + ": u0M and the horizon must be finite and >= 0");
}

}  // namespace

double LeaderInputCouplingNorm(const AugmentedModel& model, const SwitchingTopology& topology) {
  const double nb = Eigen::JacobiSVD<MatrixXd>(model.Ba).singularValues()(0);
  double bm = 0.0;
  for (const VectorXd& l21 : topology.L21) bm = std::max(bm, l21.norm() * nb);
  return bm;
}

double QuadraticLyapunovValue(const Eigen::Ref<const MatrixXd>& Pa, const Eigen::Ref<const VectorXd>& x) {
  internal::RequireSquare(Pa, "QuadraticLyapunovValue", "P^a");
  const Eigen::Index na = Pa.rows();
  if (x.size() % na != 0) throw DesignError("QuadraticLyapunovValue: x is not a stack of n_a vectors");
  double v = 0.0;
  for (Eigen::Index i = 0; i < x.size() / na; ++i) v += x.segment(i * na, na).dot(Pa * x.segment(i * na, na));
  return v;
}

QuadraticCostBound QuadraticSwitchingCostBound(const AugmentedModel& model, const SwitchingTopology& topology,
                                               const QuadraticSwitchingDesign& design, const Eigen::Ref<const VectorXd>& x,
                                               double u0M, double horizon) {
  CheckBoundArgs(u0M, horizon, "QuadraticSwitchingCostBound");
  QuadraticCostBound b;
  b.V = QuadraticLyapunovValue(design.Pa, x);
  const auto [pmin, pmax] = EigRange(design.Pa);
  const double qmin = EigRange(design.Qa).first;
  b.G = 2.0 * pmax * LeaderInputCouplingNorm(model, topology) * u0M / qmin;
  b.e_max = std::max(b.G, std::sqrt(pmax / pmin) * x.norm());
  b.delta_bound = horizon * qmin * b.G * b.e_max;
  b.J1 = b.V + b.delta_bound;
  return b;
}

HullCostBound ConvexHullCostBound(const AugmentedModel& model, const SwitchingTopology& topology,
                                  const ConvexHullDesign& design, const Eigen::Ref<const VectorXd>& x, double u0M,
                                  double horizon) {
  CheckBoundArgs(u0M, horizon, "ConvexHullCostBound");
  HullCostBound b;
  const HullValue hv = ConvexHullValue(design.P, x);
  b.V = hv.value;
  b.theta = hv.theta;
  double pmin = std::numeric_limits<double>::infinity(), pmax = 0.0;
  for (const MatrixXd& P : design.P) {
    const auto [lo, hi] = EigRange(P);
    pmin = std::min(pmin, lo);
    pmax = std::max(pmax, hi);
  }
  b.p_tilde = 1.0 / pmin;
  const double qmin = EigRange(design.Qa).first;  // lambda_min(I (x) Q^a) = lambda_min(Q^a)
  b.G = 2.0 * u0M * LeaderInputCouplingNorm(model, topology) * b.p_tilde / (design.gamma * qmin);
  b.e_max = std::max(b.G, std::sqrt(pmax / pmin) * x.norm());
  b.delta_bound = horizon * design.gamma * qmin * b.G * b.e_max;
  b.J1 = (b.V + b.delta_bound) / design.gamma;
  return b;
}

double LocalLyapunovValue(const Eigen::Ref<const MatrixXd>& P, const Eigen::Ref<const VectorXd>& eta) {
  internal::RequireSize(P, eta.size(), eta.size(), "LocalLyapunovValue", "P");
  return eta.dot(P * eta);
}

}  // namespace fdir::supervisor_free
