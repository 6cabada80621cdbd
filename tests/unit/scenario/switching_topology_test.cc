// Switching topologies (topology.graphs + schedule + period) and chapter-5
// design data: parsing, validation (every error names its field) and the
// Scenario graph API.
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "fdir/scenario/graph_checks.h"
#include "fdir/scenario/scenario.h"
#include "scenario_text.h"

namespace fdir::scenario {
namespace {

using testing::ExpectError;
using testing::ReadFile;

const std::string kCh5 = std::string(FDIR_SCENARIO_DIR) + "/ch5_switching.yaml";

std::string Edited(const std::string& from, const std::string& to) { return testing::EditedFile(kCh5, from, to); }

TEST(SwitchingTopology, CaseStudyLoads) {
  const Scenario s = LoadScenario(kCh5);
  EXPECT_TRUE(s.topology.Switching());
  EXPECT_TRUE(s.topology.directed);
  EXPECT_EQ(s.GraphNames(), (std::vector<std::string>{"G1", "G2", "G3"}));
  ASSERT_EQ(s.topology.schedule.size(), 4u);
  EXPECT_EQ(s.topology.period, 400.0);
  // Single-graph code sees the graph in force at t = 0.
  EXPECT_EQ(s.topology.edges, s.topology.graphs[0].edges);
  EXPECT_EQ(GraphOf(s).edges.size(), 8u);
  ASSERT_TRUE(s.design.ch5.has_value());
  EXPECT_EQ(s.design.ch5->k2, Ch5Design::K2::kConvexHull);
  EXPECT_EQ(s.design.ch5->M, 2);
  EXPECT_TRUE(s.design.ch5->F.isApprox((Eigen::MatrixXd(1, 4) << 0, 0, 1, 0).finished()));
  EXPECT_DOUBLE_EQ(s.design.ch5->epsilon1, 0.01);
  EXPECT_TRUE(s.design.ch5->Q2.isApprox(Eigen::MatrixXd::Identity(1, 1)));
  EXPECT_EQ(s.ModelOf(1).Bw.rows(), 4);
  EXPECT_DOUBLE_EQ(s.disturbance.current_intensity, 4e-4);
  EXPECT_EQ(s.disturbance.seed, 12345u);
  EXPECT_NEAR(s.reference->Evaluate(30)(0), 10.0, 1e-9);  // mid-ramp of the first cosine ramp
  EXPECT_NEAR(s.reference->Evaluate(1000)(0), 35.0, 1e-9);
}

TEST(SwitchingTopology, EveryCaseStudyGraphHasASpanningTreeAndItsPinning) {
  const Scenario s = LoadScenario(kCh5);
  for (const auto& name : s.GraphNames()) {
    const auto g = s.GraphNamed(name);
    EXPECT_TRUE(supervisor_free::HasSpanningTreeRootedAt(g, 0)) << name;
    EXPECT_TRUE(UnreachableFromLeader(g).empty()) << name;
  }
  const auto pinned = [&](const std::string& name) {
    const Eigen::VectorXd p = supervisor_free::PinningVector(s.GraphNamed(name));
    std::vector<int> ids;
    const auto followers = s.FollowerIds();
    for (int k = 0; k < p.size(); ++k)
      if (p(k) > 0) ids.push_back(followers[static_cast<size_t>(k)]);
    return ids;
  };
  EXPECT_EQ(pinned("G1"), (std::vector<int>{1, 4}));
  EXPECT_EQ(pinned("G2"), (std::vector<int>{2}));
  EXPECT_EQ(pinned("G3"), (std::vector<int>{1, 6}));
  // In-neighbours of a directed graph: 1 hears 6 in G1 (6 -> 1), and only 2 in G2.
  EXPECT_EQ(supervisor_free::InNeighbours(s.GraphNamed("G1"), 1), (std::vector<int>{6}));
  EXPECT_EQ(supervisor_free::InNeighbours(s.GraphNamed("G2"), 1), (std::vector<int>{2}));
  EXPECT_THROW(s.GraphNamed("G9"), std::out_of_range);
}

TEST(SwitchingTopology, GraphAtFollowsThePeriodicSchedule) {
  const Scenario s = LoadScenario(kCh5);
  const auto index_at = [&](double t) { return s.topology.GraphIndexAt(t); };
  // G1 [0,100), G3 [100,200), G2 [200,300), G3 [300,400), G1 [400,500), ...
  EXPECT_EQ(index_at(0), 0);
  EXPECT_EQ(index_at(99.99), 0);
  EXPECT_EQ(index_at(100), 2);
  EXPECT_EQ(index_at(250), 1);
  EXPECT_EQ(index_at(399), 2);
  EXPECT_EQ(index_at(400), 0);
  EXPECT_EQ(index_at(650), 1);
  EXPECT_EQ(index_at(999), 2);
  EXPECT_EQ(s.GraphAt(250).edges.size(), s.GraphNamed("G2").edges.size());
  EXPECT_EQ(s.GraphAt(250).edges.front().from, 0);
  EXPECT_EQ(s.GraphAt(250).edges.front().to, 2);
}

TEST(SwitchingTopology, SwitchesExpandThePeriodUpToTheDuration) {
  const Scenario s = LoadScenario(kCh5);
  const auto switches = s.Switches(1000.0);
  ASSERT_EQ(switches.size(), 10u);  // 0, 100, ..., 900
  const int expected[] = {0, 2, 1, 2, 0, 2, 1, 2, 0, 2};
  for (size_t i = 0; i < switches.size(); ++i) {
    EXPECT_DOUBLE_EQ(switches[i].t, 100.0 * static_cast<double>(i));
    EXPECT_EQ(switches[i].graph, expected[i]) << i;
    EXPECT_EQ(switches[i].graph, s.topology.GraphIndexAt(switches[i].t));
  }
  EXPECT_EQ(s.Switches(100.0).size(), 1u);   // t = 100 is the end of the mission, not a switch
  EXPECT_EQ(s.Switches(100.05).size(), 2u);
  // Without a period the schedule ends with its last entry.
  const Scenario once = ParseScenario(Edited("  period: 400\n", ""));
  EXPECT_EQ(once.Switches(1000.0).size(), 4u);
  EXPECT_EQ(once.topology.GraphIndexAt(900), 2);
  // An entry naming the graph already in force is no switch.
  const Scenario merged = ParseScenario(Edited("[[0, G1], [100, G3], [200, G2], [300, G3]]", "[[0, G1], [100, G1], [200, G2]]"));
  const auto m = merged.Switches(1000.0);
  ASSERT_EQ(m.size(), 5u);  // 0 G1, 200 G2, 400 G1, 600 G2, 800 G1
  EXPECT_DOUBLE_EQ(m[1].t, 200.0);
  EXPECT_DOUBLE_EQ(m[2].t, 400.0);
}

TEST(SwitchingTopology, SingleGraphScenariosKeepWorking) {
  const Scenario s = LoadScenario(std::string(FDIR_SCENARIO_DIR) + "/ch3_leader_follower.yaml");
  EXPECT_FALSE(s.topology.Switching());
  EXPECT_TRUE(s.GraphNames().empty());
  EXPECT_TRUE(s.Switches(1000.0).empty());
  EXPECT_EQ(s.GraphAt(500).edges.size(), 9u);
  EXPECT_FALSE(s.design.ch5.has_value());
}

TEST(SwitchingTopology, ValidationNamesTheField) {
  ExpectError(Edited("G2: {edges: [[0, 2], [2, 1], [1, 3], [2, 3], [3, 5], [5, 4], [4, 6], [6, 5]]}",
                     "G2: {edges: [[0, 2], [2, 1], [1, 3], [2, 3]]}"),
              "topology.graphs.G2.edges", "cannot reach vehicle(s) 4, 5, 6");
  ExpectError(Edited("[[0, G1], [100, G3]", "[[0, G1], [100, G7]"), "topology.schedule[1][1]", "unknown graph 'G7'");
  ExpectError(Edited("[[0, G1], [100, G3]", "[[5, G1], [100, G3]"), "topology.schedule[0][0]", "starts at t = 0");
  ExpectError(Edited("[200, G2], [300, G3]", "[200, G2], [150, G3]"), "topology.schedule[3][0]", "must increase");
  ExpectError(Edited("[200, G2], [300, G3]", "[200, G2], [200.01, G3]"), "topology.schedule[3][0]", "subscription lead time");
  // 0.45 s < kSubscriptionLead: no time to subscribe to the next graph's in-neighbours.
  ExpectError(Edited("[200, G2], [300, G3]", "[200, G2], [200.45, G3]"), "topology.schedule[3][0]", "subscription lead time (0.5");
  ExpectError(Edited("period: 400", "period: 300.2"), "topology.period", "subscription lead time");
  ExpectError(Edited("period: 400", "period: 300"), "topology.period", "must exceed the last schedule time");
  ExpectError(Edited("period: 400", "period: 0.001"), "topology.period", "must exceed");
  ExpectError(Edited("  period: 400\n", "  period: 400\n  perod: 3\n"), "topology.perod", "unknown field");
}

TEST(SwitchingTopology, ASwitchExactlyTheLeadAfterThePreviousIsAccepted) {
  const Scenario s = ParseScenario(Edited("[200, G2], [300, G3]", "[200, G2], [200.5, G3]"));
  EXPECT_EQ(s.topology.schedule.size(), 4u);
}

TEST(SwitchingTopology, MoreValidation) {
  ExpectError(Edited("  schedule: [[0, G1], [100, G3], [200, G2], [300, G3]]\n", ""), "topology.schedule", "required");
  ExpectError(Edited("  directed: true\n", "  directed: true\n  edges: [[0, 1]]\n"), "topology.graphs", "not both");
  ExpectError(Edited("[[0, 1], [1, 2], [2, 3]", "[[0, 1], [1, 9], [2, 3]"), "topology.graphs.G1.edges[1]", "vehicle 9");
  ExpectError(Edited("[[0, 1], [1, 2], [2, 3]", "[[0, 1], [1, 0], [2, 3]"), "topology.graphs.G1.edges[1]", "listens to no one");
  ExpectError(Edited("[[0, 1], [1, 2], [2, 3]", "[[0, 1], [1, 1], [2, 3]"), "topology.graphs.G1.edges[1]", "self-loop");
  ExpectError(Edited("[[0, 1], [1, 2], [2, 3]", "[[0, 1], [0, 1], [2, 3]"), "topology.graphs.G1.edges[1]", "duplicate");
  ExpectError(Edited("G1: {edges:", "G1: {egdes: [], edges:"), "topology.graphs.G1.egdes", "unknown field");
  ExpectError(Edited("    G1: {", "    G1/x: {edges: [[0, 1]]}\n    G1: {"), "topology.graphs.G1/x", "graph name");
  // A single graph takes no schedule.
  const std::string ch3 = ReadFile(std::string(FDIR_SCENARIO_DIR) + "/ch3_leader_follower.yaml");
  std::string text = ch3;
  text.replace(text.find("  directed: false\n"), 18, "  directed: false\n  period: 100\n");
  ExpectError(text, "topology.period", "only a switching topology");
}

TEST(SwitchingTopology, UncheckedGraphsAreNotScheduled) {
  const std::string broken = "    G4: {edges: [[0, 1], [1, 2]], unchecked: true}\n";
  const Scenario s = ParseScenario(Edited("    G3: {", broken + "    G3: {"));
  EXPECT_EQ(s.GraphNames().size(), 4u);
  EXPECT_TRUE(s.topology.graphs[static_cast<size_t>(*s.topology.GraphIndex("G4"))].unchecked);
  EXPECT_EQ(s.GraphNames(), (std::vector<std::string>{"G1", "G2", "G4", "G3"}));  // file order
  EXPECT_EQ(UnreachableFromLeader(s.GraphNamed("G4")), (std::vector<int>{3, 4, 5, 6}));
  std::string scheduled = Edited("    G3: {", broken + "    G3: {");
  scheduled.replace(scheduled.find("[300, G3]"), 9, "[300, G4]");
  ExpectError(scheduled, "topology.schedule[3][1]", "cannot be scheduled");
}

TEST(SwitchingTopology, Ch5DesignValidation) {
  ExpectError(Edited("F: [[0, 0, 1, 0]]", "F: [[0, 0, 1]]"), "design.ch5.F", "n = 4 columns");
  ExpectError(Edited("F: [[0, 0, 1, 0]]", "F: [[0, 0, 1, 0], [0, 0, 2, 0]]"), "design.ch5.F", "full row rank");
  ExpectError(Edited("F: [[0, 0, 1, 0]]", "F: [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0]]"), "design.ch5.F", "at most m = 2");
  ExpectError(Edited("k2: hull", "k2: convex"), "design.ch5.k2", "quad or hull");
  ExpectError(Edited("M: 2", "M: 0"), "design.ch5.M", "1..8");
  ExpectError(Edited("epsilon1: 0.01", "epsilon1: 0"), "design.ch5.epsilon1", "> 0");
  ExpectError(Edited("epsilon2: 0.01", "epsilon2: -1"), "design.ch5.epsilon2", "> 0");
  ExpectError(Edited("Q2: identity", "Q2: [[1, 0], [0, 1]]"), "design.ch5.Q2", "1 x 1");
  ExpectError(Edited("Q2: identity", "Q2: identity, gamma: 1"), "design.ch5.gamma", "unknown field");
  ExpectError(Edited("  ch5: {k2: hull, M: 2, F: [[0, 0, 1, 0]], epsilon1: 0.01, epsilon2: 0.01, Q2: identity}\n", ""),
              "design.ch5", "required");
  ExpectError(Edited("method: ch5_switched", "method: ch3_cost"), "design.ch5", "only method ch5_switched");
  EXPECT_EQ(ParseScenario(Edited("k2: hull", "k2: quad")).design.ch5->k2, Ch5Design::K2::kQuadratic);
}

TEST(SwitchingTopology, DesignFileIsRelativeToTheScenarioFile) {
  const std::string dir = (std::filesystem::path(::testing::TempDir()) / "ch5_design_file").lexically_normal().string();
  std::filesystem::create_directories(dir);
  const std::string path = dir + "/s.yaml";
  std::ofstream(path) << Edited("Q2: identity}", "Q2: identity, design_file: gains/k2.json}");
  EXPECT_EQ(LoadScenario(path).design.ch5->design_file, dir + "/gains/k2.json");
  ExpectError(Edited("Q2: identity}", "Q2: identity, design_file: ''}"), "design.ch5.design_file", "empty");
}

}  // namespace
}  // namespace fdir::scenario
