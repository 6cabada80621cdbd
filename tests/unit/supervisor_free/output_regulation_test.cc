// Chapter 6 output regulation: regulator equations, P1, P2, mu, the eigenvalue certificate, the
// bound (6.38), the sampled controller and the bad-input paths (docs/design/ch6.md).
#include "supervisor_free/output_regulation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "case_study_ch6.h"
#include "supervisor_free/sdp.h"

namespace fdir::supervisor_free {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;
using testing::Ch6Graph;
using testing::Ch6Options;
using testing::Ch6Ramp;
using testing::Ch6Team;
using testing::Ch6Vehicles;
using testing::Ch6Weights;

using Faults = std::vector<std::vector<ActuatorFault>>;

constexpr double kKappa = 0.1156;  // 2 x the largest kappa_min of scenarios A-D (pinned below)

ActuatorFault Outage(int ch) { return {ch, FaultType::kOutage}; }
ActuatorFault Loe(int ch, double g) { return {ch, FaultType::kLoe, g}; }
ActuatorFault Stuck(int ch, double value) {
  ActuatorFault f{ch, FaultType::kStuck};
  f.stuck_value = value;
  return f;
}

Faults Healthy() { return Faults(6); }
Faults ScenarioB() {
  Faults f(6);
  f[1] = {Outage(2)};
  f[4] = {Loe(1, 0.6), Loe(2, 0.7)};
  return f;
}
Faults ScenarioC() {
  Faults f(6);
  f[3] = {Stuck(2, 5.0)};
  f[4] = {Stuck(2, 5.0)};
  return f;
}
Faults ScenarioD() {
  Faults f(6);
  f[0] = {Outage(1)};
  f[5] = {Outage(2)};
  f[3] = {Loe(1, 0.5), Loe(2, 0.5)};
  return f;
}

std::vector<RegulationWeights> Weights() { return std::vector<RegulationWeights>(6, Ch6Weights()); }

std::vector<int> All() { return {0, 1, 2, 3, 4, 5}; }

std::vector<TruePlantInput> AssumedPlants(const RegulationTeam& team, const TeamRegulationDesign& d) {
  std::vector<TruePlantInput> p;
  for (int i = 0; i < team.size(); ++i) p.push_back(PlantAssumedBy(team.vehicles[i], d.designs[i]));
  return p;
}

// ---------------------------------------------------------------------------------------------
// Team assembly and bad input.

TEST(RegulationTeam, CaseStudyLaplacianIsThePrintedOnePlusPinning) {
  const auto t = MakeRegulationTeam(Ch6Graph(), Ch6Vehicles(), Ch6Ramp());
  ASSERT_EQ(t.status, RegulationStatus::kOk) << t.reason;
  MatrixXd L(6, 6);
  L << 1, 0, 0, 0, -1, 0, -1, 2, 0, -1, 0, 0, 0, -1, 2, -1, 0, 0, 0, -1, 0, 2, -1, 0, 0, 0, 0, -1, 2, -1, -1, 0, -1,
      0, -1, 3;
  MatrixXd expected = L;
  expected(0, 0) += 1.0;  // g_10 = 1
  EXPECT_TRUE(t.team.LL.isApprox(expected, 0.0)) << t.team.LL;
  EXPECT_EQ(t.team.pinning, (VectorXd(6) << 1, 0, 0, 0, 0, 0).finished());
  for (const auto& lam : t.LL_eigenvalues) EXPECT_GT(lam.real(), 0.0);
}

TEST(RegulationTeam, ExoHeardByNobodyIsRefused) {
  Graph g = Ch6Graph();
  g.edges.pop_back();  // drop {0, 1}
  g.vehicles = {1, 2, 3, 4, 5, 6};
  const auto t = MakeRegulationTeam(g, Ch6Vehicles(), Ch6Ramp());
  EXPECT_EQ(t.status, RegulationStatus::kBadInput);
  EXPECT_NE(t.reason.find("heard by no vehicle"), std::string::npos) << t.reason;
}

TEST(RegulationTeam, NoExoNodeIsRefused) {
  Graph g = Ch6Graph();
  g.leader.reset();
  const auto t = MakeRegulationTeam(g, Ch6Vehicles(), Ch6Ramp());
  EXPECT_EQ(t.status, RegulationStatus::kBadInput);
  EXPECT_NE(t.reason.find("no exo node"), std::string::npos) << t.reason;
}

TEST(RegulationTeam, OutputDimensionMismatchNamesTheVehicleAndSizes) {
  auto v = Ch6Vehicles();
  v[2].C = MatrixXd::Identity(2, 4);  // vehicle 3 measures two outputs, v = R w has one
  const auto t = MakeRegulationTeam(Ch6Graph(), v, Ch6Ramp());
  EXPECT_EQ(t.status, RegulationStatus::kBadInput);
  EXPECT_NE(t.reason.find("vehicle 3: C is 2 x 4, expected 1 x 4"), std::string::npos) << t.reason;
}

TEST(RegulationTeam, VehicleCountAndStableExoAreRefused) {
  auto v = Ch6Vehicles();
  v.pop_back();
  auto t = MakeRegulationTeam(Ch6Graph(), v, Ch6Ramp());
  EXPECT_EQ(t.status, RegulationStatus::kBadInput);
  EXPECT_NE(t.reason.find("5 models given for a graph of 6"), std::string::npos) << t.reason;
  ExoSystem exo = Ch6Ramp();
  exo.S(1, 1) = -1.0;
  t = MakeRegulationTeam(Ch6Graph(), Ch6Vehicles(), exo);
  EXPECT_EQ(t.status, RegulationStatus::kBadInput);
  EXPECT_NE(t.reason.find("Assumption 6.1"), std::string::npos) << t.reason;
}

TEST(RegulationTeam, VehicleNotReachedFromTheExoNodeIsRefused) {
  Graph g;
  g.undirected = false;
  g.leader = 0;
  g.edges = {{0, 1}, {1, 2}, {3, 4}, {4, 3}};  // 3 <-> 4 never hear 1, 2 or the exo node
  std::vector<RegulatedVehicle> v(4, testing::Ch6OddVehicle());
  const auto t = MakeRegulationTeam(g, v, Ch6Ramp());
  EXPECT_EQ(t.status, RegulationStatus::kBadInput);
  EXPECT_NE(t.reason.find("Assumption 6.4"), std::string::npos) << t.reason;
}

TEST(RegulationTeam, HeterogeneousDimensionsAreAccepted) {
  auto v = Ch6Vehicles();
  // Vehicle 6: a 3-state, 1-input vehicle (depth loop x = [w, z, integral-free]); same output size.
  v[5].A = (MatrixXd(3, 3) << -0.5, 0.1, 0, 1, 0, 0.2, 0, 0, -1).finished();
  v[5].B = (MatrixXd(3, 1) << 0.2, 0, 0.1).finished();
  v[5].C = (MatrixXd(1, 3) << 0, 1, 0).finished();
  const auto t = MakeRegulationTeam(Ch6Graph(), v, Ch6Ramp());
  ASSERT_EQ(t.status, RegulationStatus::kOk) << t.reason;
  const auto d = DesignTeamRegulation(t.team, Healthy(), [&] {
    auto w = Weights();
    w[5].R = 0.01 * MatrixXd::Identity(1, 1);
    return w;
  }(), Ch6Options(kKappa));
  ASSERT_TRUE(d.ok()) << d.reason;
  EXPECT_EQ(d.controllers[5].Ac.rows(), 3 + 2);
  EXPECT_EQ(d.controllers[0].Ac.rows(), 4 + 2);
}

// ---------------------------------------------------------------------------------------------
// Faulted input and regulator equations.

TEST(RegulatorEquations, HealthyVehicleSolvesTheFrancisEquationsExactly) {
  const auto v = testing::Ch6OddVehicle();
  const ExoSystem exo = Ch6Ramp();
  const auto s = SolveVehicleRegulatorEquations(v.A, v.B, v.C, exo, VectorXd::Zero(4));
  ASSERT_EQ(s.status, RegulationStatus::kOk) << s.reason;
  EXPECT_FALSE(s.augmented);
  EXPECT_LT((s.X * exo.S - v.A * s.X - v.B * s.U).norm(), 1e-10);
  EXPECT_LT((v.C * s.X - exo.R).norm(), 1e-12);
  EXPECT_EQ(s.rank_deficient_count, 0);
}

TEST(RegulatorEquations, StuckActuatorIsCompensatedThroughTheAugmentedExoState) {
  const auto team = Ch6Team();
  // Vehicle 4, channel 2 stuck at 5 (scenario C): (6.6) fails, least squares leaves a residual.
  const FaultedInput in = AnalyseFaultedInput(team.vehicles[3], {Stuck(2, 5.0)});
  ASSERT_EQ(in.status, RegulationStatus::kOk) << in.reason;
  EXPECT_FALSE(in.exact);
  EXPECT_NEAR(in.residual_norm, 0.9116, 1e-3);  // an independent prototype: 0.91 (vehicle 4) and 1.00 (vehicle 5)
  EXPECT_NEAR(AnalyseFaultedInput(team.vehicles[4], {Stuck(2, 5.0)}).residual_norm, 0.9971, 1e-3);
  // Least squares: the residual is orthogonal to range(B^r).
  EXPECT_LT(std::abs(in.Br.col(0).dot(in.residual)), 1e-12);
  const auto s = SolveVehicleRegulatorEquations(team.vehicles[3].A, in.Br, team.vehicles[3].C, team.exo,
                                                in.stuck_input);
  ASSERT_EQ(s.status, RegulationStatus::kOk) << s.reason;
  ASSERT_TRUE(s.augmented);
  MatrixXd Sa = MatrixXd::Zero(3, 3);
  Sa.topLeftCorner(2, 2) = team.exo.S;
  MatrixXd D = MatrixXd::Zero(4, 3);
  D.col(2) = in.stuck_input;
  EXPECT_LT((s.X * Sa - team.vehicles[3].A * s.X - in.Br * s.U - D).norm(), 1e-9);
  EXPECT_LT((team.vehicles[3].C * s.X - (MatrixXd(1, 3) << 1, 0, 0).finished()).norm(), 1e-12);
}

TEST(RegulatorEquations, ExactStuckCompensationWhenTheStuckColumnIsInRangeOfTheRest) {
  RegulatedVehicle v = testing::Ch6OddVehicle();
  v.B.col(1) = 2.0 * v.B.col(0);  // b^2 parallel to b^1: (6.6) holds
  const FaultedInput in = AnalyseFaultedInput(v, {Stuck(2, 0.3)});
  ASSERT_EQ(in.status, RegulationStatus::kOk);
  EXPECT_TRUE(in.exact);
  EXPECT_NEAR(in.ur(0), -0.6, 1e-12);
  EXPECT_EQ(in.residual.norm(), 0.0);
}

TEST(RegulatorEquations, NoSolutionIsReportedWithTheFailingEigenvalue) {
  // y does not depend on u at all (C (sI - A)^-1 B = 0): rank [[A, B], [C, 0]] < n + m at lambda = 0.
  const MatrixXd A = -MatrixXd::Identity(2, 2);
  const MatrixXd B = (MatrixXd(2, 1) << 1, 0).finished();
  const MatrixXd C = (MatrixXd(1, 2) << 0, 1).finished();
  const auto s = SolveVehicleRegulatorEquations(A, B, C, Ch6Ramp(), VectorXd::Zero(2));
  EXPECT_EQ(s.status, RegulationStatus::kNoSolution);
  EXPECT_NE(s.reason.find("Assumption 6.3"), std::string::npos) << s.reason;
  EXPECT_NE(s.reason.find("lambda = (0,0)"), std::string::npos) << s.reason;
}

TEST(RegulatorEquations, EveryActuatorLostIsBadInputNamingTheFault) {
  const auto team = Ch6Team();
  const auto d = DesignVehicleRegulator(team, 2, {Outage(1), Stuck(2, 1.0)}, Ch6Weights(), 0.2, Ch6Options(kKappa));
  EXPECT_EQ(d.status, RegulationStatus::kBadInput);
  EXPECT_NE(d.reason.find("vehicle 3: faults: "), std::string::npos) << d.reason;
  EXPECT_NE(d.reason.find("every actuator is lost"), std::string::npos) << d.reason;
}

// ---------------------------------------------------------------------------------------------
// P1.

TEST(LocalGain, AreSolutionIsTheMaxTraceSolutionOfLmi626) {
  const auto team = Ch6Team();
  VehicleRegulatorDesign d;
  d.degree = team.LL(1, 1);
  d.input = AnalyseFaultedInput(team.vehicles[1], {Outage(2)});
  DesignLocalGain(team.vehicles[1], team.exo, Ch6Weights(), Ch6Options(kKappa), d);
  ASSERT_TRUE(d.ok()) << d.reason;
  EXPECT_EQ(d.Cc1.rows(), 1);
  EXPECT_EQ(d.Cc2.cols(), 2);
  // The loop A^a + B^a C_c is Hurwitz.
  MatrixXd Cc(1, 6);
  Cc << d.Cc1, d.Cc2;
  EXPECT_LT(Eigen::EigenSolver<MatrixXd>(d.Aa + d.Ba * Cc).eigenvalues().real().maxCoeff(), 0.0);
  // (6.26) by CSDP: max tr P s.t. [[A'P + PA + Q^a, PB], [B'P, R]] >= 0.
  const int na = 6;
  MatrixXd Qa = 0.01 * MatrixXd::Identity(na, na);
  Qa.topLeftCorner(4, 4) += team.vehicles[1].C.transpose() * team.vehicles[1].C;
  const MatrixXd R = 0.01 * MatrixXd::Identity(1, 1);
  SymmetricBasis basis(na);
  SdpProblem sdp(basis.size());
  AddAffineMatrixBlock(sdp, basis, 0, [&](const MatrixXd& P) {
    MatrixXd F(na + 1, na + 1);
    F << d.Aa.transpose() * P + P * d.Aa + Qa, P * d.Ba, d.Ba.transpose() * P, R;
    return F;
  });
  sdp.SetObjective(basis.TraceObjective());
  const auto sol = sdp.Solve();
  ASSERT_TRUE(sol.ok()) << sol.message;
  const MatrixXd Psdp = basis.Assemble(sol.y);
  EXPECT_LT((Psdp - d.P).norm() / d.P.norm(), 1e-5);
}

// ---------------------------------------------------------------------------------------------
// P2 and mu.

TEST(ObserverGain, CorrectedLmiHoldsAtTheMaximalSolution) {
  const auto team = Ch6Team();
  const auto d = DesignVehicleRegulator(team, 0, {}, Ch6Weights(), 0.48, Ch6Options(kKappa));
  ASSERT_TRUE(d.ok()) << d.reason;
  const auto& A = team.vehicles[0].A;
  const auto& C = team.vehicles[0].C;
  const MatrixXd& X = d.X2;
  EXPECT_GT(Eigen::SelfAdjointEigenSolver<MatrixXd>(X).eigenvalues().minCoeff(), 0.0);
  // Riccati form of the LMI: A'X + XA - kappa C'C + eta_2 I + eta_1 X^2 <= 0, active (max trace).
  const MatrixXd F = A.transpose() * X + X * A - kKappa * C.transpose() * C + d.eta2 * MatrixXd::Identity(4, 4) +
                     1.01 * X * X;
  const auto eig = Eigen::SelfAdjointEigenSolver<MatrixXd>(0.5 * (F + F.transpose())).eigenvalues();
  EXPECT_LT(eig.maxCoeff(), 1e-6);
  EXPECT_GT(eig.maxCoeff(), -1e-3);  // maximal solution: the inequality is (nearly) active
  // eta_2 = s 2 ||C_c^1' R C_c^1||.
  const MatrixXd W = d.Cc1.transpose() * (0.01 * MatrixXd::Identity(2, 2)) * d.Cc1;
  EXPECT_NEAR(d.eta2, 1e-4 * 2.0 * Eigen::JacobiSVD<MatrixXd>(W).singularValues()(0), 1e-15);
  EXPECT_TRUE(d.Bc1.isApprox(0.48 * X.llt().solve(C.transpose()), 1e-12));
}

TEST(ObserverGain, UnscaledCostMakesTheLmiInfeasibleWithAReason) {
  const auto team = Ch6Team();
  auto o = Ch6Options(kKappa);
  o.cost_scale = 1.0;  // the thesis' eta_2 >= 2 ||Cc1' R Cc1||
  const auto d = DesignVehicleRegulator(team, 0, {}, Ch6Weights(), 0.48, o);
  EXPECT_EQ(d.status, RegulationStatus::kNoSolution);
  EXPECT_NE(d.reason.find("P2"), std::string::npos) << d.reason;
  EXPECT_NE(d.reason.find("lower the cost scale"), std::string::npos) << d.reason;
}

TEST(ObserverGain, KappaIsTwiceTheLargestMinimumOverScenariosAToD) {
  const auto team = Ch6Team();
  const auto k = ChooseObserverScale(team, {ScenarioB(), ScenarioC(), ScenarioD()}, Weights(), Ch6Options(1.0), 2.0);
  ASSERT_EQ(k.status, RegulationStatus::kOk) << k.reason;
  // An independent reference prototype chose kappa = 2 max kappa_i^min = 0.1156.
  EXPECT_NEAR(k.kappa, 0.1156, 2e-4);
  // Below kappa_min the LMI of the critical configuration is infeasible, above it is not.
  RegulationOptions lo = Ch6Options(0.9 * k.kappa_min), hi = Ch6Options(1.1 * k.kappa_min);
  bool lo_failed = false;
  for (const auto& cfg : {Healthy(), ScenarioB(), ScenarioC(), ScenarioD()}) {
    const auto dl = DesignTeamRegulation(team, cfg, Weights(), lo);
    lo_failed |= dl.status == RegulationStatus::kNoSolution && dl.reason.find("raise kappa") != std::string::npos;
    const auto dh = DesignTeamRegulation(team, cfg, Weights(), hi);
    EXPECT_NE(dh.status, RegulationStatus::kNoSolution) << dh.reason;
  }
  EXPECT_TRUE(lo_failed);
}

TEST(PinningScale, SolvesTheLmi631WithEquality) {
  const auto team = Ch6Team();
  const auto mu = SolvePinningScale(team.LL, kKappa);
  ASSERT_EQ(mu.status, RegulationStatus::kOk) << mu.reason;
  EXPECT_GT(mu.mu.minCoeff(), 0.0);
  const MatrixXd M = team.LL.transpose() * mu.mu.asDiagonal() + mu.mu.asDiagonal() * team.LL;
  const double lmin = Eigen::SelfAdjointEigenSolver<MatrixXd>(M).eigenvalues().minCoeff();
  EXPECT_GE(lmin, kKappa * (1 - 1e-6));
  EXPECT_LT(lmin, kKappa * 1.01);  // min trace: the constraint is active
  // A plain Laplacian (nobody pinned) is singular: (6.31) has no solution.
  MatrixXd L = team.LL;
  L(0, 0) -= 1.0;
  EXPECT_EQ(SolvePinningScale(L, kKappa).status, RegulationStatus::kNoSolution);
}

// ---------------------------------------------------------------------------------------------
// Certificate.

TEST(Certificate, TeamSpectrumIsTheUnionOfAbar1AndAbar3) {
  const auto team = Ch6Team();
  for (const auto& cfg : {Healthy(), ScenarioB(), ScenarioC(), ScenarioD()}) {
    const auto d = DesignTeamRegulation(team, cfg, Weights(), Ch6Options(kKappa));
    ASSERT_TRUE(d.ok()) << d.reason;
    const auto loop = BuildRegulationClosedLoop(team, d.controllers, AssumedPlants(team, d), All());
    ASSERT_EQ(loop.status, RegulationStatus::kOk) << loop.reason;
    const double full = Eigen::EigenSolver<MatrixXd>(loop.M).eigenvalues().real().maxCoeff();
    EXPECT_NEAR(full, d.certificate.margin, 1e-8);
    EXPECT_LT(d.certificate.margin, -0.01);
    EXPECT_GT(d.certificate.margin, -0.02);  // the slow internal-model mode (pinned: -0.0104 in C)
  }
}

TEST(Certificate, TheoremGershgorinConditionNeverHolds) {
  const auto d = DesignTeamRegulation(Ch6Team(), Healthy(), Weights(), Ch6Options(kKappa));
  ASSERT_TRUE(d.ok()) << d.reason;
  ASSERT_EQ(d.gershgorin.size(), 6u);
  for (const auto& row : d.gershgorin) {
    EXPECT_FALSE(row.holds);
    EXPECT_LT(row.lhs, 0.01);
    EXPECT_GT(row.rhs, 10.0);
  }
}

TEST(Certificate, UncertifiableReconfigurationKeepsTheCurrentGain) {
  // q = R = 1 (s = 1e-6 to keep P2 feasible): scenario C's loop is unstable (independent prototype: +0.089).
  const auto team = Ch6Team();
  std::vector<RegulationWeights> w = Weights();
  for (auto& x : w) {
    x.q = 1.0;
    x.R = MatrixXd::Identity(2, 2);
  }
  auto o = Ch6Options(1.0);
  o.cost_scale = 1e-6;
  const auto k = ChooseObserverScale(team, {ScenarioC()}, w, o, 2.0);
  ASSERT_EQ(k.status, RegulationStatus::kOk) << k.reason;
  o.kappa = k.kappa;
  const auto healthy = DesignTeamRegulation(team, Healthy(), w, o);
  ASSERT_TRUE(healthy.ok()) << healthy.reason;
  const auto all = DesignTeamRegulation(team, ScenarioC(), w, o);
  EXPECT_EQ(all.status, RegulationStatus::kUncertified);
  EXPECT_NEAR(all.certificate.abar1_margin, 0.0886, 1e-3);
  const auto r = ReconfigureRegulationVehicle(team, healthy, 3, ScenarioC()[3], w[3], o, 0.0);
  EXPECT_EQ(r.status, RegulationStatus::kUncertified);
  EXPECT_NE(r.reason.find("vehicles {2, 4, 5} not certified"), std::string::npos) << r.reason;
}

TEST(Certificate, HealthyGainsOnTheFaultyPlantAreUnstable) {
  const auto team = Ch6Team();
  const auto d = DesignTeamRegulation(team, Healthy(), Weights(), Ch6Options(kKappa));
  ASSERT_TRUE(d.ok());
  for (const auto& cfg : {ScenarioB(), ScenarioC(), ScenarioD()}) {
    std::vector<TruePlantInput> plants;
    for (int i = 0; i < 6; ++i) {
      std::string why;
      plants.push_back(MakeTruePlantInput(team.vehicles[i], cfg[i], &why));
      ASSERT_TRUE(why.empty()) << why;
    }
    const auto loop = BuildRegulationClosedLoop(team, d.controllers, plants, All());
    EXPECT_GT(Eigen::EigenSolver<MatrixXd>(loop.M).eigenvalues().real().maxCoeff(), 0.5);
  }
}

// ---------------------------------------------------------------------------------------------
// Network regulator equations and the bound.

TEST(Bound, CorrectedBoundHoldsAndThePrintedOneIsNegative) {
  const auto team = Ch6Team();
  const double depth0[6] = {2, -1, 3, -2, 1, -3};
  for (const auto& cfg : {ScenarioB(), ScenarioC(), ScenarioD()}) {
    const auto d = DesignTeamRegulation(team, cfg, Weights(), Ch6Options(kKappa));
    ASSERT_TRUE(d.ok()) << d.reason;
    const auto loop = BuildRegulationClosedLoop(team, d.controllers, AssumedPlants(team, d), All());
    const auto ss = SolveTeamRegulatorEquations(loop, team.exo);
    ASSERT_EQ(ss.status, RegulationStatus::kOk) << ss.reason;
    EXPECT_LT(ss.regulation_residual, 1e-9);  // e_ss = 0: output regulation (Lemma 6.4)
    // t_f: w = [5, 0.1], vehicles at their offsets, controller states zero (X_c(t_f) = 0).
    VectorXd wa(3);
    wa << 5.0, 0.1, 1.0;
    VectorXd z = VectorXd::Zero(loop.M.rows());
    for (int i = 0; i < 6; ++i) z(loop.offset[i] + 2) = 5.0 + depth0[i];
    const VectorXd dev = z - ss.Z * wa.head(ss.Z.cols());
    const auto bound = ComputeRegulationBound(team, d.designs, Weights(), dev);
    ASSERT_EQ(bound.status, RegulationStatus::kOk) << bound.reason;
    const auto J = ExactRegulationCost(loop, Weights(), dev);
    ASSERT_EQ(J.status, RegulationStatus::kOk) << J.reason;
    EXPECT_GT(J.J, 0.0);
    EXPECT_LE(J.J, bound.bound);
    EXPECT_LT(bound.thesis_bound, 0.0);  // a "bound" on a non-negative cost
  }
}

// The bound along a mission: a combined fault on one vehicle (LOE on the bow plane, the stern plane
// stuck) re-designed at its report; the bound holds at both points and the thesis' point ignores the
// delay; bad missions are refused with the reason.
std::vector<VectorXd> X0() {
  const double depth0[6] = {2, -1, 3, -2, 1, -3};
  std::vector<VectorXd> x;
  for (double z : depth0) x.push_back((VectorXd(4) << 0, 0, z, 0).finished());
  return x;
}

TEST(Bound, MissionBoundOfACombinedFaultOnOneVehicle) {
  const auto team = Ch6Team();
  const auto healthy = DesignTeamRegulation(team, Healthy(), Weights(), Ch6Options(kKappa));
  ASSERT_TRUE(healthy.ok()) << healthy.reason;
  const VectorXd w0 = (VectorXd(2) << 0.0, 0.1).finished();
  double last = 0.0;
  RegulationBoundPoint thesis;
  for (double delta : {1.0, 4.0}) {
    const std::vector<RegulationFaultEvent> events = {{3, Loe(1, 0.6), 50.0, 50.0 + delta},
                                                      {3, Stuck(2, 0.5), 50.0, 50.0 + delta}};
    const auto b = MissionBound(team, healthy, events, Weights(), Ch6Options(kKappa), X0(), w0, 0.02);
    ASSERT_EQ(b.status, RegulationStatus::kOk) << b.reason;
    EXPECT_EQ(b.reconfigured, std::vector<int>{3});
    EXPECT_DOUBLE_EQ(b.t_fault, 50.0);
    EXPECT_DOUBLE_EQ(b.t_reconfigured, 50.0 + delta);
    for (const auto& p : {b.thesis_point, b.reached_point}) {
      EXPECT_GT(p.exact, 0.0);
      EXPECT_LE(p.exact, p.bound);
    }
    if (delta == 1.0) thesis = b.thesis_point;
    EXPECT_NEAR(b.thesis_point.bound, thesis.bound, 1e-6 * thesis.bound);
    EXPECT_GT(b.reached_point.exact, last);  // the unreconfigured loop is unstable: a later report costs more
    last = b.reached_point.exact;
  }
}

TEST(Bound, MissionBoundRefusesBadMissionsWithTheReason) {
  const auto team = Ch6Team();
  const auto healthy = DesignTeamRegulation(team, Healthy(), Weights(), Ch6Options(kKappa));
  ASSERT_TRUE(healthy.ok()) << healthy.reason;
  const VectorXd w0 = (VectorXd(2) << 0.0, 0.1).finished();
  auto bound = [&](const std::vector<RegulationFaultEvent>& e, std::vector<VectorXd> x0 = X0()) {
    return MissionBound(team, healthy, e, Weights(), Ch6Options(kKappa), x0, w0, 0.02);
  };
  auto early = bound({{1, Outage(2), 50.0, 49.0}});
  EXPECT_EQ(early.status, RegulationStatus::kBadInput);
  EXPECT_NE(early.reason.find("0 <= t <= t_report"), std::string::npos) << early.reason;
  auto cleared = bound({{1, ActuatorFault{2, FaultType::kNone}, 50.0, 50.0}});
  EXPECT_NE(cleared.reason.find("cleared fault"), std::string::npos) << cleared.reason;
  auto all_lost = bound({{1, Outage(1), 50.0, 52.0}, {1, Outage(2), 50.0, 52.0}});
  EXPECT_EQ(all_lost.status, RegulationStatus::kBadInput);
  EXPECT_NE(all_lost.reason.find("vehicle 2: AnalyseFaults: every actuator is lost"), std::string::npos) << all_lost.reason;
  auto x0 = X0();
  x0[2] = VectorXd::Zero(3);
  auto sized = bound({}, x0);
  EXPECT_EQ(sized.status, RegulationStatus::kBadInput);
  EXPECT_NE(sized.reason.find("x0 of vehicle 3 must have n_i = 4"), std::string::npos) << sized.reason;
}

// ---------------------------------------------------------------------------------------------
// Sampled controller and control period.

TEST(SampledController, MatrixExponentialMatchesAFineReferenceIntegration) {
  const auto team = Ch6Team();
  const auto d = DesignTeamRegulation(team, ScenarioC(), Weights(), Ch6Options(kKappa));
  ASSERT_TRUE(d.ok()) << d.reason;
  const RegulationController& c = d.controllers[3];
  const double h = 0.05;
  const auto s = DiscretizeRegulationController(c, h);
  ASSERT_EQ(s.status, RegulationStatus::kOk) << s.reason;
  EXPECT_GT(s.stiffness * h, 0.5);  // stiff relative to the period
  VectorXd xc = VectorXd::LinSpaced(6, -1.0, 2.0);
  const VectorXd e = (VectorXd(1) << 0.7).finished(), sn = (VectorXd(1) << -0.4).finished();
  // Reference: RK4 with 20000 sub-steps (h |lambda| / 20000 << 1).
  VectorXd x = xc;
  const int K = 20000;
  const double dt = h / K;
  auto f = [&](const VectorXd& y) { return VectorXd(c.Ac * y + c.Be * e + c.Bn * sn); };
  for (int k = 0; k < K; ++k) {
    const VectorXd k1 = f(x), k2 = f(x + 0.5 * dt * k1), k3 = f(x + 0.5 * dt * k2), k4 = f(x + dt * k3);
    x += dt / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  const VectorXd u = StepRegulationController(s, xc, e, sn);
  EXPECT_LT((xc - x).norm() / x.norm(), 1e-10);
  EXPECT_TRUE(u.isApprox(c.Cc * VectorXd::LinSpaced(6, -1.0, 2.0) + c.ur, 1e-14));
  EXPECT_EQ(u(1), 0.0);  // the stuck channel is not commanded
  EXPECT_EQ(DiscretizeRegulationController(c, 0.0).status, RegulationStatus::kBadInput);
}

TEST(SampledController, TooLongAControlPeriodIsRefusedWithTheReason) {
  const auto team = Ch6Team();
  const auto d = DesignTeamRegulation(team, ScenarioC(), Weights(), Ch6Options(kKappa));
  ASSERT_TRUE(d.ok()) << d.reason;
  const auto plants = AssumedPlants(team, d);
  const auto ok = CheckControlPeriod(team, d.controllers, plants, All(), 0.02);
  EXPECT_TRUE(ok.certified()) << ok.reason;
  // Scenario C's reconfigured loop is certified in continuous time and diverges sampled at 50 ms.
  const auto bad = CheckControlPeriod(team, d.controllers, plants, All(), 0.05);
  EXPECT_EQ(bad.status, RegulationStatus::kUncertified);
  EXPECT_GT(bad.spectral_radius, 1.0);
  EXPECT_LT(bad.continuous_margin, 0.0);
  EXPECT_NE(bad.reason.find("control period h = 0.05 s too long"), std::string::npos) << bad.reason;
  // The healthy team tolerates 50 ms.
  const auto healthy = DesignTeamRegulation(team, Healthy(), Weights(), Ch6Options(kKappa));
  EXPECT_TRUE(CheckControlPeriod(team, healthy.controllers, AssumedPlants(team, healthy), All(), 0.05).certified());
  // On line, vehicle 4's reconfiguration checks the sampled loop of its neighbourhood at its period.
  const auto r = ReconfigureRegulationVehicle(team, healthy, 3, ScenarioC()[3], Ch6Weights(), Ch6Options(kKappa), 0.02);
  EXPECT_TRUE(r.ok()) << r.reason;
  EXPECT_TRUE(r.sampled.certified());
}

}  // namespace
}  // namespace fdir::supervisor_free
