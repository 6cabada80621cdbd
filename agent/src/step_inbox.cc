#include "fdir/agent/step_inbox.h"

#include <algorithm>
#include <cstring>

namespace fdir::agent {
namespace {
/// The same report, bit for bit (what it says; not the transport's fields).
bool SameReport(const transport::FdirStatus& a, const transport::FdirStatus& b) {
  auto bits = [](const auto& x, const auto& y) { return std::memcmp(&x, &y, sizeof x) == 0; };
  return a.vehicle == b.vehicle && a.step == b.step && bits(a.t, b.t) && a.event == b.event && a.m == b.m && a.n == b.n &&
         a.certified == b.certified && a.team_state == b.team_state && a.design_mode == b.design_mode &&
         bits(a.fault_type, b.fault_type) && bits(a.effectiveness, b.effectiveness) && bits(a.K, b.K) &&
         bits(a.t_fault, b.t_fault) && bits(a.t_detected, b.t_detected) && bits(a.certificate, b.certificate);
}
}  // namespace

StepInbox::StepInbox(int self, InboxSources sources, Neighbourhood initial)
    : self_(self), sources_(std::move(sources)), neighbourhood_(std::move(initial)), tracker_(self) {}

bool StepInbox::Hears(int source) const {
  return std::find(sources_.states.begin(), sources_.states.end(), source) != sources_.states.end();
}

bool StepInbox::AddState(int source, const transport::VehicleState& state) {
  if (state.vehicle != source || !Hears(source) || state.step < pruned_before_) return false;
  states_[source][state.step] = state;
  auto newest = newest_.find(source);
  if (newest == newest_.end() || newest->second.step <= state.step) newest_[source] = state;
  return true;
}

bool StepInbox::IsWaited(int source) const {
  if (!sources_.neighbour_sets) return true;
  const auto& always = sources_.always;
  const auto& in = neighbourhood_.in_neighbours;
  return std::find(always.begin(), always.end(), source) != always.end() || std::find(in.begin(), in.end(), source) != in.end();
}

std::vector<int> StepInbox::Waited() const {
  std::vector<int> out;
  for (int source : sources_.states)
    if (IsWaited(source)) out.push_back(source);
  return out;
}

void StepInbox::SetHeard(std::vector<int> states, std::vector<int> fdir) {
  auto kept = [](const std::vector<int>& list, int source) { return std::find(list.begin(), list.end(), source) != list.end(); };
  for (int source : sources_.states)
    if (!kept(states, source)) {
      states_.erase(source);
      newest_.erase(source);
    }
  for (int source : sources_.fdir)
    if (!kept(fdir, source)) {
      fdir_pending_.erase(source);
      fdir_taken_.erase(source);
      fdir_from_.erase(source);
    }
  sources_.states = std::move(states);
  sources_.fdir = std::move(fdir);
}

void StepInbox::StartFdirCount(int source, long step) {
  if (!sources_.neighbour_sets || fdir_from_.count(source)) return;
  const transport::VehicleState* state = StateAt(source, step);
  if (!state) return;
  fdir_from_[source] = {step, std::max<int32_t>(state->fdir_reports, 0)};
  auto& box = fdir_pending_[source];
  box.erase(std::remove_if(box.begin(), box.end(), [&](const transport::FdirStatus& f) { return f.step < step; }), box.end());
  fdir_taken_[source] = 0;
}

bool StepInbox::AddFdir(int source, const transport::FdirStatus& status, int inputs) {
  if (status.vehicle != source || status.n <= 0 || status.n > transport::kMaxStates || status.m != inputs) return false;
  if (std::find(sources_.fdir.begin(), sources_.fdir.end(), source) == sources_.fdir.end()) return false;
  if (const auto from = fdir_from_.find(source); from != fdir_from_.end() && status.step < from->second.first) return false;
  if (const auto before = taken_before_.find(source); before != taken_before_.end()) {
    auto& box = before->second;
    const auto again = std::find_if(box.begin(), box.end(), [&](const transport::FdirStatus& f) { return SameReport(f, status); });
    if (again != box.end()) {
      box.erase(again);
      return false;
    }
  }
  fdir_pending_[source].push_back(status);
  return true;
}

bool StepInbox::AddFaultRecord(const transport::FaultApplied& record) {
  if (!sources_.fault_log || record.vehicle != self_) return false;
  if (fault_log_skip_ > 0) {  // taken by the previous process (SkipFaultRecordsTaken)
    --fault_log_skip_;
    return false;
  }
  fault_log_.push_back(record);
  return true;
}

bool StepInbox::AddNeighbourSet(const transport::NeighbourSet& set) {
  return sources_.neighbour_sets && tracker_.Add(set);
}

std::vector<int> StepInbox::DropLost(uint64_t lost_mask) {
  std::vector<int> newly;
  for (int source : sources_.states)
    if (source >= 0 && source < transport::kMaxVehicles && (lost_mask & (uint64_t{1} << source)) &&
        dropped_.insert(source).second)
      newly.push_back(source);
  return newly;
}

StepGaps StepInbox::Gaps(const transport::Measurement& m) {
  StepGaps gaps;
  if (sources_.neighbour_sets && !(m.graph_seq == neighbourhood_.graph_seq && tracker_.InForce())) {
    if (const NeighbourSet* set = tracker_.For(m.graph_seq)) {
      neighbourhood_ = {set->seq, set->pinned, set->in_neighbours};
      neighbourhood_changed_ = true;
    } else {
      gaps.graph = true;
    }
  }
  for (int source : sources_.states) {
    if (dropped(source) || skipped(source, m.step) || !IsWaited(source)) continue;
    const auto box = states_.find(source);
    if (box == states_.end() || !box->second.count(m.step)) gaps.states.push_back(source);
  }
  for (int source : sources_.fdir) {
    if (!IsWaited(source)) continue;
    const transport::VehicleState* state = StateAt(source, m.step);
    if (!state) continue;  // dropped, or no state yet (counted in gaps.states)
    StartFdirCount(source, m.step);
    const auto from = fdir_from_.find(source);
    const int32_t base = from == fdir_from_.end() ? 0 : from->second.second;
    const auto pending = fdir_pending_.find(source);
    const auto taken = fdir_taken_.find(source);
    const size_t have = (taken == fdir_taken_.end() ? 0 : static_cast<size_t>(taken->second)) +
                        (pending == fdir_pending_.end() ? 0 : pending->second.size());
    if (have < static_cast<size_t>(std::max<int32_t>(state->fdir_reports - base, 0))) gaps.fdir.push_back(source);
  }
  gaps.fault_log = sources_.fault_log && fault_log_taken_ + static_cast<int32_t>(fault_log_.size()) < m.faults_applied;
  return gaps;
}

std::vector<int> StepInbox::SkipMissing(long step) {
  std::vector<int> newly;
  for (int source : sources_.states) {
    if (dropped(source) || skipped(source, step) || !IsWaited(source)) continue;
    const auto box = states_.find(source);
    if (box == states_.end() || !box->second.count(step)) {
      skipped_[source] = step;
      newly.push_back(source);
    }
  }
  return newly;
}

bool StepInbox::TakeNeighbourhoodChange() { return std::exchange(neighbourhood_changed_, false); }

const transport::VehicleState* StepInbox::StateAt(int source, long step) const {
  if (dropped(source) || skipped(source, step)) return nullptr;
  const auto box = states_.find(source);
  if (box == states_.end()) return nullptr;
  const auto it = box->second.find(step);
  return it == box->second.end() ? nullptr : &it->second;
}

const transport::VehicleState* StepInbox::Newest(int source) const {
  if (dropped(source)) return nullptr;
  const auto it = newest_.find(source);
  return it == newest_.end() ? nullptr : &it->second;
}

std::vector<transport::FdirStatus> StepInbox::TakeFdir(std::optional<long> step) {
  std::vector<transport::FdirStatus> out;
  for (auto& [source, box] : fdir_pending_) {
    // Lockstep, switching: a source not waited for at this step (heard for the next graph only)
    // keeps its reports until it is; its state of this step may or may not have arrived.
    if (step && sources_.neighbour_sets && (!IsWaited(source) || !fdir_from_.count(source))) continue;
    int32_t& taken = fdir_taken_[source];
    size_t count = box.size();
    const auto from = fdir_from_.find(source);
    const int32_t base = from == fdir_from_.end() ? 0 : from->second.second;
    if (step)
      if (const transport::VehicleState* state = StateAt(source, *step))
        count = std::min(count, static_cast<size_t>(std::max<int32_t>(state->fdir_reports - base - taken, 0)));
    out.insert(out.end(), box.begin(), box.begin() + static_cast<std::ptrdiff_t>(count));
    box.erase(box.begin(), box.begin() + static_cast<std::ptrdiff_t>(count));
    taken += static_cast<int32_t>(count);
  }
  return out;
}

std::vector<transport::FaultApplied> StepInbox::TakeFaultRecords(int32_t count) {
  std::vector<transport::FaultApplied> out;
  while (!fault_log_.empty() && fault_log_taken_ < count) {
    out.push_back(fault_log_.front());
    fault_log_.pop_front();
    ++fault_log_taken_;
  }
  return out;
}

void StepInbox::CountTaken(int source, int32_t count) { fdir_taken_[source] += count; }

std::vector<std::pair<int, int32_t>> StepInbox::GiveUpMissingReports(long step) {
  std::vector<std::pair<int, int32_t>> missed;
  for (int source : sources_.fdir) {
    const transport::VehicleState* state = IsWaited(source) ? StateAt(source, step) : nullptr;
    if (!state) continue;
    const auto from = fdir_from_.find(source);
    const int32_t base = from == fdir_from_.end() ? 0 : from->second.second;
    const auto pending = fdir_pending_.find(source);
    int32_t& taken = fdir_taken_[source];
    const auto have = taken + static_cast<int32_t>(pending == fdir_pending_.end() ? 0 : pending->second.size());
    const int32_t announced = std::max<int32_t>(state->fdir_reports - base, 0);
    if (have >= announced) continue;
    taken += announced - have;
    missed.emplace_back(source, announced - have);
  }
  return missed;
}

void StepInbox::Prune(long step) {
  pruned_before_ = std::max(pruned_before_, step);
  for (auto& [source, box] : states_) box.erase(box.begin(), box.lower_bound(step));
}

void StepInbox::TakenBefore(int source, std::vector<transport::FdirStatus> taken) {
  taken_before_[source] = {taken.begin(), taken.end()};
}

FollowedGraph StepInbox::Followed() const {
  FollowedGraph f;
  f.sets = tracker_.Stored();
  f.pending = tracker_.PendingSets();
  f.in_force = tracker_.in_force_seq();
  f.neighbourhood = neighbourhood_;
  f.states = sources_.states;
  f.fdir = sources_.fdir;
  for (const auto& [source, from] : fdir_from_) f.fdir_from.emplace_back(source, from.first, from.second);
  for (const auto& [source, taken] : fdir_taken_) f.fdir_taken.emplace_back(source, taken);
  return f;
}

void StepInbox::Restore(const FollowedGraph& f) {
  tracker_.Restore(f.sets, f.pending, f.in_force);
  neighbourhood_ = f.neighbourhood;
  neighbourhood_changed_ = false;
  sources_.states = f.states;
  sources_.fdir = f.fdir;
  states_.clear();
  newest_.clear();
  fdir_pending_.clear();
  fdir_from_.clear();
  for (const auto& [source, step, base] : f.fdir_from) fdir_from_[source] = {step, base};
  fdir_taken_.clear();
  for (const auto& [source, taken] : f.fdir_taken) fdir_taken_[source] = taken;
}

}  // namespace fdir::agent
