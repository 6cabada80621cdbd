"""Issue 16 part 5: Ctrl-C (SIGINT) of run_scenario mid-run exits 130 after the monitor has written
the partial results, and says where: summary.json is "aborted" with recording.complete false and
the steps it lacks, trajectory.csv has every step up to there. --quiet prints no progress. The
progress lines (not a terminal: one every 10 s) come from the streamed files."""
import json
import os
import signal
import subprocess
import sys
import time

import harness


def test(domain, tmp):
    path = harness.write_scenario(tmp, harness.scenario_text(duration="200.0"))
    out = tmp + "/out"
    proc = subprocess.Popen([sys.executable, harness.RUN_SCENARIO, path, "--out", out, "--domain", str(domain),
                             "--max-warp", "20", "--quiet"], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    log = out + "/logs/team_monitor.log"
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline and proc.poll() is None and not (os.path.exists(log) and "recording" in open(log).read()):
        time.sleep(0.05)
    time.sleep(2.0)
    proc.send_signal(signal.SIGINT)
    stdout, stderr = proc.communicate(timeout=120)
    harness.check(proc.returncode == 130, "exit %d, expected 130:\n%s%s" % (proc.returncode, stdout, stderr))
    harness.check("partial results in %s" % out in stderr, "run_scenario did not say where the results are:\n" + stderr)
    harness.check(stdout.strip() == "", "--quiet printed:\n" + stdout)
    with open(out + "/summary.json") as f:
        summary = json.load(f)
    rec = summary["recording"]
    harness.check(summary["status"] == "aborted" and rec["complete"] is False and rec["missing_steps"][-1][1] == 4000,
                  "summary: status %s, recording %s" % (summary["status"], rec))
    first_missing = rec["missing_steps"][0][0]
    with open(out + "/trajectory.csv") as f:
        rows = sum(1 for _ in f) - 1
    harness.check(rows == 7 * first_missing, "%d rows in trajectory.csv, expected 7 x %d" % (rows, first_missing))
    harness.assert_no_process_left(domain)
    print("interrupted at step %d: exit 130, partial summary and %d rows written" % (first_missing, rows))


if __name__ == "__main__":
    harness.main(test)
