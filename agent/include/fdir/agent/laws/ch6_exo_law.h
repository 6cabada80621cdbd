// The exo-system of chapter 6 (design.method ch6_output_regulation, top-level `exo`) in the leader
// role: the root of the graph, a source on the wire that listens to no one. At every step it shares
// its state w(t_k) = e^{S t_k} w0, evaluated at the step's time (exact: no integration over the
// steps, so no drift), on its state topic; only the vehicles the graph pins (edges [exo.id, i])
// subscribe to it, and they form v = R w from the w that arrived (Ch6RegulationLaw). It has no
// plant, no command and no FDI.
#pragma once

#include <string>
#include <vector>

#include "fdir/agent/vehicle_law.h"

namespace fdir::agent {

class Ch6ExoLaw final : public VehicleLaw {
 public:
  /// @throws std::invalid_argument when the scenario has no exo-system, or when the graph pins no
  /// vehicle (an exo-system heard by no vehicle; the loader refuses it too).
  explicit Ch6ExoLaw(const scenario::Scenario& scenario);

  std::string Describe() const override { return description_; }
  /// x = w(t) = e^{S t} w0 (r numbers); the argument `x` is ignored (the exo node has no plant).
  SharedState Share(const Eigen::VectorXd& x, double t) const override;
  /// The exo node commands nothing: e, u and u_feedback are empty.
  ControlOutput Step(const LawInput& in) override;
  bool Reconfigurable() const override { return false; }
  /// @throws std::logic_error: the exo-system has no FDI and never re-designs.
  supervisor_free::ReconfigurationResult Reconfigure(const fdi::FaultReport& report) override;
  /// Empty: no gain.
  runtime::LoopInForce Loop() const override { return {}; }
  double certificate() const override { return 0.0; }

  /// The vehicles that hear the exo-system (g_i0 = 1), in id order.
  const std::vector<int>& pinned() const { return pinned_; }

 private:
  Eigen::MatrixXd S_;
  Eigen::VectorXd w0_;
  std::vector<int> pinned_;
  std::string description_;
};

}  // namespace fdir::agent
