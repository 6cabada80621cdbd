#include "fdir/agent/neighbour_set_tracker.h"

#include <algorithm>
#include <stdexcept>
#include <string>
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

std::vector<NeighbourSet> NeighbourSetTracker::Stored() const {
  std::vector<NeighbourSet> out;
  for (const auto& [seq, set] : sets_) out.push_back(set);
  return out;
}

std::vector<NeighbourSet> NeighbourSetTracker::PendingSets() const {
  std::vector<NeighbourSet> out;
  for (const auto& [seq, set] : pending_) out.push_back(set);
  return out;
}

void NeighbourSetTracker::Restore(const std::vector<NeighbourSet>& stored, const std::vector<NeighbourSet>& pending,
                                  int in_force) {
  auto check = [](const NeighbourSet& set) {
    for (int j : set.in_neighbours)
      if (j < 0 || j >= transport::kMaxVehicles)
        throw std::invalid_argument("neighbour set " + std::to_string(set.seq) + ": in-neighbour " + std::to_string(j) +
                                    " (0 to " + std::to_string(transport::kMaxVehicles - 1) + ")");
  };
  std::map<int, NeighbourSet> sets, waiting;
  for (const NeighbourSet& set : stored) check(set), sets[set.seq] = set;
  for (const NeighbourSet& set : pending) check(set), waiting[set.seq] = set;
  if (in_force >= 0 && !sets.count(in_force))
    throw std::invalid_argument("neighbour set in force " + std::to_string(in_force) + " is not among the stored sets");
  sets_ = std::move(sets);
  pending_ = std::move(waiting);
  in_force_ = in_force >= 0 ? std::optional<int>(in_force) : std::nullopt;
}

}  // namespace fdir::agent
