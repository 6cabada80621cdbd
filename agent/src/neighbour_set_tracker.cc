#include "fdir/agent/neighbour_set_tracker.h"

#include <utility>

#include "fdir/scenario/graph_in_force.h"

namespace fdir::agent {
namespace {
scenario::GraphChangeKey Key(const NeighbourSet& s) { return {s.step_from, s.seq}; }
}  // namespace

bool NeighbourSetTracker::Add(const transport::NeighbourSet& m) {
  if (m.vehicle != vehicle_ || m.count < 0 || m.count > transport::kMaxVehicles) return false;
  NeighbourSet set;
  set.seq = m.seq;
  set.step_from = m.step_from;
  set.t_switch = m.t_switch;
  set.pinned = m.pinned != 0;
  set.in_neighbours.assign(m.in_neighbours.begin(), m.in_neighbours.begin() + m.count);
  if (const NeighbourSet* current = InForce(); current && Key(set) < Key(*current)) return false;
  sets_[set.seq] = std::move(set);
  return true;
}

const NeighbourSet* NeighbourSetTracker::For(int seq) {
  const auto it = sets_.find(seq);
  if (it == sets_.end()) return nullptr;
  const auto key = Key(it->second);
  for (auto other = sets_.begin(); other != sets_.end();)
    other = Key(other->second) < key ? sets_.erase(other) : std::next(other);
  in_force_ = seq;
  return &sets_.at(seq);
}

const NeighbourSet* NeighbourSetTracker::InForce() const {
  if (!in_force_) return nullptr;
  const auto it = sets_.find(*in_force_);
  return it == sets_.end() ? nullptr : &it->second;
}

}  // namespace fdir::agent
