// Scenario validation: every bad input gives one error naming the field.
#include <cmath>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "fdir/scenario/scenario.h"
#include "scenario_text.h"

namespace fdir::scenario {
namespace {

using testing::ExpectError;

const std::string kDefault = std::string(FDIR_SCENARIO_DIR) + "/ch3_leader_follower.yaml";

// The default scenario with one substring replaced.
std::string Edited(const std::string& from, const std::string& to) { return testing::EditedFile(kDefault, from, to); }

TEST(Scenario, DefaultScenarioLoads) {
  const Scenario s = LoadScenario(kDefault);
  EXPECT_EQ(s.name, "ch3-leader-follower");
  EXPECT_EQ(s.vehicles.size(), 7u);
  EXPECT_EQ(s.LeaderId(), 0);
  EXPECT_EQ(s.timing.Steps(), 20000);
  const Model& m = s.ModelOf(3);
  EXPECT_EQ(m.n(), 4);
  EXPECT_EQ(m.m(), 2);
  EXPECT_DOUBLE_EQ(m.A(1, 1), -0.35);  // the sign the PDF lost
  EXPECT_EQ(s.topology.edges.size(), 9u);
  EXPECT_TRUE(s.design.Q.isApprox(100 * Eigen::MatrixXd::Identity(4, 4)));
  EXPECT_DOUBLE_EQ(s.reference->Evaluate(200)(0), 525.0);  // trapezoid ramp midpoint
  EXPECT_DOUBLE_EQ(s.reference->Evaluate(5000)(0), 500.0);
}

TEST(Scenario, LeaderlessScenarioLoads) {
  const Scenario s = LoadScenario(std::string(FDIR_SCENARIO_DIR) + "/ch3_leaderless.yaml");
  EXPECT_FALSE(s.LeaderId().has_value());
  EXPECT_EQ(s.FollowerIds().size(), 6u);
}

// Issue 14 item 4: actuator limits per model.
TEST(Scenario, ActuatorLimits) {
  EXPECT_EQ(LoadScenario(kDefault).ModelOf(3).u_max.size(), 0);  // not given: no limits
  const Scenario s = LoadScenario(std::string(FDIR_SCENARIO_DIR) + "/ch3_limited_planes.yaml");
  ASSERT_EQ(s.ModelOf(3).u_max.size(), 2);
  EXPECT_DOUBLE_EQ(s.ModelOf(3).u_max(0), 0.5);
  EXPECT_DOUBLE_EQ(s.ModelOf(3).u_max(1), 0.5);
  const std::string c = "    C: [[0, 0, 1, 0]]";
  ExpectError(Edited(c, c + "\n    u_max: [0.5]"), "models.sentry_diving.u_max", "m = 2 entries");
  ExpectError(Edited(c, c + "\n    u_max: [0.5, 0]"), "models.sentry_diving.u_max[1]", "> 0");
  ExpectError(Edited(c, c + "\n    u_max: [-1, 1]"), "models.sentry_diving.u_max[0]", "got -1");
}

// Issue 14 item 2: the team certificate's knobs (docs/scenario-format.md, design.team_certificate).
TEST(Scenario, TeamCertificateDesign) {
  const Scenario d = LoadScenario(kDefault);
  EXPECT_EQ(d.design.team_certificate.min_decay, 1e-6);
  EXPECT_FALSE(d.design.team_certificate.gain_bound);
  EXPECT_EQ(d.design.team_certificate.retune_limit, 3.0);
  const std::string r = "  R: identity";
  const Scenario s = ParseScenario(Edited(r, r + "\n  team_certificate: {min_decay: 0.12, gain_bound: 1.6, retune_limit: 2}"));
  EXPECT_EQ(s.design.team_certificate.min_decay, 0.12);
  EXPECT_EQ(*s.design.team_certificate.gain_bound, 1.6);
  EXPECT_EQ(s.design.team_certificate.retune_limit, 2.0);
  using Stuck = TeamCertificateDesign::StuckCompensation;
  EXPECT_EQ(d.design.team_certificate.stuck_compensation, Stuck::kChoose);
  EXPECT_EQ(ParseScenario(Edited(r, r + "\n  team_certificate: {stuck_compensation: never}")).design.team_certificate.stuck_compensation,
            Stuck::kNever);
  EXPECT_EQ(ParseScenario(Edited(r, r + "\n  team_certificate: {stuck_compensation: always}")).design.team_certificate.stuck_compensation,
            Stuck::kAlways);
  ExpectError(Edited(r, r + "\n  team_certificate: {stuck_compensation: sometimes}"), "design.team_certificate.stuck_compensation",
              "got 'sometimes'");
  ExpectError(Edited(r, r + "\n  team_certificate: {min_decay: -1}"), "design.team_certificate.min_decay", "got -1");
  ExpectError(Edited(r, r + "\n  team_certificate: {gain_bound: 0}"), "design.team_certificate.gain_bound", "> 0");
  ExpectError(Edited(r, r + "\n  team_certificate: {retune: 2}"), "design.team_certificate.retune", "unknown field");
}

TEST(Scenario, UnknownFieldIsNamed) {
  ExpectError(Edited("  control_period: 0.05", "  control_period: 0.05\n  contrl_period: 0.05"), "timing.contrl_period",
              "unknown field");
  ExpectError(Edited("name: ch3-leader-follower", "name: x\nnmae: y"), "nmae", "unknown field");
}

// The name reaches plot titles and file names: anything outside [A-Za-z0-9_.-] is refused, naming the field.
TEST(Scenario, NameIsRestrictedToASafeCharacterSet) {
  for (const std::string& bad : std::vector<std::string>{"\"a';x=system('id>PWNED_BY_SCENARIO');#\"", "\"a b\"", "\"a/b\"", "\"..\"", "\".hidden\"",
                                "\"a`id`\"", "\"a@b\"", "\"a$(id)\"", "\"a\\nb\"", "\"\"", std::string(65, 'x')})
    ExpectError(Edited("name: ch3-leader-follower", "name: " + bad), "name", "[A-Za-z0-9_.-]");
  EXPECT_NO_THROW(ParseScenario(testing::ReadFile(kDefault)));
  const std::string ok = "A-z_0.9" + std::string(57, 'x');
  EXPECT_EQ(ParseScenario(testing::EditedFile(kDefault, "name: ch3-leader-follower", "name: " + ok)).name, ok);
}

// Issue 13: a design file stays inside the scenario's folder.
TEST(Scenario, DesignFileStaysInsideTheScenarioFolder) {
  const std::string ch5 = std::string(FDIR_SCENARIO_DIR) + "/ch5/ch5_A.yaml";
  const std::string from = "design_file: ch5.hull.design.json";
  for (const std::string bad : {"/etc/passwd", "../x.json", "a/../../x.json", "..", ".", "./", "a/.."})
    ExpectError(testing::EditedFile(ch5, from, "design_file: '" + bad + "'"), "design.ch5.design_file", "'" + bad + "'");
  EXPECT_EQ(ParseScenario(testing::EditedFile(ch5, from, "design_file: sub/../d.json")).design.ch5->design_file, "d.json");
  EXPECT_EQ(LoadScenario(ch5).design.ch5->design_file, std::string(FDIR_SCENARIO_DIR) + "/ch5/ch5.hull.design.json");
}

TEST(Scenario, ResolveInsideRefusesLinksOutOfTheFolder) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::path(::testing::TempDir()) / "resolve_inside_test";
  fs::remove_all(dir);
  fs::create_directories(dir / "in");
  fs::create_symlink(fs::temp_directory_path(), dir / "in" / "out_link");
  EXPECT_EQ(ResolveInside((dir / "in").string(), "a/b.json", "f"), (dir / "in" / "a" / "b.json").string());
  try {
    ResolveInside((dir / "in").string(), "out_link/x.json", "security.folder");
    ADD_FAILURE() << "followed a link out of the folder";
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.field(), "security.folder");
    EXPECT_NE(std::string(e.what()).find("symbolic link"), std::string::npos) << e.what();
  }
  EXPECT_THROW(ResolveInside((dir / "in").string(), "../in2/x", "f"), ScenarioError);
  fs::remove_all(dir);
}

// Found by fuzz_graph_switch: a time from a message (NaN, infinite, huge) maps to a step without UB.
TEST(Scenario, StepAtSaturatesTimesFromMessages) {
  Timing timing;
  timing.control_period = 0.05;
  EXPECT_EQ(timing.StepAt(100.0), 2000);
  EXPECT_EQ(timing.StepAt(-3.0), 0);
  EXPECT_EQ(timing.StepAt(std::nan("")), 0);
  EXPECT_EQ(timing.StepAt(-INFINITY), 0);
  EXPECT_EQ(timing.StepAt(INFINITY), std::numeric_limits<long>::max() / 2);
  EXPECT_EQ(timing.StepAt(1e300), std::numeric_limits<long>::max() / 2);
}

// Found by fuzz_scenario: a key holding a NUL byte is refused with a ScenarioError naming it (the
// re-thrown error used to cut what() at the NUL and throw std::out_of_range).
TEST(Scenario, FieldNamesWithNulBytesAreReported) {
  const std::string key("ab\0cd", 5);
  try {
    ParseScenario(Edited("  control_period: 0.05", "  control_period: 0.05\n  \"ab\\0cd\": 1"), "test.yaml");
    ADD_FAILURE() << "accepted an unknown field";
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.field(), "test.yaml: timing." + key);
    EXPECT_NE(e.problem().find("unknown field"), std::string::npos) << e.problem();
  }
}

TEST(Scenario, MissingRequiredField) {
  ExpectError(Edited("  duration: 1000.0\n", ""), "timing.duration", "missing");
}

TEST(Scenario, ANotSquare) {
  ExpectError(Edited("[0, 1, 0, 0]]\n    B:", "[0, 1, 0]]\n    B:"), "models.sentry_diving.A[3]", "has 3 entries");
  ExpectError(Edited(", [0, 1, 0, 0]]\n    B:", "]\n    B:"), "models.sentry_diving.A", "square");
}

TEST(Scenario, BWrongRows) {
  ExpectError(Edited("[0, 0], [0, 0]]", "[0, 0]]"), "models.sentry_diving.B", "n = 4 rows");
}

TEST(Scenario, X0WrongLength) {
  ExpectError(Edited("x0: [2, 0, 450, -1]", "x0: [2, 0, 450]"), "vehicles[1].x0", "expected 4 numbers");
}

TEST(Scenario, NonFiniteNumbers) {
  ExpectError(Edited("x0: [2, 0, 450, -1]", "x0: [2, .nan, 450, -1]"), "vehicles[1].x0[1]", "finite");
  ExpectError(Edited("control_period: 0.05", "control_period: .inf"), "timing.control_period", "finite");
  ExpectError(Edited("[-0.51, 0.56", "[.nan, 0.56"), "models.sentry_diving.A[0][0]", "finite");
  ExpectError(Edited("control_period: 0.05", "control_period: fast"), "timing.control_period", "expected a number");
}

TEST(Scenario, NoSpanningTreeFromLeader) {
  // Without [0, 3] and [0, 6] the leader reaches no one.
  ExpectError(Edited("[[0, 3], [0, 6], ", "["), "topology", "no spanning tree rooted at the leader");
  // Follower 5 hangs only on 3; removing that edge isolates it.
  ExpectError(Edited(", [3, 5]]", "]"), "topology", "vehicle(s) 5");
}

TEST(Scenario, UnknownVehicleIds) {
  ExpectError(Edited("[3, 5]]", "[3, 9]]"), "topology.edges[8]", "vehicle 9");
  ExpectError(Edited("fdi:\n", "faults:\n  - {t: 200, vehicle: 12, actuator: 1, type: outage}\nfdi:\n"), "faults[0].vehicle",
              "no vehicle with id 12");
}

TEST(Scenario, BadFaults) {
  auto with_fault = [](const std::string& fault) { return Edited("fdi:\n", "faults:\n  - " + fault + "\nfdi:\n"); };
  ExpectError(with_fault("{t: 200, vehicle: 1, actuator: 3, type: outage}"), "faults[0].actuator", "1..2");
  ExpectError(with_fault("{t: 200, vehicle: 1, actuator: 1, type: loe, effectiveness: 1.5}"), "faults[0].effectiveness",
              "(0, 1]");
  ExpectError(with_fault("{t: 200, vehicle: 1, actuator: 1, type: loe}"), "faults[0].effectiveness", "needs");
  ExpectError(with_fault("{t: 200, vehicle: 1, actuator: 1, type: broken}"), "faults[0].type", "not a fault type");
  ExpectError(with_fault("{t: 2000, vehicle: 1, actuator: 1, type: outage}"), "faults[0].t", "mission");
  ExpectError(with_fault("{t: 20, vehicle: 1, actuator: 1, type: stuck, value: .nan}"), "faults[0].value", "finite");
  ExpectError(with_fault("{t: 20, vehicle: 1, actuator: 1, type: outage, delay: -1}"), "faults[0].delay", ">= 0");
  EXPECT_NO_THROW(ParseScenario(with_fault("{t: 20, vehicle: 1, actuator: 2, type: stuck, value: 1.0}")));
  EXPECT_EQ(ParseScenario(with_fault("{t: 20, vehicle: 1, actuator: 2, type: outage, delay: 1}")).faults[0].delay, 1.0);
}

TEST(Scenario, BadWeightsAndModes) {
  ExpectError(Edited("R: identity", "R: [[1, 0.1], [0.1, 1]]"), "design.R", "diagonal");
  ExpectError(Edited("Q: 100", "Q: [[1, 0], [0, 1]]"), "design.Q", "4 x 4");
  ExpectError(Edited("Q: 100", "Q: -1"), "design.Q", "> 0");
  ExpectError(Edited("mode: lockstep", "mode: fast"), "timing.mode", "lockstep or realtime");
  ExpectError(Edited("mode: lockstep", "mode: lockstep\n  max_warp: 0"), "timing.max_warp", "> 0");
  ExpectError(Edited("mode: lockstep", "mode: lockstep\n  max_warp: .nan"), "timing.max_warp", "finite");
  EXPECT_EQ(LoadScenario(kDefault).timing.max_warp, 0.0);  // unlimited by default
  ExpectError(Edited("method: ch3_cost", "method: ch9"), "design.method", "not a design method");
}

TEST(Scenario, DirectedEdgeIntoLeaderIsAnError) {
  ExpectError(Edited("directed: false\n  edges: [[0, 3]", "directed: true\n  edges: [[3, 0], [0, 3]"), "topology.edges[0]",
              "listens to no one");
}

TEST(Scenario, UnreadableFileAndInvalidYaml) {
  EXPECT_THROW(LoadScenario("/nonexistent/scenario.yaml"), ScenarioError);
  ExpectError("name: [unclosed", "(yaml)", "YAML");
}

}  // namespace
}  // namespace fdir::scenario
