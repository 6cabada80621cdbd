#include "fdir/agent/consensus_controller.h"

namespace fdir::agent {

ControlOutput FollowerController::Compute(const Eigen::VectorXd& x_self, const std::optional<Eigen::VectorXd>& x_leader,
                                          const std::vector<Eigen::VectorXd>& x_neighbours,
                                          const std::optional<Eigen::VectorXd>& u0) const {
  ControlOutput out;
  out.e = Eigen::VectorXd::Zero(x_self.size());
  if (x_leader) out.e += x_self - *x_leader;
  for (const auto& x_j : x_neighbours) out.e += x_self - x_j;
  out.u_feedback = gains_.K * out.e;
  out.u = out.u_feedback + gains_.bias;
  if (u0) out.u += gains_.feedforward * *u0;
  return out;
}

LeaderController::LeaderController(Eigen::MatrixXd K_L, const Eigen::MatrixXd& C, scenario::Reference reference)
    : K_L_(std::move(K_L)),
      C_pinv_(C.completeOrthogonalDecomposition().pseudoInverse()),
      reference_(std::move(reference)) {}

Eigen::VectorXd LeaderController::StateReference(double t) const { return C_pinv_ * reference_.Evaluate(t); }

ControlOutput LeaderController::Compute(const Eigen::VectorXd& x0, double t) const {
  ControlOutput out;
  out.e = x0 - StateReference(t);
  out.u_feedback = K_L_ * out.e;
  out.u = out.u_feedback;
  return out;
}

}  // namespace fdir::agent
