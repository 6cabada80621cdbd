#include "supervisor_free/reconfiguration.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <map>

#include "case_study.h"
#include "supervisor_free/design_error.h"
#include "supervisor_free/reconfiguration_lmi.h"

namespace fdir::supervisor_free {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

const MatrixXd kI4 = MatrixXd::Identity(4, 4);
const MatrixXd kI2 = MatrixXd::Identity(2, 2);

double MinEig(const MatrixXd& X) {
  return Eigen::SelfAdjointEigenSolver<MatrixXd>(0.5 * (X + X.transpose())).eigenvalues().minCoeff();
}
double MaxRe(const MatrixXd& X) { return Eigen::EigenSolver<MatrixXd>(X).eigenvalues().real().maxCoeff(); }

// Scenario faults of docs/design/ch3.md §9 ([CHOICE] Gamma_hat = 1.1 Gamma, xi_M = 0.1 Gamma_hat for B).
std::vector<ActuatorFault> FaultsB() {
  return {{1, FaultType::kLoe, 0.55, 0.055, 0.0}, {2, FaultType::kLoe, 0.33, 0.033, 0.0}};
}
std::vector<ActuatorFault> Outage2() { return {{2, FaultType::kOutage, 1.0, 0.0, 0.0}}; }
std::vector<ActuatorFault> Stuck2At1() { return {{2, FaultType::kStuck, 1.0, 0.0, 1.0}}; }
std::vector<ActuatorFault> Loe2Half() { return {{2, FaultType::kLoe, 0.5, 0.0, 0.0}}; }

struct Team {
  Graph graph;
  HealthyDesign healthy;
  MatrixXd L;
  bool lf;
};

Team MakeTeam(bool lf, double q = 1.0) {
  Team t;
  t.lf = lf;
  t.graph = lf ? testing::CaseGraphLF() : testing::CaseGraphLL();
  t.healthy = DesignHealthy(testing::CaseA(), testing::CaseB(), q * kI4, kI2, t.graph);
  t.L = lf ? FollowerLaplacianOf(t.graph).L22 : LaplacianOf(t.graph);
  return t;
}

AgentDesignContext Context(const Team& t, int id, double q = 1.0) {
  return MakeHealthyContext(testing::CaseA(), testing::CaseB(), q * kI4, kI2, t.graph, id, t.healthy);
}

ReconfigurationLmiData LmiData(const AgentDesignContext& c, const ReconfigurationDesign& d) {
  ReconfigurationLmiData data;
  data.A = c.A;
  data.Q = c.Q;
  data.degree = c.rows.degree;
  data.F_half = d.F_half;
  data.rows = c.rows.rows;
  for (const auto& nb : c.neighbours) {
    data.H.push_back(-nb.loop.B_eff * nb.loop.K);
    data.W.push_back(nb.loop.K.transpose() * c.R * nb.loop.K);
  }
  return data;
}

// Team certificate of step V with agent `id` running `loop`, everybody else healthy.
Certificate TeamWith(const Team& t, const std::map<int, AgentLoop>& changed) {
  std::vector<AgentLoop> loops(6, AgentLoop{testing::CaseB(), t.healthy.K});
  for (const auto& [id, loop] : changed) loops[static_cast<size_t>(FollowerIndex(t.graph, id))] = loop;
  return CertifyTeam(testing::CaseA(), t.L, loops, t.lf);
}

TEST(Reconfiguration, LocalSdpKroneckerSdpAndAreAgree) {
  const Team t = MakeTeam(true);
  const SymmetricBasis basis(4);
  for (const auto& [agent, faults] : std::vector<std::pair<int, std::vector<ActuatorFault>>>{
           {5, FaultsB()}, {1, Outage2()}, {3, Stuck2At1()}}) {
    const AgentDesignContext c = Context(t, agent);
    const ReconfigurationDesign are = DesignReconfiguration(c, faults, ReconfigurationMode::kThesis);
    ASSERT_FALSE(are.used_sdp);
    ReconfigurationOptions sdp_opt;
    sdp_opt.solver = LmiSolver::kSdp;
    const ReconfigurationDesign sdp = DesignReconfiguration(c, faults, ReconfigurationMode::kThesis, sdp_opt);
    ASSERT_TRUE(sdp.used_sdp);
    const SdpSolution kro = SolveKroneckerLmi(LmiData(c, are));
    ASSERT_TRUE(kro.ok()) << kro.message;
    const MatrixXd Pk = basis.Assemble(kro.y);
    const double scale = are.P.norm();
    EXPECT_LT((are.P - sdp.P).norm() / scale, 1e-5) << "agent " << agent;
    EXPECT_LT((are.P - Pk).norm() / scale, 1e-5) << "agent " << agent;
    for (double e : sdp.sdp.block_min_eig) EXPECT_GT(e, -1e-7);
    for (double e : kro.block_min_eig) EXPECT_GT(e, -1e-7);
  }
}

TEST(Reconfiguration, LmiResidualOfTheAreSolutionIsNonNegative) {
  const Team t = MakeTeam(true);
  for (int agent : {1, 3, 5}) {
    const AgentDesignContext c = Context(t, agent);
    for (auto mode : {ReconfigurationMode::kThesis, ReconfigurationMode::kLocal}) {
      const ReconfigurationDesign d = DesignReconfiguration(c, Outage2(), mode);
      EXPECT_EQ((d.P - d.P.transpose()).norm(), 0.0);
      EXPECT_GT(MinEig(d.P), 0.0);
      // A'P + PA + Q - P G P = 0 (ARE) -> the LMI's Schur complement is PSD (zero to round-off).
      const MatrixXd Sc = c.A.transpose() * d.P + d.P * c.A + c.Q - d.P * d.G * d.P;
      EXPECT_GT(MinEig(Sc), -1e-9 * d.P.norm());
      EXPECT_LT(Sc.norm(), 1e-8 * std::max(1.0, d.P.norm() * d.P.norm() * d.G.norm()));
      EXPECT_LT(MaxRe(c.A - d.G * d.P), 0.0);
    }
  }
}

TEST(Reconfiguration, LocalModeIsRiccatiOfTheOwnLoop) {
  const Team t = MakeTeam(true);
  const AgentDesignContext c = Context(t, 5);
  const ReconfigurationDesign d = DesignReconfiguration(c, FaultsB(), ReconfigurationMode::kLocal);
  const MatrixXd P = SolveCare(c.A, c.rows.degree * d.F_half, c.Q, kI2).P;
  EXPECT_LT((d.P - P).norm() / P.norm(), 1e-10);
  // F_half = B diag(sqrt((Gamma_hat - 2 xi_M) Gamma_hat / r)).
  VectorXd w(2);
  w << std::sqrt((0.55 - 0.11) * 0.55), std::sqrt((0.33 - 0.066) * 0.33);
  EXPECT_LT((d.F_half - testing::CaseB() * w.asDiagonal()).norm(), 1e-14);
  // A + d_i B Gamma_hat K is Hurwitz by construction (docs/design/ch3.md, INTERP-I2).
  EXPECT_LT(MaxRe(c.A + c.rows.degree * d.B_eff * d.K), 0.0);
}

TEST(Reconfiguration, GainFeedForwardAndChannelStructure) {
  const Team t = MakeTeam(true);
  const AgentDesignContext c = Context(t, 1);
  const ReconfigurationDesign out = DesignReconfiguration(c, Outage2(), ReconfigurationMode::kLocal);
  EXPECT_EQ(out.K.rows(), 2);
  EXPECT_EQ(out.K.row(1).norm(), 0.0);  // outage channel commands 0
  const MatrixXd b1 = testing::CaseB().col(0);
  EXPECT_LT((out.K.row(0) + c.rows.degree * b1.transpose() * out.P).norm(), 1e-12);
  EXPECT_EQ(out.FF.row(1).norm(), 0.0);
  EXPECT_LT((out.FF.row(0) - (b1.transpose() * testing::CaseB()) / b1.squaredNorm()).norm(), 1e-12);
  EXPECT_EQ(out.B_eff.col(1).norm(), 0.0);

  const AgentDesignContext c5 = Context(t, 5);
  const ReconfigurationDesign loe = DesignReconfiguration(c5, FaultsB(), ReconfigurationMode::kLocal);
  MatrixXd inv(2, 2);
  inv << 1 / 0.55, 0, 0, 1 / 0.33;
  EXPECT_LT((loe.FF - inv).norm(), 1e-10);  // FF = Gamma_hat^-1 for full-rank B
  MatrixXd K = -c5.rows.degree * VectorXd((VectorXd(2) << 0.55, 0.33).finished()).asDiagonal() *
               testing::CaseB().transpose() * loe.P;
  EXPECT_LT((loe.K - K).norm(), 1e-12);

  const Team ll = MakeTeam(false);
  const ReconfigurationDesign lld = DesignReconfiguration(Context(ll, 1), Outage2(), ReconfigurationMode::kLocal);
  EXPECT_EQ(lld.FF.norm(), 0.0);  // no leader
}

TEST(Reconfiguration, StuckCompensationReferenceFigures) {
  // docs/design/ch3.md §6.2 / §10, scenario D: u_bar = (-0.8252, 0), Pi = (0, 0.260, 0, 0), method B-2.
  const Team t = MakeTeam(true);
  const ReconfigurationDesign d = DesignReconfiguration(Context(t, 3), Stuck2At1(), ReconfigurationMode::kLocal);
  EXPECT_EQ(d.stuck.method, StuckMethod::kL1);
  EXPECT_NEAR(d.ubar(0), -0.8252, 5e-5);
  EXPECT_EQ(d.ubar(1), 0.0);
  EXPECT_NEAR(d.Pi(0), 0.0, 1e-6);
  EXPECT_NEAR(d.Pi(1), 0.260, 5e-4);
  EXPECT_EQ(d.Pi(2), 0.0);
  EXPECT_EQ(d.Pi(3), 0.0);
  EXPECT_EQ(d.K.row(1).norm(), 0.0);
}

TEST(Reconfiguration, StuckExactCancellationWhenInRange) {
  // Three channels, b3 = b1 + b2 stuck: B-1 cancels exactly.
  MatrixXd B3(4, 3);
  B3 << testing::CaseB(), testing::CaseB().col(0) + testing::CaseB().col(1);
  const ChannelSets ch = AnalyseFaults(3, {{3, FaultType::kStuck, 1.0, 0.0, 0.7}});
  const StuckCompensation s = DesignStuckCompensation(B3, ch);
  EXPECT_EQ(s.method, StuckMethod::kExact);
  EXPECT_LT((B3 * s.ubar + B3.col(2) * 0.7).norm(), 1e-12);
  EXPECT_EQ(s.Pi.norm(), 0.0);
  EXPECT_EQ(s.ubar(2), 0.0);
}

TEST(Reconfiguration, StuckL1CompensationForEveryStuckValue) {
  // The B-2 LP carries a row per state; depth and pitch are unactuated (zero rows of B and c), which
  // makes it degenerate, and CSDP stopped at "the edge of primal feasibility" for about 3 % of the
  // stuck values (1.0000138112652657 on actuator 2: the estimator FDI's report in scenario
  // ch3/lf_D_d10, which left the vehicle on its healthy gain). Every value must give a compensation.
  const MatrixXd B = testing::CaseB();
  std::vector<double> values = {1.0000138112652657};
  for (double v = 0.05; v <= 1.5; v += 0.0137) values.push_back(v);
  for (int actuator : {1, 2})
    for (double v : values) {
      const ChannelSets ch = AnalyseFaults(2, {{actuator, FaultType::kStuck, 1.0, 0.0, v}});
      StuckCompensation s;
      ASSERT_NO_THROW(s = DesignStuckCompensation(B, ch)) << "actuator " << actuator << ", stuck at " << v;
      EXPECT_EQ(s.method, StuckMethod::kL1);
      // The optimum: the healthy channel cancels the stuck one's effect on the rows it can reach
      // best in l1; what is left is no larger than with no compensation at all.
      EXPECT_LE(s.residual_l1, (B.col(actuator - 1) * v).lpNorm<1>() + 1e-9);
    }
}

TEST(Reconfiguration, StuckSteadyStateError) {
  const Team t = MakeTeam(true);
  const AgentDesignContext c = Context(t, 3);
  const ReconfigurationDesign d = DesignReconfiguration(c, Stuck2At1(), ReconfigurationMode::kLocal);
  std::vector<AgentLoop> loops(6, AgentLoop{testing::CaseB(), t.healthy.K});
  loops[2] = AgentLoop{d.B_eff, d.K};
  const VectorXd es = SteadyStateError(c.A, t.L, loops, 2, d.Pi, true);
  const MatrixXd M = TeamClosedLoopMatrix(c.A, t.L, loops);
  VectorXd w = VectorXd::Zero(24);
  for (int a = 0; a < 6; ++a) w.segment(4 * a, 4) = t.L(a, 2) * d.Pi;
  EXPECT_LT((M * es + w).norm(), 1e-9);
  EXPECT_GT(es.norm(), 0.0);
}

TEST(Reconfiguration, NeighbourProtectionLmiIsInfeasible) {
  // docs/design/ch3.md, FLAW-3: the second LMI of (3.41)/(3.56) has no solution (B, B with xi_M = 0, C).
  const Team t = MakeTeam(true);
  const MatrixXd B = testing::CaseB();
  struct Case { int agent; std::vector<ActuatorFault> faults; };
  std::vector<Case> cases = {{5, FaultsB()},
                             {5, {{1, FaultType::kLoe, 0.55, 0.0, 0.0}, {2, FaultType::kLoe, 0.33, 0.0, 0.0}}},
                             {1, Outage2()}};
  for (const Case& k : cases) {
    const AgentDesignContext c = Context(t, k.agent);
    const ReconfigurationDesign d = DesignReconfiguration(c, k.faults, ReconfigurationMode::kThesis);
    const ChannelSets& ch = d.channels;
    NeighbourProtectionData pr;
    pr.P_healthy = c.P_healthy;
    pr.F = B * B.transpose();
    const MatrixXd BG = B * ch.gamma_hat.asDiagonal();
    pr.E_tilde = BG * BG.transpose();
    pr.E_half = B * (ch.loe.cwiseProduct(ch.xi_bound).cwiseProduct(ch.gamma_hat)).cwiseSqrt().asDiagonal();
    // The full (3.41) / (3.56): LMI (a) together with (b).
    const SdpSolution both = SolveNeighbourProtectionLmi(LmiData(c, d), pr, true);
    EXPECT_EQ(both.status, SdpStatus::kInfeasible) << "agent " << k.agent << ": " << both.message;
    // (b) alone: never solvable. With xi_M = 0 its infeasibility is weak (X(P) = 0 is missed by a
    // 2-dimensional affine family), and CSDP may report the recession direction P + t v v',
    // v in ker B', instead (kUnbounded); either way there is no optimal P.
    const SdpSolution only_b = SolveNeighbourProtectionLmi(LmiData(c, d), pr, false);
    EXPECT_FALSE(only_b.ok()) << only_b.message;
    if (ch.xi_bound.sum() > 0.0 || !ch.lost.empty()) {
      EXPECT_EQ(only_b.status, SdpStatus::kInfeasible);
    }
    // Independent check of the reduced form: X(P) = d P E_tilde P^h - P^h F P^h = 0 has no
    // symmetric solution (least-squares residual bounded away from 0).
    const SymmetricBasis basis(4);
    MatrixXd Op(16, basis.size());
    for (int v = 0; v < basis.size(); ++v) {
      const MatrixXd X = c.rows.degree * basis.E(v) * pr.E_tilde * pr.P_healthy;
      Op.col(v) = Eigen::Map<const VectorXd>(X.data(), 16);
    }
    const MatrixXd rhs = pr.P_healthy * pr.F * pr.P_healthy;
    const VectorXd b = Eigen::Map<const VectorXd>(rhs.data(), 16);
    const VectorXd sol = Op.colPivHouseholderQr().solve(b);
    EXPECT_GT((Op * sol - b).norm() / b.norm(), 1e-3) << "agent " << k.agent;
  }
}

TEST(Reconfiguration, CertificatesNegativeOnTheCaseStudyInLocalMode) {
  for (bool lf : {true, false}) {
    const Team t = MakeTeam(lf);
    for (const auto& [agent, faults] : std::vector<std::pair<int, std::vector<ActuatorFault>>>{
             {5, FaultsB()}, {1, Outage2()}, {4, Outage2()}}) {
      const AgentDesignContext c = Context(t, agent);
      const ReconfigurationResult r = ReconfigureAgent(c, faults, ReconfigurationMode::kLocal);
      EXPECT_EQ(r.status, DesignStatus::kCertified) << r.message;
      EXPECT_LT(r.certificate.margin, 0.0);
    }
  }
}

TEST(Reconfiguration, TeamStabilityWithQ1000) {
  // docs/design/ch3.md §9/§10 CHOICE Q = 1000 I: mode local stabilises every LF case, thesis mode does not
  // (thesis-mode local loops +0.34 .. +0.35 here for C/D/E with the corrected A; prototype: ~ +0.54).
  const Team t = MakeTeam(true, 1000.0);
  for (const auto& [agent, faults] : std::vector<std::pair<int, std::vector<ActuatorFault>>>{
           {5, FaultsB()}, {1, Outage2()}, {3, Stuck2At1()}, {4, Outage2()}}) {
    const AgentDesignContext c = Context(t, agent, 1000.0);
    const ReconfigurationDesign loc = DesignReconfiguration(c, faults, ReconfigurationMode::kLocal);
    const Certificate team = TeamWith(t, {{agent, AgentLoop{loc.B_eff, loc.K}}});
    EXPECT_TRUE(team.certified) << "agent " << agent << " margin " << team.margin;
    const ReconfigurationResult r = ReconfigureAgent(c, faults, ReconfigurationMode::kThesis);
    EXPECT_EQ(r.status, DesignStatus::kCertified);
    if (agent != 5) {
      EXPECT_EQ(r.mode_used, ReconfigurationMode::kLocal) << r.message;  // thesis rejected
      ASSERT_EQ(r.attempts.size(), 2u);
      EXPECT_FALSE(r.attempts[0].certificate.certified);
    }
  }
}

TEST(Reconfiguration, SubsequentFaultUsesReconfiguredNeighbour) {
  // Scenario E: agent 4 outage of actuator 2, then agent 3 LOE 50 % on actuator 2 next to it.
  const Team t = MakeTeam(true);
  const AgentDesignContext c4 = Context(t, 4);
  const ReconfigurationResult r4 = ReconfigureAgent(c4, Outage2(), ReconfigurationMode::kLocal);
  ASSERT_EQ(r4.status, DesignStatus::kCertified);
  AgentDesignContext c3 = Context(t, 3);
  const auto it = std::find(c3.rows.neighbours.begin(), c3.rows.neighbours.end(), 4);
  ASSERT_NE(it, c3.rows.neighbours.end());
  const size_t j = static_cast<size_t>(it - c3.rows.neighbours.begin());
  const ReconfigurationDesign before = DesignReconfiguration(c3, Loe2Half(), ReconfigurationMode::kThesis);
  c3.neighbours[j].loop = AgentLoop{r4.B_eff, r4.K};
  const ReconfigurationDesign after = DesignReconfiguration(c3, Loe2Half(), ReconfigurationMode::kThesis);
  EXPECT_GT((after.G - before.G).norm(), 1e-6);  // the neighbour term changed
  // H_4 = -B_4^est K_4^r enters G exactly as in the LMI: SDP agrees with the ARE.
  ReconfigurationOptions o;
  o.solver = LmiSolver::kSdp;
  const ReconfigurationDesign sdp = DesignReconfiguration(c3, Loe2Half(), ReconfigurationMode::kThesis, o);
  EXPECT_LT((after.P - sdp.P).norm() / after.P.norm(), 1e-5);
  const ReconfigurationResult r3 = ReconfigureAgent(c3, Loe2Half(), ReconfigurationMode::kLocal);
  EXPECT_EQ(r3.status, DesignStatus::kCertified) << r3.message;
  // Scenario F: agent 1 outage, then agent 4 LOE using agent 1's new gain.
  const ReconfigurationResult r1 = ReconfigureAgent(Context(t, 1), Outage2(), ReconfigurationMode::kLocal);
  AgentDesignContext c4f = Context(t, 4);
  c4f.neighbours[0].loop = AgentLoop{r1.B_eff, r1.K};  // N_4 = {1, 3}
  ASSERT_EQ(c4f.neighbours[0].id, 1);
  EXPECT_EQ(ReconfigureAgent(c4f, Loe2Half(), ReconfigurationMode::kLocal).status, DesignStatus::kCertified);
}

TEST(Reconfiguration, ConcurrentFaultsInOneAgent) {
  // LOE on actuator 1 and outage on actuator 2: S = {1}, F_tilde from the LOE channel only.
  const Team t = MakeTeam(true);
  const AgentDesignContext c = Context(t, 4);
  const std::vector<ActuatorFault> f = {{1, FaultType::kLoe, 0.6, 0.05, 0.0}, {2, FaultType::kOutage, 1, 0, 0}};
  const ReconfigurationDesign d = DesignReconfiguration(c, f, ReconfigurationMode::kLocal);
  ASSERT_EQ(d.F_half.cols(), 1);
  EXPECT_LT((d.F_half - testing::CaseB().col(0) * std::sqrt((0.6 - 0.1) * 0.6)).norm(), 1e-14);
  EXPECT_EQ(d.K.row(1).norm(), 0.0);
  EXPECT_NEAR(d.FF(0, 0), 1.0 / 0.6, 1e-12);
  const ReconfigurationResult r = ReconfigureAgent(c, f, ReconfigurationMode::kThesis);
  EXPECT_EQ(r.status, DesignStatus::kCertified) << r.message;
  // Stuck + LOE: compensation uses B_S Gamma_hat_S.
  const std::vector<ActuatorFault> g = {{1, FaultType::kLoe, 0.5, 0.0, 0.0}, {2, FaultType::kStuck, 1, 0, 1.0}};
  const ReconfigurationDesign ds = DesignReconfiguration(c, g, ReconfigurationMode::kLocal);
  EXPECT_NEAR(ds.ubar(0), -0.8252 / 0.5, 1e-4);
}

TEST(Reconfiguration, RankDeficientRowsUseTheSdp) {
  // LL star: the centre's {i} u N_i is the whole team, Rows_i = L is rank deficient.
  Graph g;
  g.edges = {{1, 2}, {1, 3}, {1, 4}};
  const HealthyDesign h = DesignHealthy(testing::CaseA(), testing::CaseB(), kI4, kI2, g);
  const AgentDesignContext c = MakeHealthyContext(testing::CaseA(), testing::CaseB(), kI4, kI2, g, 1, h);
  const ReconfigurationDesign d = DesignReconfiguration(c, Outage2(), ReconfigurationMode::kThesis);
  EXPECT_TRUE(d.used_sdp);
  ReconfigurationOptions o;
  o.solver = LmiSolver::kAre;
  EXPECT_THROW(DesignReconfiguration(c, Outage2(), ReconfigurationMode::kThesis, o), DesignError);
  const SdpSolution kro = SolveKroneckerLmi(LmiData(c, d));
  ASSERT_TRUE(kro.ok()) << kro.message;
  EXPECT_LT((d.P - SymmetricBasis(4).Assemble(kro.y)).norm() / d.P.norm(), 1e-5);
  // The local certificate restricts to the disagreement space (S = whole team).
  const ReconfigurationResult r = ReconfigureAgent(c, Outage2(), ReconfigurationMode::kThesis);
  EXPECT_EQ(r.certificate.dimension, 12);
}

TEST(Reconfiguration, UncertifiedKeepsTheCurrentGain) {
  const Team t = MakeTeam(true);
  AgentDesignContext c = Context(t, 1);
  c.min_decay = 10.0;  // unreachable decay rate: nothing can be certified
  const ReconfigurationResult r = ReconfigureAgent(c, Outage2(), ReconfigurationMode::kThesis);
  EXPECT_EQ(r.status, DesignStatus::kUncertified);
  EXPECT_EQ(r.K, c.K_current);
  EXPECT_EQ(r.FF, c.FF_current);
  EXPECT_EQ(r.ubar, c.ubar_current);
  ASSERT_EQ(r.attempts.size(), 2u);
  EXPECT_EQ(r.attempts[0].mode, ReconfigurationMode::kThesis);
  EXPECT_EQ(r.attempts[1].mode, ReconfigurationMode::kLocal);
  EXPECT_NE(r.message.find("keeping the current gain"), std::string::npos);

  // A design that cannot exist (the only usable channel cannot move the unstable part): reported,
  // not thrown.
  MatrixXd A = testing::CaseA();
  A(1, 1) = 0.5;
  A(1, 0) = 0.0;
  A(0, 1) = 0.0;  // q-dynamics unstable and decoupled from w
  MatrixXd B = testing::CaseB();
  B(1, 0) = 0.0;  // b1 only drives w
  Graph g = testing::CaseGraphLF();
  HealthyDesign h;
  h.P = kI4;
  h.K = -B.transpose();
  AgentDesignContext bad = MakeHealthyContext(A, B, kI4, kI2, g, 1, h);
  EXPECT_THROW(DesignReconfiguration(bad, Outage2(), ReconfigurationMode::kLocal), DesignError);
  const ReconfigurationResult rb = ReconfigureAgent(bad, Outage2(), ReconfigurationMode::kLocal);
  EXPECT_EQ(rb.status, DesignStatus::kUncertified);
  EXPECT_FALSE(rb.attempts[0].designed);
  EXPECT_NE(rb.attempts[0].message.find("stabilis"), std::string::npos) << rb.attempts[0].message;
}

TEST(Reconfiguration, RejectsInvalidFaultsAndContext) {
  const Team t = MakeTeam(true);
  AgentDesignContext c = Context(t, 5);
  using M = ReconfigurationMode;
  EXPECT_THROW(ReconfigureAgent(c, {{3, FaultType::kOutage, 1, 0, 0}}, M::kLocal), DesignError);
  EXPECT_THROW(ReconfigureAgent(c, {{1, FaultType::kLoe, 0.5, 0.3, 0}}, M::kLocal), DesignError);
  EXPECT_THROW(ReconfigureAgent(c, {{1, FaultType::kOutage, 1, 0, 0}, {2, FaultType::kStuck, 1, 0, 1}}, M::kLocal),
               DesignError);
  EXPECT_THROW(ReconfigureAgent(c, {{1, FaultType::kOutage, 1, 0, 0}, {1, FaultType::kLoe, 0.5, 0, 0}}, M::kLocal),
               DesignError);
  AgentDesignContext r = c;
  r.R(0, 1) = r.R(1, 0) = 0.1;
  EXPECT_THROW(ReconfigureAgent(r, Outage2(), M::kLocal), DesignError);
  AgentDesignContext n = c;
  n.neighbours.clear();
  EXPECT_THROW(ReconfigureAgent(n, Outage2(), M::kLocal), DesignError);
}

}  // namespace
}  // namespace fdir::supervisor_free
