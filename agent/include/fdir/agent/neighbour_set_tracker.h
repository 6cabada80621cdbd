// The in-neighbours of one vehicle under a switching topology, as the
// graph_switcher tells it (NeighbourSet on NeighbourSetTopic(i)): the thesis'
// N_i(t) and g_i0(t) (docs/design/ch5.md §1.2), never the global graph.
//
// A vehicle acts on step k with the set whose seq the plant stamped on that
// step's Measurement (graph_seq). Sets arrive ahead of time (the schedule before
// the run, operator switches at least 0.5 s ahead) and possibly out of order.
// The set in force at step k is the one with the largest step_from <= k, ties
// to the higher seq (graph_switcher/graph_schedule.h): its key (step_from, seq)
// never decreases, so once a set is in force every set with a smaller key is
// dropped, and one with a smaller key that arrives later is ignored.
//
// An operator switch first arrives pending (step_from = transport::kPendingStep): the vehicle
// subscribes to its in-neighbours and confirms the match to the switcher, which then sends the
// same seq again with the step it acts from (or kWithdrawnStep: the switch was refused).
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <vector>

#include "fdir/transport/messages.h"

namespace fdir::agent {

/// One vehicle's view of graph seq.
struct NeighbourSet {
  int seq = 0;
  long step_from = 0;
  double t_switch = 0.0;
  bool pinned = false;             // receives the leader's state (g_i0 = 1)
  std::vector<int> in_neighbours;  // followers it receives from, as sent (ascending), leader excluded
  bool operator==(const NeighbourSet&) const = default;
};

class NeighbourSetTracker {
 public:
  explicit NeighbourSetTracker(int vehicle) : vehicle_(vehicle) {}

  /// Stores a set (a pending one apart; a withdrawn one removes the pending set of its seq).
  /// Ignored (false) when it is for another vehicle, malformed (count outside 0..kMaxVehicles),
  /// or older than the set in force.
  bool Add(const transport::NeighbourSet& message);

  /// Seqs of the pending sets, ascending.
  std::vector<int> Pending() const;

  /// The in-neighbours of pending set `seq` (empty when there is none).
  std::vector<int> PendingInNeighbours(int seq) const;

  bool Has(int seq) const { return sets_.count(seq) > 0; }

  /// The set `seq`, which becomes the set in force: every set with a smaller
  /// (step_from, seq) key is dropped. Null when it has not arrived (or was dropped).
  const NeighbourSet* For(int seq);

  /// The set in force (the last one For returned), if any.
  const NeighbourSet* InForce() const;
  size_t size() const { return sets_.size(); }

  /// The followers this vehicle needs around `step` (ascending, no duplicates): the in-neighbours
  /// of the stored set in force at `step` by the graph-in-force rule, of every stored set with
  /// step < step_from <= step + lead (announced next), and of every pending set. Empty when no
  /// set is stored.
  std::vector<int> InNeighboursAround(long step, long lead) const;

  // --- a restarted agent (rejoin_state.h): what the tracker holds, and the same put back ---------
  /// The stored sets (ascending seq), the pending ones (ascending seq), the seq in force (-1: none).
  std::vector<NeighbourSet> Stored() const;
  std::vector<NeighbourSet> PendingSets() const;
  int in_force_seq() const { return in_force_.value_or(-1); }
  /// Replaces everything held by what Stored, PendingSets and in_force_seq returned.
  /// @throws std::invalid_argument when `in_force` (>= 0) is not among `stored`, or a set is of
  /// another vehicle's size (in-neighbours outside 0..kMaxVehicles - 1).
  void Restore(const std::vector<NeighbourSet>& stored, const std::vector<NeighbourSet>& pending, int in_force);

 private:
  int vehicle_;
  std::map<int, NeighbourSet> sets_;  // by seq
  std::map<int, NeighbourSet> pending_;  // by seq: operator switches awaiting their step
  std::optional<int> in_force_;       // seq
};

}  // namespace fdir::agent
