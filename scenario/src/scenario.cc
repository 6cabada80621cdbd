#include "fdir/scenario/scenario.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace fdir::scenario {

std::string TimeModeName(TimeMode mode) { return mode == TimeMode::kLockstep ? "lockstep" : "realtime"; }

TimeMode ParseTimeMode(const std::string& text, const std::string& field) {
  if (text == "lockstep") return TimeMode::kLockstep;
  if (text == "realtime") return TimeMode::kRealtime;
  throw ScenarioError(field, "'" + text + "' is not a time mode (expected lockstep or realtime)");
}

long Timing::Steps() const { return std::lround(duration / control_period); }

long Timing::StepAt(double t) const {
  // Tolerance: t = 100 with a 0.05 s period is step 2000, not 2001 after rounding error.
  const double step = std::ceil(t / control_period - 1e-9);
  // t may come from a message: NaN and t <= 0 are step 0, a time past any mission saturates
  // (a double-to-long conversion out of range is undefined behaviour; found by fuzz_graph_switch).
  if (!(step > 0)) return 0;
  constexpr long kLast = std::numeric_limits<long>::max() / 2;
  return step >= static_cast<double>(kLast) ? kLast : static_cast<long>(step);
}

std::optional<int> Topology::GraphIndex(const std::string& name) const {
  for (size_t i = 0; i < graphs.size(); ++i)
    if (graphs[i].name == name) return static_cast<int>(i);
  return std::nullopt;
}

int Topology::GraphIndexAt(double t) const {
  if (schedule.empty()) return 0;
  double local = t;
  if (period && t >= *period) local = std::fmod(t, *period);
  int graph = schedule.front().graph;
  for (const auto& entry : schedule)
    if (entry.t <= local) graph = entry.graph;
  return graph;
}

std::vector<GraphSwitch> Topology::Switches(double duration) const {
  std::vector<GraphSwitch> out;
  if (schedule.empty()) return out;
  for (double base = 0.0;; base += *period) {
    for (const auto& entry : schedule) {
      const double t = base + entry.t;
      if (t >= duration && !out.empty()) return out;
      if (out.empty() || out.back().graph != entry.graph) out.push_back({t, entry.graph});
    }
    if (!period) return out;
  }
}

Eigen::VectorXd Reference::Evaluate(double time) const {
  if (time <= t.front()) return y.front();
  if (time >= t.back()) return y.back();
  const auto upper = std::upper_bound(t.begin(), t.end(), time);
  const size_t k = static_cast<size_t>(upper - t.begin());  // t[k-1] <= time < t[k]
  const double s = (time - t[k - 1]) / (t[k] - t[k - 1]);
  return (1.0 - s) * y[k - 1] + s * y[k];
}

std::optional<int> Scenario::LeaderId() const {
  for (const auto& v : vehicles)
    if (v.role == Role::kLeader) return v.id;
  return std::nullopt;
}

std::optional<int> Scenario::RootId() const {
  if (exo) return exo->id;
  return LeaderId();
}

const Vehicle& Scenario::VehicleById(int id) const {
  for (const auto& v : vehicles)
    if (v.id == id) return v;
  throw std::out_of_range("no vehicle with id " + std::to_string(id));
}

bool Scenario::HasVehicle(int id) const {
  return std::any_of(vehicles.begin(), vehicles.end(), [id](const Vehicle& v) { return v.id == id; });
}

const Model& Scenario::ModelOf(int vehicle_id) const { return models.at(VehicleById(vehicle_id).model); }

std::vector<int> Scenario::VehicleIds() const {
  std::vector<int> ids;
  for (const auto& v : vehicles) ids.push_back(v.id);
  return ids;
}

std::vector<int> Scenario::FollowerIds() const {
  std::vector<int> ids;
  for (const auto& v : vehicles)
    if (v.role == Role::kFollower) ids.push_back(v.id);
  return ids;
}

}  // namespace fdir::scenario
