// Chapter 6 vehicle (design.method ch6_output_regulation): the local internal-model controller
// (6.3)-(6.4) of docs/design/ch6.md, integrated exactly over the control period. It shares two
// m-vectors, its output y_i and its estimated output yhat_i = C_i x_ci^1, never its state; a
// pinned vehicle forms v = R w from the exo state w that arrived from the exo-system (Ch6ExoLaw,
// the graph's root on the wire), and refuses to step without it. Start-up: mu (6.31, the same SDP in every vehicle) and its own P1 + P2. A fault report
// re-designs P1, the stuck command, the regulator equations and P2 at the team's fixed kappa and
// mu_i, certified with its neighbours (their healthy designs: they are not re-broadcast) and at the
// control period; otherwise the gains in force stay.
#pragma once

#include <string>
#include <vector>

#include "fdir/agent/vehicle_law.h"
#include "fdir/scenario/ch6_problem.h"
#include "supervisor_free/output_regulation.h"

namespace fdir::agent {

class Ch6RegulationLaw final : public VehicleLaw {
 public:
  /// @throws supervisor_free::DesignError (team refused, healthy design not certified).
  Ch6RegulationLaw(const scenario::Scenario& scenario, int vehicle_id);

  std::string Describe() const override { return description_; }
  /// x = [y_i; yhat_i] (2m).
  SharedState Share(const Eigen::VectorXd& x, double t) const override;
  /// e = e_i (m, regulation error (2.23)); u on all p_i channels (lost ones 0); u_feedback = C_ci x_ci.
  /// in.neighbours: the shared [y_j; yhat_j] of the in-neighbours (all of them: lockstep);
  /// in.x_leader: the exo state w (r) of this step, required when the vehicle is pinned.
  /// @throws std::runtime_error when a pinned vehicle got no exo state; std::invalid_argument when a
  /// neighbour's vector is not 2m long or the exo state not r long.
  ControlOutput Step(const LawInput& in) override;
  supervisor_free::ReconfigurationResult Reconfigure(const fdi::FaultReport& report) override;
  /// C_ci on all p_i channels (p_i x (n_i + r)) and P1's P_i.
  runtime::LoopInForce Loop() const override;
  double certificate() const override { return certificate_; }

  const supervisor_free::VehicleRegulatorDesign& design() const { return team_.designs[static_cast<size_t>(index_)]; }
  const Eigen::VectorXd& controller_state() const { return xc_; }
  /// Exo states used so far (pinned vehicles: one per step; others: 0).
  long exo_samples() const { return exo_samples_; }

 private:
  scenario::Ch6Problem problem_;
  int id_ = 0;
  int index_ = 0;
  long exo_samples_ = 0;
  supervisor_free::TeamRegulationDesign team_;  // healthy designs of every vehicle; own entry replaced on re-design
  supervisor_free::SampledRegulationController sampled_;
  Eigen::VectorXd xc_;
  double certificate_ = 0.0;
  std::string description_;
};

}  // namespace fdir::agent
