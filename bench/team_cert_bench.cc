// Cost of the team certificate computed by the team (issue 14 item 5, supervisor_free/team_certificate.h):
// per certification round, for teams of N = 7, 16 and 32 vehicles (LF: one leader, N - 1 followers;
// LL: N agents), the synchronous message rounds, the messages and doubles sent, the Krylov dimension,
// the agreement with the centralised CertifyTeam, and the wall time of the whole round run in one
// process (every vehicle's computation in one thread, message delivery free: the compute part of
// the round; on the wire each round adds one hop of latency).
// Then the chapter-3 scenario-D search (vehicle 3's bow-plane row, one round per evaluation).
//
// Usage: team_cert_bench [REPEATS]
#include <algorithm>
#include <map>
#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include "fdir/runtime/cli.h"
#include "fdir/scenario/graph_checks.h"
#include "fdir/scenario/scenario.h"
#include "supervisor_free/certification.h"
#include "supervisor_free/healthy_design.h"
#include "supervisor_free/reconfiguration.h"
#include "supervisor_free/team_certificate.h"

namespace {

namespace sf = fdir::supervisor_free;
using Eigen::MatrixXd;
using Clock = std::chrono::steady_clock;

// The Sentry depth model of the shipped chapter-3 scenario (the thesis' case study, corrected).
const fdir::scenario::Model& CaseModel() {
  static const fdir::scenario::Scenario s =
      fdir::scenario::LoadScenario(std::string(FDIR_SCENARIO_DIR) + "/ch3_leader_follower.yaml");
  return s.ModelOf(1);
}

// N = 7: the chapter-3 graph; larger: followers 1..N-1 on a ring with chords i - (i+3), leader 0
// pinned to 1 and N/2 (undirected). LL: the same without the leader.
sf::Graph TeamGraph(int N, bool lf) {
  sf::Graph g;
  g.undirected = true;
  if (N == 7) {
    g.edges = {{1, 3}, {1, 4}, {1, 6}, {2, 3}, {2, 6}, {3, 4}, {3, 5}, {0, 3}, {0, 6}};
  } else {
    const int F = N - 1;
    for (int i = 1; i <= F; ++i) {
      g.edges.push_back({i, i % F + 1});
      if (i + 3 <= F && i % 2 == 0) g.edges.push_back({i, i + 3});
    }
    g.edges.push_back({0, 1});
    g.edges.push_back({0, F / 2});
  }
  g.leader = 0;
  return lf ? g : sf::WithoutLeader(g);
}

double Ms(Clock::duration d) { return std::chrono::duration<double, std::milli>(d).count(); }

sf::Certificate TeamRound(const MatrixXd& A, const sf::Graph& g, const std::vector<sf::AgentLoop>& loops, int proposer,
                          const sf::AgentLoop& proposed) {
  sf::TeamCertNetwork net(sf::MakeTeamCertConfigs(A, g, loops));
  net.Certify({1, proposer, 1, {{proposer, proposed}}, {}}, 0);
  const auto& o = net.node(proposer).outcome();
  sf::Certificate c;
  c.margin = o.converged ? o.margin : std::numeric_limits<double>::infinity();
  c.certified = o.state == sf::TeamCertState::kCommitted;
  return c;
}

// Tables 3.1 / 3.2 with the oracle FDI, offline: each faulty vehicle re-designs in report order
// (ReconfigureAgent in the scenario's mode, its neighbours' reconfigured loops known, as in the
// agent), the team certifies the gain; when it is not team-stable the vehicle searches its usable
// rows (SearchTeamGain, |K| <= max |K_healthy|). Margins: with Gamma_hat (what the team certifies)
// and with the true Gamma (the monitor's check).
bool TablesOffline() {
  std::printf("\nTables 3.1/3.2 rows (oracle FDI, offline): local gain -> team margin; searched gain when needed\n");
  std::printf("%-16s %8s %12s %12s %12s %12s %6s\n", "scenario", "vehicle", "team(local)", "true(local)",
              "team(final)", "true(final)", "evals");
  bool ok = true;
  for (const char* name : {"lf_B_d250", "lf_C_d20", "lf_D_d10", "lf_E_d50_100", "lf_F_d0_1", "ll_B_d10", "ll_C_d10",
                           "ll_D_d10"}) {
    const fdir::scenario::Scenario s =
        fdir::scenario::LoadScenario(std::string(FDIR_SCENARIO_DIR) + "/ch3/" + name + ".yaml");
    const auto& model = s.ModelOf(s.FollowerIds().front());
    const MatrixXd &A = model.A, &B = model.B, &Q = s.design.Q, &R = s.design.R;
    const sf::Graph g = fdir::scenario::GraphOf(s);
    const bool lf = g.leader.has_value();
    const MatrixXd L = lf ? sf::FollowerLaplacianOf(g).L22 : sf::LaplacianOf(g);
    const sf::HealthyDesign h = sf::DesignHealthy(A, B, Q, R, g);
    const std::vector<int> ids = sf::FollowerIds(g);
    std::vector<sf::AgentLoop> loops(ids.size(), sf::AgentLoop{B, h.K});
    std::vector<Eigen::VectorXd> gamma(ids.size(), Eigen::VectorXd::Ones(B.cols()));
    // Faults grouped per vehicle, in report order (t + delay).
    std::map<double, std::map<int, std::vector<fdir::scenario::Fault>>> reports;
    for (const auto& f : s.faults) reports[f.t + f.delay.value_or(s.fdi.delay)][f.vehicle].push_back(f);
    for (const auto& [t, per] : reports)
      for (const auto& [vid, faults] : per) {
        const size_t i = static_cast<size_t>(std::find(ids.begin(), ids.end(), vid) - ids.begin());
        sf::AgentDesignContext ctx = sf::MakeHealthyContext(A, B, Q, R, g, vid, h);
        for (auto& nb : ctx.neighbours)
          nb.loop = loops[static_cast<size_t>(std::find(ids.begin(), ids.end(), nb.id) - ids.begin())];
        ctx.K_current = loops[i].K;
        std::vector<sf::ActuatorFault> af;
        for (const auto& f : faults) {
          const double e = s.fdi.severity_error;
          if (f.type == sf::FaultType::kLoe) {
            const double gh = std::min(1.0, f.effectiveness * (1 + e));
            af.push_back({f.actuator, sf::FaultType::kLoe, gh, std::abs(e) * gh, 0.0});
            gamma[i](f.actuator - 1) = f.effectiveness;
          } else {
            af.push_back({f.actuator, f.type, 1.0, 0.0, f.value.value_or(0.0)});
            gamma[i](f.actuator - 1) = 0.0;
          }
        }
        const auto r = sf::ReconfigureAgent(ctx, af,
                                            s.design.reconfiguration == fdir::scenario::ReconfigurationMode::kThesis
                                                ? sf::ReconfigurationMode::kThesis
                                                : sf::ReconfigurationMode::kLocal);
        auto true_margin = [&](const MatrixXd& K) {
          std::vector<sf::AgentLoop> t = loops;
          for (size_t j = 0; j < ids.size(); ++j) t[j].B_eff = B * gamma[j].asDiagonal();
          t[i].K = K;
          for (size_t j = 0; j < ids.size(); ++j)
            if (j != i && loops[j].K == h.K) t[j].K = h.K;
          return sf::CertifyTeam(A, L, t, lf).margin;
        };
        const sf::Certificate local = TeamRound(A, g, loops, vid, sf::AgentLoop{r.B_eff, r.K});
        MatrixXd K = r.K;
        double team_final = local.margin;
        int evals = 0;
        if (!local.certified) {
          MatrixXd Kh = h.K;
          std::vector<int> rows;
          for (int k = 0; k < B.cols(); ++k)
            if (r.B_eff.col(k).norm() == 0) Kh.row(k).setZero(); else rows.push_back(k);
          sf::TeamGainSearchOptions so;
          so.bound = h.K.cwiseAbs().maxCoeff();
          so.max_evaluations = 300;
          const auto found = sf::SearchTeamGain(
              [&](const MatrixXd& Kt) { return TeamRound(A, g, loops, vid, sf::AgentLoop{r.B_eff, Kt}); }, {r.K, Kh}, rows, so);
          evals = found.evaluations;
          if (found.certified) {
            K = found.K;
            team_final = found.margin;
          }
          ok = ok && found.certified;
        }
        std::printf("%-16s %8d %12.4f %12.4f %12.4f %12.4f %6d\n", name, vid, local.margin, true_margin(r.K), team_final,
                    true_margin(K), evals);
        loops[i] = sf::AgentLoop{r.B_eff, K};
      }
  }
  return ok;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"team_cert_bench: messages, rounds and wall time of one team-certificate round (N = 7, 16, 32)"};
  fdir::runtime::ConfigureApp(app, "team_cert_bench", "Exit status: 0 every round agreed with the centralised check, 1 otherwise.");
  int repeats = 20;
  app.add_option_function<std::string>(
         "REPEATS",
         [&repeats](const std::string& text) { repeats = fdir::runtime::ParseIntFlag("REPEATS", text, 1, 100000); },
         "rounds timed per team (default 20; the median is printed)")
      ->type_name("INT");
  if (const auto status = fdir::runtime::ParseCommandLine(app, argc, argv)) return *status;

  const MatrixXd A = CaseModel().A, B = CaseModel().B, Q = 100 * MatrixXd::Identity(4, 4), R = MatrixXd::Identity(2, 2);
  bool ok = true;
  std::printf("%-3s %3s %5s %7s %9s %9s %10s %6s %11s %11s %10s\n", "", "N", "dim", "rounds", "messages", "msg/veh",
              "doubles", "depth", "margin", "central", "wall [ms]");
  for (bool lf : {true, false}) {
    for (int N : {7, 16, 32}) {
      const sf::Graph g = TeamGraph(N, lf);
      const sf::HealthyDesign h = sf::DesignHealthy(A, B, Q, R, g);
      const std::vector<int> ids = sf::FollowerIds(g);
      std::vector<sf::AgentLoop> loops(ids.size(), sf::AgentLoop{B, h.K});
      // Vehicle 3 proposes a different gain (stern plane lost, bow row kept): M is then not
      // derogatory and the Krylov space has the full dimension (the worst case).
      MatrixXd B3 = B;
      B3.col(1).setZero();
      MatrixXd K3 = h.K;
      K3.row(1).setZero();
      sf::TeamProposal p{1, 3, 1, {{3, sf::AgentLoop{B3, K3}}}, {}};
      std::vector<sf::AgentLoop> after = loops;
      after[static_cast<size_t>(std::find(ids.begin(), ids.end(), 3) - ids.begin())] = sf::AgentLoop{B3, K3};
      const MatrixXd L = lf ? sf::FollowerLaplacianOf(g).L22 : sf::LaplacianOf(g);
      const double central = sf::CertifyTeam(A, L, after, lf).margin;
      std::vector<double> wall;
      sf::TeamCertNetwork::Run run;
      sf::TeamCertOutcome out;
      for (int r = 0; r < repeats; ++r) {
        sf::TeamCertNetwork net(sf::MakeTeamCertConfigs(A, g, loops));
        const auto t0 = Clock::now();
        run = net.Certify(p, 0);
        wall.push_back(Ms(Clock::now() - t0));
        out = net.node(3).outcome();
      }
      std::sort(wall.begin(), wall.end());
      // Tree depth from the rounds of the first reduction is not exposed; estimate it from the graph (BFS from 3).
      std::vector<int> dist(ids.back() + 1, -1), queue{3};
      dist[3] = 0;
      int depth = 0;
      for (size_t q = 0; q < queue.size(); ++q)
        for (int j : ids) {
          const auto nb = sf::InNeighbours(g, queue[q]);
          if (dist[j] < 0 && std::find(nb.begin(), nb.end(), j) != nb.end()) {
            dist[j] = dist[queue[q]] + 1;
            depth = std::max(depth, dist[j]);
            queue.push_back(j);
          }
        }
      const bool agree = out.converged && std::abs(out.margin - central) <= 1e-3;
      ok = ok && agree;
      std::printf("%-3s %3d %5d %7d %9ld %9.1f %10ld %6d %11.6f %11.6f %10.3f%s\n", lf ? "LF" : "LL", N,
                  out.krylov_dim, run.rounds, run.messages, static_cast<double>(run.messages) / ids.size(),
                  run.doubles, depth, out.margin, central, wall[wall.size() / 2], agree ? "" : "  DISAGREES");
    }
  }

  // Scenario D: vehicle 3's stern plane stuck; search over its bow-plane row.
  {
    const sf::Graph g = TeamGraph(7, true);
    const sf::HealthyDesign h = sf::DesignHealthy(A, B, Q, R, g);
    const auto r = sf::ReconfigureAgent(sf::MakeHealthyContext(A, B, Q, R, g, 3, h),
                                        {{2, sf::FaultType::kStuck, 1, 0, 1.0}}, sf::ReconfigurationMode::kLocal);
    std::vector<sf::AgentLoop> loops(6, sf::AgentLoop{B, h.K});
    loops[2] = sf::AgentLoop{r.B_eff, h.K};
    int rounds = 0;
    long messages = 0;
    auto certify = [&](const MatrixXd& K) {
      sf::TeamCertNetwork net(sf::MakeTeamCertConfigs(A, g, loops));
      const auto run = net.Certify({1, 3, 1, {{3, sf::AgentLoop{r.B_eff, K}}}, {}}, 0);
      rounds += run.rounds;
      messages += run.messages;
      const auto& o = net.node(3).outcome();
      sf::Certificate c;
      c.margin = o.converged ? o.margin : std::numeric_limits<double>::infinity();
      c.certified = o.state == sf::TeamCertState::kCommitted;
      return c;
    };
    MatrixXd Kh = h.K;
    Kh.row(1).setZero();
    sf::TeamGainSearchOptions so;
    so.bound = h.K.cwiseAbs().maxCoeff();
    so.max_evaluations = 300;
    const auto t0 = Clock::now();
    const auto s = sf::SearchTeamGain(certify, {r.K, Kh}, {0}, so);
    const double ms = Ms(Clock::now() - t0);
    std::printf("\nscenario D (vehicle 3, stern plane stuck): local gain team margin %.4f; search over the bow-plane row\n"
                "  (|K| <= %.2f): %s\n  K = [%.3f, %.3f, %.3f, %.3f], %d rounds, %ld messages, %.1f ms in one process\n",
                certify(r.K).margin, so.bound, s.message.c_str(), s.K(0, 0), s.K(0, 1), s.K(0, 2), s.K(0, 3), rounds,
                messages, ms);
    MatrixXd K_issue = MatrixXd::Zero(2, 4);  // issue 14's example, found by a centralised search
    K_issue.row(0) << 1.72, 9.36, 0.29, 2.61;
    std::printf("  issue 14's K = [1.72, 9.36, 0.29, 2.61]: team margin %.4f by the team's own round; healthy K: max |K| %.2f\n",
                certify(K_issue).margin, h.K.cwiseAbs().maxCoeff());
    ok = ok && s.certified;
  }
  ok = TablesOffline() && ok;
  return ok ? 0 : 1;
}
