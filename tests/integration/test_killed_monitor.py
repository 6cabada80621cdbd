"""Issue 12 item 2, the monitor is not on the team's critical path: kill -9 of team_monitor mid-run.

The team goes on to the end of its mission (the plant finishes, no vehicle is lost), run_scenario
starts the monitor again with --resume, and the results are a valid partial run: trajectory.csv
keeps every row written before the kill and carries on after it, in step order, without
duplicates; events.jsonl says monitor_start, monitor_resume, steps_missing and run_end; summary.json
is "finished" with recording.complete false and the missing steps listed; run_scenario exits 1 and
says the results are partial."""
import csv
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
    proc = harness.start_run(path, out, domain, max_warp=25)
    if proc.poll() is not None:
        raise harness.TestFailure("the run ended before it recorded:\n%s" % proc.communicate()[0])
    # Let it stream for a while, so that rows and a partial summary are on disk before the kill.
    time.sleep(2.5)
    with open(out + "/trajectory.csv") as f:
        rows_before_kill = sum(1 for _ in f) - 1
    with open(out + "/pids.json") as f:
        pid = json.load(f)["team_monitor"]
    os.kill(pid, signal.SIGKILL)
    output, _ = proc.communicate(timeout=240)
    harness.check(proc.returncode == 1, "run_scenario exited %d, expected 1 (partial results):\n%s" % (proc.returncode, output))
    harness.check("restarting it with --resume" in output and "results are partial" in output,
                  "run_scenario did not say it restarted the monitor and that the results are partial:\n" + output)
    plant_log = open(out + "/logs/sim_plant.log").read()
    harness.check("sim_plant: finished after 4001 steps" in plant_log, "the plant did not finish the mission:\n" + plant_log[-2000:])

    with open(out + "/summary.json") as f:
        summary = json.load(f)
    rec = summary["recording"]
    harness.check(summary["status"] == "finished", "summary status %s" % summary["status"])
    harness.check(summary["lost_vehicles"] == [], "vehicles lost: %s" % summary["lost_vehicles"])
    harness.check(rec["complete"] is False and rec["monitor_restarts"] == 1, "recording: %s" % rec)
    harness.check(len(rec["missing_steps"]) >= 1 and "not in trajectory.csv" in rec["note"], "recording: %s" % rec)
    for key in ("version", "git_commit", "command_line", "scenario_path", "scenario_sha256"):
        harness.check(summary.get(key), "summary has no %s" % key)

    # trajectory.csv: every step once, in order, the rows before the kill kept, the end of the mission reached.
    steps = {}
    with open(out + "/trajectory.csv") as f:
        for row in csv.DictReader(f):
            steps.setdefault(round(float(row["t"]) / 0.05), []).append(int(row["id"]))
    order = sorted(steps)
    harness.check(all(ids == list(range(7)) for ids in steps.values()), "a step has missing or repeated vehicle rows")
    harness.check(len(steps) * 7 >= rows_before_kill, "rows written before the kill were lost")
    harness.check(order[0] == 0 and order[-1] == 4000, "trajectory.csv covers steps %d..%d" % (order[0], order[-1]))
    missing = sum(b - a + 1 for a, b in rec["missing_steps"])
    harness.check(len(steps) + missing == 4001, "%d steps written + %d missing != 4001" % (len(steps), missing))
    for a, b in rec["missing_steps"]:
        harness.check(not any(a <= k <= b for k in steps), "a step listed missing is in trajectory.csv")

    events = [json.loads(line) for line in open(out + "/events.jsonl")]
    names = [e["event"] for e in events]
    for wanted in ("monitor_start", "monitor_resume", "steps_missing", "run_end"):
        harness.check(wanted in names, "events.jsonl has no %s event: %s" % (wanted, sorted(set(names))))
    harness.assert_no_process_left(domain)
    print("monitor killed after %d rows, restarted; the plant finished; %d steps written, %d missing %s"
          % (rows_before_kill, len(steps), missing, rec["missing_steps"]))


if __name__ == "__main__":
    harness.main(test)
