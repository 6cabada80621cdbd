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
#include "fdir/runtime/cli.h"
#include "fdir/runtime/exit_codes.h"
#include "supervisor_free/design_error.h"

namespace {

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
  using namespace fdir;
  CLI::App app{"hls_baseline: the centralized HLS comparison baseline (no DDS, no agents)"};
  runtime::ConfigureApp(app, "hls_baseline",
                        "Exit status: 0 done, 1 failure, 2 bad command line or invalid/unsupported scenario.");
  std::string scenario_path, out_dir;
  bool trajectory = false;
  runtime::AddTextFlag(app, "--scenario", &scenario_path, "scenario YAML")->type_name("FILE")->required();
  runtime::AddTextFlag(app, "--out", &out_dir, "output folder (summary.json)")->type_name("DIR")->required();
  runtime::AddSwitch(app, "--trajectory", &trajectory, "also write trajectory.csv");
  if (const auto status = runtime::ParseCommandLine(app, argc, argv)) return *status;
  fdir::scenario::Scenario scenario;
  try {
    scenario = fdir::scenario::LoadScenario(scenario_path);
  } catch (const fdir::scenario::ScenarioError& e) {
    std::cerr << "hls_baseline: invalid scenario: " << e.what() << "\n";
    return exit_code::kBadInput;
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
    return exit_code::kOk;
  } catch (const fdir::scenario::ScenarioError& e) {
    std::cerr << "hls_baseline: unsupported scenario: " << e.what() << "\n";
    return exit_code::kBadInput;
  } catch (const std::exception& e) {
    std::cerr << "hls_baseline: " << e.what() << "\n";
    return exit_code::kFailed;
  }
}
