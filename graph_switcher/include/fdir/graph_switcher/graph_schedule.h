// What the graph_switcher publishes, computed from the scenario (no DDS, no I/O).
//
// Graphs in force and their sequence numbers (the contract with sim_plant and the agents)
// -------------------------------------------------------------------------------------
// * Scheduled switches. Before the run starts the switcher publishes, on kGraphStateTopic, one
//   GraphState per entry of Scenario::Switches(timing.duration) (topology.schedule with the period
//   expanded up to the end of the mission, t = 0 first): seq = 0, 1, ..., S - 1 in time order,
//   step_from = Timing::StepAt(t) (the first control step at or after t), t_switch =
//   step_from * control_period. With each, every follower i gets its NeighbourSet (same seq,
//   step_from, t_switch) on NeighbourSetTopic(i): its in-neighbours in that graph (followers it
//   receives from, leader excluded, ascending) and pinned = it receives from the leader.
//   The leader gets no NeighbourSet: it listens to no one.
// * Operator switches (graph_switch CLI, GraphSwitchCommand) get the next numbers S, S + 1, ...
//   in the order the switcher accepts them, and
//     step_from = max(current step + ceil(kOperatorLead / control_period), StepAt(t_apply)),
//   where the current step is the newest the switcher knows from the plant's RunStatus. The
//   operator's graph is inserted as one more change: the schedule continues at its own times, so a
//   scheduled switch with a later step_from replaces the operator's graph when it comes.
// * The rule every consumer applies (the plant stamps Measurement.graph_seq with it; an agent
//   applies NeighbourSet graph_seq before it acts on step k; InForce() below is the reference):
//     the graph in force at step k is, among the GraphStates received, the one with the largest
//     step_from <= k; ties (same step_from) go to the higher seq.
//   So the key (step_from, seq) of the graph in force never decreases as k grows: a set with a
//   smaller key than the one in force can never come back into force and may be dropped.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "fdir/scenario/graph_in_force.h"
#include "fdir/scenario/scenario.h"
#include "fdir/transport/messages.h"

namespace fdir::graph_switcher {

/// ParticipantStatus.vehicle of the graph_switcher in the start-up handshake
/// (the monitor is transport::kMonitorId = -1).
inline constexpr int32_t kGraphSwitcherId = -2;

/// Simulated seconds between the switcher's current step and the earliest
/// step an operator switch acts from (time for the GraphState to reach the plant).
/// At least the subscription lead: every vehicle then learns of the switch early enough to
/// subscribe to its new in-neighbours, and in lockstep it does not compute the step before the
/// switch until those readers are matched (docs/architecture.md), so the step_from of the
/// acknowledgement is met by every process.
inline constexpr double kOperatorLead = 0.5;
static_assert(kOperatorLead >= scenario::kSubscriptionLead, "operator switches must leave the subscription lead");

/// Wall seconds an operator switch may wait for its followers' match confirmations before it is
/// refused (graph_switch waits 3 s for the answer). Before they confirm, the switch has no step.
inline constexpr double kMatchConfirmTimeout = 2.0;

/// One graph change: GraphState.seq `seq` puts graph `graph` (index in topology.graphs) in force
/// from step `step_from` (time t_switch) on.
struct PlannedSwitch {
  int32_t seq = 0;
  int graph = 0;
  long step_from = 0;
  double t_switch = 0.0;
};

/// The scheduled switches of the whole mission, seq 0..S-1 (empty for a single-graph scenario).
std::vector<PlannedSwitch> ScheduledSwitches(const scenario::Scenario& scenario);

/// The reference rule above: seq of the switch in force at `step` (largest step_from <= step, then
/// the higher seq); none when no switch has step_from <= step.
std::optional<int32_t> InForce(const std::vector<PlannedSwitch>& switches, long step);

/// First step an operator switch requested for t_apply may act from, seen from `current_step`.
long OperatorStepFrom(const scenario::Timing& timing, long current_step, double t_apply);

/// "" when an operator may switch to graph `name` at time t_apply (now for an immediate switch)
/// while the run is at time `now`; else the reason, for the GraphSwitchAck:
/// an unknown graph ("unknown graph 'X'; known: G1, G2, G3"), a graph without a spanning tree
/// rooted at the leader (naming the unreachable vehicles), a t_apply that is not finite, in the
/// past or after the end of the mission.
std::string SwitchProblem(const scenario::Scenario& scenario, const std::string& name, double t_apply, double now);

/// The graph name of a command: none when the array holds no NUL (malformed).
std::optional<std::string> NameOf(const transport::GraphName& name);

transport::GraphState MakeGraphState(const scenario::Scenario& scenario, const PlannedSwitch& change);

/// One NeighbourSet per follower (ascending ids) for `change`.
std::vector<transport::NeighbourSet> MakeNeighbourSets(const scenario::Scenario& scenario, const PlannedSwitch& change);

/// The followers that must confirm an operator switch to `change` before it gets its step: every
/// follower with follower in-neighbours under the new graph (one already matched with them
/// confirms at once), except those in `lost` (RunStatus.lost_mask). Ascending.
std::vector<int> FollowersToConfirm(const scenario::Scenario& scenario, const PlannedSwitch& change, uint64_t lost);

}  // namespace fdir::graph_switcher
