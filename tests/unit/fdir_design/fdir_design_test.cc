// fdir_design through its library: the printed designs satisfy what the design must satisfy
// (recomputed here from the scenario file, not from the design library), and every bad request
// exits with the documented status and a message naming the field and the value.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <nlohmann/json.hpp>

#include "fdir/design_tool/design_report.h"
#include "fdir/design_tool/design_request.h"
#include "fdir/scenario/scenario.h"
#include "fdir/version.h"

namespace fdir::design_tool {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;
using nlohmann::json;

const std::string kDir = FDIR_SCENARIO_DIR;
const std::string kLF = kDir + "/ch3_leader_follower.yaml";
const std::string kLL = kDir + "/ch3_leaderless.yaml";

struct ToolRun {
  int code = -1;
  std::string out, err;
  json j;  // parsed stdout (null if not JSON)
};

ToolRun Tool(std::vector<std::string> args) {
  std::ostringstream out, err;
  ToolRun r;
  r.code = RunDesignTool(args, out, err);
  r.out = out.str();
  r.err = err.str();
  r.j = json::parse(r.out, nullptr, /*allow_exceptions=*/false);
  return r;
}

MatrixXd Matrix(const json& rows) {
  MatrixXd M(static_cast<Eigen::Index>(rows.size()), static_cast<Eigen::Index>(rows.at(0).size()));
  for (Eigen::Index i = 0; i < M.rows(); ++i)
    for (Eigen::Index k = 0; k < M.cols(); ++k) M(i, k) = rows.at(i).at(k).get<double>();
  return M;
}

VectorXd Vector(const json& v) {
  VectorXd x(static_cast<Eigen::Index>(v.size()));
  for (Eigen::Index i = 0; i < x.size(); ++i) x(i) = v.at(i).get<double>();
  return x;
}

double MaxRealEig(const MatrixXd& M) { return Eigen::EigenSolver<MatrixXd>(M, false).eigenvalues().real().maxCoeff(); }

// The team as the scenario file states it, rebuilt here without the graph library.
struct Team {
  scenario::Scenario s;
  MatrixXd A, B, Q, R;
  std::vector<int> ids;  // followers (LF) / agents (LL), ascending
  MatrixXd L;            // L22 (LF) or L (LL), undirected
  int Index(int id) const { return static_cast<int>(std::find(ids.begin(), ids.end(), id) - ids.begin()); }
};

Team LoadTeam(const std::string& path) {
  Team t;
  t.s = scenario::LoadScenario(path);
  t.A = t.s.ModelOf(t.s.vehicles.front().id).A;
  t.B = t.s.ModelOf(t.s.vehicles.front().id).B;
  t.Q = t.s.design.Q;
  t.R = t.s.design.R;
  const auto leader = t.s.LeaderId();
  for (const auto& v : t.s.vehicles)
    if (!leader || v.id != *leader) t.ids.push_back(v.id);
  const Eigen::Index N = static_cast<Eigen::Index>(t.ids.size());
  t.L = MatrixXd::Zero(N, N);
  EXPECT_FALSE(t.s.topology.directed);
  for (const auto& [a, b] : t.s.topology.edges) {
    if (leader && (a == *leader || b == *leader)) {
      const int f = t.Index(a == *leader ? b : a);
      t.L(f, f) += 1.0;  // pinning g_i0
      continue;
    }
    const int i = t.Index(a), k = t.Index(b);
    t.L(i, i) += 1.0;
    t.L(k, k) += 1.0;
    t.L(i, k) -= 1.0;
    t.L(k, i) -= 1.0;
  }
  return t;
}

// max Re eig of I (x) A + (L_S (x) I) blkdiag(B_j^eff K_j) over S = {self} u N_self: the local
// certificate the vehicle can compute (docs/design/ch3.md §8 V restricted to its neighbourhood).
double LocalMargin(const Team& t, int self, const MatrixXd& B_eff_self, const MatrixXd& K_self,
                   const MatrixXd& K_healthy) {
  const int i = t.Index(self);
  std::vector<int> S = {i};
  for (int k = 0; k < t.L.rows(); ++k)
    if (k != i && t.L(i, k) != 0.0) S.push_back(k);
  const Eigen::Index n = t.A.rows(), p = static_cast<Eigen::Index>(S.size());
  MatrixXd M = MatrixXd::Zero(p * n, p * n);
  for (Eigen::Index a = 0; a < p; ++a) {
    M.block(a * n, a * n, n, n) += t.A;
    for (Eigen::Index b = 0; b < p; ++b) {
      const MatrixXd loop = b == 0 ? MatrixXd(B_eff_self * K_self) : MatrixXd(t.B * K_healthy);
      M.block(a * n, b * n, n, n) += t.L(S[a], S[b]) * loop;
    }
  }
  return MaxRealEig(M);
}

const std::vector<std::string> kKeys = {"P", "K", "feedforward", "stuck_compensation", "stuck_residual",
                                        "certificate", "mode", "status", "solve_ms"};

void ExpectAllKeys(const json& j, Eigen::Index n, Eigen::Index m) {
  ASSERT_TRUE(j.is_object());
  for (const auto& k : kKeys) EXPECT_TRUE(j.contains(k)) << "missing key " << k;
  EXPECT_EQ(Matrix(j["P"]).rows(), n);
  EXPECT_EQ(Matrix(j["P"]).cols(), n);
  EXPECT_EQ(Matrix(j["K"]).rows(), m);
  EXPECT_EQ(Matrix(j["K"]).cols(), n);
  EXPECT_EQ(Matrix(j["feedforward"]).rows(), m);
  EXPECT_EQ(Matrix(j["feedforward"]).cols(), m);
  EXPECT_EQ(j["stuck_compensation"].size(), static_cast<size_t>(m));
  EXPECT_EQ(j["stuck_residual"].size(), static_cast<size_t>(n));
  EXPECT_TRUE(j["certificate"].is_number());
  EXPECT_TRUE(j["solve_ms"].is_number());
  EXPECT_GE(j["solve_ms"].get<double>(), 0.0);
}

void ExpectSpd(const MatrixXd& P) {
  EXPECT_LE((P - P.transpose()).cwiseAbs().maxCoeff(), 1e-12 * P.cwiseAbs().maxCoeff());
  EXPECT_GT(Eigen::SelfAdjointEigenSolver<MatrixXd>(P).eigenvalues().minCoeff(), 0.0);
}

json HealthyJson(const std::string& path) {
  const ToolRun r = Tool({path, "--json"});
  EXPECT_EQ(r.code, exit_code::kOk) << r.err;
  return r.j;
}

// ------------------------------------------------------------------------------------------------
// Healthy team

TEST(FdirDesignHealthy, LeaderFollowerCertificateIsTheClosedLoopSpectrum) {
  const Team t = LoadTeam(kLF);
  const ToolRun r = Tool({kLF, "--json"});
  ASSERT_EQ(r.code, exit_code::kOk) << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;
  const json& j = r.j;
  ExpectAllKeys(j, t.A.rows(), t.B.cols());
  const MatrixXd P = Matrix(j["P"]), K = Matrix(j["K"]);
  ExpectSpd(P);
  EXPECT_LE((K + t.R.inverse() * t.B.transpose() * P).cwiseAbs().maxCoeff(), 1e-9 * K.cwiseAbs().maxCoeff());

  // certificate = max_k max Re eig(A + lambda_k B K), lambda_k = eig(L22), L22 built from the file.
  const VectorXd lambdas = Eigen::SelfAdjointEigenSolver<MatrixXd>(t.L).eigenvalues();
  ASSERT_GT(lambdas.minCoeff(), 0.0);
  double margin = -INFINITY;
  for (double l : lambdas) margin = std::max(margin, MaxRealEig(t.A + l * t.B * K));
  EXPECT_LT(j["certificate"].get<double>(), 0.0);
  EXPECT_NEAR(j["certificate"].get<double>(), margin, 1e-9);
  ASSERT_EQ(j["lambdas"].size(), static_cast<size_t>(lambdas.size()));
  for (Eigen::Index k = 0; k < lambdas.size(); ++k) EXPECT_NEAR(j["lambdas"][k].get<double>(), lambdas(k), 1e-9);

  EXPECT_EQ(Matrix(j["feedforward"]), MatrixXd::Identity(2, 2));  // k_i0 = 1
  EXPECT_EQ(Vector(j["stuck_compensation"]), VectorXd::Zero(2));
  EXPECT_EQ(Vector(j["stuck_residual"]), VectorXd::Zero(4));
  EXPECT_EQ(j["mode"], "healthy");
  EXPECT_EQ(j["status"], "certified");
  EXPECT_TRUE(j["method"] == "theorem_3_1" || j["method"] == "riccati_consensus_fallback") << j["method"];
  EXPECT_FALSE(j["note"].get<std::string>().empty());
  EXPECT_EQ(j["architecture"], "leader_follower");
}

TEST(FdirDesignHealthy, LeaderlessUsesTheNonZeroEigenvaluesAndNoFeedforward) {
  const Team t = LoadTeam(kLL);
  const json j = HealthyJson(kLL);
  ExpectAllKeys(j, 4, 2);
  const MatrixXd K = Matrix(j["K"]);
  ExpectSpd(Matrix(j["P"]));
  const VectorXd eig = Eigen::SelfAdjointEigenSolver<MatrixXd>(t.L).eigenvalues();
  ASSERT_NEAR(eig(0), 0.0, 1e-12);
  double margin = -INFINITY;
  for (Eigen::Index k = 1; k < eig.size(); ++k) margin = std::max(margin, MaxRealEig(t.A + eig(k) * t.B * K));
  EXPECT_LT(j["certificate"].get<double>(), 0.0);
  EXPECT_NEAR(j["certificate"].get<double>(), margin, 1e-9);
  EXPECT_EQ(Matrix(j["feedforward"]), MatrixXd::Zero(2, 2));
  EXPECT_EQ(j["architecture"], "leaderless");
}

TEST(FdirDesignHealthy, VehicleWithoutFaultIsTheTeamDesign) {
  const json team = HealthyJson(kLF);
  const ToolRun r = Tool({kLF, "--vehicle", "4", "--json"});
  ASSERT_EQ(r.code, exit_code::kOk) << r.err;
  EXPECT_EQ(r.j["vehicle"], 4);
  EXPECT_EQ(r.j["K"], team["K"]);
  EXPECT_EQ(r.j["mode"], "healthy");
}

TEST(FdirDesignHealthy, HumanReadableSummaryWithoutJson) {
  const ToolRun r = Tool({kLF});
  ASSERT_EQ(r.code, exit_code::kOk) << r.err;
  EXPECT_TRUE(r.j.is_discarded());
  EXPECT_NE(r.out.find("healthy design"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("status certified"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("K = "), std::string::npos) << r.out;
}

// ------------------------------------------------------------------------------------------------
// Faults

TEST(FdirDesignFault, OutageOfActuator2OnVehicle1) {
  const Team t = LoadTeam(kLF);
  const MatrixXd Kh = Matrix(HealthyJson(kLF)["K"]);
  const ToolRun r = Tool({kLF, "--vehicle", "1", "--fault", "actuator=2,type=outage", "--json"});
  ASSERT_EQ(r.code, exit_code::kOk) << r.err;
  const json& j = r.j;
  ExpectAllKeys(j, 4, 2);
  EXPECT_EQ(j["status"], "certified");
  EXPECT_EQ(j["mode"], "local");
  const MatrixXd P = Matrix(j["P"]), K = Matrix(j["K"]);
  ExpectSpd(P);
  EXPECT_EQ(K.row(1), Eigen::RowVectorXd::Zero(4));  // no command on the lost channel
  EXPECT_GT(K.row(0).norm(), 0.0);
  const double c = j["certificate"].get<double>();
  EXPECT_LT(c, 0.0);

  // The certificate is the spectrum of vehicle 1 and its healthy neighbours, recomputed.
  MatrixXd B_eff = t.B;
  B_eff.col(1).setZero();
  EXPECT_NEAR(c, LocalMargin(t, 1, B_eff, K, Kh), 1e-9);
  // Mode local: K = -d_i R_S^-1 B_S' P on the usable row, and A + d_i B_S K_S is Hurwitz.
  const double d1 = t.L(t.Index(1), t.Index(1));
  EXPECT_EQ(j["degree"].get<double>(), d1);
  EXPECT_LE((K.row(0) + d1 / t.R(0, 0) * t.B.col(0).transpose() * P).cwiseAbs().maxCoeff(), 1e-9 * K.norm());
  EXPECT_LT(MaxRealEig(t.A + d1 * B_eff * K), 0.0);
  // Feed-forward (B_S)^+ B on row S, zero on the lost row.
  const MatrixXd FF = Matrix(j["feedforward"]);
  EXPECT_EQ(FF.row(1), Eigen::RowVectorXd::Zero(2));
  const MatrixXd BS = t.B.col(0);
  EXPECT_LE((FF.row(0) - BS.completeOrthogonalDecomposition().solve(t.B)).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_EQ(Vector(j["stuck_compensation"]), VectorXd::Zero(2));
  EXPECT_EQ(Vector(j["stuck_residual"]), VectorXd::Zero(4));
  EXPECT_EQ(j["channels"]["usable"], json::array({1}));
  EXPECT_EQ(j["channels"]["lost"], json::array({2}));
}

TEST(FdirDesignFault, LossOfEffectivenessWithBoundCertifiesTheWorstVertex) {
  // Scenario B of docs/design/ch3.md §9 on vehicle 5: Gamma = diag(0.5, 0.3), estimate 10 % high, xi_M = 0.1 Gamma_hat.
  const Team t = LoadTeam(kLF);
  const MatrixXd Kh = Matrix(HealthyJson(kLF)["K"]);
  const ToolRun r = Tool({kLF, "--vehicle", "5", "--fault", "actuator=1,type=loe,effectiveness=0.55,bound=0.055", "--fault",
                      "actuator=2,type=loe,effectiveness=0.33,bound=0.033", "--json"});
  ASSERT_EQ(r.code, exit_code::kOk) << r.err;
  const json& j = r.j;
  ExpectAllKeys(j, 4, 2);
  EXPECT_EQ(j["status"], "certified");
  const MatrixXd P = Matrix(j["P"]), K = Matrix(j["K"]);
  ExpectSpd(P);
  const VectorXd g(Eigen::Vector2d(0.55, 0.33)), xi(Eigen::Vector2d(0.055, 0.033));
  const double d5 = t.L(t.Index(5), t.Index(5));
  if (j["mode"] == "local") {
    const MatrixXd expected = -d5 * t.R.inverse() * g.asDiagonal() * t.B.transpose() * P;
    EXPECT_LE((K - expected).cwiseAbs().maxCoeff(), 1e-9 * K.cwiseAbs().maxCoeff());
  }
  // B has full column rank: the feed-forward is Gamma_hat^-1.
  EXPECT_LE((Matrix(j["feedforward"]) - MatrixXd(g.cwiseInverse().asDiagonal())).cwiseAbs().maxCoeff(), 1e-9);
  // certificate = worst local margin over Gamma_hat and the four vertices Gamma_hat +- xi_M.
  double worst = LocalMargin(t, 5, t.B * g.asDiagonal(), K, Kh);
  for (int v = 0; v < 4; ++v) {
    const VectorXd gv(Eigen::Vector2d(g(0) + ((v & 1) ? xi(0) : -xi(0)), g(1) + ((v & 2) ? xi(1) : -xi(1))));
    worst = std::max(worst, LocalMargin(t, 5, t.B * gv.asDiagonal(), K, Kh));
  }
  EXPECT_LT(j["certificate"].get<double>(), 0.0);
  EXPECT_NEAR(j["certificate"].get<double>(), worst, 1e-9);
  EXPECT_EQ(j["channels"]["usable"], json::array({1, 2}));
  EXPECT_EQ(Vector(j["channels"]["bound"]), xi);
}

TEST(FdirDesignFault, StuckActuator2OnVehicle3IsScenarioD) {
  const Team t = LoadTeam(kLF);
  const ToolRun r = Tool({kLF, "--vehicle", "3", "--fault", "actuator=2,type=stuck,value=1.0", "--json"});
  ASSERT_EQ(r.code, exit_code::kOk) << r.err;
  const json& j = r.j;
  ExpectAllKeys(j, 4, 2);
  EXPECT_EQ(j["status"], "certified");
  EXPECT_LT(j["certificate"].get<double>(), 0.0);
  const VectorXd ubar = Vector(j["stuck_compensation"]), Pi = Vector(j["stuck_residual"]);
  // docs/design/ch3.md §6.2 (B-2, b^2 not in range(b^1)): u_bar = (-0.8252, 0), Pi = (0, 0.260, 0, 0).
  EXPECT_NEAR(ubar(0), -0.8252, 5e-4);
  EXPECT_EQ(ubar(1), 0.0);
  EXPECT_NEAR(Pi(0), 0.0, 1e-6);
  EXPECT_NEAR(Pi(1), 0.260, 5e-4);
  EXPECT_EQ(Pi(2), 0.0);
  EXPECT_EQ(Pi(3), 0.0);
  // Pi is the residual of what is applied: b^1 u_bar^1 + b^2 u_hat^2.
  EXPECT_LE((Pi - (t.B.col(0) * ubar(0) + t.B.col(1) * 1.0)).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_EQ(Matrix(j["K"]).row(1), Eigen::RowVectorXd::Zero(4));
  EXPECT_NE(j["stuck_method"].get<std::string>().find("l1"), std::string::npos) << j["stuck_method"];
  EXPECT_EQ(j["channels"]["stuck"], json::array({2}));
}

TEST(FdirDesignFault, ConcurrentLossOfEffectivenessAndStuck) {
  const Team t = LoadTeam(kLF);
  const ToolRun r = Tool({kLF, "--vehicle", "4", "--fault", "actuator=1,type=loe,effectiveness=0.5", "--fault",
                      "actuator=2,type=stuck,value=0.5", "--json"});
  ASSERT_EQ(r.code, exit_code::kOk) << r.err;
  const json& j = r.j;
  ExpectAllKeys(j, 4, 2);
  EXPECT_EQ(j["status"], "certified");
  EXPECT_LT(j["certificate"].get<double>(), 0.0);
  ASSERT_EQ(j["faults"].size(), 2u);
  EXPECT_EQ(j["faults"][0]["type"], "loe");
  EXPECT_EQ(j["faults"][1]["type"], "stuck");
  EXPECT_EQ(j["channels"]["usable"], json::array({1}));
  EXPECT_EQ(j["channels"]["lost"], json::array({2}));
  EXPECT_EQ(Matrix(j["K"]).row(1), Eigen::RowVectorXd::Zero(4));
  // Compensation through the half-effective bow plane: 0.5 b^1 u_bar^1 + 0.5 b^2 has residual Pi.
  const VectorXd ubar = Vector(j["stuck_compensation"]), Pi = Vector(j["stuck_residual"]);
  EXPECT_LE((Pi - (0.5 * t.B.col(0) * ubar(0) + 0.5 * t.B.col(1))).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_NEAR(ubar(0), -0.8252, 5e-4);
  EXPECT_NEAR(Matrix(j["feedforward"])(0, 0), 2.0, 1e-9);  // (0.5 b^1)^+ b^1
}

TEST(FdirDesignFault, ThesisModeIsTriedFirstWhenRequested) {
  const ToolRun r = Tool({kLF, "--vehicle", "1", "--fault", "actuator=2,type=outage", "--mode", "thesis", "--json"});
  ASSERT_TRUE(r.code == exit_code::kOk || r.code == exit_code::kUncertified) << r.err;
  ExpectAllKeys(r.j, 4, 2);
  EXPECT_EQ(r.j["requested_mode"], "thesis");
  ASSERT_GE(r.j["attempts"].size(), 1u);
  EXPECT_EQ(r.j["attempts"][0]["mode"], "thesis");
  if (r.code == exit_code::kOk) {
    EXPECT_EQ(r.j["mode"], r.j["attempts"].back()["mode"]);
  }
}

TEST(FdirDesignFault, HumanReadableSummaryNamesTheVehicleAndStatus) {
  const ToolRun r = Tool({kLF, "--vehicle", "3", "--fault", "actuator=2,type=stuck,value=1.0"});
  ASSERT_EQ(r.code, exit_code::kOk) << r.err;
  EXPECT_NE(r.out.find("vehicle 3"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("status certified"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("stuck compensation"), std::string::npos) << r.out;
}

// ------------------------------------------------------------------------------------------------
// Uncertified and design errors, on small scenarios written here

std::string WriteScenario(const std::string& name, const std::string& models, const std::string& follower_model) {
  const std::string path = ::testing::TempDir() + "/fdir_design_" + name + ".yaml";
  std::ofstream f(path);
  f << "name: " << name << "\n"
    << "timing: {control_period: 0.05, duration: 10.0, mode: lockstep}\n"
    << "models:\n" << models
    << "vehicles:\n"
    << "  - {id: 0, role: leader, model: m, x0: [0, 0]}\n"
    << "  - {id: 1, model: " << follower_model << ", x0: [1, 0]}\n"
    << "  - {id: 2, model: m, x0: [0, 1]}\n"
    << "leader:\n  reference:\n    points: [[0, 0], [10, 0]]\n"
    << "topology:\n  directed: false\n  edges: [[0, 1], [1, 2]]\n"
    << "design: {method: ch3_cost, Q: identity, R: identity}\n";
  return path;
}

TEST(FdirDesignUncertified, UncontrollableAfterOutageExits3AndStillPrintsTheJson) {
  // x2 is unstable and only actuator 2 reaches it: after its outage no mode can stabilise.
  const std::string path = WriteScenario(
      "uncontrollable", "  m: {A: [[0, 0], [0, 0.5]], B: [[1, 0], [0, 1]], C: [[1, 0]]}\n", "m");
  const ToolRun r = Tool({path, "--vehicle", "1", "--fault", "actuator=2,type=outage", "--json"});
  ASSERT_EQ(r.code, exit_code::kUncertified) << r.err << r.out;
  ExpectAllKeys(r.j, 2, 2);
  EXPECT_EQ(r.j["status"], "uncertified");
  ASSERT_EQ(r.j["attempts"].size(), 2u);
  for (const json& a : r.j["attempts"]) {
    EXPECT_FALSE(a["certified"].get<bool>()) << a["message"];
    // Mode local has no neighbour terms: its Riccati equation has no stabilising solution. (Mode
    // thesis may still find a P_i through the neighbours' fictitious actuators (docs/design/ch3.md, FLAW-4), and fail
    // the certificate.)
    if (a["mode"] == "local") {
      EXPECT_FALSE(a["designed"].get<bool>());
      EXPECT_NE(a["message"].get<std::string>().find("stabilis"), std::string::npos) << a["message"];
    }
  }
  EXPECT_NE(r.err.find("not certified"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("vehicle 1"), std::string::npos) << r.err;
  // The healthy gain is kept, and its (unstable) margin under the fault is what is reported.
  EXPECT_EQ(r.j["K"], HealthyJson(path)["K"]);
  EXPECT_GE(r.j["certificate"].get<double>(), 0.0);
}

TEST(FdirDesignErrors, EveryActuatorLostIsADesignError) {
  const ToolRun r = Tool({kLF, "--vehicle", "1", "--fault", "actuator=1,type=outage", "--fault", "actuator=2,type=outage",
                      "--json"});
  EXPECT_EQ(r.code, exit_code::kFailed);
  EXPECT_TRUE(r.out.empty()) << r.out;
  EXPECT_NE(r.err.find("every actuator is lost"), std::string::npos) << r.err;
}

TEST(FdirDesignErrors, DifferentVehicleModelsAreADesignError) {
  const std::string path = WriteScenario("heterogeneous",
                                         "  m: {A: [[0, 1], [0, 0]], B: [[0, 0], [1, 1]], C: [[1, 0]]}\n"
                                         "  other: {A: [[0, 1], [0, -1]], B: [[0, 0], [1, 1]], C: [[1, 0]]}\n",
                                         "other");
  const ToolRun r = Tool({path, "--json"});
  EXPECT_EQ(r.code, exit_code::kFailed);
  EXPECT_NE(r.err.find("identical vehicles"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("other"), std::string::npos) << r.err;
}

// ------------------------------------------------------------------------------------------------
// Request errors: exit 2, nothing on stdout, the message names the field and the value.

void ExpectUsageError(const std::vector<std::string>& args, const std::vector<std::string>& needles) {
  const ToolRun r = Tool(args);
  std::string cmd;
  for (const auto& a : args) cmd += " " + a;
  EXPECT_EQ(r.code, exit_code::kBadInput) << cmd << "\n" << r.err;
  EXPECT_TRUE(r.out.empty()) << cmd << "\n" << r.out;
  for (const auto& n : needles) EXPECT_NE(r.err.find(n), std::string::npos) << cmd << ": '" << n << "' not in: " << r.err;
}

TEST(FdirDesignErrors, UnknownActuator) {
  ExpectUsageError({kLF, "--vehicle", "1", "--fault", "actuator=3,type=outage", "--json"},
                   {"actuator", "3", "1..2"});
  ExpectUsageError({kLF, "--vehicle", "1", "--fault", "actuator=0,type=outage"}, {"actuator", "0"});
  ExpectUsageError({kLF, "--vehicle", "1", "--fault", "actuator=two,type=outage"}, {"actuator", "two"});
}

TEST(FdirDesignErrors, EffectivenessOutsideZeroOne) {
  ExpectUsageError({kLF, "--vehicle", "1", "--fault", "actuator=1,type=loe,effectiveness=1.5", "--json"},
                   {"effectiveness", "1.5", "(0, 1]"});
  ExpectUsageError({kLF, "--vehicle", "1", "--fault", "actuator=1,type=loe,effectiveness=0"}, {"effectiveness", "0"});
  ExpectUsageError({kLF, "--vehicle", "1", "--fault", "actuator=1,type=loe"}, {"effectiveness", "missing"});
}

TEST(FdirDesignErrors, UncertaintyBoundTooLarge) {
  ExpectUsageError({kLF, "--vehicle", "1", "--fault", "actuator=1,type=loe,effectiveness=0.1,bound=0.06", "--json"},
                   {"bound", "0.06", "0.1", "< 0"});
  ExpectUsageError({kLF, "--vehicle", "1", "--fault", "actuator=1,type=loe,effectiveness=0.5,bound=-0.1"},
                   {"bound", "-0.1"});
}

TEST(FdirDesignErrors, FaultWithoutVehicle) {
  ExpectUsageError({kLF, "--fault", "actuator=2,type=outage", "--json"}, {"--vehicle", "missing"});
}

TEST(FdirDesignErrors, VehicleIsTheLeaderOrUnknown) {
  ExpectUsageError({kLF, "--vehicle", "0", "--fault", "actuator=2,type=outage", "--json"}, {"--vehicle", "0", "leader"});
  ExpectUsageError({kLF, "--vehicle", "0", "--json"}, {"--vehicle", "leader"});
  ExpectUsageError({kLF, "--vehicle", "9", "--fault", "actuator=2,type=outage"}, {"--vehicle", "9"});
  ExpectUsageError({kLF, "--vehicle", "x1", "--fault", "actuator=2,type=outage"}, {"--vehicle", "x1"});
  ExpectUsageError({kLF, "--vehicle", "0x1", "--fault", "actuator=2,type=outage"}, {"--vehicle", "0x1"});
  ExpectUsageError({kLF, "--vehicle", "", "--fault", "actuator=2,type=outage"}, {"--vehicle", "''"});
  ExpectUsageError({kLF, "--vehicle", "64", "--fault", "actuator=2,type=outage"}, {"--vehicle", "64", "0..63"});
}

TEST(FdirDesignErrors, UnknownKeyAndMissingValue) {
  ExpectUsageError({kLF, "--vehicle", "1", "--fault", "actuator=2,type=outage,severity=1", "--json"},
                   {"severity", "unknown key"});
  ExpectUsageError({kLF, "--vehicle", "1", "--fault", "actuator=2,type="}, {"type", "missing value"});
  ExpectUsageError({kLF, "--vehicle", "1", "--fault", "actuator=2,type"}, {"type", "missing value"});
  ExpectUsageError({kLF, "--vehicle", "1", "--fault", "actuator=2"}, {"type", "missing"});
  ExpectUsageError({kLF, "--vehicle", "1", "--fault", "type=outage"}, {"actuator", "missing"});
  ExpectUsageError({kLF, "--vehicle", "1", "--fault", "actuator=2,type=broken"}, {"type", "broken"});
  ExpectUsageError({kLF, "--vehicle", "1", "--fault", "actuator=2,type=stuck"}, {"value", "missing"});
  ExpectUsageError({kLF, "--vehicle", "1", "--fault", "actuator=2,type=outage,value=1"}, {"value", "type=stuck"});
  ExpectUsageError({kLF, "--vehicle", "1", "--fault", "actuator=2,type=outage,actuator=1"}, {"actuator", "twice"});
  ExpectUsageError({kLF, "--vehicle", "1", "--fault"}, {"--fault", "missing"});
}

TEST(FdirDesignErrors, NotANumber) {
  ExpectUsageError({kLF, "--vehicle", "1", "--fault", "actuator=1,type=loe,effectiveness=nan", "--json"},
                   {"effectiveness", "nan"});
  ExpectUsageError({kLF, "--vehicle", "1", "--fault", "actuator=1,type=loe,effectiveness=0.5,bound=NaN"},
                   {"bound", "NaN"});
  ExpectUsageError({kLF, "--vehicle", "3", "--fault", "actuator=2,type=stuck,value=inf"}, {"value", "inf"});
  ExpectUsageError({kLF, "--vehicle", "3", "--fault", "actuator=2,type=stuck,value=1rad"}, {"value", "1rad"});
}

TEST(FdirDesignErrors, TwoFaultsOnOneActuator) {
  ExpectUsageError({kLF, "--vehicle", "1", "--fault", "actuator=2,type=outage", "--fault",
                    "actuator=2,type=loe,effectiveness=0.5"},
                   {"actuator", "2", "already"});
}

TEST(FdirDesignErrors, CommandLineAndScenario) {
  ExpectUsageError({"--json"}, {"SCENARIO", "missing"});
  ExpectUsageError({kLF, kLL}, {"SCENARIO"});
  ExpectUsageError({kLF, "--verbose"}, {"--verbose"});
  ExpectUsageError({kLF, "--mode", "global"}, {"--mode", "global"});
  ExpectUsageError({kLF, "--mode", "local", "--mode", "thesis"}, {"--mode"});
  ExpectUsageError({kLF, "--json=yes"}, {"json"});
  ExpectUsageError({kLF, "--ch5-offline", "--u0-max", "-1"}, {"--u0-max", "-1"});
  ExpectUsageError({kLF, "--ch5-offline", "--u0-max", "1e400"}, {"--u0-max", "1e400"});
  ExpectUsageError({kDir + "/no_such_scenario.yaml", "--json"}, {"no_such_scenario.yaml", "cannot read"});
  const std::string bad = ::testing::TempDir() + "/fdir_design_bad.yaml";
  std::ofstream(bad) << "name: bad\n";
  ExpectUsageError({bad, "--json"}, {"invalid scenario"});
}

TEST(FdirDesignArgs, ParsesEveryForm) {
  const DesignRequest r = ParseDesignArgs({"s.yaml", "--vehicle=3", "--fault", " actuator = 1 , type=loe,effectiveness=0.5 ",
                                           "--fault=actuator=2,type=stuck,value=-0.25", "--mode", "thesis", "--json"});
  EXPECT_EQ(r.scenario_path, "s.yaml");
  EXPECT_EQ(r.vehicle, 3);
  ASSERT_EQ(r.faults.size(), 2u);
  EXPECT_EQ(r.faults[0].actuator, 1);
  EXPECT_EQ(r.faults[0].type, supervisor_free::FaultType::kLoe);
  EXPECT_EQ(r.faults[0].effectiveness, 0.5);
  EXPECT_EQ(r.faults[0].bound, 0.0);
  EXPECT_EQ(r.faults[1].type, supervisor_free::FaultType::kStuck);
  EXPECT_EQ(r.faults[1].stuck_value, -0.25);
  EXPECT_EQ(r.mode, supervisor_free::ReconfigurationMode::kThesis);
  EXPECT_TRUE(r.json);
  EXPECT_EQ(ParseDesignArgs({"s.yaml"}).mode, supervisor_free::ReconfigurationMode::kLocal);
  EXPECT_TRUE(ParseDesignArgs({"--help"}).help);
  // Gamma_hat - 2 xi_M = 0 is allowed (F_tilde = 0 on that channel is still PSD).
  EXPECT_EQ(ParseFaultSpec("actuator=1,type=loe,effectiveness=0.5,bound=0.25").bound, 0.25);
  try {
    ParseFaultSpec("actuator=1,type=loe,effectiveness=1.5");
    FAIL() << "no error";
  } catch (const RequestError& e) {
    EXPECT_EQ(e.field(), "--fault 'actuator=1,type=loe,effectiveness=1.5': effectiveness");
  }
}

TEST(FdirDesignTool, HelpExitsZero) {
  const ToolRun r = Tool({"--help"});
  EXPECT_EQ(r.code, exit_code::kOk);
  EXPECT_NE(r.out.find("usage: fdir_design"), std::string::npos);
}

TEST(FdirDesignTool, VersionExitsZero) {
  const ToolRun r = Tool({"--version"});
  EXPECT_EQ(r.code, exit_code::kOk);
  EXPECT_EQ(r.out, std::string("fdir_design (fdir_team) ") + kVersion + "\n");
}

}  // namespace
}  // namespace fdir::design_tool
