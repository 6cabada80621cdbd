// Time of each design step of supervisor_free on the docs/design/ch3.md case study (a22 = -0.35, Q = R = I,
// LF topology of Fig. 3.1), median over many runs. Target: every on-line reconfiguration < 5 ms.
//
//   design_bench [runs] [--no-ch5] [--no-ch4] [--no-ch6]   (default 200)
// Chapter 5 section (docs/design/ch5.md §5 case study, switching graphs G1/G2/G3): Q1, C1 for M = 1, 2, 3 (one
// run each; the Python prototype took 150-900 s per C1 run, the target is >= 10x faster), R1 (median).
// Chapter 4 section (docs/design/ch4.md §7 case study, Sentry speed-heading, five followers): the
// healthy design H1-H8 and the on-line re-design R1-R10 (ReconfigureHinfAgent: V*, K2r, u^C, the
// regularised LMI on CSDP, certificate) per fault of section 4.3. Target: < 5 ms per re-design.
// Chapter 6 section (scenarios/ch6, heterogeneous output regulation): the healthy team design and
// the on-line re-design of each faulty vehicle of scenarios B-D (P1 + stuck command + regulator
// equations + P2 SDP + neighbourhood certificate + sampled loop at the control period), median.
// Target: each re-design < 5 ms.
#include <algorithm>
#include <cctype>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "fdir/runtime/cli.h"
#include "fdir/runtime/exit_codes.h"
#include "fdir/scenario/ch6_problem.h"
#include "fdir/scenario/graph_checks.h"
#include "fdir/scenario/scenario.h"
#include "supervisor_free/supervisor_free.h"

namespace sf = fdir::supervisor_free;
using Eigen::MatrixXd;

namespace {

// The thesis' case study as the shipped chapter-3 scenario gives it (Sentry depth model, Fig. 3.1 graph).
const fdir::scenario::Scenario& CaseScenario() {
  static const fdir::scenario::Scenario s =
      fdir::scenario::LoadScenario(std::string(FDIR_SCENARIO_DIR) + "/ch3_leader_follower.yaml");
  return s;
}

struct Figure {
  double median_ms, p90_ms, max_ms;
};

Figure Time(int runs, const std::function<void()>& f) {
  f();  // warm-up (page faults, first allocations)
  std::vector<double> t;
  t.reserve(static_cast<size_t>(runs));
  for (int r = 0; r < runs; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    f();
    t.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  }
  std::sort(t.begin(), t.end());
  return {t[t.size() / 2], t[std::min(t.size() - 1, t.size() * 9 / 10)], t.back()};
}

void Row(const std::string& name, const Figure& f) {
  std::printf("%-54s %9.3f %9.3f %9.3f\n", name.c_str(), f.median_ms, f.p90_ms, f.max_ms);
}

// Chapter 5: docs/design/ch5.md §5 case study.
int RunChapter5(int runs) {
  MatrixXd A(4, 4), B(4, 2), F(1, 4);
  A << -0.61, 0.68, 0, 0.001, 0.27, -0.43, 0, -0.01, 1.00, 0, 0, 1.00, 0, 1.00, 0, 0;
  B << 0.205, 0.17, -0.18, 0.22, 0, 0, 0, 0;
  F << 0, 0, 1, 0;
  auto directed = [](std::vector<sf::Edge> e) {
    sf::Graph g;
    g.leader = 0;
    g.undirected = false;
    g.edges = std::move(e);
    return g;
  };
  const std::vector<sf::Graph> graphs = {
      directed({{0, 1}, {1, 2}, {2, 3}, {3, 4}, {4, 5}, {5, 6}, {6, 1}, {0, 4}}),
      directed({{0, 2}, {2, 1}, {1, 3}, {2, 3}, {3, 5}, {5, 4}, {4, 6}, {6, 5}}),
      directed({{0, 1}, {0, 6}, {1, 2}, {2, 1}, {6, 5}, {5, 4}, {4, 3}, {3, 2}})};
  const MatrixXd Q = MatrixXd::Identity(4, 4);
  const sf::AugmentedModel model = sf::BuildAugmentedModel(A, B, F);
  const sf::SwitchingTopology topo = sf::BuildSwitchingTopology(graphs);
  Eigen::VectorXd x(24);
  x.setZero();
  const double z[6] = {8, -6, 12, -10, 4, -3}, th[6] = {0.05, -0.05, 0, 0.02, -0.02, 0};
  for (int i = 0; i < 6; ++i) x(4 * i + 2) = z[i], x(4 * i + 3) = th[i];
  const Eigen::VectorXd x0 = sf::InitialVirtualError(topo, 0, 1, x, Eigen::VectorXd::Zero(4));

  std::printf("\nchapter 5 (ch5.md §5 case study: directed switching graphs G1/G2/G3, F = [0 0 1 0])\n");
  std::printf("%-54s %9s %9s %9s\n", "step", "median", "p90", "max");
  const auto row = Row;
  sf::QuadraticSwitchingDesign quad;
  row("H1 healthy K_1^h (CARE)", Time(runs, [&] { sf::DesignHealthyLocalGain(A, B, Q, topo.lambda_bar); }));
  row("Q1 Lemma 5.3 (SDP 5.28 + CARE + certificate)",
      Time(std::max(1, runs / 10), [&] { quad = sf::DesignQuadraticSwitching(model, topo, Q); }));
  const double vq = sf::QuadraticLyapunovValue(quad.Pa, x0);
  std::printf("    -> lambda_bar %.4f, c = [%.3f %.3f %.3f %.3f %.3f %.3f], V_q(x0) = %.1f, certified %d\n",
              topo.lambda_bar, quad.c(0), quad.c(1), quad.c(2), quad.c(3), quad.c(4), quad.c(5), vq,
              quad.certificate.certified);
  bool ok = quad.certificate.certified;
  for (int M = 1; M <= 3; ++M) {
    sf::ConvexHullOptions opt;
    opt.M = M;
    const sf::ConvexHullDesign d = sf::DesignConvexHull(model, topo, quad, x0, opt);
    std::printf("%-54s %9.1f   (one run, wall; CPU %.1f ms)\n", ("C1 Algorithm 5.1, M = " + std::to_string(M)).c_str(),
                d.solve_ms, d.cpu_ms);
    std::printf("    -> %d SDPs, %d steps, bound %.1f (start %.1f, 2 V_q %.1f), V_c(x0) %.1f, BMI residual %.3g, "
                "certified %d, %s; speed-up vs prototype (150-900 s), wall %.0fx-%.0fx, CPU %.0fx-%.0fx\n",
                d.iterations, d.accepted_steps, d.bound, d.start_bound, 2 * vq, d.vc_x0, d.bmi_residual,
                d.certificate.certified, d.stop_reason.c_str(), 150e3 / d.solve_ms, 900e3 / d.solve_ms, 150e3 / d.cpu_ms,
                900e3 / d.cpu_ms);
    ok &= d.certificate.certified;
  }
  using FT = sf::FaultType;
  const std::vector<std::pair<std::string, std::vector<sf::ActuatorFault>>> faults = {
      {"outage actuator 2", {{2, FT::kOutage, 1, 0, 0}}},
      {"LOE (0.38, 0.58), xi_M = 0.1 (4 corners)", {{1, FT::kLoe, 0.38, 0.1, 0}, {2, FT::kLoe, 0.58, 0.1, 0}}},
      {"stuck actuator 2", {{2, FT::kStuck, 1, 0, 0.95}}}};
  double worst = 0.0;
  for (const auto& [name, f] : faults) {
    const Figure fig = Time(runs * 5, [&] { sf::RedesignFaultyAgent(model, Q, topo.lambda_bar, f); });
    worst = std::max(worst, fig.median_ms);
    row("R1 " + name, fig);
    const auto r = sf::RedesignFaultyAgent(model, Q, topo.lambda_bar, f);
    std::printf("    -> %s, slowest mode %.4f\n", r.certified() ? "certified" : r.reason.c_str(), r.worst_max_real);
    ok &= r.certified();
  }
  std::printf("worst median R1: %.4f ms (target well under 1 ms): %s\n", worst, worst < 1.0 ? "met" : "NOT met");
  return ok && worst < 1.0 ? fdir::exit_code::kOk : fdir::exit_code::kFailed;
}


// Chapter 4: docs/design/ch4.md §7 case study.
int RunChapter4(int runs) {
  sf::HinfModel m;
  m.A.resize(4, 4);
  m.A << -0.0401, 0, 0, 0, 0, -0.709, -0.648, 0, 0, -1.770, 1.414, 0, 0, 0, 1.00, 0;
  m.B.resize(4, 4);
  m.B << 0.44, 0.44, 0.44, 0.44, 0.06, -0.06, 0.06, -0.06, 0.49, -0.49, 0.49, -0.49, 0, 0, 0, 0;
  m.B *= 1e-3;
  m.C = Eigen::RowVector4d(1, 0, 0, 0);
  m.Bw = Eigen::Vector4d(0.023, 0.017, 0.03, 0);
  sf::Graph g;
  g.leader = 0;
  g.undirected = false;
  g.edges = {{0, 1}, {0, 2}, {1, 2}, {1, 3}, {4, 3}, {2, 4}, {3, 4}, {4, 5}};
  sf::HinfHealthyOptions o;
  o.u0_bound = 93.4;

  std::printf("\nchapter 4 (ch4.md §7 case study: Sentry speed-heading, 4 thrusters, 5 followers, c3* = 1e6)\n");
  std::printf("%-54s %9s %9s %9s\n", "step", "median", "p90", "max");
  sf::HinfHealthyDesign h;
  Row("H1-H8 healthy (gamma bisection + ARE + certificate)", Time(std::max(1, runs / 4), [&] { h = sf::DesignHinfHealthy(m, g, o); }));
  std::printf("    -> %s, gamma_min %.5f (%d ARE solves), gamma %.5f\n", sf::ToString(h.status), h.gamma_search.gamma_min,
              h.gamma_search.solves, h.gamma);
  if (!h.ok()) return fdir::exit_code::kFailed;
  sf::HinfAgentLaw current;
  current.gains = h.AgentGains(1);
  using FT = sf::FaultType;
  const std::vector<std::pair<std::string, std::vector<sf::ActuatorFault>>> faults = {
      {"outage thruster 2 (agent 1)", {{2, FT::kOutage, 1, 0, 0}}},
      {"LOE 0.7 + stuck 1 (agent 2, scenario 2)", {{1, FT::kLoe, 0.7, 0, 0}, {2, FT::kStuck, 1, 0, 1.0}}},
      {"LOE 0.6 + stuck 0.9 (agent 2, scenario 3)", {{1, FT::kLoe, 0.6, 0, 0}, {2, FT::kStuck, 1, 0, 0.9}}},
      {"LOE 0.5 thrusters 3 and 4", {{3, FT::kLoe, 0.5, 0, 0}, {4, FT::kLoe, 0.5, 0, 0}}},
      {"outage 1 + stuck 4 at 2", {{1, FT::kOutage, 1, 0, 0}, {4, FT::kStuck, 1, 0, 2.0}}}};
  double worst = 0.0;
  bool ok = true;
  for (const auto& [name, f] : faults) {
    const Figure fig = Time(runs, [&] { sf::ReconfigureHinfAgent(m, current, f); });
    worst = std::max(worst, fig.median_ms);
    Row("R1-R10 " + name, fig);
    const auto r = sf::ReconfigureHinfAgent(m, current, f);
    std::printf("    -> %s, alpha %.1f, max Re eig(A + B_r K1r) %.4f, SDP %.3f ms, %d variables\n",
                r.applied ? "certified" : r.reason.c_str(), r.design.alpha, r.design.closed_loop_max_real,
                r.design.sdp.solve_ms, r.design.sdp_variables);
    ok &= r.applied;
  }
  std::printf("worst median re-design: %.3f ms (target < 5 ms): %s\n", worst, worst < 5.0 ? "met" : "NOT met");
  return ok && worst < 5.0 ? fdir::exit_code::kOk : fdir::exit_code::kFailed;
}

// Chapter 6: the case-study team of scenarios/ch6 (the scenario files are the data's one source).
int RunChapter6(int runs) {
  const std::string dir = FDIR_SCENARIO_DIR "/ch6/";
  const fdir::scenario::Ch6Problem p = fdir::scenario::Ch6ProblemOf(fdir::scenario::LoadScenario(dir + "ch6_A.yaml"));
  const std::vector<std::vector<sf::ActuatorFault>> none(static_cast<size_t>(p.team.size()));
  std::printf("\nchapter 6 (scenarios/ch6: two model sets, ramp exo-system heard by vehicle 1, kappa %.4g, h = %g s)\n",
              p.options.kappa, p.control_period);
  std::printf("%-54s %9s %9s %9s\n", "step", "median", "p90", "max");
  sf::TeamRegulationDesign healthy;
  Row("healthy team (mu SDP, 6 x (P1 + P2), team certificate)",
      Time(std::max(1, runs / 10), [&] { healthy = sf::DesignTeamRegulation(p.team, none, p.weights, p.options); }));
  bool ok = healthy.ok();
  double worst = 0.0;
  for (const char* file : {"ch6_B_d3.yaml", "ch6_C_d6.yaml", "ch6_D_d2.yaml"}) {
    const fdir::scenario::Ch6Problem f = fdir::scenario::Ch6ProblemOf(fdir::scenario::LoadScenario(dir + file));
    for (int i = 0; i < f.team.size(); ++i) {
      const auto& faults = f.scenario_faults[static_cast<size_t>(i)];
      if (faults.empty()) continue;
      sf::RegulationReconfiguration r;
      const Figure fig = Time(runs, [&] {
        r = sf::ReconfigureRegulationVehicle(p.team, healthy, i, faults, p.weights[static_cast<size_t>(i)], p.options,
                                             p.control_period);
      });
      std::string what;
      for (const auto& a : faults) what += std::string(what.empty() ? "" : "+") + sf::ToString(a.type) + std::to_string(a.actuator);
      Row(std::string(file).substr(4, 1) + ": vehicle " + std::to_string(f.team.ids[static_cast<size_t>(i)]) + " " + what +
              ", ReconfigureRegulationVehicle",
          fig);
      std::printf("    -> %s, local margin %.4f, sampled spectral radius %.6f, P2 SDP %.3f ms\n",
                  r.ok() ? "certified" : r.reason.c_str(), r.certificate.margin, r.sampled.spectral_radius,
                  r.design.observer_sdp.solve_ms);
      ok &= r.ok();
      worst = std::max(worst, fig.median_ms);
    }
  }
  std::printf("worst median chapter-6 re-design: %.3f ms (target < 5 ms): %s\n", worst, worst < 5.0 ? "met" : "NOT met");
  return ok && worst < 5.0 ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"design_bench: time of each supervisor_free design step (median over many runs)"};
  fdir::runtime::ConfigureApp(app, "design_bench", "Exit status: 0 every target met, 1 a target missed or a design failed.");
  int runs = 200;
  bool no_ch5 = false;
  app.add_option_function<std::string>(
         "RUNS", [&runs](const std::string& text) { runs = fdir::runtime::ParseIntFlag("RUNS", text, 1, 1000000); },
         "runs per figure (default 200)")
      ->type_name("INT");
  bool no_ch4 = false, no_ch6 = false;
  fdir::runtime::AddSwitch(app, "--no-ch5", &no_ch5, "skip the chapter-5 section (C1 takes minutes)");
  fdir::runtime::AddSwitch(app, "--no-ch4", &no_ch4, "skip the chapter-4 section");
  fdir::runtime::AddSwitch(app, "--no-ch6", &no_ch6, "skip the chapter-6 section");
  if (const auto status = fdir::runtime::ParseCommandLine(app, argc, argv)) return *status;
  const bool ch5 = !no_ch5, ch4 = !no_ch4, ch6 = !no_ch6;
  const MatrixXd A = CaseScenario().ModelOf(1).A, B = CaseScenario().ModelOf(1).B, Q = MatrixXd::Identity(4, 4), R = MatrixXd::Identity(2, 2);
  const sf::Graph g = fdir::scenario::GraphOf(CaseScenario());
  const sf::Graph ll = sf::WithoutLeader(g);
  const sf::HealthyDesign h = sf::DesignHealthy(A, B, Q, R, g);

  using FT = sf::FaultType;
  const std::vector<sf::ActuatorFault> loe = {{1, FT::kLoe, 0.55, 0.055, 0}, {2, FT::kLoe, 0.33, 0.033, 0}};
  const std::vector<sf::ActuatorFault> outage = {{2, FT::kOutage, 1, 0, 0}};
  const std::vector<sf::ActuatorFault> stuck = {{2, FT::kStuck, 1, 0, 1.0}};
  const std::vector<sf::ActuatorFault> concurrent = {{1, FT::kLoe, 0.5, 0.05, 0}, {2, FT::kOutage, 1, 0, 0}};
  const std::vector<sf::ActuatorFault> loe_half = {{2, FT::kLoe, 0.5, 0.0, 0}};

  // Scenario E second fault: agent 3 next to the reconfigured agent 4.
  sf::AgentDesignContext c3e = sf::MakeHealthyContext(A, B, Q, R, g, 3, h);
  {
    const auto r4 = sf::ReconfigureAgent(sf::MakeHealthyContext(A, B, Q, R, g, 4, h), outage,
                                         sf::ReconfigurationMode::kLocal);
    for (auto& nb : c3e.neighbours)
      if (nb.id == 4) nb.loop = sf::AgentLoop{r4.B_eff, r4.K};
  }

  struct Case {
    std::string name;
    sf::AgentDesignContext ctx;
    std::vector<sf::ActuatorFault> faults;
  };
  const std::vector<Case> cases = {
      {"LOE (B, agent 5)", sf::MakeHealthyContext(A, B, Q, R, g, 5, h), loe},
      {"outage (C, agent 1)", sf::MakeHealthyContext(A, B, Q, R, g, 1, h), outage},
      {"stuck (D, agent 3)", sf::MakeHealthyContext(A, B, Q, R, g, 3, h), stuck},
      {"concurrent (agent 4)", sf::MakeHealthyContext(A, B, Q, R, g, 4, h), concurrent},
      {"subsequent (E, agent 3)", c3e, loe_half},
  };

  std::printf("supervisor_free design bench: case study, Q = R = I, %d runs, times in ms\n\n", runs);
  std::printf("%-54s %9s %9s %9s\n", "step", "median", "p90", "max");
  const auto row = Row;
  row("healthy LF (Thm 3.1 SDP + certificate)", Time(std::max(1, runs / 4), [&] { sf::DesignHealthy(A, B, Q, R, g); }));
  row("healthy LL (Thm 3.1 SDP + certificate)", Time(std::max(1, runs / 4), [&] { sf::DesignHealthy(A, B, Q, R, ll); }));

  double worst_online = 0.0;
  sf::ReconfigurationOptions sdp_opt;
  sdp_opt.solver = sf::LmiSolver::kSdp;
  for (const Case& c : cases) {
    for (auto mode : {sf::ReconfigurationMode::kThesis, sf::ReconfigurationMode::kLocal}) {
      const std::string m = sf::ToString(mode);
      const Figure f = Time(runs, [&] { sf::ReconfigureAgent(c.ctx, c.faults, mode); });
      worst_online = std::max(worst_online, f.median_ms);
      row(c.name + ", ReconfigureAgent(" + m + ")", f);
      row(c.name + ", design only, ARE (" + m + ")",
          Time(runs, [&] { sf::DesignReconfiguration(c.ctx, c.faults, mode); }));
      const Figure fs = Time(std::max(1, runs / 4), [&] { sf::DesignReconfiguration(c.ctx, c.faults, mode, sdp_opt); });
      row(c.name + ", design only, SDP (" + m + ")", fs);
    }
    const auto r = sf::ReconfigureAgent(c.ctx, c.faults, sf::ReconfigurationMode::kThesis);
    std::printf("    -> %s, mode %s, local margin %.4f\n", sf::ToString(r.status), sf::ToString(r.mode_used),
                r.certificate.margin);
  }
  std::printf("\nworst median of an on-line ReconfigureAgent call: %.3f ms (target < 5 ms): %s\n", worst_online,
              worst_online < 5.0 ? "met" : "NOT met");
  const int ch5_rc = ch5 ? RunChapter5(runs) : fdir::exit_code::kOk;
  const int ch4_rc = ch4 ? RunChapter4(runs) : fdir::exit_code::kOk;
  const int ch6_rc = ch6 ? RunChapter6(runs) : fdir::exit_code::kOk;
  return worst_online < 5.0 && ch5_rc == fdir::exit_code::kOk && ch4_rc == fdir::exit_code::kOk &&
                 ch6_rc == fdir::exit_code::kOk
             ? fdir::exit_code::kOk
             : fdir::exit_code::kFailed;
}
