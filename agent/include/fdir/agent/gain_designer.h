// An agent's own gain design, at start-up and on line (supervisor-free: only
// what the agent knows locally goes in).
//
// Start-up: the healthy design of Theorem 3.1 (max-trace SDP, exact
// per-eigenvalue reduction, certified; the ARE consensus design when the
// certificate fails, docs/design/ch3.md, FLAW-1). On line: ReconfigureAgent for the
// reported faults, trying the preferred mode (thesis | local), then the other;
// a gain is applied only when its certificate holds, otherwise the current
// gain is kept and the result says `uncertified`.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "fdir/agent/consensus_controller.h"
#include "fdir/scenario/scenario.h"
#include "supervisor_free/healthy_design.h"
#include "supervisor_free/reconfiguration.h"

namespace fdir::agent {

class GainDesigner {
 public:
  /// Designs the healthy gain of follower `vehicle_id`. @throws supervisor_free::DesignError.
  GainDesigner(const scenario::Scenario& scenario, int vehicle_id);

  const supervisor_free::HealthyDesign& healthy() const { return healthy_; }
  /// The gains in force (healthy until a certified reconfiguration replaces them).
  const FollowerGains& gains() const { return gains_; }
  double certificate() const { return certificate_; }
  std::string healthy_method() const;

  /// A neighbour reported its reconfigured loop (FDIR message): its actuators
  /// now produce B_eff (n x m) and it applies K (m x n). Later designs of this
  /// agent use it (docs/design/ch3.md §7, subsequent faults). Unknown ids are ignored.
  void UpdateNeighbour(int id, const Eigen::MatrixXd& B_eff, const Eigen::MatrixXd& K, const Eigen::VectorXd& stuck_residual);

  /// The effective input matrix of this agent's gain in force (B diag(Γ̂), zero columns on lost channels).
  const Eigen::MatrixXd& effective_input() const { return B_eff_; }
  const Eigen::MatrixXd& lyapunov() const { return context_.P_current; }

  /// Re-designs for `faults` (all faults of this agent now in force). When
  /// certified the new gains are in force on return; otherwise nothing changes.
  supervisor_free::ReconfigurationResult Reconfigure(const std::vector<supervisor_free::ActuatorFault>& faults,
                                                     supervisor_free::ReconfigurationMode preferred);
  /// Reconfigure in two halves: the design alone (nothing changes) ...
  supervisor_free::ReconfigurationResult Design(const std::vector<supervisor_free::ActuatorFault>& faults,
                                                supervisor_free::ReconfigurationMode preferred) const;
  /// ... and putting a certified result in force (its K may be a team-searched gain; nothing
  /// changes for an uncertified result).
  void Adopt(const supervisor_free::ReconfigurationResult& result);
  /// Only the gain changes (a team-certified re-tuning: FF, ubar, P and B_eff stay); `certificate`
  /// becomes the certificate in force. @throws std::invalid_argument on a K of another size.
  void AdoptGain(const Eigen::MatrixXd& K, double certificate);

  /// Vehicles were lost: `remaining` is the graph without them. When this agent's local rows
  /// differ there (a lost in-neighbour, or a neighbour of its own lost one), its context takes them
  /// (the lost neighbours' loops go) and it re-designs for `faults` (the faults last reported), with the same
  /// local certificate: certified, the new gains are in force on return; else the gain in force is
  /// kept (the result says why). nullopt: its rows are unchanged, nothing done.
  /// @throws supervisor_free::DesignError when no rows remain (no neighbour and not pinned).
  std::optional<supervisor_free::ReconfigurationResult> OnTopology(const supervisor_free::Graph& remaining,
                                                                   const std::vector<supervisor_free::ActuatorFault>& faults,
                                                                   supervisor_free::ReconfigurationMode preferred);

 private:
  supervisor_free::HealthyDesign healthy_;
  supervisor_free::AgentDesignContext context_;
  FollowerGains gains_;
  Eigen::MatrixXd B_eff_;
  double certificate_ = 0.0;
};

/// Leader tracking gain K_L = -R^-1 B' Ric(A, B, Q, R) (m x n).
Eigen::MatrixXd DesignLeaderGain(const scenario::Scenario& scenario);

}  // namespace fdir::agent
