// Time of each design step of supervisor_free on the ch3.md case study (a22 = -0.35, Q = R = I,
// LF topology of Fig. 3.1), median over many runs. Target: every on-line reconfiguration < 5 ms.
//
//   design_bench [runs]      (default 200)
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "supervisor_free/supervisor_free.h"

namespace sf = fdir::supervisor_free;
using Eigen::MatrixXd;

namespace {

MatrixXd CaseA() {
  MatrixXd A(4, 4);
  A << -0.51, 0.56, 0, 0.001, 0.22, -0.35, 0, -0.01, 1, 0, 0, 1, 0, 1, 0, 0;
  return A;
}
MatrixXd CaseB() {
  MatrixXd B(4, 2);
  B << 0.143, 0.118, -0.126, 0.156, 0, 0, 0, 0;
  return B;
}
sf::Graph CaseGraph() {
  sf::Graph g;
  g.leader = 0;
  g.edges = {{1, 3}, {1, 4}, {1, 6}, {2, 3}, {2, 6}, {3, 4}, {3, 5}, {0, 3}, {0, 6}};
  return g;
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

}  // namespace

int main(int argc, char** argv) {
  const int runs = argc > 1 ? std::max(1, std::atoi(argv[1])) : 200;
  const MatrixXd A = CaseA(), B = CaseB(), Q = MatrixXd::Identity(4, 4), R = MatrixXd::Identity(2, 2);
  const sf::Graph g = CaseGraph();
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
  auto row = [](const std::string& name, const Figure& f) {
    std::printf("%-54s %9.3f %9.3f %9.3f\n", name.c_str(), f.median_ms, f.p90_ms, f.max_ms);
  };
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
  return worst_online < 5.0 ? 0 : 1;
}
