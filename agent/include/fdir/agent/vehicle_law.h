// The control law of one vehicle, behind one interface: one implementation per
// role and method (agent/src/laws/), chosen from the scenario by MakeVehicleLaw.
// AgentNode only moves data: it hands a law what arrived for step k and sends
// what the law returns. A new chapter adds a law file and one line in
// MakeVehicleLaw; no other law changes.
//
//   leader     LeaderLaw          u_0 = K_L (x_0 - x_ref(t))        shares x_0 and u_0
//   ch3_cost   Ch3FollowerLaw     u_i = K_i e_i + u_0 (+ ubar_i)     shares x_i
//   ch4_hinf   Ch4LeaderLaw       u_0 = K_1 x_0 + F_0 r(t)          shares x_0 and u_0
//              Ch4FollowerLaw     auxiliary system + tracking        shares x_i^a
//   ch5_switched Ch5FollowerLaw   virtual system + local layer        shares xbar_i
//   ch6_output_regulation
//              Ch6ExoLaw          the exo-system (leader role)       shares w(t) = e^{S t} w0
//              Ch6RegulationLaw   internal-model controller           shares [y_i; yhat_i]
//
// Per step k the agent calls Share (before it waits for its neighbours: its
// listeners need the state of step k), then Step with what arrived. A fault
// report calls Reconfigure, which applies the new gain only when certified;
// the gain takes effect in the same step's Step.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "fdi/fault_report.h"
#include "fdir/agent/consensus_controller.h"
#include "fdir/runtime/wire_codec.h"
#include "fdir/scenario/scenario.h"
#include "supervisor_free/reconfiguration.h"

namespace fdir::agent {

/// What one vehicle sends its listeners for step k.
struct SharedState {
  Eigen::VectorXd x;                  ///< n: the state the method exchanges (real or virtual)
  std::optional<Eigen::VectorXd> u0;  ///< m: the leader's input (leader only)
};

/// What a law sees at step k.
struct LawInput {
  double t = 0.0;
  Eigen::VectorXd x;                        ///< n, own measured state
  std::optional<Eigen::VectorXd> x_leader;  ///< n, x_0 when pinned and the leader's state arrived
                                            ///< (chapter 6: r, the exo state w(t) when pinned)
  std::optional<Eigen::VectorXd> u0;        ///< m, the leader's input (leader-follower teams)
  std::vector<Eigen::VectorXd> neighbours;  ///< shared states of the in-neighbours in force that arrived
};

/// What the team certificate (team_cert_session.h, docs/design/team_certificate.md) needs of a law
/// whose re-designs the team certifies (chapter 3): the loop in force and the re-design in two
/// halves, so that a gain is designed, certified by the team, and only then put in force.
class TeamCertifiable {
 public:
  virtual ~TeamCertifiable() = default;
  /// (B diag(Γ̂), K) in force: this vehicle's block of the team matrix.
  virtual supervisor_free::AgentLoop TeamLoop() const = 0;
  /// The re-design for `report`; nothing changes.
  virtual supervisor_free::ReconfigurationResult Design(const fdi::FaultReport& report) const = 0;
  /// Puts a certified design in force (its K possibly replaced by a team-searched gain).
  virtual void Adopt(const supervisor_free::ReconfigurationResult& result) = 0;
  /// The healthy gain (start of the bounded search; its largest entry bounds the search).
  virtual Eigen::MatrixXd HealthyGain() const = 0;
  /// Cooperative re-tuning: a neighbour's proposal, team-certified and committed, scaled this
  /// vehicle's gain; K replaces the gain in force (everything else of the loop stays), and the
  /// team's margin becomes its certificate.
  virtual void AdoptTeamGain(const Eigen::MatrixXd& K, double team_margin) = 0;
  /// The consensus error e_i of step `in` (n; what K multiplies): a transient query under actuator
  /// limits starts from it (docs/design/team_certificate.md §7). Changes nothing.
  virtual Eigen::VectorXd ConsensusError(const LawInput& in) const = 0;
};

class VehicleLaw {
 public:
  virtual ~VehicleLaw() = default;

  /// One line for the log at start-up: the design and its certificate.
  virtual std::string Describe() const = 0;
  /// What this vehicle shares for step k (own measured state `x` at time t).
  virtual SharedState Share(const Eigen::VectorXd& x, double t) const = 0;
  /// The command of step k. Advances the law's internal states (virtual systems) by one period.
  virtual ControlOutput Step(const LawInput& in) = 0;

  /// False for a law without on-line re-design (the leader: it has no FDI).
  virtual bool Reconfigurable() const { return true; }
  /// Re-designs for every fault of this vehicle now in force. Certified: the new gain is in force
  /// on return; otherwise nothing changes and the result says why.
  virtual supervisor_free::ReconfigurationResult Reconfigure(const fdi::FaultReport& report) = 0;
  /// The loop in force, as this vehicle's FDIR reports carry it to its listeners.
  virtual runtime::LoopInForce Loop() const = 0;
  /// Max Re eig of the certified loop in force (the start-up handshake reports it).
  virtual double certificate() const = 0;
  /// A follower it hears reported a reconfigured loop. Laws whose designs depend on their
  /// neighbours' loops (chapter 3) use it in later designs; the default ignores it.
  virtual void OnNeighbourLoop(int source, const runtime::NeighbourLoop& loop) {
    (void)source;
    (void)loop;
  }
  /// Non-null for a law whose re-designs the team certifies before they act (chapter 3).
  virtual TeamCertifiable* team_certifiable() { return nullptr; }
  /// Vehicles were lost; `remaining` is the graph without them, `faults` this vehicle's faults last
  /// reported. A law whose design rests on its local rows of the graph (chapter 3) re-designs for
  /// them (the new gain only when certified,
  /// else the gain in force stays) and returns the result; nullopt: nothing to re-design (its rows
  /// are unchanged, or the method's design covers the change: the default).
  virtual std::optional<supervisor_free::ReconfigurationResult> OnTopology(
      const supervisor_free::Graph& remaining, const std::vector<supervisor_free::ActuatorFault>& faults) {
    (void)remaining;
    (void)faults;
    return std::nullopt;
  }
};

/// True when every follower takes the leader's shared state (x_0, u_0: the feed-forward k_i0 u_0 of
/// chapters 3 and 5); false for ch4_hinf, whose followers exchange only auxiliary states and where
/// only the pinned followers receive the leader's x_0 (docs/design/ch4.md §1), and for
/// ch6_output_regulation, where only the pinned vehicles hear the exo-system (docs/design/ch6.md §14).
bool LeaderStateToEveryFollower(const scenario::Scenario& scenario);

/// The law of vehicle `vehicle_id` for the scenario's role and design.method; for the exo node's
/// id (chapter 6), the exo-system's law.
/// @throws std::invalid_argument naming an unknown design method; the law's own design errors.
std::unique_ptr<VehicleLaw> MakeVehicleLaw(const scenario::Scenario& scenario, int vehicle_id);

}  // namespace fdir::agent
