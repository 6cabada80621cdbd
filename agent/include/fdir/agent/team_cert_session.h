// The team certificate (supervisor_free/team_certificate.h) over DDS: one vehicle's TeamCertNode,
// its messages on the topic TeamCertTopic(i) (read only by its communication links), and the
// agent's side of propose / verify / commit (docs/design/team_certificate.md).
//
// Links: the followers that vehicle i listens to (in-neighbours) and those that listen to it
// (out-neighbours), both ways; the leader takes no part (its row of L is not in the team matrix).
// Vehicle i subscribes to TeamCertTopic(j) of every link j and keeps the messages addressed to it.
//
// Execution: asynchronous. A vehicle runs TeamCertNode::Round whenever messages arrived; the
// global sums are exact (fixed point), so the result does not depend on which messages arrive
// first. In lockstep a proposal is made inside step k, before Command(k) exists: the plant cannot
// integrate step k without that command, so it holds (kept from declaring the proposer lost by
// ParticipantStatus kCertifying every 100 ms), every other vehicle is between steps and answers
// from its step loop (Service), and the new gain acts from Command(k): the step at which the
// gain was adopted before the team certificate existed.
#pragma once

#include <chrono>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "fdir/scenario/scenario.h"
#include "fdir/transport/participant.h"
#include "supervisor_free/reconfiguration.h"
#include "supervisor_free/team_certificate.h"

namespace fdir::agent {

/// Stuck compensation of a team-certified re-design (issue 14 item 3, docs/design/team_certificate.md
/// §5.2): the team's predicted steady cost rate 1/2 sum_i (e_si' Q e_si + u_si' R u_si) with the design's
/// ubar and without it (two steady-error queries), and which is in force.
struct StuckFigures {
  int32_t choice = 0;  ///< transport::StuckChoiceCode (kStuckNotEvaluated: no stuck channel or no commit)
  double compensated = std::numeric_limits<double>::quiet_NaN();    ///< with ubar (NaN: not computed / no answer)
  double uncompensated = std::numeric_limits<double>::quiet_NaN();  ///< without
  int queries = 0;     ///< steady-error query sessions run
};

/// What the team decided about one re-design (the FDIR report's team fields carry it).
struct TeamDecision {
  int32_t code = 0;            ///< transport::TeamCertCode
  double margin = 0.0;         ///< the team margin of the gain put in force (NaN: none)
  int evaluations = 0;         ///< team certificates computed (the first proposal, the search, the commit)
  std::string reason;          ///< what is in force and why
  supervisor_free::ReconfigurationResult adopted;  ///< the result to adopt (status kCertified) or not
  double wall_ms = 0.0;        ///< wall time of every session of this decision
  long messages = 0;           ///< protocol messages this vehicle sent for it
  long commit_step = 0;        ///< the step from which `adopted` acts (the proposal's step; +1 when neighbours re-tune)
  double retune_scale = 1.0;   ///< cooperative: the factor of the re-tuned neighbours' gains (1: none re-tuned)
  std::vector<int> retuned;    ///< cooperative: the re-tuned neighbours (this vehicle's links)
  int reruns = 0;              ///< sessions run again after a member's silence (a restarting agent)
  StuckFigures stuck;          ///< stuck channels: the compensation in force and both predicted rates
  /// Actuator limits (docs/design/team_certificate.md §7): the transient query of the gain put in force
  /// (or, refused, of the last gain tried): the team's peak |u_ik| / u_max_ik to the horizon and the
  /// bound beyond it (NaN: no query), and the factor applied to the certified gain to fit the limits.
  double peak_ratio = std::numeric_limits<double>::quiet_NaN();
  double tail_ratio = std::numeric_limits<double>::quiet_NaN();
  double limit_scale = 1.0;
  int transient_queries = 0;
};

/// Per certification, at the proposer: for the benchmark and the log.
struct TeamCertTiming {
  long sessions = 0;
  double wall_ms_total = 0.0;
  double wall_ms_max = 0.0;
  long messages_total = 0;     ///< sent by the proposer
  long chunks_sent = 0;        ///< DDS samples this vehicle wrote
};

class TeamCertSession {
 public:
  /// True when the team certificate applies to this scenario: chapter 3 (ch3_cost), a static
  /// topology, one model for every follower, lockstep.
  static bool AppliesTo(const scenario::Scenario& scenario);

  /// Creates the writer of TeamCertTopic(id) and a reader per link. `K_healthy`: this vehicle's healthy
  /// gain (its largest entry times design.team_certificate.retune_limit bounds a re-tuning of it).
  TeamCertSession(const scenario::Scenario& scenario, int vehicle_id, transport::Participant* participant,
                  const supervisor_free::AgentLoop& loop, const Eigen::MatrixXd& K_healthy);

  /// Every link's reader matched and the writer matched by every link (start-up handshake).
  /// `lost`: a mask of vehicles the plant declared lost, whose endpoints are not waited for (a rejoin).
  bool Matched(uint64_t lost = 0) const;

  /// Between and during steps: takes what arrived, runs a round, sends. `loop` is the loop in
  /// force (a new session starts from it); `now_step` the last step the plant has integrated
  /// (newest measurement - 1). A running session that hears nothing for the wall timeout is dropped.
  void Service(long now_step, const supervisor_free::AgentLoop& loop);

  /// The proposer's side, inside step `step` (the plant holds): certifies `local` (a locally
  /// certified re-design) with the team; if the team rejects it, searches within bounded gains
  /// (SearchCooperativeGain, each evaluation a trial session: its own rows first, then with its links
  /// re-tuned) and proposes the best; commits at `step`, or at `step + 1` when neighbours re-tune
  /// (they have sent Command(step) already: TeamDecision::commit_step).
  /// With stuck channels (local.stuck_method != kNone) and a gain to commit, the team also predicts the
  /// steady cost rate with the design's ubar and without it (two steady-error queries, with the gain to
  /// commit: after the commit of the local gain, before the commit of a searched one) and
  /// design.team_certificate.stuck_compensation decides which goes in force (default: the smaller;
  /// TeamDecision::adopted then has ubar = 0 and Pi the stuck offset when none is chosen).
  /// With actuator limits on any follower (WantsError), no gain is committed before a transient query
  /// (docs/design/team_certificate.md §7) predicts every vehicle's command within its limits over the
  /// horizon and beyond: the certified gain, else the same gain scaled by 0.8, 0.64, ... 0.25 (each
  /// team-certified by a trial first); none: refused with the predicted peak, gain in force kept.
  /// `keep_alive` is called about every 100 ms of wall time while sessions run.
  TeamDecision Decide(long step, const supervisor_free::AgentLoop& in_force, const supervisor_free::ReconfigurationResult& local,
                      const Eigen::MatrixXd& K_healthy, const std::function<void()>& keep_alive);

  /// The same-step barrier (docs/design/team_certificate.md §4): this vehicle's FDI of `step` has run
  /// and it does not propose at it (Decide declares the steps it proposes at itself). Sessions made at
  /// `step` get this vehicle's vote only from then on.
  void StepReady(long step);
  /// Actuator limits on some follower: the transient query needs every vehicle's consensus error of the
  /// step (SetCurrentError before StepReady, and the proposer's before Decide).
  bool WantsError() const { return limits_; }
  void SetCurrentError(long step, const Eigen::VectorXd& e) { node_->SetCurrentError(step, e); }

  /// True while a session that re-tunes this vehicle from a step <= `step` runs here: Command(step)
  /// must wait for its decision (the plant has already moved on: the proposer commits at once).
  bool Holds(long step) const;
  /// A committed loop for this vehicle acting from a step <= `step` that differs from `in_force`
  /// (a neighbour's proposal re-tuned it); cleared once returned. nullopt: nothing to apply.
  std::optional<supervisor_free::AgentLoop> TakeCommitted(long step, const supervisor_free::AgentLoop& in_force);
  /// The outcome of the last session at this vehicle (proposer, margin, commit step, re-tune factor).
  const supervisor_free::TeamCertOutcome& outcome() const { return node_->outcome(); }
  /// Vehicles were lost: a running session is dropped, and the rows and links become those of
  /// `remaining` (the graph without them): a lost vehicle is no certificate link any more.
  void OnVehiclesLost(const supervisor_free::Graph& remaining, const std::vector<int>& lost);

  const TeamCertTiming& timing() const { return timing_; }
  const std::vector<int>& links() const { return links_; }

 private:
  /// One session rooted here, run to its end at this vehicle (or the wall timeout).
  supervisor_free::TeamCertOutcome RunSession(const supervisor_free::TeamProposal& proposal, long now_step,
                                              const std::function<void()>& keep_alive);
  /// Waits while another vehicle's session older than `id` runs here; pre-empts a newer one.
  void AwaitIdle(long id, long now_step, const std::function<void()>& tick);
  /// The next session id of a proposal made at `step`: ((step + 1) 64 + id) 1024 + counter, so ids
  /// order sessions by step, then proposer id (the barrier's order), then within a decision.
  long NextId(long step);
  std::vector<supervisor_free::TeamCertMessage> TakeInbox();
  void Send(const std::vector<supervisor_free::TeamCertMessage>& messages);

  const int id_;
  const std::chrono::nanoseconds timeout_;
  const Eigen::MatrixXd A_;                      // the team's model (MakeTeamCertConfigs)
  const scenario::TeamCertificateDesign design_;
  const double period_;                          // the control period: the transient query's grid
  bool limits_ = false;                          // some follower's model has u_max  // min_decay, gain_bound, retune_limit  // a session silent this long is dropped (lost vehicle)
  transport::Participant* participant_;
  std::vector<int> links_;
  std::unique_ptr<supervisor_free::TeamCertNode> node_;
  std::unique_ptr<transport::Writer<transport::TeamCertChunk>> writer_;
  std::map<int, std::unique_ptr<transport::Reader<transport::TeamCertChunk>>> readers_;
  std::map<int, supervisor_free::TeamCertMessage> partial_;  // per sender: the message being reassembled
  std::chrono::steady_clock::time_point last_heard_;
  long sessions_started_ = 0;
  long counter_ = 0;       // sessions of the decision running (NextId)
  long declared_ = -1;     // the last step declared to the barrier
  long preemptions_ = 0;   // this vehicle's proposals pre-empted by a lower id's (all decisions)
  long reruns_ = 0;        // sessions run again after a drop for a member's silence (RunSession)
  long seq_ = 0;
  TeamCertTiming timing_;
};

}  // namespace fdir::agent
