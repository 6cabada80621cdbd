#include "fdir/agent/gain_designer.h"

#include <map>
#include <stdexcept>
#include <string>
#include <utility>

#include "fdir/scenario/graph_checks.h"
#include "supervisor_free/design_error.h"
#include "supervisor_free/riccati.h"

namespace fdir::agent {

GainDesigner::GainDesigner(const scenario::Scenario& scenario, int vehicle_id) {
  const scenario::Model& model = scenario.ModelOf(vehicle_id);
  const auto graph = scenario::GraphOf(scenario);
  healthy_ = supervisor_free::DesignHealthy(model.A, model.B, scenario.design.Q, scenario.design.R, graph);
  if (!healthy_.certificate.certified)
    throw supervisor_free::DesignError("healthy gain of vehicle " + std::to_string(vehicle_id) +
                                       " not certified: max Re eig = " + std::to_string(healthy_.certificate.margin));
  context_ = supervisor_free::MakeHealthyContext(model.A, model.B, scenario.design.Q, scenario.design.R, graph, vehicle_id, healthy_);
  gains_.K = healthy_.K;
  gains_.feedforward = Eigen::MatrixXd::Identity(model.m(), model.m());  // k_i0 = 1 (L22 1 + L21 = 0)
  if (!scenario.LeaderId()) gains_.feedforward.setZero();
  gains_.bias = Eigen::VectorXd::Zero(model.m());
  certificate_ = healthy_.certificate.margin;
  B_eff_ = model.B;
}

void GainDesigner::UpdateNeighbour(int id, const Eigen::MatrixXd& B_eff, const Eigen::MatrixXd& K,
                                   const Eigen::VectorXd& stuck_residual) {
  for (auto& neighbour : context_.neighbours) {
    if (neighbour.id != id) continue;
    neighbour.loop = {B_eff, K};
    neighbour.stuck_residual = stuck_residual;
  }
}

std::string GainDesigner::healthy_method() const {
  return healthy_.method == supervisor_free::HealthyMethod::kTheorem31 ? "theorem_3_1"
                                                                       : "riccati_consensus (" + healthy_.note + ")";
}

supervisor_free::ReconfigurationResult GainDesigner::Design(const std::vector<supervisor_free::ActuatorFault>& faults,
                                                             supervisor_free::ReconfigurationMode preferred) const {
  return supervisor_free::ReconfigureAgent(context_, faults, preferred);
}

supervisor_free::ReconfigurationResult GainDesigner::Reconfigure(const std::vector<supervisor_free::ActuatorFault>& faults,
                                                                 supervisor_free::ReconfigurationMode preferred) {
  auto result = Design(faults, preferred);
  Adopt(result);
  return result;
}

void GainDesigner::Adopt(const supervisor_free::ReconfigurationResult& result) {
  if (result.status == supervisor_free::DesignStatus::kCertified) {
    gains_ = {result.K, result.FF, result.ubar};
    certificate_ = result.certificate.margin;
    context_.P_current = result.P;
    context_.K_current = result.K;
    context_.FF_current = result.FF;
    context_.ubar_current = result.ubar;
    B_eff_ = result.B_eff;
  }
}

void GainDesigner::AdoptGain(const Eigen::MatrixXd& K, double certificate) {
  if (K.rows() != gains_.K.rows() || K.cols() != gains_.K.cols())
    throw std::invalid_argument("GainDesigner::AdoptGain: K is " + std::to_string(K.rows()) + " x " + std::to_string(K.cols()) +
                                ", the gain in force " + std::to_string(gains_.K.rows()) + " x " + std::to_string(gains_.K.cols()));
  gains_.K = K;
  context_.K_current = K;
  certificate_ = certificate;
}

std::optional<supervisor_free::ReconfigurationResult> GainDesigner::OnTopology(
    const supervisor_free::Graph& remaining, const std::vector<supervisor_free::ActuatorFault>& faults,
    supervisor_free::ReconfigurationMode preferred) {
  const supervisor_free::LocalRows rows = supervisor_free::LocalRowsOf(remaining, context_.rows.self);
  // Rows_i by (row vehicle, column vehicle): a lost vehicle no row touches only drops a zero column.
  auto entries = [](const supervisor_free::LocalRows& r) {
    std::map<std::pair<int, int>, double> out;
    for (Eigen::Index k = 0; k < r.rows.rows(); ++k)
      for (Eigen::Index c = 0; c < r.rows.cols(); ++c)
        if (r.rows(k, c) != 0.0)
          out[{k == 0 ? r.self : r.neighbours[static_cast<size_t>(k - 1)], r.columns[static_cast<size_t>(c)]}] = r.rows(k, c);
    return out;
  };
  if (rows.neighbours == context_.rows.neighbours && rows.pinning == context_.rows.pinning &&
      entries(rows) == entries(context_.rows))
    return std::nullopt;
  if (rows.degree <= 0.0)
    throw supervisor_free::DesignError("vehicle " + std::to_string(rows.self) +
                                       ": no in-neighbour and no leader left in the remaining graph");
  std::vector<supervisor_free::NeighbourState> kept;
  for (int id : rows.neighbours)
    for (const auto& neighbour : context_.neighbours)
      if (neighbour.id == id) kept.push_back(neighbour);
  context_.rows = rows;  // the graph has changed, whatever the design below gives
  context_.neighbours = std::move(kept);
  auto result = supervisor_free::ReconfigureAgent(context_, faults, preferred);
  Adopt(result);
  return result;
}

Eigen::MatrixXd DesignLeaderGain(const scenario::Scenario& scenario) {
  const scenario::Model& model = scenario.ModelOf(*scenario.LeaderId());
  const auto care = supervisor_free::SolveCare(model.A, model.B, scenario.design.Q, scenario.design.R);
  return -scenario.design.R.llt().solve(model.B.transpose() * care.P);
}

}  // namespace fdir::agent
