// Chapter-4 scenarios (design.method ch4_hinf, design.ch4): the section-4.3 files load with the
// values the thesis gives, and every bad field is named.
#include <string>

#include <gtest/gtest.h>

#include "fdir/scenario/scenario.h"
#include "scenario_text.h"

namespace fdir::scenario {
namespace {

using testing::ExpectError;

const std::string kDir = std::string(FDIR_SCENARIO_DIR) + "/ch4/";
const std::string kS2 = kDir + "s2_reconfiguration.yaml";

std::string Edited(const std::string& from, const std::string& to) { return testing::EditedFile(kS2, from, to); }

std::string Replaced(std::string text, const std::string& from, const std::string& to) {
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << "test bug: '" << from << "' not in the text";
  return at == std::string::npos ? text : text.replace(at, from.size(), to);
}

TEST(Ch4Scenario, Scenario2Loads) {
  const Scenario s = LoadScenario(kS2);
  EXPECT_EQ(s.design.method, "ch4_hinf");
  ASSERT_TRUE(s.design.ch4.has_value());
  const Ch4Design& d = *s.design.ch4;
  EXPECT_EQ(d.coupling, Ch4Design::Coupling::kClosedForm);
  EXPECT_EQ(d.c3, 1e6);
  EXPECT_EQ(d.gamma, 0.0);
  EXPECT_EQ(d.gamma_factor, 1.5);
  EXPECT_EQ(d.u0_margin, 1.2);
  EXPECT_TRUE(d.reconfigure);
  EXPECT_TRUE(d.regularise);
  EXPECT_EQ(d.sigma_u, 1000.0);
  EXPECT_EQ(d.envelope.size(), 4);
  EXPECT_TRUE(d.estimates.empty());
  const Model& m = s.ModelOf(2);
  EXPECT_EQ(m.n(), 4);
  EXPECT_EQ(m.m(), 4);
  EXPECT_EQ(m.Bw.cols(), 1);
  EXPECT_DOUBLE_EQ(m.Bw(2, 0), 0.03);
  EXPECT_DOUBLE_EQ(m.B(2, 1), -0.49e-3);
  EXPECT_EQ(m.B.col(0), m.B.col(2));  // thrusters 1 and 3 cannot be told apart
  EXPECT_EQ(s.timing.control_period, 0.01);
  EXPECT_EQ(s.faults.size(), 3u);
  EXPECT_EQ(s.fdi.delay, 5.0);  // t_r = 30 s
  EXPECT_EQ(s.disturbance.current_intensity, 4e-4);
  EXPECT_DOUBLE_EQ(s.reference->Evaluate(60)(0), 1.5);
}

TEST(Ch4Scenario, Scenarios1And3DifferOnlyInTheirPoint) {
  const Scenario s1 = LoadScenario(kDir + "s1_no_reconfiguration.yaml");
  EXPECT_FALSE(s1.design.ch4->reconfigure);
  const Scenario s3 = LoadScenario(kDir + "s3_wrong_estimates.yaml");
  EXPECT_TRUE(s3.design.ch4->reconfigure);
  ASSERT_EQ(s3.design.ch4->estimates.size(), 2u);
  EXPECT_EQ(s3.design.ch4->estimates[0].vehicle, 2);
  EXPECT_EQ(*s3.design.ch4->estimates[0].effectiveness, 0.6);
  EXPECT_FALSE(s3.design.ch4->estimates[0].value.has_value());
  EXPECT_EQ(*s3.design.ch4->estimates[1].value, 0.9);
}

TEST(Ch4Scenario, DefaultsWithoutACh4Section) {
  const Scenario s = ParseScenario(testing::ReadFile(kS2).substr(0, testing::ReadFile(kS2).find("  ch4:")) +
                                   testing::ReadFile(kS2).substr(testing::ReadFile(kS2).find("faults:")));
  ASSERT_TRUE(s.design.ch4.has_value());
  EXPECT_EQ(s.design.ch4->c3, 1e6);
  EXPECT_EQ(s.design.ch4->layer_epsilon, 0.01);
  EXPECT_EQ(s.design.ch4->envelope.size(), 0);
}

TEST(Ch4Scenario, ModelChecks) {
  ExpectError(Edited("    Bw: [[0.023], [0.017], [0.03], [0]]\n", ""), "models.sentry_speed_heading.Bw", "required with method ch4_hinf");
  ExpectError(Edited("Bw: [[0.023], [0.017], [0.03], [0]]", "Bw: [[0.88e-3], [0], [0], [0]]"),
              "models.sentry_speed_heading.Bw", "Im B");
  ExpectError(Edited(", [4, 5]]", "]"), "topology", "5");  // follower 5 hears no one: no spanning tree
  ExpectError(Replaced(Edited("  - {id: 5, model: sentry_speed_heading, x0: [0.2, 0, 0, 0.1]}\n",
                              "  - {id: 5, model: other, x0: [0.2, 0, 0, 0.1]}\n"),
                       "vehicles:\n", "  other:\n    A: [[-0.0401, 0, 0, 0], [0, -0.709, -0.648, 0], [0, -1.770, 1.414, 0], [0, 0, 1.00, 0]]\n"
                                           "    B: [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]\n    Bw: [[1], [0], [0], [0]]\nvehicles:\n"),
              "vehicles", "identical agents");
}

TEST(Ch4Scenario, BadFieldsAreNamed) {
  ExpectError(Edited("coupling: closed_form", "coupling: lp"), "design.ch4.coupling", "closed_form or sdp");
  ExpectError(Edited("c3: 1.0e6", "c3: 0"), "design.ch4.c3", "must be > 0");
  ExpectError(Edited("epsilon_Q: 0.05", "epsilon_Q: -1"), "design.ch4.epsilon_Q", "must be > 0");
  ExpectError(Edited("gamma_factor: 1.5", "gamma_factor: 1.0"), "design.ch4.gamma_factor", "must be > 1");
  ExpectError(Edited("u0_margin: 1.2", "u0_margin: 0.5"), "design.ch4.u0_margin", "must be >= 1");
  ExpectError(Edited("delta0: 0.05", "delta0: 0"), "design.ch4.delta0", "must be > 0");
  ExpectError(Edited("layer_epsilon: 0.01", "layer_epsilon: -0.01"), "design.ch4.layer_epsilon", "must be >= 0");
  ExpectError(Edited("reconfigure: true", "reconfigure: maybe"), "design.ch4.reconfigure", "true or false");
  ExpectError(Edited("sigma_u: 1000", "sigma_u: 0"), "design.ch4.lmi.sigma_u", "must be > 0");
  ExpectError(Edited("regularise: true", "regularise: false"), "design.ch4.lmi.sigma_u", "only the regularised LMI");
  ExpectError(Edited("gain_bound: 1", "y_b: 1"), "design.ch4.lmi.y_b", "unknown field");
  ExpectError(Edited("envelope: [3.0, 1.0, 1.0, 3.14]", "envelope: [3.0, 1.0]"), "design.ch4.envelope", "expected n = 4");
  ExpectError(Edited("envelope: [3.0, 1.0, 1.0, 3.14]", "envelope: [3.0, 1.0, 0, 3.14]"), "design.ch4.envelope", "> 0");
  ExpectError(Edited("    gamma_factor: 1.5", "    gamma_factor: 1.5\n    gama: 0.2"), "design.ch4.gama", "unknown field");
  ExpectError(Edited("    gamma_factor: 1.5", "    gamma_factor: 1.5\n    gamma: -0.2"), "design.ch4.gamma", "must be > 0");
  ExpectError(Edited("method: ch4_hinf", "method: ch3_cost"), "design.ch4", "only method ch4_hinf");
}

TEST(Ch4Scenario, EstimatesMustNameAFaultOfTheirType) {
  auto with = [](const std::string& estimate) {
    return Edited("    envelope: [3.0, 1.0, 1.0, 3.14]\n", "    envelope: [3.0, 1.0, 1.0, 3.14]\n    estimates: [" + estimate + "]\n");
  };
  EXPECT_NO_THROW(ParseScenario(with("{vehicle: 2, actuator: 1, effectiveness: 0.6}")));
  ExpectError(with("{vehicle: 3, actuator: 1, effectiveness: 0.6}"), "design.ch4.estimates[0]", "no fault of vehicle 3");
  ExpectError(with("{vehicle: 2, actuator: 2, effectiveness: 0.6}"), "design.ch4.estimates[0].effectiveness", "not loe");
  ExpectError(with("{vehicle: 1, actuator: 2, value: 0.6}"), "design.ch4.estimates[0].value", "not stuck");
  ExpectError(with("{vehicle: 2, actuator: 1, effectiveness: 1.6}"), "design.ch4.estimates[0].effectiveness", "(0, 1]");
  ExpectError(with("{vehicle: 2, actuator: 1}"), "design.ch4.estimates[0]", "needs effectiveness");
  ExpectError(with("{vehicle: 2, actuator: 1, effectiveness: 0.6, value: 1}"), "design.ch4.estimates[0]", "not both");
  ExpectError(with("{vehicle: 2, actuator: 1, effectiveness: 0.6}, {vehicle: 2, actuator: 1, effectiveness: 0.5}"),
              "design.ch4.estimates[1]", "a second estimate");
}

}  // namespace
}  // namespace fdir::scenario
