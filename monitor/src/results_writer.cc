#include "fdir/monitor/results_writer.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>

#include <nlohmann/json.hpp>
#include <openssl/evp.h>
#include <unsupported/Eigen/MatrixFunctions>

#include "fdir/runtime/wire_codec.h"


namespace fdir::monitor {
namespace {

// The team certificate's decision on one re-design (FdirStatus team fields, docs/design/team_certificate.md).
nlohmann::json TeamCertificateJson(const transport::FdirStatus& r) {
  const char* state = r.team_state == transport::kTeamCommitted  ? "committed"
                      : r.team_state == transport::kTeamSearched ? "searched_and_committed"
                      : r.team_state == transport::kTeamRejected ? "rejected"
                      : r.team_state == transport::kTeamDropped  ? "dropped"
                      : r.team_state == transport::kTeamCooperative ? "cooperative_committed"
                      : r.team_state == transport::kTeamRetuned  ? "retuned"
                                                                 : "none";
  nlohmann::json j = {{"state", state},
                      {"margin", std::isfinite(r.team_margin) ? nlohmann::json(r.team_margin) : nlohmann::json()},
                      {"evaluations", r.team_evaluations},
                      {"reason", std::string(r.team_reason.data(), strnlen(r.team_reason.data(), r.team_reason.size()))}};
  // Stuck compensation (issue 14 item 3): what is in force, and both candidates' predicted steady cost rates.
  if (r.stuck_choice != transport::kStuckNotEvaluated) {
    auto rate = [](double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(); };
    j["stuck_compensation"] = {{"in_force", r.stuck_choice == transport::kStuckCompensated ? "design" : "none"},
                               {"steady_rate_compensated", rate(r.steady_rate_compensated)},
                               {"steady_rate_uncompensated", rate(r.steady_rate_uncompensated)}};
  }
  return j;
}

std::ofstream OpenOrThrow(const std::string& path) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write " + path);
  out.precision(17);
  return out;
}

nlohmann::json BackendsObject(const std::string& text) {
  nlohmann::json j = nlohmann::json::object();
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    const size_t eq = item.find('=');
    if (eq != std::string::npos) j[item.substr(0, eq)] = item.substr(eq + 1);
  }
  return j;
}

}  // namespace

std::string FileSha256(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + path);
  EVP_MD_CTX* ctx = EVP_MD_CTX_new();
  EVP_DigestInit_ex(ctx, EVP_sha256(), nullptr);
  char buffer[1 << 14];
  while (in.read(buffer, sizeof buffer) || in.gcount() > 0) EVP_DigestUpdate(ctx, buffer, static_cast<size_t>(in.gcount()));
  unsigned char digest[EVP_MAX_MD_SIZE];
  unsigned int length = 0;
  EVP_DigestFinal_ex(ctx, digest, &length);
  EVP_MD_CTX_free(ctx);
  static const char* hex = "0123456789abcdef";
  std::string out;
  for (unsigned int i = 0; i < length; ++i) {
    out += hex[digest[i] >> 4];
    out += hex[digest[i] & 15];
  }
  return out;
}

std::string GnuplotQuoted(std::string_view text) {
  std::string out = "'";
  for (const char c : text) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '\'') {
      out += "''";  // the only escape a single-quoted gnuplot string knows
    } else if (u < 0x20 || u == 0x7f || c == '`' || c == '@') {
      out += '?';  // line breaks end the command; backquotes and @ are gnuplot's substitutions
    } else {
      out += c;
    }
  }
  return out + "'";
}

int RunGnuplot(const std::string& script, const std::string& dir) {
  int fds[2];
  if (pipe2(fds, O_CLOEXEC) != 0) return -1;
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, fds[0], STDIN_FILENO);
  posix_spawn_file_actions_addchdir_np(&actions, dir.c_str());
  char arg0[] = "gnuplot";
  char* argv[] = {arg0, nullptr};
  pid_t pid = 0;
  const int spawned = posix_spawnp(&pid, "gnuplot", &actions, nullptr, argv, environ);
  posix_spawn_file_actions_destroy(&actions);
  close(fds[0]);
  if (spawned != 0) {
    close(fds[1]);
    return -1;
  }
  // A gnuplot that dies early must not take the monitor with it (SIGPIPE): ignore it while writing.
  struct sigaction ignore {}, previous {};
  ignore.sa_handler = SIG_IGN;
  sigaction(SIGPIPE, &ignore, &previous);
  size_t written = 0;
  while (written < script.size()) {
    const ssize_t w = write(fds[1], script.data() + written, script.size() - written);
    if (w <= 0) break;  // gnuplot died: its exit status says why
    written += static_cast<size_t>(w);
  }
  close(fds[1]);
  sigaction(SIGPIPE, &previous, nullptr);
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (!WIFEXITED(status)) return 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
  return WEXITSTATUS(status) != 0 ? WEXITSTATUS(status) : (written == script.size() ? 0 : -1);
}

void WriteSummary(const RunRecord& record, const RunOutcome& outcome, const std::string& path) {
  const auto& s = record.scenario();
  const uint64_t lost = outcome.last_status.lost_mask;
  const TeamFigures figures = ComputeFigures(record, lost);
  nlohmann::json j;
  j["scenario"] = s.name;
  j["status"] = outcome.status;
  j["mode"] = scenario::TimeModeName(s.timing.mode);
  j["backends"] = BackendsObject(outcome.backends);
  j["duration"] = s.timing.duration;
  j["control_period"] = s.timing.control_period;
  j["steps"] = record.steps_recorded();
  j["wall_seconds"] = outcome.last_status.wall_seconds;
  j["real_time_factor"] = outcome.last_status.wall_seconds > 0 ? s.timing.duration / outcome.last_status.wall_seconds : 0.0;
  j["J"] = figures.J;
  j["J_per_vehicle"] = nlohmann::json::object();
  for (const auto& [id, J] : figures.J_per_vehicle) j["J_per_vehicle"][std::to_string(id)] = J;
  j["final_consensus_error"] = figures.final_consensus_error;
  j["final_output_error"] = figures.final_output_error;
  j["deadline_misses"] = outcome.last_status.deadline_misses;
  j["faults"] = nlohmann::json::array();
  for (const auto& [f, source] : AllFaults(record)) {
    nlohmann::json fj = {{"t", f.t}, {"vehicle", f.vehicle}, {"actuator", f.actuator}, {"type", supervisor_free::ToString(f.type)}};
    if (f.type == scenario::FaultType::kLoe) fj["effectiveness"] = f.effectiveness;
    if (f.value) fj["value"] = *f.value;
    fj["source"] = source;
    j["faults"].push_back(fj);
  }
  // docs/design/ch3.md §8 step V on the true team: the margin right after each reported gain.
  const std::vector<TeamCheck>& checks = outcome.team_checks;
  auto margin_after = [&](const transport::FdirStatus& r) -> nlohmann::json {
    for (auto it = checks.rbegin(); it != checks.rend(); ++it)
      if (it->event == "gain" && it->vehicle == r.vehicle && it->step == r.step) return it->margin;
    return nullptr;
  };
  j["reconfigurations"] = nlohmann::json::array();
  auto reports = record.fdir_reports();
  std::stable_sort(reports.begin(), reports.end(), [](const auto& a, const auto& b) {
    return a.step != b.step ? a.step < b.step : a.vehicle < b.vehicle;  // arrival order is not deterministic
  });
  for (const auto& r : reports) {
    if (r.event != transport::kFdirReconfigured && r.event != transport::kFdirUncertified) continue;
    nlohmann::json rj = {{"vehicle", r.vehicle},
                         {"t_fault", r.t_fault},
                         {"t_detected", r.t_detected},
                         {"t_reconfigured", std::isfinite(r.t_reconfigured) ? nlohmann::json(r.t_reconfigured) : nlohmann::json()},
                         {"solve_ms", r.solve_ms},
                         {"fdi_mode", runtime::FdiModeName(r.fdi_mode)},
                         {"status", r.certified ? "certified" : "uncertified"},
                         {"design_mode", runtime::DesignModeName(r.design_mode)},
                         {"certificate", r.certificate},
                         {"t_reported", r.t}};  // when the agent acted on the FDI report
    if (!checks.empty()) rj["team_margin"] = margin_after(r);
    if (r.team_state != transport::kTeamNone) rj["team_certificate"] = TeamCertificateJson(r);
    j["reconfigurations"].push_back(rj);
  }
  // The FDIs' news (estimator mode): detections, isolations, clears, in step order.
  j["fdi_events"] = nlohmann::json::array();
  for (const auto& r : reports) {
    if (r.event != transport::kFdirDetected && r.event != transport::kFdirIsolated && r.event != transport::kFdirCleared) continue;
    j["fdi_events"].push_back({{"vehicle", r.vehicle},
                               {"event", r.event == transport::kFdirDetected ? "detected"
                                         : r.event == transport::kFdirIsolated ? "isolated" : "cleared"},
                               {"t", r.t}});
  }
  // What is in force per follower and why: the last re-design report of each (healthy gain if none).
  if (s.design.method == "ch3_cost") {
    nlohmann::json in_force = nlohmann::json::object();
    for (int id : s.FollowerIds()) in_force[std::to_string(id)] = {{"gain", "healthy"}, {"why", "no re-design reported"}};
    for (const auto& r : reports) {
      if (r.event != transport::kFdirReconfigured && r.event != transport::kFdirUncertified) continue;
      nlohmann::json& v = in_force[std::to_string(r.vehicle)];
      if (r.event == transport::kFdirReconfigured) {
        v = {{"gain", r.team_state == transport::kTeamSearched       ? "team-searched re-design"
                      : r.team_state == transport::kTeamCooperative ? "team-searched re-design, links re-tuned"
                      : r.team_state == transport::kTeamRetuned     ? "re-tuned by the team"
                                                                    : "re-design"},
             {"since_t", r.t_reconfigured}};
      } else {
        v["kept_at_t"] = r.t;  // the gain in force before this report stays
      }
      if (r.team_state != transport::kTeamNone) {
        v["team_certificate"] = TeamCertificateJson(r);
        v["why"] = v["team_certificate"]["reason"];
      } else {
        v["why"] = r.event == transport::kFdirReconfigured ? "locally certified re-design"
                                                           : "no certified re-design: the gain in force is kept";
      }
    }
    j["gain_in_force"] = in_force;
  }
  if (!checks.empty()) {
    j["team_checks"] = nlohmann::json::array();
    for (const TeamCheck& c : checks)
      j["team_checks"].push_back({{"t", c.t}, {"event", c.event}, {"vehicle", c.vehicle}, {"margin", c.margin}, {"stable", c.stable}});
    j["team_margin_final"] = checks.back().margin;
  }
  // The FDI's dither (excitation) per vehicle: what it cost, as the agent's last telemetry counts it
  // (cumulative, so a lost sample or a monitor restart loses nothing of it). docs/design/fdi.md §5.2.
  j["excitation"] = nlohmann::json::object();
  for (int id : s.VehicleIds()) {
    const std::vector<StepRecord>& steps = record.steps(id);
    const auto last = std::find_if(steps.rbegin(), steps.rend(), [](const StepRecord& r) { return r.has_telemetry; });
    if (last == steps.rend()) continue;
    const transport::Telemetry& t = last->telemetry;
    j["excitation"][std::to_string(id)] = {{"energy", t.probe_energy}, {"seconds", t.probe_time}, {"peak", t.probe_peak},
                                           {"probes", t.probes}, {"through_t", t.t}};
  }
  // Actuator limits (models' u_max): seconds each actuator spent at its limit (the plant clamps to it exactly).
  for (const auto& v : s.vehicles) {
    const scenario::Model& model = s.ModelOf(v.id);
    if (model.u_max.size() == 0) continue;
    if (!j.contains("saturation_seconds")) j["saturation_seconds"] = nlohmann::json::object();
    std::vector<long> at_limit(static_cast<size_t>(model.m()), 0);
    for (const StepRecord& r : record.steps(v.id))
      if (r.has_truth)
        for (int k = 0; k < model.m(); ++k)
          if (std::abs(r.truth.u_applied[static_cast<size_t>(k)]) >= model.u_max(k)) ++at_limit[static_cast<size_t>(k)];
    nlohmann::json per = nlohmann::json::array();
    for (long c : at_limit) per.push_back(static_cast<double>(c) * s.timing.control_period);
    j["saturation_seconds"][std::to_string(v.id)] = per;
  }
  // Graph changes in the order they act (t = 0 included); seqs below the schedule's count are scheduled.
  j["graph_switches"] = nlohmann::json::array();
  const size_t scheduled = s.Switches(s.timing.duration).size();
  for (const auto& g : record.GraphSwitches()) {
    const std::string name(g.name.data(), strnlen(g.name.data(), g.name.size()));
    j["graph_switches"].push_back({{"seq", g.seq}, {"graph", name}, {"t", g.t_switch}, {"step", g.step_from},
                                   {"source", static_cast<size_t>(g.seq) < scheduled ? "schedule" : "graph_switch"}});
  }
  j["lost_vehicles"] = nlohmann::json::array();
  for (int id : s.VehicleIds())
    if (lost & (uint64_t{1} << id)) j["lost_vehicles"].push_back(id);
  j["stalls"] = nlohmann::json::array();
  for (const Stall& st : outcome.stalls) {
    nlohmann::json e = {{"vehicle", st.vehicle}, {"step", st.step}, {"t", st.t}, {"seconds", st.seconds}, {"end", st.end}};
    if (st.rejoined_step >= 0) e["rejoined_step"] = st.rejoined_step;
    j["stalls"].push_back(e);
  }
  j["rejoins"] = nlohmann::json::array();
  for (const Rejoin& r : outcome.rejoins)
    j["rejoins"].push_back({{"vehicle", r.vehicle}, {"step", r.step}, {"t", r.t},
                            {"outage", {{"step", r.outage_step}, {"seconds", r.outage_seconds}}}});
  if (!outcome.plant_lost.empty()) j["plant_lost"] = outcome.plant_lost;
  if (outcome.topology)
    j["topology_after_loss"] = {{"lost", outcome.topology->lost}, {"spanning_tree", outcome.topology->spanning_tree},
                                {"step", outcome.topology->step}, {"t", outcome.topology->t}};
  j["ignored_samples"] = record.ignored_samples();
  const RunProvenance& p = outcome.provenance;
  j["version"] = p.version;
  j["git_commit"] = p.git_commit;
  j["command_line"] = p.command_line;
  j["scenario_path"] = p.scenario_path;
  j["scenario_sha256"] = p.scenario_sha256;
  const RecordingState& rec = outcome.recording;
  nlohmann::json missing = nlohmann::json::array();
  for (const auto& [first, last] : rec.missing_steps) missing.push_back({first, last});
  j["recording"] = {{"complete", rec.complete}, {"steps_expected", rec.steps_expected}, {"missing_steps", missing},
                    {"monitor_restarts", rec.monitor_restarts}, {"note", rec.note},
                    {"files", nlohmann::json::array({"trajectory.csv", "events.jsonl"})}};
  {
    auto out = OpenOrThrow(path + ".tmp");
    out << j.dump(2) << "\n";
    out.close();
    if (!out) throw std::runtime_error("cannot write " + path + ".tmp");
  }
  std::error_code error;
  std::filesystem::rename(path + ".tmp", path, error);
  if (error) throw std::runtime_error("cannot write " + path + ": " + error.message());
}

void WritePlots(const RunRecord& record, const std::string& out_dir) {
  const auto& s = record.scenario();
  const auto leader = s.LeaderId();
  const long steps = record.steps_recorded();
  const long stride = std::max<long>(1, steps / 4000);  // a few thousand points per curve is plenty for a PNG
  // Curves go to gnuplot inline, one '-' block each, so nothing but the PNGs is left behind.
  std::ostringstream outputs_plot, outputs_data, errors_plot, errors_data;
  outputs_data.precision(10);
  errors_data.precision(10);
  for (int id : s.VehicleIds()) {
    const bool is_leader = leader && id == *leader;
    outputs_plot << (outputs_plot.tellp() > 0 ? ", " : "") << "'-' using 1:2 with lines lw " << (is_leader ? 3 : 1.5)
                 << " title " << GnuplotQuoted((is_leader ? "leader " : "vehicle ") + std::to_string(id));
    const scenario::Model& model = s.ModelOf(id);  // each vehicle's own output map
    for (long k = 0; k < steps; k += stride) {
      const auto& r = record.steps(id)[static_cast<size_t>(k)];
      const Eigen::Map<const Eigen::VectorXd> x(r.truth.x.data(), model.n());
      outputs_data << r.truth.t << ' ' << (model.C.row(0) * x) << '\n';
    }
    outputs_data << "e\n";
    if (is_leader) continue;
    errors_plot << (errors_plot.tellp() > 0 ? ", " : "") << "'-' using 1:2 with lines lw 1.5 title 'vehicle " << id << "'";
    for (long k = 0; k < steps; k += stride) {
      const auto& r = record.steps(id)[static_cast<size_t>(k)];
      if (!r.has_telemetry) continue;
      const double norm = Eigen::Map<const Eigen::VectorXd>(r.telemetry.e.data(), ErrorSizeOf(s, id)).norm();
      errors_data << r.truth.t << ' ' << std::max(norm, 1e-16) << '\n';  // log scale: no zeros
    }
    errors_data << "e\n";
  }
  if (s.exo) {
    // Chapter 6: the exo-system's reference v(t) = R e^{S t} w0, first output.
    outputs_plot << ", '-' using 1:2 with lines dt 2 lw 1.5 lc rgb 'black' title " << GnuplotQuoted("exo reference");
    for (long k = 0; k < steps; k += stride) {
      const double t = static_cast<double>(k) * s.timing.control_period;
      outputs_data << t << ' ' << (s.exo->R * (s.exo->S * t).exp() * s.exo->w0)(0) << '\n';
    }
    outputs_data << "e\n";
  }
  if (leader && s.reference) {
    outputs_plot << ", '-' using 1:2 with lines dt 2 lw 1.5 lc rgb 'black' title 'reference'";
    for (size_t k = 0; k < s.reference->t.size(); ++k) outputs_data << s.reference->t[k] << ' ' << s.reference->y[k](0) << '\n';
    outputs_data << s.timing.duration << ' ' << s.reference->Evaluate(s.timing.duration)(0) << "\ne\n";
  }
  std::ostringstream script;
  script << "set terminal pngcairo size 1200,700 font 'sans,11'\n"
         << "set key outside right\nset grid\nset xlabel 'time [s]'\n";
  // Graph switching instants: one vertical line each, on both plots.
  for (const auto& g : record.GraphSwitches())
    if (g.t_switch > 0)
      script << "set arrow from " << g.t_switch << ", graph 0 to " << g.t_switch
             << ", graph 1 nohead dt 3 lw 1 lc rgb 'gray40' back\n";
  // Faults the plant applied (red) and reconfigurations the agents reported (green): one line each.
  for (const auto& [f, source] : AllFaults(record))
    if (f.t > 0 && f.t <= s.timing.duration)
      script << "set arrow from " << f.t << ", graph 0 to " << f.t << ", graph 1 nohead dt 2 lw 1 lc rgb 'red' back\n";
  for (const auto& r : record.fdir_reports())
    if (r.event == transport::kFdirReconfigured && std::isfinite(r.t_reconfigured))
      script << "set arrow from " << r.t_reconfigured << ", graph 0 to " << r.t_reconfigured
             << ", graph 1 nohead dt 3 lw 1 lc rgb 'dark-green' back\n";
  // gnuplot runs inside out_dir, so no path is spliced into the script; the scenario name is quoted as data.
  script << "set output 'outputs.png'\n"
         << "set title " << GnuplotQuoted(s.name + ": output y_1 = C_1 x of every vehicle" + (leader ? " against the leader" : "")) << "\n"
         << "set ylabel 'y_1 (depth [m] for the Sentry model)'\n"
         << "plot " << outputs_plot.str() << "\n" << outputs_data.str()
         << "set output 'consensus_error.png'\n"
         << "set title " << GnuplotQuoted(s.name + ": consensus error norms |e_i|") << "\n"
         << "set ylabel '|e_i| (Euclidean norm, state units)'\nset logscale y\nset format y '10^{%L}'\n"
         << "plot " << errors_plot.str() << "\n" << errors_data.str();
  // commands.png: per actuator, every vehicle's commanded input (solid) and what its actuator applied (dashed).
  int m = 0;
  for (int id : s.VehicleIds()) m = std::max(m, s.ModelOf(id).m());
  script << "unset logscale y\nset format y '% g'\nset output 'commands.png'\nset terminal pngcairo size 1200,"
         << 300 + 250 * m << " font 'sans,10'\nset multiplot layout " << m << ",1 title "
         << GnuplotQuoted(s.name + ": commanded (solid) and applied (dashed) inputs; faults red, reconfigurations green")
         << "\n";
  for (int j = 0; j < m; ++j) {
    std::ostringstream plot, data;
    data.precision(10);
    int colour = 0;
    for (int id : s.VehicleIds()) {
      ++colour;
      if (j >= s.ModelOf(id).m()) continue;
      for (const bool applied : {false, true}) {
        plot << (plot.tellp() > 0 ? ", " : "") << "'-' using 1:2 with lines lw 1.2 lc " << colour << (applied ? " dt 2" : "")
             << " title " << GnuplotQuoted((applied ? "applied " : "vehicle ") + std::to_string(id));
        for (long k = 0; k < steps; k += stride) {
          const auto& r = record.steps(id)[static_cast<size_t>(k)];
          data << r.truth.t << ' ' << (applied ? r.truth.u_applied : r.truth.u_commanded)[static_cast<size_t>(j)] << '\n';
        }
        data << "e\n";
      }
    }
    script << "unset title\nset ylabel " << GnuplotQuoted("u_" + std::to_string(j + 1) + " (actuator " + std::to_string(j + 1) + ")")
           << "\nplot " << plot.str() << "\n" << data.str();
  }
  script << "unset multiplot\n";
  const int status = RunGnuplot(script.str(), out_dir);
  if (status < 0) throw std::runtime_error("cannot run gnuplot in " + out_dir + " (apt-get install gnuplot-nox)");
  if (status != 0) throw std::runtime_error("gnuplot failed (exit status " + std::to_string(status) + ") drawing the plots in " + out_dir);
}

}  // namespace fdir::monitor
