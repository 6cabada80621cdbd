// fdir_design on chapter-6 scenarios: the printed gains are checked against what they must satisfy,
// recomputed here from the scenario file (the closed-loop spectrum from the printed gains, the
// sign-corrected observer LMI at the printed X_2, B_c^1 = mu X_2^-1 C'), and the refusals exit
// with their status and reason.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <nlohmann/json.hpp>

#include "fdir/design_tool/design_report.h"
#include "fdir/runtime/exit_codes.h"
#include "fdir/design_tool/design_request.h"
#include "fdir/scenario/scenario.h"

namespace fdir::design_tool {
namespace {

using Eigen::MatrixXd;
using nlohmann::json;

const std::string kDir = std::string(FDIR_SCENARIO_DIR) + "/ch6/";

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
  MatrixXd M(static_cast<Eigen::Index>(rows.size()), static_cast<Eigen::Index>(rows.at(0).size()));
  for (Eigen::Index i = 0; i < M.rows(); ++i)
    for (Eigen::Index k = 0; k < M.cols(); ++k) M(i, k) = rows.at(i).at(k).get<double>();
  return M;
}

// The team closed loop [x_i; x_ci] built from the printed gains and the scenario's own matrices.
MatrixXd ClosedLoopFromReport(const scenario::Scenario& s, const json& vehicles) {
  const std::vector<int> ids = s.VehicleIds();
  const int N = static_cast<int>(ids.size()), r = 2;
  MatrixXd LL = MatrixXd::Zero(N, N);
  auto index = [&](int id) { return static_cast<int>(std::find(ids.begin(), ids.end(), id) - ids.begin()); };
  for (const auto& [from, to] : s.topology.edges) {
    LL(index(to), index(to)) += 1.0;
    if (from != s.exo->id) LL(index(to), index(from)) -= 1.0;
  }
  const int block = 4 + 4 + r;
  MatrixXd M = MatrixXd::Zero(N * block, N * block);
  for (int i = 0; i < N; ++i) {
    const json& v = vehicles.at(i);
    EXPECT_EQ(v["id"].get<int>(), ids[i]);
    const scenario::Model& m = s.ModelOf(ids[i]);
    const MatrixXd Cc1 = Matrix(v["Cc1"]), Cc2 = Matrix(v["Cc2"]), Bc1 = Matrix(v["Bc1"]), Bc2 = Matrix(v["Bc2"]);
    const MatrixXd Br = Matrix(v["Br"]);
    const int o = i * block;
    M.block(o, o, 4, 4) = m.A;
    M.block(o, o + 4, 4, 4) = Br * Cc1;
    M.block(o, o + 8, 4, r) = Br * Cc2;
    M.block(o + 4, o + 4, 4, 4) = m.A + Br * Cc1 - LL(i, i) * Bc1 * m.C;
    M.block(o + 4, o + 8, 4, r) = Br * Cc2;
    M.block(o + 8, o + 8, r, r) = s.exo->S;
    for (int j = 0; j < N; ++j) {
      if (LL(i, j) == 0.0) continue;
      const int oj = j * block;
      const MatrixXd& Cj = s.ModelOf(ids[j]).C;
      M.block(o + 4, oj, 4, 4) += LL(i, j) * Bc1 * Cj;  // B_c^1 e_i
      M.block(o + 8, oj, r, 4) += LL(i, j) * Bc2 * Cj;  // B_c^2 e_i
      if (j != i) M.block(o + 4, oj + 4, 4, 4) -= LL(i, j) * Bc1 * Cj;  // B_c^1 yhat_j
    }
  }
  return M;
}

TEST(Ch6Tool, HealthyDesignIsWhatTheTheoremsAsk) {
  const std::string file = kDir + "ch6_A.yaml";
  const ToolRun r = Tool({file, "--json"});
  ASSERT_EQ(r.code, exit_code::kOk) << r.err;
  ASSERT_FALSE(r.j.is_discarded()) << r.out;
  EXPECT_EQ(r.j["status"], "certified");
  EXPECT_EQ(r.j["mode"], "healthy");
  const scenario::Scenario s = scenario::LoadScenario(file);
  const MatrixXd M = ClosedLoopFromReport(s, r.j["vehicles"]);
  const double margin = Eigen::EigenSolver<MatrixXd>(M).eigenvalues().real().maxCoeff();
  EXPECT_NEAR(margin, r.j["certificate"]["margin"].get<double>(), 1e-7);
  EXPECT_LT(margin, 0.0);
  const double kappa = r.j["kappa"].get<double>();
  for (size_t i = 0; i < 6; ++i) {
    const json& v = r.j["vehicles"][i];
    const scenario::Model& m = s.ModelOf(v["id"].get<int>());
    const MatrixXd X = Matrix(v["X2"]);
    const double eta2 = v["eta2"].get<double>();
    const MatrixXd F = m.A.transpose() * X + X * m.A - kappa * m.C.transpose() * m.C +
                       eta2 * MatrixXd::Identity(4, 4) + 1.01 * X * X;
    EXPECT_LT(Eigen::SelfAdjointEigenSolver<MatrixXd>(0.5 * (F + F.transpose())).eigenvalues().maxCoeff(), 1e-6);
    EXPECT_TRUE(Matrix(v["Bc1"]).isApprox(v["mu"].get<double>() * X.inverse() * m.C.transpose(), 1e-9));
    EXPECT_FALSE(r.j["gershgorin"][i]["holds"].get<bool>());
  }
  EXPECT_TRUE(r.j["sampled"]["certified"].get<bool>());
  EXPECT_LT(r.j["sampled"]["spectral_radius"].get<double>(), 1.0);
}

TEST(Ch6Tool, StuckReDesignIsCertifiedWithItsNeighbours) {
  const ToolRun r = Tool({kDir + "ch6_C_d6.yaml", "--vehicle", "4", "--fault", "actuator=2,type=stuck,value=5", "--json"});
  ASSERT_EQ(r.code, exit_code::kOk) << r.err;
  EXPECT_EQ(r.j["status"], "certified");
  EXPECT_EQ(r.j["members"], json::array({2, 4, 5}));
  const json& v = r.j["vehicles"][0];
  EXPECT_EQ(v["channels"]["usable"], json::array({1}));
  EXPECT_FALSE(v["exact_stuck_compensation"].get<bool>());
  // u^r is the least-squares solution of b^1 u^r = -b^2 * 5: residual orthogonal to b^1.
  const scenario::Scenario s = scenario::LoadScenario(kDir + "ch6_C_d6.yaml");
  const scenario::Model& m = s.ModelOf(4);
  const double ur = v["ur"][0].get<double>();
  EXPECT_NEAR(m.B.col(0).dot(m.B.col(0) * ur + m.B.col(1) * 5.0), 0.0, 1e-12);
  EXPECT_LT(r.j["certificate"]["margin"].get<double>(), 0.0);
  EXPECT_LT(r.j["solve_ms"].get<double>(), 1000.0);
}

TEST(Ch6Tool, TooLongAControlPeriodIsRefusedWithTheReason) {
  std::ifstream in(kDir + "ch6_C_d6.yaml");
  std::stringstream text;
  text << in.rdbuf();
  std::string yaml = text.str();
  yaml.replace(yaml.find("control_period: 0.02"), std::string("control_period: 0.02").size(), "control_period: 0.2");
  const std::string path = ::testing::TempDir() + "/ch6_long_period.yaml";
  std::ofstream(path) << yaml;
  const ToolRun r = Tool({path, "--json"});
  EXPECT_EQ(r.code, exit_code::kUncertified);
  EXPECT_EQ(r.j["status"], "uncertified");
  EXPECT_NE(r.j["reason"].get<std::string>().find("control period h = 0.2 s too long"), std::string::npos);
  EXPECT_NE(r.err.find("shorten the control period"), std::string::npos) << r.err;
  std::remove(path.c_str());
}

TEST(Ch6Tool, ModeAndImpossibleFaultsAreRefused) {
  ToolRun r = Tool({kDir + "ch6_A.yaml", "--vehicle", "2", "--fault", "actuator=1,type=outage", "--mode", "local"});
  EXPECT_EQ(r.code, exit_code::kBadInput);
  EXPECT_NE(r.err.find("--mode"), std::string::npos) << r.err;
  r = Tool({kDir + "ch6_A.yaml", "--vehicle", "2", "--fault", "actuator=1,type=outage", "--fault", "actuator=2,type=outage",
            "--json"});
  EXPECT_EQ(r.code, exit_code::kFailed);
  EXPECT_EQ(r.j["status"], "bad input");
  EXPECT_NE(r.j["reason"].get<std::string>().find("every actuator is lost"), std::string::npos) << r.j["reason"];
}

// The bound (6.38) of each scenario's mission: a bound (corrected >= exact J^f > 0) at both points;
// the thesis' point (x(t_f), X_c(t_f) = 0) does not depend on the report delay, the state reached at
// the report does, and its bound and cost grow with the delay; the printed matrix goes negative.
TEST(Ch6Tool, BoundOfTheMissionHoldsAndGrowsWithTheDelay) {
  const ToolRun a = Tool({kDir + "ch6_A.yaml", "--json"});
  ASSERT_EQ(a.code, exit_code::kOk) << a.err;
  const json& ba = a.j["bound"];
  ASSERT_EQ(ba["status"], "certified") << ba["reason"];
  EXPECT_EQ(ba["t_fault"], 0.0);
  EXPECT_TRUE(ba["reconfigured"].empty());
  EXPECT_EQ(ba["thesis_point"], ba["reached_point"]);  // no fault: both at t = 0 from x0, X_c = 0
  EXPECT_GT(ba["thesis_point"]["exact"].get<double>(), 0.0);
  EXPECT_LE(ba["thesis_point"]["exact"].get<double>(), ba["thesis_point"]["bound"].get<double>());
  EXPECT_LT(ba["thesis_point"]["thesis_bound"].get<double>(), 0.0);
  EXPECT_NE(Tool({kDir + "ch6_A.yaml"}).out.find("bound (6.38), corrected: certified"), std::string::npos);
  const std::vector<std::pair<std::vector<std::string>, std::vector<int>>> groups = {
      {{"B_d3", "B_d7", "B_d10"}, {2, 5}}, {{"C_d6", "C_d12", "C_d17"}, {4, 5}}, {{"D_d2", "D_d12", "D_d20"}, {1, 4, 6}}};
  for (const auto& [names, ids] : groups) {
    double last_bound = 0.0, last_exact = 0.0;
    json first_thesis;
    for (const std::string& name : names) {
      const ToolRun r = Tool({kDir + "ch6_" + name + ".yaml", "--json"});
      ASSERT_EQ(r.code, exit_code::kOk) << name << ": " << r.err;
      const json& b = r.j["bound"];
      ASSERT_EQ(b["status"], "certified") << name << ": " << b["reason"];
      std::vector<int> got = b["reconfigured"].get<std::vector<int>>();
      std::sort(got.begin(), got.end());
      EXPECT_EQ(got, ids) << name;
      EXPECT_EQ(b["t_fault"], 50.0) << name;
      for (const char* point : {"thesis_point", "reached_point"}) {
        EXPECT_GT(b[point]["exact"].get<double>(), 0.0) << name << " " << point;
        EXPECT_LE(b[point]["exact"].get<double>(), b[point]["bound"].get<double>()) << name << " " << point;
      }
      if (first_thesis.is_null()) first_thesis = b["thesis_point"];
      EXPECT_NEAR(b["thesis_point"]["bound"].get<double>(), first_thesis["bound"].get<double>(),
                  1e-6 * first_thesis["bound"].get<double>())
          << name;
      EXPECT_GT(b["reached_point"]["bound"].get<double>(), last_bound) << name;
      EXPECT_GT(b["reached_point"]["exact"].get<double>(), last_exact) << name;
      last_bound = b["reached_point"]["bound"].get<double>();
      last_exact = b["reached_point"]["exact"].get<double>();
    }
  }
  // The printed matrix gives a negative "bound" of a non-negative cost (docs/design/ch6.md §10).
  const ToolRun c = Tool({kDir + "ch6_C_d6.yaml", "--json"});
  EXPECT_LT(c.j["bound"]["thesis_point"]["thesis_bound"].get<double>(), 0.0);
}

}  // namespace
}  // namespace fdir::design_tool
