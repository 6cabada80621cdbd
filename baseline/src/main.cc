// hls_baseline --scenario FILE --out DIR [--trajectory]
//
// The centralized HLS comparison baseline (no DDS, no agents): simulates the scenario with the
// supervisor's centralized LQR (central_supervisor.h) and writes DIR/summary.json (and with
// --trajectory DIR/trajectory.csv, the runtime's columns t,id,x..,u..,e..).
// Exit status: 0 done, 2 bad command line or invalid/unsupported scenario, 1 failure.
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>

#include <nlohmann/json.hpp>

#include "fdir/baseline/central_supervisor.h"
#include "supervisor_free/design_error.h"

namespace {

constexpr const char* kUsage = "usage: hls_baseline --scenario FILE --out DIR [--trajectory]\n";

std::ofstream OpenOrThrow(const std::string& path) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write " + path);
  out.precision(17);
  return out;
}

nlohmann::json Summary(const fdir::scenario::Scenario& s, const fdir::baseline::CentralResult& r, double wall) {
  nlohmann::json j;
  j["scenario"] = s.name;
  j["mode"] = "centralized_lqr";
  j["fdi_mode"] = s.fdi.mode == fdir::scenario::FdiMode::kOracle ? "oracle" : "estimator (not simulated: faults go undetected)";
  j["duration"] = s.timing.duration;
  j["control_period"] = s.timing.control_period;
  j["steps"] = r.steps;
  j["wall_seconds"] = wall;
  j["J"] = r.J;
  j["J_per_vehicle"] = nlohmann::json::object();
  for (const auto& [id, J] : r.J_per_vehicle) j["J_per_vehicle"][std::to_string(id)] = J;
  j["final_consensus_error"] = r.final_consensus_error;
  j["healthy_certificate"] = r.healthy_margin;
  j["healthy_lqr_value"] = std::isfinite(r.healthy_lqr_value) ? nlohmann::json(r.healthy_lqr_value) : nlohmann::json();
  j["reconfigurations"] = nlohmann::json::array();
  for (const auto& c : r.reconfigurations) {
    nlohmann::json cj = {{"vehicle", c.vehicle},
                         {"t_fault", c.t_fault},
                         {"t_reported", c.t_reported},
                         {"t_reconfigured", c.certified ? nlohmann::json(c.t_reported) : nlohmann::json()},
                         {"certificate", std::isfinite(c.margin) ? nlohmann::json(c.margin) : nlohmann::json()},
                         {"status", c.certified ? "certified" : "uncertified"},
                         {"solve_ms", c.solve_ms}};
    if (!c.note.empty()) cj["note"] = c.note;
    j["reconfigurations"].push_back(cj);
  }
  return j;
}

void WriteTrajectory(const fdir::baseline::CentralResult& r, const std::string& path) {
  auto out = OpenOrThrow(path);
  const auto& first = r.trajectory.front();
  out << "t,id";
  for (Eigen::Index i = 1; i <= first.x.size(); ++i) out << ",x" << i;
  for (Eigen::Index i = 1; i <= first.u.size(); ++i) out << ",u" << i;
  for (Eigen::Index i = 1; i <= first.e.size(); ++i) out << ",e" << i;
  out << "\n";
  for (const auto& row : r.trajectory) {
    out << row.t << ',' << row.id;
    for (const auto* v : {&row.x, &row.u, &row.e})
      for (Eigen::Index i = 0; i < v->size(); ++i) out << ',' << (*v)(i);
    out << "\n";
  }
}

}  // namespace

int main(int argc, char** argv) {
  std::string scenario_path, out_dir;
  bool trajectory = false;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if ((arg == "--scenario" || arg == "--out") && i + 1 < argc) {
      (arg == "--scenario" ? scenario_path : out_dir) = argv[++i];
    } else if (arg == "--trajectory") {
      trajectory = true;
    } else if (arg == "--help" || arg == "-h") {
      std::cout << kUsage;
      return 0;
    } else {
      std::cerr << "hls_baseline: unknown or incomplete argument '" << arg << "'\n" << kUsage;
      return 2;
    }
  }
  if (scenario_path.empty() || out_dir.empty()) {
    std::cerr << "hls_baseline: --scenario and --out are required\n" << kUsage;
    return 2;
  }
  fdir::scenario::Scenario scenario;
  try {
    scenario = fdir::scenario::LoadScenario(scenario_path);
  } catch (const fdir::scenario::ScenarioError& e) {
    std::cerr << "hls_baseline: invalid scenario: " << e.what() << "\n";
    return 2;
  }
  try {
    const auto start = std::chrono::steady_clock::now();
    fdir::baseline::SimulationOptions options;
    options.record_trajectory = trajectory;
    const auto result = fdir::baseline::SimulateCentral(scenario, options);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::filesystem::create_directories(out_dir);
    OpenOrThrow(out_dir + "/summary.json") << Summary(scenario, result, wall).dump(2) << "\n";
    if (trajectory && !result.trajectory.empty()) WriteTrajectory(result, out_dir + "/trajectory.csv");
    std::cout << "hls_baseline: " << scenario.name << ": J = " << result.J << ", final consensus error = "
              << result.final_consensus_error << ", " << result.reconfigurations.size() << " reconfiguration(s), " << wall
              << " s -> " << out_dir << "/summary.json\n";
    return 0;
  } catch (const fdir::scenario::ScenarioError& e) {
    std::cerr << "hls_baseline: unsupported scenario: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "hls_baseline: " << e.what() << "\n";
    return 1;
  }
}
