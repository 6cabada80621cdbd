#include "fdir/sim_plant/discretization.h"

#include "supervisor_free/zero_order_hold.h"

namespace fdir::sim_plant {

DiscreteModel DiscretizeZeroOrderHold(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, double dt) {
  const supervisor_free::ZeroOrderHold zoh = supervisor_free::DiscretizeZeroOrderHold(A, B, dt);
  return {zoh.Ad, zoh.Bd};
}

}  // namespace fdir::sim_plant
