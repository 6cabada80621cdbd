// Chapter-6 scenarios (method ch6_output_regulation): the exo-system, heterogeneous vehicles and
// design.ch6; every bad field is refused with the field named.
#include <string>

#include <gtest/gtest.h>

#include "fdir/scenario/graph_checks.h"
#include "fdir/scenario/scenario.h"
#include "scenario_text.h"
#include "supervisor_free/output_regulation.h"

namespace fdir::scenario {
namespace {

using testing::ExpectError;

const std::string kDir = std::string(FDIR_SCENARIO_DIR) + "/ch6/";
const std::string kA = kDir + "ch6_A.yaml";

std::string Edited(const std::string& from, const std::string& to) { return testing::EditedFile(kA, from, to); }

TEST(Ch6Scenario, ScenarioALoadsWithTheExoNodeAsTheGraphRoot) {
  const Scenario s = LoadScenario(kA);
  EXPECT_EQ(s.design.method, "ch6_output_regulation");
  ASSERT_TRUE(s.exo.has_value());
  EXPECT_EQ(s.exo->id, 0);
  EXPECT_EQ(s.RootId(), 0);
  EXPECT_FALSE(s.LeaderId().has_value());
  EXPECT_EQ(s.VehicleIds(), (std::vector<int>{1, 2, 3, 4, 5, 6}));
  EXPECT_EQ(s.exo->w0, Eigen::Vector2d(0, 0.1));
  EXPECT_EQ(s.ModelOf(1).name, "sentry_odd");
  EXPECT_EQ(s.ModelOf(2).name, "sentry_even");
  ASSERT_TRUE(s.design.ch6.has_value());
  EXPECT_DOUBLE_EQ(*s.design.ch6->kappa, 0.1156);
  EXPECT_DOUBLE_EQ(s.design.ch6->cost_scale, 1e-4);
  EXPECT_TRUE(s.design.ch6->R.at(4).isApprox(0.01 * Eigen::MatrixXd::Identity(2, 2)));
  EXPECT_TRUE(s.design.Q.isApprox(Eigen::MatrixXd::Identity(1, 1)));
  // The graph the design library takes: L + diag(g_i0) of the printed L with g_10 = 1.
  std::vector<supervisor_free::RegulatedVehicle> v;
  for (int id : s.VehicleIds()) v.push_back({s.ModelOf(id).A, s.ModelOf(id).B, s.ModelOf(id).C});
  const auto team = supervisor_free::MakeRegulationTeam(GraphOf(s), v, {s.exo->S, s.exo->R});
  ASSERT_EQ(team.status, supervisor_free::RegulationStatus::kOk) << team.reason;
  Eigen::MatrixXd LL(6, 6);
  LL << 2, 0, 0, 0, -1, 0, -1, 2, 0, -1, 0, 0, 0, -1, 2, -1, 0, 0, 0, -1, 0, 2, -1, 0, 0, 0, 0, -1, 2, -1, -1, 0, -1, 0,
      -1, 3;
  EXPECT_TRUE(team.team.LL.isApprox(LL, 0.0)) << team.team.LL;
}

TEST(Ch6Scenario, EveryTable61ScenarioLoadsWithItsDelay) {
  const std::vector<std::pair<std::string, double>> files = {
      {"B_d3", 3}, {"B_d7", 7}, {"B_d10", 10}, {"C_d6", 6}, {"C_d12", 12}, {"C_d17", 17}, {"D_d2", 2}, {"D_d12", 12}, {"D_d20", 20}};
  for (const auto& [tag, delay] : files) {
    const Scenario s = LoadScenario(kDir + "ch6_" + tag + ".yaml");
    EXPECT_EQ(s.fdi.mode, FdiMode::kOracle) << tag;
    EXPECT_DOUBLE_EQ(s.fdi.delay, delay) << tag;
    ASSERT_FALSE(s.faults.empty()) << tag;
    for (const Fault& f : s.faults) EXPECT_DOUBLE_EQ(f.t, 50.0) << tag;
  }
  const Scenario c = LoadScenario(kDir + "ch6_C_d6.yaml");
  ASSERT_EQ(c.faults.size(), 2u);
  EXPECT_EQ(c.faults[0].vehicle, 4);
  EXPECT_EQ(c.faults[0].type, FaultType::kStuck);
  EXPECT_DOUBLE_EQ(*c.faults[0].value, 5.0);
}

// A 3-state, 1-input vehicle in the team (same output dimension).
const char* kSmallModel =
    "models:\n  small:\n    A: [[-0.5, 0.1, 0], [1, 0, 0.2], [0, 0, -1]]\n    B: [[0.2], [0], [0.1]]\n    C: [[0, 1, 0]]\n"
    "  sentry_odd:";

TEST(Ch6Scenario, HeterogeneousDimensionsAreAcceptedForThisMethodOnly) {
  std::string text = testing::ReadFile(kA);
  text.replace(text.find("models:\n  sentry_odd:"), std::string("models:\n  sentry_odd:").size(), kSmallModel);
  text.replace(text.find("{id: 6, model: sentry_even, x0: [0, 0, -3, 0]}"),
               std::string("{id: 6, model: sentry_even, x0: [0, 0, -3, 0]}").size(), "{id: 6, model: small, x0: [0, -3, 0]}");
  const Scenario s = ParseScenario(text, "test.yaml");
  EXPECT_EQ(s.ModelOf(6).n(), 3);
  EXPECT_EQ(s.design.ch6->R.at(6).rows(), 1);
  // A consensus method cannot take it (identical agents, Assumption 3.1).
  std::string ch3 = text;
  ch3.replace(ch3.find("method: ch6_output_regulation"), std::string("method: ch6_output_regulation").size(), "method: ch3_cost");
  ExpectError(ch3, "vehicles", "only design.method ch6_output_regulation takes vehicles of different dimensions");
  // With different input counts a matrix R is ambiguous.
  std::string r = text;
  r.replace(r.find("R: 0.01\n"), std::string("R: 0.01\n").size(), "R: [[0.01, 0], [0, 0.01]]\n");
  ExpectError(r, "design.R", "different numbers of inputs");
  // Faults are checked against each vehicle's own input count.
  ExpectError(text + "faults:\n  - {t: 50, vehicle: 6, actuator: 2, type: outage}\n", "faults[0].actuator", "must be in 1..1");
}

TEST(Ch6Scenario, ExoFieldsAreValidatedByName) {
  ExpectError(Edited("exo:\n  id: 0\n  S: [[0, 1], [0, 0]]\n  R: [[1, 0]]\n  w0: [0, 0.1]\n", ""), "exo", "required with method ch6_output_regulation");
  ExpectError(Edited("S: [[0, 1], [0, 0]]", "S: [[0, 1, 0], [0, 0, 0]]"), "exo.S", "must be square");
  ExpectError(Edited("S: [[0, 1], [0, 0]]", "S: [[0, 1], [0, -2]]"), "exo.S", "Assumption 6.1");
  ExpectError(Edited("R: [[1, 0]]\n  w0", "R: [[1, 0, 0]]\n  w0"), "exo.R", "must have r = 2 columns");
  ExpectError(Edited("w0: [0, 0.1]", "w0: [0]"), "exo.w0", "expected r = 2 numbers");
  ExpectError(Edited("  id: 0\n  S:", "  id: 3\n  S:"), "exo.id", "the id of a vehicle");
  ExpectError(Edited("  id: 0\n  S:", "  id: 0\n  T: 1\n  S:"), "exo.T", "unknown field");
  // Output dimension mismatch: a vehicle model with two outputs against v = R w of one.
  ExpectError(Edited("    C: [[0, 0, 1, 0]]\n  sentry_even", "    C: [[0, 0, 1, 0], [0, 0, 0, 1]]\n  sentry_even"),
              "models.sentry_odd.C", "every vehicle exchanges an output of the exo-system's dimension");
}

TEST(Ch6Scenario, ExoNodeRootsTheGraph) {
  ExpectError(Edited("edges: [[0, 1], ", "edges: [[1, 0], [0, 1], "), "topology.edges[0]", "exo node 0 listens to no one");
  ExpectError(Edited("edges: [[0, 1], ", "edges: ["), "topology",
              "has no spanning tree rooted at the exo node 0: it cannot reach vehicle(s) 1, 2, 3, 4, 5, 6");
  // One graph only: a switching topology is refused for this method.
  const std::string edges =
      "  edges: [[0, 1], [5, 1], [1, 2], [4, 2], [2, 3], [4, 3], [2, 4], [5, 4], [4, 5], [6, 5], [1, 6], [3, 6], [5, 6]]";
  ExpectError(Edited(edges, "  graphs:\n    G1: {edges: [[0, 1], [1, 2], [2, 3], [3, 4], [4, 5], [5, 6]]}\n  schedule: [[0, G1]]"),
              "topology.graphs", "takes one graph");
  ExpectError(Edited("[1, 6], [3, 6], [5, 6]]", "[1, 6], [3, 6], [5, 6], [0, 7]]"), "topology.edges[13]", "names vehicle 7");
}

TEST(Ch6Scenario, MethodAndExoGoTogether) {
  const std::string lf = std::string(FDIR_SCENARIO_DIR) + "/ch3_leader_follower.yaml";
  std::string text = testing::ReadFile(lf);
  text += "exo: {S: [[0]], R: [[1]], w0: [0]}\n";
  ExpectError(text, "exo", "only method ch6_output_regulation takes an exo-system");
  ExpectError(Edited("{id: 1, model: sentry_odd", "{id: 1, role: leader, model: sentry_odd"), "vehicles", "has no leader vehicle");
  ExpectError(Edited("  R: 0.01\n", "  R: 0.01\n  reconfiguration: local\n"), "design.reconfiguration", "drop this field");
}

TEST(Ch6Scenario, DesignCh6FieldsAreValidatedByName) {
  const std::string ch6 = "ch6: {q: 0.01, eta1: 1.01, cost_scale: 1.0e-4, kappa: 0.1156, Bc2: [[0], [1]], observer_lmi: corrected}";
  auto with = [&](const std::string& c) { return Edited(ch6, c); };
  ExpectError(with("ch6: {q: 0}"), "design.ch6.q", "must be > 0");
  ExpectError(with("ch6: {eta1: -1}"), "design.ch6.eta1", "must be > 0");
  ExpectError(with("ch6: {cost_scale: 2}"), "design.ch6.cost_scale", "must be in (0, 1]");
  ExpectError(with("ch6: {kappa: -0.1}"), "design.ch6.kappa", "must be > 0 or auto");
  ExpectError(with("ch6: {kappa: 0.2, kappa_factor: 2}"), "design.ch6.kappa_factor", "only used with kappa: auto");
  ExpectError(with("ch6: {kappa: auto, kappa_factor: 0.5}"), "design.ch6.kappa_factor", "must be >= 1");
  ExpectError(with("ch6: {Bc2: [[0, 1]]}"), "design.ch6.Bc2", "must be r x m = 2 x 1");
  ExpectError(with("ch6: {Bc2: [[1], [0]]}"), "design.ch6.Bc2", "not controllable");
  ExpectError(with("ch6: {observer_lmi: literal}"), "design.ch6.observer_lmi", "expected corrected or thesis");
  ExpectError(with("ch6: {eta: 1}"), "design.ch6.eta", "unknown field");
  const Scenario s = ParseScenario(with("ch6: {kappa: auto, observer_lmi: thesis}"), "test.yaml");
  EXPECT_FALSE(s.design.ch6->kappa.has_value());
  EXPECT_TRUE(s.design.ch6->thesis_observer_lmi);
  EXPECT_DOUBLE_EQ(s.design.ch6->kappa_factor, 2.0);
  // ch6 data under another method, and Q of the wrong (output) size.
  ExpectError(testing::EditedFile(std::string(FDIR_SCENARIO_DIR) + "/ch3_leader_follower.yaml", "design:\n", "design:\n  ch6: {q: 1}\n"),
              "design.ch6", "only method ch6_output_regulation takes ch6 design data");
  ExpectError(Edited("  Q: 1\n", "  Q: [[1, 0], [0, 1]]\n"), "design.Q", "must be 1 x 1");
}

}  // namespace
}  // namespace fdir::scenario
