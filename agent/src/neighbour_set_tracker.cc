#include "fdir/agent/neighbour_set_tracker.h"

#include <algorithm>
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
  if (m.step_from == transport::kWithdrawnStep) return pending_.erase(m.seq) > 0;
  if (m.step_from == transport::kPendingStep) {
    if (sets_.count(m.seq)) return false;  // already committed
    pending_[m.seq] = std::move(set);
    return true;
  }
  if (m.step_from < 0) return false;
  pending_.erase(m.seq);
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

std::vector<int> NeighbourSetTracker::Pending() const {
  std::vector<int> seqs;
  for (const auto& [seq, set] : pending_) seqs.push_back(seq);
  return seqs;
}

std::vector<int> NeighbourSetTracker::PendingInNeighbours(int seq) const {
  const auto it = pending_.find(seq);
  return it == pending_.end() ? std::vector<int>{} : it->second.in_neighbours;
}

std::vector<int> NeighbourSetTracker::InNeighboursAround(long step, long lead) const {
  std::vector<int> out;
  for (const auto& [seq, set] : pending_) out.insert(out.end(), set.in_neighbours.begin(), set.in_neighbours.end());
  const auto in_force =
      scenario::GraphInForce(sets_.begin(), sets_.end(), step, [](const auto& entry) { return Key(entry.second); });
  for (auto it = sets_.begin(); it != sets_.end(); ++it)
    if (it == in_force || (it->second.step_from > step && it->second.step_from <= step + lead))
      out.insert(out.end(), it->second.in_neighbours.begin(), it->second.in_neighbours.end());
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

}  // namespace fdir::agent
