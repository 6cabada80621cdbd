// The one rule for which communication graph is in force at a step, applied by
// the plant (Measurement.graph_seq), the monitor (the true consensus error),
// the switcher's schedule and each vehicle's neighbour-set tracker.
//
// Each graph change has a key (step_from, seq): it acts from step step_from,
// and seq numbers changes in the order the switcher made them. The graph in
// force at step k is the change with the largest key among those with
// step_from <= k. The key in force never decreases as k grows, so a change
// whose key is below the one in force can never come back into force.
#pragma once

#include <cmath>
#include <compare>
#include <cstdint>

namespace fdir::scenario {

/// Subscription lead time (simulated seconds): a vehicle subscribes to the in-neighbours of the
/// next graph this long before the switch acts, so that the new readers are matched (discovery on
/// loopback takes milliseconds, docs/architecture.md "Subscriptions follow the graph") before the
/// first state it needs from them is published. Scheduled switches must be at least this far apart
/// (the scenario loader refuses closer ones); operator switches act at least this far ahead.
inline constexpr double kSubscriptionLead = 0.5;

/// kSubscriptionLead in control steps of period `h` (at least 1).
inline long SubscriptionLeadSteps(double h) {
  const long steps = static_cast<long>(std::ceil(kSubscriptionLead / h - 1e-9));
  return steps < 1 ? 1 : steps;
}

struct GraphChangeKey {
  long step_from = 0;
  int32_t seq = 0;
  friend auto operator<=>(const GraphChangeKey&, const GraphChangeKey&) = default;
};

/// The change in force at `step` among [first, last), `key(*it)` giving each one's
/// GraphChangeKey; `last` when none has step_from <= step.
template <typename It, typename KeyOf>
It GraphInForce(It first, It last, long step, KeyOf key) {
  It best = last;
  for (It it = first; it != last; ++it) {
    const GraphChangeKey k = key(*it);
    if (k.step_from <= step && (best == last || key(*best) < k)) best = it;
  }
  return best;
}

}  // namespace fdir::scenario
