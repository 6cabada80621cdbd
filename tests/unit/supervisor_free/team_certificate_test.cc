#include "supervisor_free/team_certificate.h"

#include <gtest/gtest.h>

#include <random>

#include <unsupported/Eigen/KroneckerProduct>
#include <unsupported/Eigen/MatrixFunctions>
#include <set>

#include "case_study.h"
#include "supervisor_free/design_error.h"
#include "supervisor_free/reconfiguration.h"
#include "supervisor_free/stuck_compensation.h"

namespace fdir::supervisor_free {
namespace {

using Eigen::MatrixXd;

const MatrixXd kI2 = MatrixXd::Identity(2, 2);

// A random graph on ids 1..N (LF: leader 0 pinned to one or two followers), connected as an
// undirected graph; directed graphs get a spanning tree from the leader / from vehicle 1.
Graph RandomGraph(std::mt19937& rng, int N, bool lf, bool undirected) {
  Graph g;
  g.undirected = undirected;
  if (lf) g.leader = 0;
  std::uniform_real_distribution<double> u(0, 1);
  for (int i = 2; i <= N; ++i) {
    const int parent = 1 + static_cast<int>(u(rng) * (i - 1));  // a tree 1 -> ... first
    g.edges.push_back({parent, i});
  }
  for (int i = 1; i <= N; ++i)
    for (int j = 1; j <= N; ++j)
      if (i != j && u(rng) < 0.2) g.edges.push_back({i, j});
  if (lf) {
    g.edges.push_back({0, 1});
    if (N > 2 && u(rng) < 0.5) g.edges.push_back({0, N});
  }
  return g;
}

struct TeamData {
  Graph graph;
  std::vector<AgentLoop> loops;
  MatrixXd L;
  bool lf = true;
};

double Centralised(const TeamData& t) { return CertifyTeam(testing::CaseA(), t.L, t.loops, t.lf).margin; }

TeamCertOutcome Distributed(const TeamData& t, int proposer, const std::map<int, AgentLoop>& proposed = {},
                            TeamCertOptions options = {}) {
  TeamCertNetwork net(MakeTeamCertConfigs(testing::CaseA(), t.graph, t.loops, options));
  TeamProposal p;
  p.id = 1;
  p.proposer = proposer;
  p.commit_step = 10;
  p.loops = proposed;
  net.Certify(p, 5);
  return net.node(proposer).outcome();
}

// Issue 14 item 1: the team's own certificate agrees with the centralised one (to 1e-3, on the sign
// when |margin| > 1e-3) on random graphs and gains, LF and LL, directed and undirected.
TEST(TeamCertificate, AgreesWithCentralisedOnRandomTeams) {
  std::mt19937 rng(20261215);
  std::normal_distribution<double> nrm(0, 1);
  int checked = 0, stable = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const int N = 3 + trial % 6;
    TeamData t;
    t.lf = trial % 2 == 0;
    const bool undirected = trial % 3 != 0;
    t.graph = RandomGraph(rng, N, t.lf, undirected);
    t.L = t.lf ? FollowerLaplacianOf(t.graph).L22 : LaplacianOf(t.graph);
    // Around the healthy design (so that both signs occur), with random perturbations and lost channels.
    const HealthyDesign h = DesignHealthy(testing::CaseA(), testing::CaseB(), MatrixXd::Identity(4, 4), kI2,
                                          t.graph);
    for (int j = 0; j < N; ++j) {
      MatrixXd K = h.K;
      for (Eigen::Index a = 0; a < K.size(); ++a) K(a) += 0.6 * nrm(rng) * std::abs(K(a));
      MatrixXd B = testing::CaseB();
      if (nrm(rng) > 1.2) B.col(1).setZero();
      t.loops.push_back({B, K});
    }
    const double c = Centralised(t);
    const TeamCertOutcome d = Distributed(t, FollowerIds(t.graph)[static_cast<size_t>(trial % N)]);
    ASSERT_TRUE(d.converged) << "trial " << trial << ": " << d.reason;
    EXPECT_NEAR(d.margin, c, 1e-3) << "trial " << trial;
    if (std::abs(c) > 1e-3) {
      EXPECT_EQ(d.margin < 0, c < 0) << "trial " << trial;
    }
    EXPECT_EQ(d.state, c < -kDefaultMinDecay ? TeamCertState::kCommitted : TeamCertState::kRejected)
        << "trial " << trial << " margin " << c;
    EXPECT_EQ(d.team_size, N);
    ++checked;
    stable += c < 0;
  }
  EXPECT_EQ(checked, 60);
  EXPECT_GT(stable, 5);       // both signs occurred
  EXPECT_LT(stable, checked);
}

// Identical gains make M derogatory (repeated Laplacian eigenvalues): the Krylov space breaks down
// early and still carries every distinct eigenvalue.
TEST(TeamCertificate, HealthyCaseStudyTeamBreaksDownEarlyAndAgrees) {
  for (bool lf : {true, false}) {
    TeamData t;
    t.lf = lf;
    t.graph = lf ? testing::CaseGraphLF() : testing::CaseGraphLL();
    t.L = lf ? FollowerLaplacianOf(t.graph).L22 : LaplacianOf(t.graph);
    const HealthyDesign h = DesignHealthy(testing::CaseA(), testing::CaseB(), 100 * MatrixXd::Identity(4, 4), kI2,
                                          t.graph);
    t.loops.assign(6, AgentLoop{testing::CaseB(), h.K});
    const TeamCertOutcome d = Distributed(t, 3);
    ASSERT_TRUE(d.converged) << d.reason;
    EXPECT_NEAR(d.margin, Centralised(t), 1e-6);
    EXPECT_LE(d.krylov_dim, lf ? 24 : 20);
    EXPECT_EQ(d.state, TeamCertState::kCommitted);
  }
}

struct CaseD {
  TeamData team;        // the team with vehicle 3 on its locally certified gain
  MatrixXd K_local;     // that gain
  MatrixXd B_eff;       // B with the stuck stern plane's column zero
  HealthyDesign healthy;
};

CaseD MakeCaseD() {
  CaseD c;
  c.team.lf = true;
  c.team.graph = testing::CaseGraphLF();
  c.team.L = FollowerLaplacianOf(c.team.graph).L22;
  const MatrixXd Q = 100 * MatrixXd::Identity(4, 4);
  c.healthy = DesignHealthy(testing::CaseA(), testing::CaseB(), Q, kI2, c.team.graph);
  const AgentDesignContext ctx =
      MakeHealthyContext(testing::CaseA(), testing::CaseB(), Q, kI2, c.team.graph, 3, c.healthy);
  const ReconfigurationResult r =
      ReconfigureAgent(ctx, {{2, FaultType::kStuck, 1.0, 0.0, 1.0}}, ReconfigurationMode::kLocal);
  EXPECT_EQ(r.status, DesignStatus::kCertified);  // locally certified ...
  c.K_local = r.K;
  c.B_eff = r.B_eff;
  for (int id : FollowerIds(c.team.graph))
    c.team.loops.push_back(id == 3 ? AgentLoop{r.B_eff, r.K} : AgentLoop{testing::CaseB(), c.healthy.K});
  return c;
}

// Issue 14 (scenario D): the locally certified gain leaves the team unstable; the team rejects it,
// every vehicle keeps its loop; a bounded search over the bow-plane row finds a team-certified gain
// that every vehicle commits at the same step.
TEST(TeamCertificate, ScenarioDRejectsTheLocalGainAndFindsATeamStableOne) {
  const CaseD c = MakeCaseD();
  const double central = Centralised(c.team);
  EXPECT_GT(central, 0.0);  // ... but the team is unstable (issue: +0.0064)
  EXPECT_NEAR(central, 0.0064, 5e-4);

  // Today's team (healthy gains) with vehicle 3 proposing its local gain.
  TeamData before = c.team;
  before.loops[2] = AgentLoop{c.B_eff, c.healthy.K};  // the fault acts, the old gain is in force
  TeamCertNetwork net(MakeTeamCertConfigs(testing::CaseA(), before.graph, before.loops));
  TeamProposal p{7, 3, 4001, {{3, AgentLoop{c.B_eff, c.K_local}}}, {}};
  net.Certify(p, 4000);
  for (int id : net.ids()) {
    const TeamCertOutcome& o = net.node(id).outcome();
    EXPECT_EQ(o.state, TeamCertState::kRejected) << "vehicle " << id;
    EXPECT_NEAR(o.margin, central, 1e-3);
    EXPECT_NE(o.reason.find("not below"), std::string::npos) << o.reason;
    EXPECT_EQ(net.node(id).LoopAt(4001).K, before.loops[static_cast<size_t>(id - 1)].K);
  }

  // The search, each evaluation one distributed round (the proposal carries the trial gain).
  const double bound = c.healthy.K.cwiseAbs().maxCoeff();
  int rounds = 0;
  auto certify = [&](const MatrixXd& K) {
    TeamCertNetwork trial(MakeTeamCertConfigs(testing::CaseA(), before.graph, before.loops));
    const TeamProposal q{1, 3, 4001, {{3, AgentLoop{c.B_eff, K}}}, {}};
    rounds += trial.Certify(q, 4000).rounds;
    const TeamCertOutcome& o = trial.node(3).outcome();
    Certificate cert;
    cert.margin = o.converged ? o.margin : std::numeric_limits<double>::infinity();
    cert.certified = o.state == TeamCertState::kCommitted;
    return cert;
  };
  MatrixXd K_healthy_rows = c.healthy.K;
  K_healthy_rows.row(1).setZero();  // the stuck stern plane's row carries nothing
  TeamGainSearchOptions so;
  so.bound = bound;
  so.max_evaluations = 300;
  const TeamGainSearchResult s = SearchTeamGain(certify, {c.K_local, K_healthy_rows}, {0}, so);
  ASSERT_TRUE(s.certified) << s.message;
  EXPECT_LT(s.margin, -0.1) << s.message;
  EXPECT_EQ(s.K.row(1).norm(), 0.0);
  EXPECT_LE(s.K.cwiseAbs().maxCoeff(), bound);
  // The centralised check agrees with what the team found.
  TeamData after = before;
  after.loops[2] = AgentLoop{c.B_eff, s.K};
  EXPECT_NEAR(Centralised(after), s.margin, 1e-3);
  EXPECT_GT(rounds, 0);

  // Commit: every vehicle switches at the same step, none before.
  TeamCertNetwork commit(MakeTeamCertConfigs(testing::CaseA(), before.graph, before.loops));
  commit.Certify({8, 3, 4001, {{3, AgentLoop{c.B_eff, s.K}}}, {}}, 4000);
  for (int id : commit.ids()) {
    EXPECT_EQ(commit.node(id).outcome().state, TeamCertState::kCommitted) << id;
    EXPECT_EQ(commit.node(id).outcome().commit_step, 4001);
  }
  EXPECT_EQ(commit.node(3).LoopAt(4000).K, c.healthy.K);
  EXPECT_EQ(commit.node(3).LoopAt(4001).K, s.K);
}

TeamData CaseHealthyLF() {
  TeamData t;
  t.graph = testing::CaseGraphLF();
  t.L = FollowerLaplacianOf(t.graph).L22;
  const HealthyDesign h = DesignHealthy(testing::CaseA(), testing::CaseB(), 100 * MatrixXd::Identity(4, 4), kI2,
                                        t.graph);
  t.loops.assign(6, AgentLoop{testing::CaseB(), h.K});
  return t;
}

// Bad input: a proposal for a step already past is dropped everywhere, the gain in force kept.
TEST(TeamCertificate, LateProposalIsDropped) {
  const TeamData t = CaseHealthyLF();
  TeamCertNetwork net(MakeTeamCertConfigs(testing::CaseA(), t.graph, t.loops));
  const MatrixXd K2 = 0.5 * t.loops[0].K;
  net.Certify({3, 3, 100, {{3, AgentLoop{testing::CaseB(), K2}}}, {}}, 100);  // commit step == now
  for (int id : net.ids()) {
    EXPECT_EQ(net.node(id).outcome().state, TeamCertState::kDropped) << id;
    EXPECT_EQ(net.node(id).LoopAt(1000).K, t.loops[0].K);
  }
  EXPECT_NE(net.node(3).outcome().reason.find("already past"), std::string::npos) << net.node(3).outcome().reason;
  // Also when the step passes during the round (1 round per step, commit 3 steps ahead): the
  // proposal is still dropped, never half applied.
  TeamCertNetwork slow(MakeTeamCertConfigs(testing::CaseA(), t.graph, t.loops));
  slow.Certify({4, 3, 103, {{3, AgentLoop{testing::CaseB(), K2}}}, {}}, 100, /*rounds_per_step=*/1);
  std::set<TeamCertState> states;
  for (int id : slow.ids()) {
    states.insert(slow.node(id).outcome().state);
    EXPECT_EQ(slow.node(id).LoopAt(1000).K, t.loops[0].K) << id;
  }
  EXPECT_EQ(states.count(TeamCertState::kCommitted), 0u);
}

// Bad input: a vehicle lost during the round: every other vehicle drops the proposal.
TEST(TeamCertificate, VehicleLostMidRoundDropsTheProposal) {
  const TeamData t = CaseHealthyLF();
  TeamCertNetwork net(MakeTeamCertConfigs(testing::CaseA(), t.graph, t.loops));
  net.LoseVehicle(5, 20);
  const MatrixXd K2 = 0.9 * t.loops[0].K;
  const auto run = net.Certify({5, 3, 1000, {{3, AgentLoop{testing::CaseB(), K2}}}, {}}, 0);
  EXPECT_LT(run.rounds, 1000);
  for (int id : net.ids()) {
    if (id == 5) continue;
    EXPECT_EQ(net.node(id).outcome().state, TeamCertState::kDropped) << id;
    EXPECT_EQ(net.node(id).LoopAt(1000).K, t.loops[0].K);
  }
  EXPECT_NE(net.node(3).outcome().reason.find("lost"), std::string::npos) << net.node(3).outcome().reason;
}

// Non-convergence (a step budget below the Krylov dimension): rejected, nothing applied.
TEST(TeamCertificate, NonConvergenceIsDetected) {
  TeamData t = CaseHealthyLF();
  t.loops[1].K *= 0.7;  // not identical: the Krylov space needs more than 3 steps
  TeamCertOptions o;
  o.max_steps = 3;
  TeamCertNetwork net(MakeTeamCertConfigs(testing::CaseA(), t.graph, t.loops, o));
  net.Certify({6, 2, 10, {{2, AgentLoop{testing::CaseB(), t.loops[0].K}}}, {}}, 0);
  for (int id : net.ids()) {
    const TeamCertOutcome& out = net.node(id).outcome();
    EXPECT_EQ(out.state, TeamCertState::kRejected) << id;
    EXPECT_FALSE(out.converged);
    EXPECT_NE(out.reason.find("did not converge"), std::string::npos) << out.reason;
    EXPECT_EQ(net.node(id).LoopAt(10).K, t.loops[static_cast<size_t>(id - 1)].K);
  }
}

// Issue 14 item 3 (leaderless scenario D, vehicle 3's stern plane stuck at 1 rad): the team's own
// steady-error query agrees with the centralised e_s, and the chosen compensation minimises the
// predicted steady cost rate (Q = 100 I on e, R = I on u = K e), never worse than none nor than the
// thesis' B-2 choice, within |u| <= 1 rad.
TEST(TeamCertificate, StuckCompensationMinimisesTheTeamSteadyCost) {
  const Graph g = testing::CaseGraphLL();
  const MatrixXd L = LaplacianOf(g);
  const MatrixXd Q = 100 * MatrixXd::Identity(4, 4);
  const HealthyDesign h = DesignHealthy(testing::CaseA(), testing::CaseB(), Q, kI2, g);
  const ReconfigurationResult r =
      ReconfigureAgent(MakeHealthyContext(testing::CaseA(), testing::CaseB(), Q, kI2, g, 3, h),
                       {{2, FaultType::kStuck, 1.0, 0.0, 1.0}}, ReconfigurationMode::kLocal);
  ASSERT_EQ(r.stuck_method, StuckMethod::kL1);
  std::vector<AgentLoop> loops(6, AgentLoop{testing::CaseB(), h.K});
  loops[2] = AgentLoop{r.B_eff, r.K};
  ASSERT_LT(CertifyTeam(testing::CaseA(), L, loops, false).margin, 0.0);
  const MatrixXd Bu = testing::CaseB().col(0);              // usable bow plane, Gamma_hat = 1
  const Eigen::VectorXd c = testing::CaseB().col(1) * 1.0;  // stuck stern plane at 1 rad
  auto central = [&](const Eigen::VectorXd& u) {
    const Eigen::VectorXd e = SteadyStateError(testing::CaseA(), L, loops, 2, Bu * u + c, false);
    double f = 0;
    for (int j = 0; j < 6; ++j) {
      const Eigen::VectorXd ej = e.segment(4 * j, 4), uj = loops[static_cast<size_t>(j)].K * ej;
      f += 0.5 * (ej.dot(Q * ej) + uj.squaredNorm());
    }
    return f;
  };
  std::vector<TeamCertNodeConfig> cfg = MakeTeamCertConfigs(testing::CaseA(), g, loops);
  for (auto& k : cfg) {
    k.Q = Q;
    k.R = kI2;
  }
  int queries = 0;
  auto team = [&](const Eigen::VectorXd& u) {
    TeamCertNetwork net(cfg);
    net.Certify({100 + queries++, 3, 10, {}, Bu * u + c}, 0);
    const TeamCertOutcome& o = net.node(3).outcome();
    EXPECT_EQ(o.state, TeamCertState::kAnswered) << o.reason;
    EXPECT_EQ(net.node(1).outcome().steady_cost_rate, o.steady_cost_rate);  // the same figure everywhere
    EXPECT_EQ(net.node(1).LoopAt(100).K, loops[0].K);                       // a query commits nothing
    return o.state == TeamCertState::kAnswered ? o.steady_cost_rate : std::numeric_limits<double>::infinity();
  };
  const Eigen::VectorXd none = Eigen::VectorXd::Zero(1);
  const Eigen::VectorXd b2 = r.ubar.head(1);
  EXPECT_NEAR(team(none), central(none), 1e-6 * central(none));
  EXPECT_NEAR(team(b2), central(b2), 1e-6 * central(b2));
  const StuckChoice choice = ChooseStuckCompensation(team, 1, {b2}, 1.0);
  EXPECT_LE(choice.steady_rate, choice.steady_rate_none);
  EXPECT_LE(choice.steady_rate, central(b2) * (1 + 1e-9));
  EXPECT_LE(choice.u.cwiseAbs().maxCoeff(), 1.0);
  // The minimum over a fine grid of the box (centralised) is not below the choice.
  double grid = std::numeric_limits<double>::infinity();
  for (double u = -1; u <= 1; u += 1e-3) grid = std::min(grid, central(Eigen::VectorXd::Constant(1, u)));
  EXPECT_LE(choice.steady_rate, grid * (1 + 1e-6));
  RecordProperty("rate_none", std::to_string(choice.steady_rate_none));
  RecordProperty("rate_b2", std::to_string(central(b2)));
  RecordProperty("rate_chosen", std::to_string(choice.steady_rate));
  RecordProperty("u_chosen", std::to_string(choice.u(0)));
  RecordProperty("u_b2", std::to_string(b2(0)));
  RecordProperty("chosen", choice.chosen);
  RecordProperty("queries", std::to_string(choice.queries));
}

TEST(TeamCertificate, RejectsBadConfiguration) {
  const TeamData t = CaseHealthyLF();
  std::vector<TeamCertNodeConfig> cfg = MakeTeamCertConfigs(testing::CaseA(), t.graph, t.loops);
  TeamCertNodeConfig bad = cfg[0];
  bad.loop.K = MatrixXd::Zero(2, 3);
  EXPECT_THROW(TeamCertNode{bad}, DesignError);
  bad = cfg[0];
  bad.links = {4, 3};
  EXPECT_THROW(TeamCertNode{bad}, DesignError);
  bad = cfg[0];
  bad.in_weights.emplace_back(99, -1.0);
  EXPECT_THROW(TeamCertNode{bad}, DesignError);
  EXPECT_THROW(MakeTeamCertConfigs(testing::CaseA(), t.graph, {t.loops[0]}), DesignError);
  EXPECT_THROW(SearchTeamGain([](const MatrixXd&) { return Certificate{}; }, {}, {0}, {}), DesignError);
  TeamGainSearchOptions so;
  so.bound = 0;
  EXPECT_THROW(SearchTeamGain([](const MatrixXd&) { return Certificate{}; }, {t.loops[0].K}, {0}, so), DesignError);
}

// Links as over DDS: every message takes 1..6 ticks, per link in order (a DDS writer's samples
// arrive in order). The delays come from the caller's generator.
class AsyncLinks {
 public:
  explicit AsyncLinks(std::mt19937& rng) : rng_(rng) {}
  void Post(std::vector<TeamCertMessage> msgs) {
    for (auto& m : msgs) {
      long& last = link_clock_[{m.from, m.to}];
      last = std::max(last, tick + delay_(rng_));
      flight_.emplace(last, std::move(m));
    }
  }
  /// The next tick: the messages due by then, per receiving vehicle.
  std::map<int, std::vector<TeamCertMessage>> Advance() {
    ++tick;
    std::map<int, std::vector<TeamCertMessage>> inbox;
    while (!flight_.empty() && flight_.begin()->first <= tick) {
      inbox[flight_.begin()->second.to].push_back(flight_.begin()->second);
      flight_.erase(flight_.begin());
    }
    return inbox;
  }
  bool empty() const { return flight_.empty(); }
  long tick = 0;

 private:
  std::mt19937& rng_;
  std::uniform_int_distribution<int> delay_{1, 6};
  std::map<std::pair<int, int>, long> link_clock_;  // (from, to) -> last delivery tick (FIFO per link)
  std::multimap<long, TeamCertMessage> flight_;
};

// Asynchronous delivery (AsyncLinks); a vehicle runs whenever something arrived. The tree then
// depends on the delays, but the sums are exact, so the margin is bit for bit the synchronous one.
// Proposals follow one another as soon as the proposer is done (as the agent's search does), so a
// later session can overtake the end of an earlier one on some link. Returns the proposer's outcomes.
std::vector<TeamCertOutcome> Asynchronous(const TeamData& t, const std::vector<TeamProposal>& proposals, unsigned seed) {
  TeamCertOptions o;
  o.timeout_rounds = 1 << 30;  // the runtime times out on the wall clock instead
  std::map<int, TeamCertNode> nodes;
  for (const auto& c : MakeTeamCertConfigs(testing::CaseA(), t.graph, t.loops, o)) nodes.emplace(c.id, TeamCertNode(c));
  std::mt19937 rng(seed);
  AsyncLinks links(rng);
  auto post = [&](std::vector<TeamCertMessage> msgs) { links.Post(std::move(msgs)); };
  const int proposer = proposals.front().proposer;
  std::vector<TeamCertOutcome> outcomes;
  size_t next = 0;
  post(nodes.at(proposer).Propose(proposals[next++], 5));
  while (!links.empty() && links.tick < 100000) {
    for (auto& [id, msgs] : links.Advance()) {
      const bool was = nodes.at(id).Running();
      post(nodes.at(id).Round(msgs, 5));
      if (id == proposer && was && !nodes.at(id).Running()) {
        outcomes.push_back(nodes.at(id).outcome());
        if (next < proposals.size()) post(nodes.at(proposer).Propose(proposals[next++], 5));
      }
    }
  }
  return outcomes;
}

TEST(TeamCertificate, MarginDoesNotDependOnTheTreeOrTheDeliveryOrder) {
  const CaseD c = MakeCaseD();
  TeamData before = c.team;
  before.loops[2] = AgentLoop{c.B_eff, c.healthy.K};
  const TeamProposal p{9, 3, 10, {{3, AgentLoop{c.B_eff, c.K_local}}}, {}};
  TeamCertNetwork sync(MakeTeamCertConfigs(testing::CaseA(), before.graph, before.loops));
  sync.Certify(p, 5);
  const TeamCertOutcome ref = sync.node(3).outcome();
  ASSERT_TRUE(ref.converged) << ref.reason;
  std::vector<TeamProposal> sequence;
  for (long k = 0; k < 4; ++k) {
    TeamProposal q = p;
    q.id = p.id + k;
    q.trial = k < 3;
    sequence.push_back(q);
  }
  for (unsigned seed : {1u, 2u, 3u, 4u, 5u}) {
    const std::vector<TeamCertOutcome> a = Asynchronous(before, sequence, seed);
    ASSERT_EQ(a.size(), sequence.size()) << "seed " << seed << ": a session stalled";
    for (size_t k = 0; k < a.size(); ++k) {
      ASSERT_EQ(a[k].state, k < 3 ? TeamCertState::kAnswered : TeamCertState::kRejected)
          << "seed " << seed << " session " << k << ": " << a[k].reason;
      EXPECT_EQ(a[k].margin, ref.margin) << "seed " << seed;  // bit for bit
      EXPECT_EQ(a[k].krylov_dim, ref.krylov_dim) << "seed " << seed;
    }
  }
}

// Two proposals made at the same control step (vehicles 3 and 4, each a trial then a commit), over
// asynchronous delivery, with every vehicle declaring the step (SetStepStatus: its FDI has run) at a
// random tick and each proposer starting when it is ready. With the barrier the outcome is that of
// the proposals decided in ascending proposer id: 3 against 4's old loop, then 4 against 3's
// committed one, bit for bit, whatever the timing. `barrier` false: the same runs without it.
struct SameStepRun {
  std::map<int, std::vector<TeamCertOutcome>> decided;  // per proposer: its non-pre-empted outcomes
  std::map<int, MatrixXd> loop_at_commit;               // every vehicle's LoopAt(5).K
  int preempted = 0;
  bool finished = false;
};
SameStepRun SameStep(const TeamData& t, const std::map<int, MatrixXd>& gains, unsigned seed, bool barrier) {
  TeamCertOptions o;
  o.timeout_rounds = 1 << 30;
  std::map<int, TeamCertNode> nodes;
  for (const auto& c : MakeTeamCertConfigs(testing::CaseA(), t.graph, t.loops, o)) nodes.emplace(c.id, TeamCertNode(c));
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> ready(1, 3000);
  AsyncLinks links(rng);
  auto post = [&](std::vector<TeamCertMessage> msgs) { links.Post(std::move(msgs)); };
  constexpr long kStep = 5, kNow = 4;
  struct Proposer {
    std::vector<TeamProposal> todo;
    size_t next = 0;
    long counter = 0;
    bool mine = false;  // its own session runs
    long session = 0;   // its id
  };
  std::map<int, Proposer> proposers;
  std::map<int, long> ready_at;
  for (auto& [id, node] : nodes) {
    ready_at[id] = ready(rng);
    node.SetStepStatus(kStep - 1, false, kNow);  // every vehicle has declared the previous step
  }
  for (const auto& [id, K] : gains)
    for (bool trial : {true, false}) {
      TeamProposal p;
      p.proposer = id;
      p.commit_step = kStep;
      p.loops = {{id, AgentLoop{testing::CaseB(), K}}};
      p.trial = trial;
      p.barrier_step = barrier ? kStep : -1;
      proposers[id].todo.push_back(p);
    }
  SameStepRun run;
  auto start = [&](int id) {  // as TeamCertSession::RunSession: pre-empt a newer session, else wait
    Proposer& pr = proposers.at(id);
    TeamCertNode& n = nodes.at(id);
    TeamProposal p = pr.todo[pr.next];
    p.id = ((kStep + 1) * 64 + id) * 1024 + pr.counter;
    if (n.Running() && n.outcome().session > p.id) post(n.Abandon("pre-empted", true));
    if (n.Running()) return;
    ++pr.counter;
    post(n.Propose(p, kNow));
    pr.mine = true;
    pr.session = p.id;
  };
  while (links.tick < 200000) {
    auto inbox = links.Advance();
    for (auto& [id, n] : nodes)
      if (links.tick == ready_at[id]) post(n.SetStepStatus(kStep, proposers.count(id) > 0, kNow));
    for (auto& [id, msgs] : inbox) post(nodes.at(id).Round(msgs, kNow));
    bool all_done = true;
    for (auto& [id, pr] : proposers) {
      TeamCertNode& n = nodes.at(id);
      if (pr.mine && (!n.Running() || n.outcome().session != pr.session)) {  // its own session ended here
        pr.mine = false;
        if (n.outcome().session != pr.session || n.outcome().preempted) {  // pre-empted (another session joined since)
          ++run.preempted;
        } else {
          run.decided[id].push_back(n.outcome());
          if (++pr.next == pr.todo.size()) post(n.SetStepStatus(kStep, false, kNow));  // decided: no longer proposing
        }
      }
      if (pr.next < pr.todo.size()) {
        all_done = false;
        if (links.tick >= ready_at[id] && !pr.mine && links.tick % 7 == 0) start(id);  // retries are not immediate
      }
    }
    if (all_done && links.empty()) {
      run.finished = true;
      break;
    }
  }
  for (const auto& [id, n] : nodes) run.loop_at_commit[id] = n.LoopAt(kStep).K;
  return run;
}

TEST(TeamCertificate, SameStepProposalsAreDecidedInProposerOrder) {
  const TeamData t = CaseHealthyLF();
  const std::map<int, MatrixXd> gains = {{3, 0.8 * t.loops[2].K}, {4, 1.3 * t.loops[3].K}};
  // Reference: 3's trial and commit, then 4's, one after the other on one synchronous network.
  TeamCertNetwork ref(MakeTeamCertConfigs(testing::CaseA(), t.graph, t.loops));
  std::map<int, std::vector<TeamCertOutcome>> expected;
  long id = 1;
  for (const auto& [v, K] : gains)
    for (bool trial : {true, false}) {
      TeamProposal p{id++, v, 5, {{v, AgentLoop{testing::CaseB(), K}}}, {}};
      p.trial = trial;
      ref.Certify(p, 4);
      expected[v].push_back(ref.node(v).outcome());
    }
  ASSERT_EQ(expected[3][1].state, TeamCertState::kCommitted) << expected[3][1].reason;
  ASSERT_EQ(expected[4][1].state, TeamCertState::kCommitted) << expected[4][1].reason;
  ASSERT_NE(expected[4][0].margin, Centralised(t)) << "4's margin must depend on 3's commit";
  int preempted = 0, differs_without = 0;
  for (unsigned seed = 1; seed <= 12; ++seed) {
    const SameStepRun run = SameStep(t, gains, seed, true);
    ASSERT_TRUE(run.finished) << "seed " << seed << ": a session stalled";
    preempted += run.preempted;
    for (int v : {3, 4}) {
      ASSERT_EQ(run.decided.at(v).size(), 2u) << "seed " << seed << " vehicle " << v;
      for (size_t k = 0; k < 2; ++k) {
        EXPECT_EQ(run.decided.at(v)[k].state, expected[v][k].state) << "seed " << seed << " vehicle " << v << ": "
                                                                     << run.decided.at(v)[k].reason;
        EXPECT_EQ(run.decided.at(v)[k].margin, expected[v][k].margin) << "seed " << seed << " vehicle " << v;  // bit for bit
      }
    }
    for (const auto& [v, K] : run.loop_at_commit) EXPECT_EQ(K, ref.node(v).LoopAt(5).K) << "seed " << seed << " vehicle " << v;
    // Without the barrier the outcome depends on who is ready first.
    const SameStepRun free = SameStep(t, gains, seed, false);
    bool same = free.finished && free.decided.count(4) && free.decided.at(4).size() == 2 &&
                free.decided.at(4)[0].margin == expected[4][0].margin;
    if (!same) ++differs_without;
  }
  EXPECT_GT(preempted, 0) << "no seed exercised a pre-emption";
  EXPECT_GT(differs_without, 0) << "without the barrier every seed gave the ordered result: the test shows nothing";
  RecordProperty("preempted_sessions", std::to_string(preempted));
  RecordProperty("seeds_differing_without_barrier", std::to_string(differs_without));
}

// A trial (one evaluation of the search) reports the margin everywhere and commits nothing.
TEST(TeamCertificate, TrialAnswersTheMarginAndCommitsNothing) {
  const TeamData t = CaseHealthyLF();
  const MatrixXd K2 = 0.9 * t.loops[0].K;
  TeamProposal p{5, 3, 10, {{3, AgentLoop{testing::CaseB(), K2}}}, {}};
  p.trial = true;
  TeamCertNetwork net(MakeTeamCertConfigs(testing::CaseA(), t.graph, t.loops));
  net.Certify(p, 5);
  TeamData after = t;
  after.loops[2].K = K2;
  for (int id : net.ids()) {
    const TeamCertOutcome& o = net.node(id).outcome();
    EXPECT_EQ(o.state, TeamCertState::kAnswered) << id;
    EXPECT_NEAR(o.margin, Centralised(after), 1e-3) << id;
    EXPECT_EQ(net.node(id).LoopAt(1000).K, t.loops[0].K) << id;
  }
  // SetLoop / Abandon: a new loop in force outside a session; a session abandoned is dropped.
  TeamCertNode& n3 = net.node(3);
  n3.SetLoop(AgentLoop{testing::CaseB(), K2});
  EXPECT_EQ(n3.LoopAt(0).K, K2);
  EXPECT_THROW(n3.SetLoop(AgentLoop{testing::CaseB(), MatrixXd::Zero(2, 3)}), DesignError);
  const auto first = n3.Propose({6, 3, 10, {}, {}}, 5);
  ASSERT_TRUE(n3.Running());
  EXPECT_THROW(n3.SetLoop(AgentLoop{testing::CaseB(), K2}), DesignError);
  const auto aborts = n3.Abandon("lost");
  EXPECT_FALSE(n3.Running());
  EXPECT_EQ(n3.outcome().state, TeamCertState::kDropped);
  EXPECT_EQ(n3.outcome().reason, "lost");
  EXPECT_FALSE(aborts.empty());
  EXPECT_FALSE(first.empty());
}

// Issue 14 item 2: a proposal re-tunes neighbours (K_j -> c K_j, held by j): accepted only within each
// re-tuned vehicle's bound and with its own block stable; committed by every vehicle at the commit
// step, or by none (one vehicle refusing stops everything, a trial included).
TEST(TeamCertificate, CooperativeRetuningCommitsAtOneStepOrNotAtAll) {
  const CaseD c = MakeCaseD();
  TeamData before = c.team;
  before.loops[2] = AgentLoop{c.B_eff, c.healthy.K};
  const double hb = c.healthy.K.cwiseAbs().maxCoeff();
  auto configs = [&](double bound_of_4) {
    std::vector<TeamCertNodeConfig> cfg = MakeTeamCertConfigs(testing::CaseA(), before.graph, before.loops);
    for (auto& k : cfg) k.retune_bound = k.id == 4 ? bound_of_4 : 3 * hb;
    return cfg;
  };
  TeamProposal p{11, 3, 4001, {{3, AgentLoop{c.B_eff, c.K_local}}}, {}};
  p.retune = {{1, 2.0}, {2, 2.0}, {4, 2.0}, {5, 2.0}, {3, 5.0}};  // 3 is in loops: its loop wins
  TeamData after = before;
  after.loops[2].K = c.K_local;
  for (int j : {1, 2, 4, 5}) after.loops[static_cast<size_t>(j - 1)].K = 2.0 * c.healthy.K;
  const double central = Centralised(after);
  {
    TeamCertNetwork net(configs(3 * hb));
    net.Certify(p, 4000);
    for (int id : net.ids()) {
      const TeamCertOutcome& o = net.node(id).outcome();
      EXPECT_NEAR(o.margin, central, 1e-3) << id;
      ASSERT_EQ(o.state, central < 0 ? TeamCertState::kCommitted : TeamCertState::kRejected) << id << " " << o.reason;
      EXPECT_EQ(net.node(id).LoopAt(4000).K, before.loops[static_cast<size_t>(id - 1)].K) << id;  // none before
      if (central < 0) {
        EXPECT_EQ(net.node(id).LoopAt(4001).K, after.loops[static_cast<size_t>(id - 1)].K) << id;
      }
    }
  }
  // Vehicle 4 allows less than 2 x its gain: it refuses, nobody applies anything, a trial is refused too.
  for (bool trial : {false, true}) {
    TeamProposal q = p;
    q.trial = trial;
    TeamCertNetwork net(configs(1.5 * hb));
    net.Certify(q, 4000);
    for (int id : net.ids()) {
      const TeamCertOutcome& o = net.node(id).outcome();
      EXPECT_EQ(o.state, TeamCertState::kRejected) << id;
      EXPECT_EQ(o.retune_refused, 1) << id;
      EXPECT_NE(o.reason.find("re-tuned vehicle refused"), std::string::npos) << o.reason;
      EXPECT_EQ(net.node(id).LoopAt(4001).K, before.loops[static_cast<size_t>(id - 1)].K) << id;
    }
  }
  // A re-tune whose own block is not stable is refused even within the bound (c K with c tiny: A's
  // integrators are left nearly open).
  TeamProposal tiny = p;
  tiny.retune = {{4, 1e-9}};
  TeamCertNetwork net(configs(3 * hb));
  net.Certify(tiny, 4000);
  EXPECT_EQ(net.node(4).outcome().state, TeamCertState::kRejected);
  EXPECT_EQ(net.node(4).outcome().retune_refused, 1);
  // Malformed factors are bad proposals (dropped, nothing applied).
  TeamProposal bad = p;
  bad.retune = {{4, -1.0}};
  TeamCertNetwork nb(configs(3 * hb));
  nb.Certify(bad, 4000);
  EXPECT_EQ(nb.node(4).outcome().state, TeamCertState::kDropped);
  EXPECT_EQ(nb.node(4).LoopAt(4001).K, c.healthy.K);
}

// Issue 14 item 2, a case where the own rows cannot do it: scenario D with vehicle 3's search bounded
// to a fifth of the healthy gain's largest entry and a required decay rate of 0.12 /s. The own-row
// search stays above -0.12; with the neighbours (its links 1, 2, 4, 5) re-tuned the team reaches it.
// Every evaluation is a distributed round; the result agrees with the centralised check.
TEST(TeamCertificate, OwnRowsFailButCooperativeRetuningSucceeds) {
  const CaseD c = MakeCaseD();
  TeamData before = c.team;
  before.loops[2] = AgentLoop{c.B_eff, c.healthy.K};
  const double hb = c.healthy.K.cwiseAbs().maxCoeff();
  TeamCertOptions opt;
  opt.min_decay = 0.12;
  std::vector<TeamCertNodeConfig> cfg = MakeTeamCertConfigs(testing::CaseA(), before.graph, before.loops, opt);
  for (auto& k : cfg) k.retune_bound = 3 * hb;
  const std::vector<int> links = cfg[2].links;
  ASSERT_EQ(links, (std::vector<int>{1, 2, 4, 5}));
  long id = 100;
  auto certify = [&](const MatrixXd& K, double scale) {
    TeamCertNetwork net(cfg);
    TeamProposal p{id++, 3, 4001, {{3, AgentLoop{c.B_eff, K}}}, {}};
    if (scale != 1.0)
      for (int j : links) p.retune[j] = scale;
    p.trial = true;
    net.Certify(p, 4000);
    const TeamCertOutcome& o = net.node(3).outcome();
    Certificate cert;
    cert.margin = (o.state == TeamCertState::kAnswered && o.converged) ? o.margin : std::numeric_limits<double>::infinity();
    cert.certified = cert.margin < -opt.min_decay;
    return cert;
  };
  MatrixXd Kh = c.healthy.K;
  Kh.row(1).setZero();
  CooperativeSearchOptions so;
  so.own.bound = 0.2 * hb;
  so.own.max_evaluations = 60;
  so.own.target_margin = -opt.min_decay;
  // The own rows alone: not enough.
  const TeamGainSearchResult own = SearchTeamGain([&](const MatrixXd& K) { return certify(K, 1.0); }, {c.K_local, Kh}, {0},
                                                  so.own);
  EXPECT_FALSE(own.certified) << own.message;
  EXPECT_GT(own.margin, -0.12);
  const CooperativeSearchResult coop = SearchCooperativeGain(certify, {c.K_local, Kh}, {0}, so);
  ASSERT_TRUE(coop.search.certified) << coop.search.message;
  EXPECT_GT(coop.scale, 1.0);
  EXPECT_LT(coop.search.margin, -0.12);
  EXPECT_LE(coop.search.K.cwiseAbs().maxCoeff(), 0.2 * hb);
  EXPECT_EQ(coop.search.K.row(1).norm(), 0.0);
  TeamData after = before;
  after.loops[2].K = coop.search.K;
  for (int j : links) after.loops[static_cast<size_t>(j - 1)].K = coop.scale * c.healthy.K;
  EXPECT_NEAR(Centralised(after), coop.search.margin, 1e-3);
  // Deterministic: the same search again gives the same gain, scale and evaluations.
  const CooperativeSearchResult again = SearchCooperativeGain(certify, {c.K_local, Kh}, {0}, so);
  EXPECT_EQ(again.search.K, coop.search.K);
  EXPECT_EQ(again.scale, coop.scale);
  EXPECT_EQ(again.search.evaluations, coop.search.evaluations);
  // The commit: the proposer's rows and the neighbours' re-tuned gains, at one step.
  TeamProposal p{999, 3, 4001, {{3, AgentLoop{c.B_eff, coop.search.K}}}, {}};
  for (int j : links) p.retune[j] = coop.scale;
  TeamCertNetwork net(cfg);
  net.Certify(p, 4000);
  for (int v : net.ids()) {
    EXPECT_EQ(net.node(v).outcome().state, TeamCertState::kCommitted) << v;
    EXPECT_EQ(net.node(v).LoopAt(4001).K, after.loops[static_cast<size_t>(v - 1)].K) << v;
  }
  RecordProperty("own_margin", std::to_string(own.margin));
  RecordProperty("coop_margin", std::to_string(coop.search.margin));
  RecordProperty("coop_scale", std::to_string(coop.scale));
  RecordProperty("evaluations", std::to_string(coop.search.evaluations));
  EXPECT_THROW(SearchCooperativeGain(certify, {Kh}, {0}, [&] { auto o = so; o.scales = {1.0}; return o; }()), DesignError);
}

// Issue 14: a lost vehicle is no certificate link: after SetRows from the graph without it, a session
// never waits for it, N excludes it and the margin is the remaining team's.
TEST(TeamCertificate, LostVehicleIsNoLinkAfterSetRows) {
  const TeamData t = CaseHealthyLF();
  TeamCertNetwork net(MakeTeamCertConfigs(testing::CaseA(), t.graph, t.loops));
  net.LoseVehicle(5, 0);
  const Graph remaining = WithoutVehicles(t.graph, {5});
  const std::vector<AgentLoop> rem_loops(5, t.loops[0]);
  for (const TeamCertNodeConfig& k : MakeTeamCertConfigs(testing::CaseA(), remaining, rem_loops))
    if (k.id != 5) {
      EXPECT_FALSE(std::binary_search(k.links.begin(), k.links.end(), 5)) << k.id;
      net.node(k.id).SetRows(k);
    }
  const MatrixXd K2 = 0.9 * t.loops[0].K;
  const auto run = net.Certify({21, 3, 1000, {{3, AgentLoop{testing::CaseB(), K2}}}, {}}, 0);
  EXPECT_LT(run.rounds, 1000);
  // The remaining team: vehicles 1, 2, 3, 4, 6 (vehicle 5 removed from the graph and the matrix).
  Graph g;
  g.leader = 0;
  g.undirected = true;
  g.edges = {{1, 3}, {1, 4}, {1, 5}, {2, 3}, {2, 5}, {3, 4}, {0, 3}, {0, 5}};  // vehicle 6 relabelled 5
  std::vector<AgentLoop> loops(5, t.loops[0]);
  loops[2].K = K2;
  const double central = CertifyTeam(testing::CaseA(), FollowerLaplacianOf(g).L22, loops, true).margin;
  for (int id : net.ids()) {
    if (id == 5) continue;
    const TeamCertOutcome& o = net.node(id).outcome();
    EXPECT_EQ(o.state, TeamCertState::kCommitted) << id << " " << o.reason;
    EXPECT_EQ(o.team_size, 5) << id;
    EXPECT_NEAR(o.margin, central, 1e-6) << id;
  }
  // SetRows is refused during a session and for another vehicle's rows.
  TeamCertNode& n3 = net.node(3);
  EXPECT_THROW(n3.SetRows(MakeTeamCertConfigs(testing::CaseA(), remaining, rem_loops)[0]), DesignError);
  n3.Propose({22, 3, 2000, {}, {}}, 0);
  ASSERT_TRUE(n3.Running());
  EXPECT_THROW(n3.SetRows(MakeTeamCertConfigs(testing::CaseA(), remaining, rem_loops)[2]), DesignError);
}

// Issue 14 item 4: the centralised prediction of every vehicle's command from the current error,
// u_j(t) = K_j e_j(t) + (j = proposer ? ubar : 0), e(t) = e_s + expm(M t) (e(0) - e_s), on the grid
// t = 0, dt, ..., T: the largest ratio |u_jk| / u_max_jk (vehicle, channel, t), and the largest ratio
// on a grid beyond T (up to t_end) for the tail bound.
struct CentralPeak {
  double ratio = 0.0, time = 0.0, beyond = 0.0;
  int vehicle = -1, channel = -1;
};
CentralPeak CentralTransient(const TeamData& t, const std::vector<int>& ids, const Eigen::VectorXd& e0,
                             const Eigen::VectorXd& es, const std::map<int, Eigen::VectorXd>& u_max, int proposer,
                             const Eigen::VectorXd& ubar, double T, double dt, double t_end) {
  const MatrixXd M = TeamClosedLoopMatrix(testing::CaseA(), t.L, t.loops);
  const MatrixXd step = (M * dt).exp();
  Eigen::VectorXd v = e0 - es;
  CentralPeak c;
  const long points = static_cast<long>(std::floor(T / dt + 1e-9)), last = static_cast<long>(std::floor(t_end / dt));
  for (long s = 0; s <= last; ++s) {
    if (s > 0) v = step * v;
    for (size_t j = 0; j < ids.size(); ++j) {
      if (!u_max.count(ids[j])) continue;
      Eigen::VectorXd u = t.loops[j].K * (es + v).segment(4 * static_cast<Eigen::Index>(j), 4);
      if (ids[j] == proposer && ubar.size()) u += ubar;
      for (Eigen::Index k = 0; k < u.size(); ++k) {
        const double r = std::abs(u(k)) / u_max.at(ids[j])(k);
        if (s <= points && r > c.ratio) c = {r, static_cast<double>(s) * dt, c.beyond, ids[j], static_cast<int>(k)};
        if (s >= points) c.beyond = std::max(c.beyond, r);
      }
    }
  }
  return c;
}

TeamProposal TransientProposal(long id, int proposer, double T, double dt) {
  TeamProposal p;
  p.id = id;
  p.proposer = proposer;
  p.commit_step = 10;
  p.barrier_step = 6;
  p.transient_horizon = T;
  p.transient_dt = dt;
  return p;
}

// The team's own transient prediction (one Arnoldi run from the current error, then each vehicle
// alone, then a convergecast max) against the centralised one on random graphs, gains, errors and
// limits, LF and LL: the peak ratio to 1e-6, the same vehicle, channel and time; the tail bound is
// above the centralised ratios beyond T (stable teams) and unbounded for unstable ones; every vehicle
// holds the same figures; another proposer (another tree) gives them bit for bit.
TEST(TeamCertificate, TransientQueryAgreesWithCentralisedOnRandomTeams) {
  std::mt19937 rng(1412);
  std::normal_distribution<double> nrm(0, 1);
  std::uniform_real_distribution<double> uni(0.2, 2.0);
  int stable = 0, unstable = 0, limited_somewhere = 0;
  for (int trial = 0; trial < 24; ++trial) {
    const int N = 3 + trial % 5;
    TeamData t;
    t.lf = trial % 2 == 0;
    t.graph = RandomGraph(rng, N, t.lf, trial % 3 != 0);
    t.L = t.lf ? FollowerLaplacianOf(t.graph).L22 : LaplacianOf(t.graph);
    const HealthyDesign h = DesignHealthy(testing::CaseA(), testing::CaseB(), MatrixXd::Identity(4, 4), kI2, t.graph);
    for (int j = 0; j < N; ++j) {
      MatrixXd K = h.K;
      for (Eigen::Index a = 0; a < K.size(); ++a) K(a) += 0.5 * nrm(rng) * std::abs(K(a));
      t.loops.push_back({testing::CaseB(), K});
    }
    const std::vector<int> ids = FollowerIds(t.graph);
    // e = (L_alpha (x) I) delta: a consensus error (LL: in range(L (x) I)).
    Eigen::VectorXd delta(4 * N);
    for (Eigen::Index k = 0; k < delta.size(); ++k) delta(k) = nrm(rng);
    const Eigen::VectorXd e0 = Eigen::kroneckerProduct(t.L, MatrixXd::Identity(4, 4)) * delta;
    std::vector<TeamCertNodeConfig> cfg = MakeTeamCertConfigs(testing::CaseA(), t.graph, t.loops);
    std::map<int, Eigen::VectorXd> u_max;
    for (size_t j = 0; j < cfg.size(); ++j)
      if (j % 3 != 1) {  // some vehicles without limits
        cfg[j].u_max = Eigen::Vector2d(uni(rng), uni(rng));
        u_max[cfg[j].id] = cfg[j].u_max;
      }
    limited_somewhere += !u_max.empty();
    const int proposer = ids[static_cast<size_t>(trial % N)];
    const Eigen::VectorXd ubar = Eigen::Vector2d(0.1 * nrm(rng), 0.1 * nrm(rng));
    auto team = [&](int who, const Eigen::VectorXd& offset) {
      TeamCertNetwork net(cfg);
      for (size_t j = 0; j < ids.size(); ++j)
        net.node(ids[j]).SetCurrentError(6, e0.segment(4 * static_cast<Eigen::Index>(j), 4));
      TeamProposal p = TransientProposal(7, who, 20.0, 0.05);
      p.offset_u = offset;
      net.Certify(p, 5);
      for (size_t j = 0; j < ids.size(); ++j) {  // the same figures at every vehicle; nothing committed
        EXPECT_EQ(net.node(ids[j]).outcome().transient_peak, net.node(who).outcome().transient_peak) << trial;
        EXPECT_EQ(net.node(ids[j]).outcome().transient_tail, net.node(who).outcome().transient_tail) << trial;
        EXPECT_EQ(net.node(ids[j]).LoopAt(100).K, t.loops[j].K);
      }
      return net.node(who).outcome();
    };
    const TeamCertOutcome o = team(proposer, ubar);
    ASSERT_EQ(o.state, TeamCertState::kAnswered) << trial << ": " << o.reason;
    const CentralPeak c = CentralTransient(t, ids, e0, Eigen::VectorXd::Zero(4 * N), u_max, proposer, ubar, 20.0, 0.05, 120.0);
    EXPECT_NEAR(o.transient_peak, c.ratio, 1e-6 * std::max(1.0, c.ratio)) << trial;
    EXPECT_EQ(o.transient_vehicle, c.vehicle) << trial;
    EXPECT_EQ(o.transient_channel, c.channel) << trial;
    EXPECT_NEAR(o.transient_time, c.time, 1e-9) << trial;
    const double central_margin = CertifyTeam(testing::CaseA(), t.L, t.loops, t.lf).margin;
    if (central_margin < -1e-3) {
      ++stable;
      ASSERT_TRUE(std::isfinite(o.transient_tail)) << trial;
      EXPECT_GE(o.transient_tail * (1 + 1e-9), c.beyond) << trial;  // a bound, valid beyond T
    } else if (central_margin > 1e-3) {
      ++unstable;
      EXPECT_FALSE(std::isfinite(o.transient_tail)) << trial;
      EXPECT_FALSE(o.WithinLimits()) << trial;
    }
    EXPECT_EQ(o.WithinLimits(), o.transient_peak <= 1 && o.transient_tail <= 1) << trial;
    // Another proposer, another tree: bit for bit the same (no ubar, which only the proposer adds).
    const TeamCertOutcome a = team(ids.front(), Eigen::VectorXd()), b = team(ids.back(), Eigen::VectorXd());
    EXPECT_EQ(a.transient_peak, b.transient_peak) << trial;
    EXPECT_EQ(a.transient_tail, b.transient_tail) << trial;
    EXPECT_EQ(a.transient_vehicle, b.transient_vehicle) << trial;
  }
  EXPECT_GT(stable, 3);
  EXPECT_GT(unstable, 0);
  EXPECT_EQ(limited_somewhere, 24);
}

// With a stuck channel the prediction settles to the steady error of the proposer's residual: the
// transient query names the steady-error query answered just before (steady_session), and agrees with
// e(t) = e_s + expm(M t)(e(0) - e_s) computed centrally. Bad input: a transient query naming a query
// never answered, or a vehicle without its error of the step, is dropped with the reason.
TEST(TeamCertificate, TransientQuerySettlesToTheSteadyError) {
  const Graph g = testing::CaseGraphLL();
  const MatrixXd L = LaplacianOf(g);
  const HealthyDesign h = DesignHealthy(testing::CaseA(), testing::CaseB(), 100 * MatrixXd::Identity(4, 4), kI2, g);
  TeamData t;
  t.graph = g;
  t.L = L;
  t.lf = false;
  t.loops.assign(6, AgentLoop{testing::CaseB(), h.K});
  MatrixXd B3 = testing::CaseB();
  B3.col(1).setZero();  // vehicle 3's stern plane stuck
  t.loops[2] = AgentLoop{B3, h.K};
  ASSERT_LT(CertifyTeam(testing::CaseA(), L, t.loops, false).margin, 0.0);
  const std::vector<int> ids = FollowerIds(g);
  const Eigen::VectorXd pi = testing::CaseB().col(1) * 0.3;
  const Eigen::VectorXd es = SteadyStateError(testing::CaseA(), L, t.loops, 2, pi, false);
  std::mt19937 rng(7);
  std::normal_distribution<double> nrm(0, 1);
  Eigen::VectorXd x(24);
  for (Eigen::Index k = 0; k < 24; ++k) x(k) = nrm(rng);
  const Eigen::VectorXd e0 = Eigen::kroneckerProduct(L, MatrixXd::Identity(4, 4)) * x;
  std::vector<TeamCertNodeConfig> cfg = MakeTeamCertConfigs(testing::CaseA(), g, t.loops);
  std::map<int, Eigen::VectorXd> u_max;
  for (auto& c : cfg) u_max[c.id] = c.u_max = Eigen::Vector2d(0.5, 0.5);
  TeamCertNetwork net(cfg);
  for (size_t j = 0; j < ids.size(); ++j) net.node(ids[j]).SetCurrentError(6, e0.segment(4 * static_cast<Eigen::Index>(j), 4));
  TeamProposal q{30, 3, 10, {}, pi};
  net.Certify(q, 5);
  ASSERT_EQ(net.node(3).outcome().state, TeamCertState::kAnswered);
  const Eigen::VectorXd ubar = Eigen::Vector2d(0.05, 0.0);
  TeamProposal p = TransientProposal(31, 3, 30.0, 0.05);
  p.steady_session = 30;
  p.offset_u = ubar;
  net.Certify(p, 5);
  const TeamCertOutcome& o = net.node(3).outcome();
  ASSERT_EQ(o.state, TeamCertState::kAnswered) << o.reason;
  const CentralPeak c = CentralTransient(t, ids, e0, es, u_max, 3, ubar, 30.0, 0.05, 200.0);
  EXPECT_NEAR(o.transient_peak, c.ratio, 1e-6 * c.ratio);
  EXPECT_EQ(o.transient_vehicle, c.vehicle);
  EXPECT_EQ(o.transient_channel, c.channel);
  EXPECT_GE(o.transient_tail * (1 + 1e-9), c.beyond);
  // Without the steady session the prediction decays to 0 instead: another peak beyond T.
  TeamProposal p0 = TransientProposal(32, 3, 30.0, 0.05);
  net.Certify(p0, 5);
  const CentralPeak c0 = CentralTransient(t, ids, e0, Eigen::VectorXd::Zero(24), u_max, 3, Eigen::VectorXd(), 30.0, 0.05, 30.0);
  EXPECT_NEAR(net.node(3).outcome().transient_peak, c0.ratio, 1e-6 * c0.ratio);
  // Bad input.
  TeamProposal bad = TransientProposal(33, 3, 30.0, 0.05);
  bad.steady_session = 12345;
  net.Certify(bad, 5);
  EXPECT_EQ(net.node(3).outcome().state, TeamCertState::kDropped);
  EXPECT_NE(net.node(3).outcome().reason.find("steady session 12345"), std::string::npos) << net.node(3).outcome().reason;
  TeamCertNetwork fresh(cfg);  // nobody has its error of step 6
  fresh.Certify(TransientProposal(34, 3, 30.0, 0.05), 5);
  EXPECT_EQ(fresh.node(3).outcome().state, TeamCertState::kDropped);
  int said = 0;  // the vehicle that dropped it says why (the others: aborted by it)
  for (int id : ids) said += fresh.node(id).outcome().reason.find("no consensus error of step 6") != std::string::npos;
  EXPECT_GE(said, 1);
  TeamProposal no_grid = TransientProposal(35, 3, 30.0, 0.0);
  net.Certify(no_grid, 5);
  EXPECT_EQ(net.node(3).outcome().state, TeamCertState::kDropped);
  EXPECT_THROW(net.node(3).SetCurrentError(6, Eigen::VectorXd::Zero(3)), DesignError);
  TeamCertNodeConfig neg = cfg[0];
  neg.u_max = Eigen::Vector2d(0.5, 0.0);
  EXPECT_THROW(TeamCertNode{neg}, DesignError);
}

}  // namespace
}  // namespace fdir::supervisor_free
