// What one agent has received for the steps it has yet to compute, and the
// lockstep barrier over it. No DDS: the agent's readers hand samples in, the
// agent's loop asks whether step k may be computed.
//
// Step k may be computed when (docs/architecture.md, "The lockstep step"):
//   * the neighbour set stamped on Measurement(k) (graph_seq) has arrived
//     (switching topologies only), and is then in force;
//   * every source waited for at step k and not dropped has sent its VehicleState
//     of step k. Fixed graph: every source. Switching topology: the `always`
//     sources (the leader) and the in-neighbours of the set in force at step k;
//     a source heard only because it is an in-neighbour of the next graph
//     (subscription lead) is not waited for;
//   * for every waited follower whose FDIR reports it applies, the reports
//     announced by that follower's state of step k (VehicleState.fdir_reports)
//     have arrived. Under a switching topology a follower may be heard only from
//     some step on (its readers are created late): its reports count from the
//     first step s it is waited for, i.e. the reports of steps >= s, which are
//     fdir_reports(k) - fdir_reports(s) at step k; earlier ones are discarded.
//     The same in every process, whatever the timing of discovery;
//   * oracle FDI: the plant's fault-log records of this vehicle up to step k
//     (Measurement.faults_applied) have arrived.
// A source is dropped when the plant declares it lost (Measurement.lost_mask or
// RunStatus.lost_mask): it is no longer waited for, and its states are not used.
// In lockstep, when the agent's wait for step k runs out (SkipMissing), a source
// without a state for k is skipped at step k only: step k + 1 waits for it again,
// so a neighbour that was late (or stalled) is taken back.
#pragma once

#include <cstdint>
#include <deque>
#include <map>
#include <optional>
#include <set>
#include <tuple>
#include <utility>
#include <vector>

#include "fdir/agent/neighbour_set_tracker.h"
#include "fdir/transport/messages.h"

namespace fdir::agent {

/// Whom a vehicle hears and whom it waits for.
struct InboxSources {
  std::vector<int> states;      ///< vehicles whose VehicleState it receives (N_i and, LF, the leader)
  std::vector<int> fdir;        ///< followers whose FdirStatus reports it applies
  std::vector<int> always;      ///< switching: sources waited for whatever the graph (the leader)
  bool fault_log = false;       ///< oracle FDI: waits for the plant's fault log of this vehicle
  bool neighbour_sets = false;  ///< switching topology: waits for the NeighbourSet of each step's graph
};

/// The in-neighbours in force (fixed graph: the scenario's; switching: the set in force).
struct Neighbourhood {
  int graph_seq = 0;
  bool pinned = false;             ///< hears the leader's state (g_i0 = 1)
  std::vector<int> in_neighbours;  ///< followers whose states enter the consensus error
  bool operator==(const Neighbourhood&) const = default;
};

/// Switching topology: what the inbox follows of the graph, the part of it that does not come from
/// the step's data (a restarted agent's journal keeps it: rejoin_state.h, docs/design/restart.md).
struct FollowedGraph {
  std::vector<NeighbourSet> sets;     ///< the tracker's stored sets, ascending seq (step_from: when each acts)
  std::vector<NeighbourSet> pending;  ///< operator switches awaiting their step
  int in_force = -1;                  ///< seq of the set in force (-1: none yet)
  Neighbourhood neighbourhood;        ///< the in-neighbours in force
  std::vector<int> states, fdir;      ///< the sources heard (InboxSources::states, fdir)
  /// Per follower whose reports count from a step on: (source, first step waited, its fdir_reports then).
  std::vector<std::tuple<int, long, int32_t>> fdir_from;
  std::vector<std::pair<int, int32_t>> fdir_taken;  ///< per source, reports applied (counted) so far
  bool operator==(const FollowedGraph&) const = default;
};

/// What is still missing for a step (all empty/false: the step may be computed).
struct StepGaps {
  bool graph = false;           ///< the neighbour set of the step's graph_seq
  std::vector<int> states;      ///< sources without a state for the step
  std::vector<int> fdir;        ///< sources with announced FDIR reports not yet received
  bool fault_log = false;       ///< plant fault-log records
  bool complete() const { return !graph && states.empty() && fdir.empty() && !fault_log; }
};

class StepInbox {
 public:
  /// @param self this vehicle's id, @param sources whom it hears, @param initial the
  /// neighbourhood in force before any NeighbourSet (the scenario's graph).
  StepInbox(int self, InboxSources sources, Neighbourhood initial);

  // --- intake; each returns false when the sample was ignored --------------
  /// A state that arrived on `source`'s topic. Ignored: another sender than the
  /// topic's, a source not heard, a step already computed (late).
  bool AddState(int source, const transport::VehicleState& state);
  /// An FDIR report of `source`, whose model has `inputs` actuators. Ignored: another sender,
  /// a source not in InboxSources::fdir, a malformed report (n outside 1..kMaxStates, m != inputs),
  /// a report the previous process of a restarted agent took (TakenBefore).
  bool AddFdir(int source, const transport::FdirStatus& status, int inputs);
  /// A plant fault-log record. Ignored: another vehicle's.
  bool AddFaultRecord(const transport::FaultApplied& record);
  /// A neighbour set from the graph switcher (NeighbourSetTracker::Add).
  bool AddNeighbourSet(const transport::NeighbourSet& set);
  /// Switching topology: the vehicles now heard (their readers exist) and the followers among
  /// them whose FDIR reports it applies. A source no longer heard is forgotten (states, reports,
  /// report count); one heard again counts its reports afresh from the step it is first waited for.
  void SetHeard(std::vector<int> states, std::vector<int> fdir);
  const std::vector<int>& heard() const { return sources_.states; }
  /// The sources step `m.step` waits for, given the set in force (call after Gaps for that step).
  std::vector<int> Waited() const;
  const NeighbourSetTracker& tracker() const { return tracker_; }

  // --- the barrier -----------------------------------------------------------
  /// Drops the sources the plant declares lost; returns those newly dropped.
  std::vector<int> DropLost(uint64_t lost_mask);
  /// What step `m.step` still waits for. When the step's neighbour set has
  /// arrived it is put in force first (see `neighbourhood`).
  StepGaps Gaps(const transport::Measurement& m);
  /// Lockstep, after the wait ran out: every source with no state for `step` is skipped at that
  /// step (not waited for, not used); later steps wait for it again. Returns them.
  std::vector<int> SkipMissing(long step);
  /// Lockstep, after the wait ran out: the FDIR reports announced by a source's state of `step`
  /// that never arrived (published before this agent's reader existed or matched: a restarted
  /// agent, FDIR reports are volatile) count as taken without being applied, so later steps do
  /// not wait for them again. Returns the sources and how many reports each missed.
  std::vector<std::pair<int, int32_t>> GiveUpMissingReports(long step);
  /// True once Gaps put a neighbour set in force that differs from the previous one
  /// (cleared by the call).
  bool TakeNeighbourhoodChange();

  // --- consumption -------------------------------------------------------------
  const Neighbourhood& neighbourhood() const { return neighbourhood_; }
  /// The state of `source` for `step` (lockstep), or null (none, or dropped).
  const transport::VehicleState* StateAt(int source, long step) const;
  /// The newest state of `source` (realtime), or null (none, or dropped).
  const transport::VehicleState* Newest(int source) const;
  /// The FDIR reports to apply, by source (ascending), each source's in arrival order; they
  /// count as applied from now on. With `step` (lockstep), a source with a state for that step
  /// gives only the reports its state announced (VehicleState.fdir_reports): one it publishes
  /// later in the same step waits for the next, whenever it arrives, so the result does not
  /// depend on timing. Without (realtime), every report received.
  std::vector<transport::FdirStatus> TakeFdir(std::optional<long> step);
  /// The fault-log records of this vehicle up to `count` in all (Measurement.faults_applied),
  /// in the plant's order; they count as taken from now on.
  std::vector<transport::FaultApplied> TakeFaultRecords(int32_t count);
  /// Forgets the states of steps before `step` (they are never needed again).
  void Prune(long step);
  /// A restarted agent that replayed its journal (rejoin_state.h): the FDIR reports `source`'s
  /// previous process took (`count` more) and the fault-log records it took (`records` more)
  /// count as taken, so the barrier waits only for those published after them.
  void CountTaken(int source, int32_t count);
  void CountFaultRecordsTaken(int32_t records) { fault_log_taken_ += records; }
  /// A restarted agent, after its replay: the fault log is transient-local, so the new reader gets
  /// every record of this vehicle again, in order; the first fault_log_taken_ (the previous process
  /// took them, the journal replayed them) are ignored, the rest (pending at the death, or published
  /// while no process was up) are taken as usual. Call before any record is added.
  void SkipFaultRecordsTaken() { fault_log_skip_ = fault_log_taken_; }
  /// A restarted agent: the FDIR reports of `source` its previous process took (the journal's, in
  /// order). FDIR report writers are transient-local (they hand a new reader every report they
  /// wrote): a report equal to one of these, bit for bit, is one the previous process applied, and
  /// AddFdir ignores it, once; the others (pending when it died, or sent while it was out) count.
  void TakenBefore(int source, std::vector<transport::FdirStatus> taken);
  /// Switching topology: what the inbox follows of the graph (FollowedGraph).
  FollowedGraph Followed() const;
  /// A restarted agent, after its replay: puts back what the previous process followed after its
  /// last journaled step (the states and reports received are those of the new readers).
  /// @throws std::invalid_argument as NeighbourSetTracker::Restore.
  void Restore(const FollowedGraph& followed);

  bool dropped(int source) const { return dropped_.count(source) > 0; }
  bool skipped(int source, long step) const {
    const auto it = skipped_.find(source);
    return it != skipped_.end() && it->second == step;
  }
  const std::set<int>& dropped_sources() const { return dropped_; }

 private:
  bool Hears(int source) const;
  bool IsWaited(int source) const;
  /// Switching: starts counting `source`'s reports at `step` (first step waited) if not yet.
  void StartFdirCount(int source, long step);

  int self_;
  InboxSources sources_;
  Neighbourhood neighbourhood_;
  bool neighbourhood_changed_ = false;
  NeighbourSetTracker tracker_;
  std::map<int, std::map<long, transport::VehicleState>> states_;  // per source, by step
  std::map<int, transport::VehicleState> newest_;                  // per source
  std::set<int> dropped_;
  std::map<int, long> skipped_;  // per source: the step it was skipped at (SkipMissing)
  long pruned_before_ = 0;                                          // steps below this are computed
  std::map<int, std::deque<transport::FdirStatus>> fdir_pending_;  // per source, not yet applied
  std::map<int, int32_t> fdir_taken_;                               // per source, applied so far
  std::map<int, std::pair<long, int32_t>> fdir_from_;               // switching: (first step, fdir_reports then)
  std::map<int, std::deque<transport::FdirStatus>> taken_before_;  // restarted: applied by the previous process
  std::deque<transport::FaultApplied> fault_log_;                  // received, not yet taken
  int32_t fault_log_taken_ = 0;
  int32_t fault_log_skip_ = 0;      // SkipFaultRecordsTaken: own records still to ignore
};

}  // namespace fdir::agent
