// graph_switcher's pure part: the scheduled switches and their seqs, the
// in-force rule, the operator's step_from, the validation of a switch request,
// and the messages (GraphState, each follower's NeighbourSet).
#include <cmath>
#include <cstring>

#include <gtest/gtest.h>

#include "fdir/graph_switcher/graph_schedule.h"
#include "scenario_text.h"

namespace fdir::graph_switcher {
namespace {

using scenario::testing::ReadFile;

scenario::Scenario CaseStudy(const std::string& extra_graph = "") {
  std::string text = ReadFile(std::string(FDIR_SCENARIO_DIR) + "/ch5_switching.yaml");
  if (!extra_graph.empty()) text.replace(text.find("    G3: {"), 0, extra_graph);
  return scenario::ParseScenario(text, "ch5.yaml");
}

TEST(GraphSchedule, ScheduledSwitchesAreNumberedInTimeOrder) {
  const auto s = CaseStudy();
  const auto switches = ScheduledSwitches(s);
  ASSERT_EQ(switches.size(), 10u);
  for (size_t i = 0; i < switches.size(); ++i) {
    EXPECT_EQ(switches[i].seq, static_cast<int>(i));
    EXPECT_EQ(switches[i].step_from, 2000L * static_cast<long>(i));  // 100 s at 0.05 s
    EXPECT_DOUBLE_EQ(switches[i].t_switch, 100.0 * static_cast<double>(i));
  }
  EXPECT_EQ(switches[1].graph, *s.topology.GraphIndex("G3"));
  EXPECT_EQ(switches[2].graph, *s.topology.GraphIndex("G2"));
}

TEST(GraphSchedule, InForceIsTheLargestStepFromThenTheHigherSeq) {
  std::vector<PlannedSwitch> sw = {{0, 0, 0, 0.0}, {1, 2, 2000, 100.0}, {2, 1, 4000, 200.0}};
  EXPECT_EQ(InForce(sw, 0), 0);
  EXPECT_EQ(InForce(sw, 1999), 0);
  EXPECT_EQ(InForce(sw, 2000), 1);
  EXPECT_EQ(InForce(sw, 99999), 2);
  EXPECT_FALSE(InForce(sw, -1).has_value());
  // An operator switch (seq after the schedule) inserts a change; the schedule continues.
  sw.push_back({3, 0, 3000, 150.0});
  EXPECT_EQ(InForce(sw, 2999), 1);
  EXPECT_EQ(InForce(sw, 3000), 3);
  EXPECT_EQ(InForce(sw, 4000), 2);
  // On a scheduled instant the higher seq wins.
  sw.push_back({4, 0, 4000, 200.0});
  EXPECT_EQ(InForce(sw, 4000), 4);
}

TEST(GraphSchedule, OperatorSwitchesLeadTheCurrentStep) {
  scenario::Timing timing;
  timing.control_period = 0.05;
  timing.duration = 1000;
  EXPECT_EQ(OperatorStepFrom(timing, 100, 0.0), 110);     // 0.5 s = 10 steps ahead
  EXPECT_EQ(OperatorStepFrom(timing, 100, 5.52), 111);    // first step at or after 5.52 s
  EXPECT_EQ(OperatorStepFrom(timing, 100, 300.0), 6000);
  timing.control_period = 0.02;
  EXPECT_EQ(OperatorStepFrom(timing, 0, 0.0), 25);
}

TEST(GraphSchedule, SwitchProblemNamesTheReason) {
  const auto s = CaseStudy("    cut: {edges: [[0, 1], [1, 2], [3, 4]], unchecked: true}\n");
  EXPECT_EQ(SwitchProblem(s, "G2", 350.0, 300.0), "");
  EXPECT_EQ(SwitchProblem(s, "G2", 300.0, 300.0), "");  // now
  EXPECT_EQ(SwitchProblem(s, "X", 350.0, 300.0), "unknown graph 'X'; known: G1, G2, cut, G3");
  const std::string cut = SwitchProblem(s, "cut", 350.0, 300.0);
  EXPECT_NE(cut.find("graph 'cut' has no spanning tree rooted at the leader"), std::string::npos) << cut;
  EXPECT_NE(cut.find("vehicle(s) 3, 4, 5, 6"), std::string::npos) << cut;
  EXPECT_NE(SwitchProblem(s, "G2", 299.0, 300.0).find("in the past"), std::string::npos);
  EXPECT_NE(SwitchProblem(s, "G2", 1001.0, 300.0).find("after the end of the mission"), std::string::npos);
  EXPECT_NE(SwitchProblem(s, "G2", NAN, 300.0).find("not a finite time"), std::string::npos);
  // A single-graph scenario has nothing to switch to.
  const auto ch3 = scenario::LoadScenario(std::string(FDIR_SCENARIO_DIR) + "/ch3_leader_follower.yaml");
  EXPECT_NE(SwitchProblem(ch3, "G1", 1.0, 0.0).find("no topology.graphs"), std::string::npos);
}

TEST(GraphSchedule, MalformedNames) {
  transport::GraphName name{};
  std::memcpy(name.data(), "G1", 2);
  EXPECT_EQ(NameOf(name), "G1");
  name.fill('A');
  EXPECT_FALSE(NameOf(name).has_value());
}

TEST(GraphSchedule, MessagesCarryTheGraphAndEachFollowersInNeighbours) {
  const auto s = CaseStudy();
  const PlannedSwitch change{3, *s.topology.GraphIndex("G3"), 6000, 300.0};
  const auto g = MakeGraphState(s, change);
  EXPECT_EQ(g.seq, 3);
  EXPECT_STREQ(g.name.data(), "G3");
  EXPECT_EQ(g.step_from, 6000);
  EXPECT_DOUBLE_EQ(g.t_switch, 300.0);
  EXPECT_EQ(g.directed, 1);
  ASSERT_EQ(g.edge_count, 8);
  EXPECT_EQ(g.edge_from[1], 0);
  EXPECT_EQ(g.edge_to[1], 6);
  const auto sets = MakeNeighbourSets(s, change);
  ASSERT_EQ(sets.size(), 6u);  // followers only: the leader listens to no one
  // G3: 0->1, 0->6, 1->2, 2->1, 6->5, 5->4, 4->3, 3->2.
  const std::vector<std::vector<int>> in = {{2}, {1, 3}, {4}, {5}, {6}, {}};
  const std::vector<int> pinned = {1, 0, 0, 0, 0, 1};
  for (size_t k = 0; k < sets.size(); ++k) {
    EXPECT_EQ(sets[k].vehicle, static_cast<int>(k) + 1);
    EXPECT_EQ(sets[k].seq, 3);
    EXPECT_EQ(sets[k].step_from, 6000);
    EXPECT_EQ(sets[k].pinned, pinned[k]) << k;
    EXPECT_EQ(std::vector<int>(sets[k].in_neighbours.begin(), sets[k].in_neighbours.begin() + sets[k].count), in[k]) << k;
  }
}

TEST(GraphSchedule, FollowersWithFollowerInNeighboursConfirmAnOperatorSwitchExceptTheLostOnes) {
  const auto s = CaseStudy();
  const PlannedSwitch change{3, *s.topology.GraphIndex("G3"), transport::kPendingStep, 0.0};
  // G3: vehicle 6 hears only the leader, so it has nothing to match.
  EXPECT_EQ(FollowersToConfirm(s, change, 0), (std::vector<int>{1, 2, 3, 4, 5}));
  EXPECT_EQ(FollowersToConfirm(s, change, (uint64_t{1} << 2) | (uint64_t{1} << 4)), (std::vector<int>{1, 3, 5}));
}

TEST(GraphSchedule, UndirectedGraphsGiveBothWays) {
  std::string text = ReadFile(std::string(FDIR_SCENARIO_DIR) + "/ch3_leader_follower.yaml");
  const std::string from = "  edges: [[0, 3], [0, 6], [1, 3], [1, 4], [1, 6], [2, 3], [2, 6], [3, 4], [3, 5]]\n";
  text.replace(text.find(from), from.size(),
               "  graphs:\n    A: {edges: [[0, 3], [0, 6], [1, 3], [1, 4], [1, 6], [2, 3], [2, 6], [3, 4], [3, 5]]}\n"
               "    B: {edges: [[0, 1], [1, 2], [2, 3], [3, 4], [4, 5], [5, 6]]}\n  schedule: [[0, A], [100, B]]\n");
  const auto s = scenario::ParseScenario(text);
  const auto sets = MakeNeighbourSets(s, {1, 1, 2000, 100.0});
  EXPECT_EQ(sets[0].pinned, 1);
  EXPECT_EQ(sets[0].count, 1);  // 1 hears 2 (and the leader)
  EXPECT_EQ(sets[2].count, 2);  // 3 hears 2 and 4
  EXPECT_EQ(sets[5].count, 1);  // 6 hears 5
  EXPECT_EQ(MakeGraphState(s, {1, 1, 2000, 100.0}).directed, 0);
}

}  // namespace
}  // namespace fdir::graph_switcher
