// fdir_design on the chapter-4 scenarios: the healthy design, a vehicle's re-design and the Cases
// I-V analysis as printed, with the key properties re-checked from the printed matrices and the
// scenario file (not from the design library), and bad requests refused with the reason.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <nlohmann/json.hpp>

#include "fdir/design_tool/design_report.h"
#include "fdir/scenario/scenario.h"

namespace fdir::design_tool {
namespace {

using Eigen::MatrixXd;
using nlohmann::json;

const std::string kDir = std::string(FDIR_SCENARIO_DIR) + "/ch4/";

struct ToolRun {
  int code = -1;
  std::string out, err;
  json j;
};

ToolRun Tool(std::vector<std::string> args) {
  std::ostringstream out, err;
  ToolRun r;
  r.code = RunDesignTool(args, out, err);
  r.out = out.str();
  r.err = err.str();
  r.j = json::parse(r.out, nullptr, false);
  return r;
}

MatrixXd Matrix(const json& rows) {
  MatrixXd M(static_cast<Eigen::Index>(rows.size()), static_cast<Eigen::Index>(rows[0].size()));
  for (size_t i = 0; i < rows.size(); ++i)
    for (size_t k = 0; k < rows[i].size(); ++k) M(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(k)) = rows[i][k].get<double>();
  return M;
}

double MaxRealEig(const MatrixXd& M) { return Eigen::EigenSolver<MatrixXd>(M, false).eigenvalues().real().maxCoeff(); }

TEST(FdirDesignCh4, HealthyDesignIsCertifiedAtTheScenarioPeriod) {
  const ToolRun r = Tool({kDir + "s2_reconfiguration.yaml", "--json"});
  ASSERT_EQ(r.code, 0) << r.err;
  const json& h = r.j["healthy"];
  EXPECT_EQ(r.j["status"], "certified");
  const auto s = scenario::LoadScenario(kDir + "s2_reconfiguration.yaml");
  const auto& m = s.ModelOf(1);
  const MatrixXd P = Matrix(h["P"]), K = Matrix(h["K"]), K1 = Matrix(h["K1"]);
  EXPECT_NEAR((K + m.B.transpose() * P).norm(), 0.0, 1e-12);
  EXPECT_LT(MaxRealEig(m.A + m.B * K1), 0.0);
  EXPECT_LT(h["certificate"]["riccati_inequality_max_eig"].get<double>(), 0.0);
  // u0M from the mission is just above the cruise thrust at 1.5 m/s times the margin 1.2.
  EXPECT_GT(h["u0_bound"].get<double>(), 1.2 * 1.5 * 22.78);
  EXPECT_LT(h["max_control_period"].get<double>(), 0.02);
  EXPECT_GT(h["max_control_period"].get<double>(), 0.01);
}

TEST(FdirDesignCh4, ReDesignOfVehicle2FromTheScenarioFaults) {
  const ToolRun r = Tool({kDir + "s2_reconfiguration.yaml", "--vehicle", "2", "--json"});
  ASSERT_EQ(r.code, 0) << r.err;
  const json& rc = r.j["reconfiguration"];
  EXPECT_EQ(rc["status"], "ok");
  EXPECT_TRUE(rc["applied"].get<bool>());
  EXPECT_EQ(rc["working"], json({1, 3, 4}));
  EXPECT_EQ(rc["stuck"], json({2}));
  EXPECT_EQ(rc["v_star_dimension"], 3);
  EXPECT_NEAR(rc["alpha"].get<double>(), 884.0, 9.0);
  // Recheck from the file: A + B(:, R) diag(0.7, 1, 1) K1r is Hurwitz, and B_r K2r = B.
  const auto s = scenario::LoadScenario(kDir + "s2_reconfiguration.yaml");
  const auto& m = s.ModelOf(2);
  MatrixXd Br(4, 3);
  Br << 0.7 * m.B.col(0), m.B.col(2), m.B.col(3);
  EXPECT_LT(MaxRealEig(m.A + Br * Matrix(rc["K1r"])), -0.5);
  EXPECT_NEAR((Br * Matrix(rc["K2r"]) - m.B).norm(), 0.0, 1e-9);
  EXPECT_NEAR(r.j["unreconfigured_max_real"].get<double>(), 0.111, 2e-3);
}

TEST(FdirDesignCh4, AnalysisOfScenario3) {
  const ToolRun r = Tool({kDir + "s3_wrong_estimates.yaml", "--vehicle", "2", "--analyse", "--json"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.j["faults"][0]["effectiveness"], 0.6);  // the estimate is designed with
  EXPECT_EQ(r.j["truth"][0]["effectiveness"], 0.7);   // the truth is analysed against
  const json& a = r.j["analysis"];
  EXPECT_LT(a["case_I"]["max_real"].get<double>(), 0.0);
  EXPECT_TRUE(a["case_II"]["exact_matching"].get<bool>());
  // Wrong estimates leave a constant surge offset (Case III), small against the 1 m/s cruise.
  const double rel = a["case_III"]["relative_output_offset"].get<double>();
  EXPECT_GT(std::abs(rel), 1e-5);
  EXPECT_LT(std::abs(rel), 0.1);
  EXPECT_GT(a["case_IV"]["epsilon_bar"].get<double>(), 0.0);
  EXPECT_GT(a["case_IV"]["epsilon_bar_sigma_min"].get<double>(), a["case_IV"]["epsilon_bar"].get<double>());
  EXPECT_TRUE(a["case_V"]["reached"].get<bool>());
  ASSERT_EQ(a["gamma_sweep"].size(), 1u);
  EXPECT_EQ(a["gamma_sweep"][0]["actuator"], 1);
  EXPECT_EQ(a["gamma_sweep"][0]["points"].size(), 96u);
  EXPECT_LE(a["gamma_sweep"][0]["stable_low"].get<double>(), 0.6);
  EXPECT_GE(a["gamma_sweep"][0]["stable_high"].get<double>(), 0.87);
}

TEST(FdirDesignCh4, FaultOnTheCommandLineOverridesTheScenario) {
  const ToolRun r = Tool({kDir + "s2_reconfiguration.yaml", "--vehicle", "3", "--fault", "actuator=4,type=outage", "--json"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.j["reconfiguration"]["outage"], json({4}));
  EXPECT_TRUE(r.j["reconfiguration"]["certified"].get<bool>());
}

TEST(FdirDesignCh4, RefusalsNameTheReason) {
  // Every thruster out: invalid report, the law in force is kept (exit 3, JSON printed).
  ToolRun r = Tool({kDir + "s2_reconfiguration.yaml", "--vehicle", "1", "--fault", "actuator=1,type=outage", "--fault",
                    "actuator=2,type=outage", "--fault", "actuator=3,type=outage", "--fault", "actuator=4,type=outage", "--json"});
  EXPECT_EQ(r.code, 3);
  EXPECT_EQ(r.j["status"], "uncertified");
  EXPECT_NE(r.j["message"].get<std::string>().find("kept"), std::string::npos) << r.out;
  // --analyse needs a vehicle, and a chapter-4 scenario.
  r = Tool({kDir + "s2_reconfiguration.yaml", "--analyse"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--vehicle"), std::string::npos) << r.err;
  r = Tool({std::string(FDIR_SCENARIO_DIR) + "/ch3_leader_follower.yaml", "--vehicle", "1", "--analyse"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("chapter-4"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace fdir::design_tool
