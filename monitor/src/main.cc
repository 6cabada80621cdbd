// team_monitor: records a run and writes summary.json, trajectory.csv, events.jsonl and the plots.
#include <filesystem>
#include <optional>

#include "fdir/git_commit.h"
#include "fdir/monitor/monitor_node.h"
#include "fdir/runtime/process_main.h"
#include "fdir/runtime/startup_failure.h"
#include "fdir/version.h"

int main(int argc, char** argv) {
  using namespace fdir;
  std::string out_dir, backends, run_command;
  bool resume = false;
  const runtime::ProcessSpec spec{
      "team_monitor", "team_monitor: records a run and writes summary.json, trajectory.csv, events.jsonl and the plots",
      "Results are streamed to DIR as the run goes (docs/scenario-format.md, Results): a monitor that was killed\n"
      "can be started again with --resume and carries on in the same files; summary.json then lists the steps\n"
      "it missed.\n"
      "Exit status: 0 the run finished and the results are written, 1 the run or the writing failed, or the run\n"
      "was stopped (partial results written; summary.json says what is missing), or the monitor could not start,\n"
      "2 bad command line or scenario.",
      [&](CLI::App& app) {
        runtime::AddTextFlag(app, "--out", &out_dir, "output folder for the results")->type_name("DIR")->required();
        runtime::AddTextFlag(app, "--backends", &backends,
                             "who runs which DDS backend, for the summary: plant=cyclone,monitor=fast,1=fast,... "
                             "(default all=<--dds>)")
            ->type_name("LIST");
        runtime::AddTextFlag(app, "--run-command", &run_command,
                             "the command line that started the run, for the summary (default: this monitor's)")
            ->type_name("TEXT");
        runtime::AddSwitch(app, "--resume", &resume,
                           "join a running team and carry on the trajectory.csv and events.jsonl already in DIR");
      }};
  return runtime::RunProcessMain(argc, argv, spec, [&](const runtime::ProcessContext& c) {
    if (backends.empty()) backends = "all=" + transport::BackendName(c.options.participant.backend);
    monitor::MonitorOptions options;
    options.out_dir = out_dir;
    options.backends = backends;
    options.resume = resume;
    if (run_command.empty())
      for (int i = 0; i < argc; ++i) run_command += (i ? " " : "") + std::string(argv[i]);
    options.provenance.command_line = run_command;
    options.provenance.version = kVersion;
    options.provenance.git_commit = kGitCommit;
    options.provenance.scenario_path = std::filesystem::absolute(c.options.scenario_path).string();
    std::optional<monitor::MonitorNode> node;
    try {
      options.provenance.scenario_sha256 = monitor::FileSha256(c.options.scenario_path);
      node.emplace(c.scenario, &c.participant, options);
    } catch (const std::exception& e) {
      runtime::ReportStartupFailure(c.participant, transport::kMonitorId, e.what());
      throw runtime::StartupFailure(std::string("the monitor cannot start: ") + e.what());
    }
    return node->Run();
  });
}
