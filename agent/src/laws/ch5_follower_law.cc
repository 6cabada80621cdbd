#include "fdir/agent/laws/ch5_follower_law.h"

#include <algorithm>
#include <stdexcept>

#include <fmt/format.h>

#include "design_store/design_store.h"
#include "design_store/scenario_inputs.h"
#include "supervisor_free/quadratic_switching.h"

namespace fdir::agent {

Ch5FollowerLaw::Ch5FollowerLaw(const scenario::Scenario& scenario, int vehicle_id) : scenario_(scenario) {
  const scenario::Model& model = scenario.ModelOf(vehicle_id);
  const std::string path = design_store::Ch5DesignPath(scenario);
  const design_store::StoredCh5Design stored = design_store::Load(path, design_store::Ch5InputsOf(scenario));
  if (!stored.certificate.certified)
    throw std::runtime_error("the chapter-5 design in " + path + " is not certified for every graph; refusing it");
  const auto it = std::find(stored.follower_ids.begin(), stored.follower_ids.end(), vehicle_id);
  if (it == stored.follower_ids.end()) throw std::runtime_error(path + " has no gain for vehicle " + std::to_string(vehicle_id));
  const Eigen::MatrixXd& K2 = stored.K2[static_cast<size_t>(it - stored.follower_ids.begin())];
  lambda_bar_ = stored.lambda_bar;
  const auto h1 = supervisor_free::DesignHealthyLocalGain(model.A, model.B, scenario.design.Q, lambda_bar_);
  healthy_local_gain_ = h1.K;
  controller_.emplace(model.A, model.B, scenario.design.ch5->F, K2, h1.K, scenario.timing.control_period,
                      scenario.VehicleById(vehicle_id).x0);
  certificate_ = h1.closed_loop_eigenvalues.real().maxCoeff();
  description_ = fmt::format("chapter-5 {} design loaded from {} (hash {}), K_1^h by H1 (lambda_bar {:.4f}, max Re eig {:.4f})",
                             stored.method, path, stored.input_hash, lambda_bar_, certificate_);
}

SharedState Ch5FollowerLaw::Share(const Eigen::VectorXd&, double) const { return {controller_->virtual_state(), std::nullopt}; }

ControlOutput Ch5FollowerLaw::Step(const LawInput& in) {
  const SwitchedStep step = controller_->Step(in.x, in.neighbours, in.x_leader);
  ControlOutput out;
  out.e = step.e_virtual;
  out.u = step.u;
  out.u_feedback = step.u;
  return out;
}

supervisor_free::ReconfigurationResult Ch5FollowerLaw::Reconfigure(const fdi::FaultReport& report) {
  supervisor_free::LocalRedesignOptions options;
  options.epsilon1 = scenario_.design.ch5->epsilon1;
  options.Q2 = scenario_.design.ch5->Q2;
  const auto design = controller_->ReconfigureFromReport(report.faults, scenario_.design.Q, lambda_bar_, options);
  supervisor_free::ReconfigurationResult result;
  result.status = design.status;
  result.solve_ms = design.solve_us / 1000.0;
  result.certificate.margin = design.worst_max_real;
  result.mode_used = supervisor_free::ReconfigurationMode::kLocal;
  result.message = design.reason;
  if (design.certified()) certificate_ = design.worst_max_real;
  return result;
}

runtime::LoopInForce Ch5FollowerLaw::Loop() const {
  const Eigen::Index m = healthy_local_gain_.rows(), n = healthy_local_gain_.cols();
  if (!controller_->design()) return {healthy_local_gain_, Eigen::MatrixXd::Zero(n, n), certificate_};
  const supervisor_free::LocalRedesign& d = *controller_->design();
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(m, d.K.cols());
  for (size_t r = 0; r < d.working.size(); ++r) K.row(d.working[r]) = d.K.row(static_cast<Eigen::Index>(r));
  return {K, d.P, certificate_};
}

}  // namespace fdir::agent
