"""(d) Killing one follower mid-run: the run goes on to its end, the vehicle is
listed in lost_vehicles, run_scenario exits with status 3 ("a vehicle was
lost", not 1 "the run failed") and no process is left."""
import json
import os
import signal
import subprocess
import sys
import time

import harness

VICTIM = 5


def test(domain, tmp):
    # Long enough to kill mid-run; a short lost_timeout keeps the test quick.
    path = harness.write_scenario(tmp, harness.scenario_text(duration="400.0", lost_timeout="2.0"))
    out = tmp + "/out"
    proc = subprocess.Popen([sys.executable, harness.RUN_SCENARIO, path, "--out", out, "--domain", str(domain)],
                            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    # Wait until the run is stepping, then kill the victim's agent outright.
    monitor_log = out + "/logs/team_monitor.log"
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline:
        if os.path.exists(monitor_log) and "recording" in open(monitor_log).read():
            break
        time.sleep(0.1)
    time.sleep(1.0)
    with open(out + "/pids.json") as f:
        victim_pid = json.load(f)["auv_agent_%d" % VICTIM]
    os.kill(victim_pid, signal.SIGKILL)
    output, _ = proc.communicate(timeout=600)
    harness.check(proc.returncode == 3, "run_scenario exited %d, expected 3 (vehicle lost):\n%s" % (proc.returncode, output))
    with open(out + "/summary.json") as f:
        summary = json.load(f)
    harness.check(summary["status"] == "finished", "the run did not go on to its end: %s" % summary["status"])
    harness.check(summary["lost_vehicles"] == [VICTIM], "lost_vehicles = %s" % summary["lost_vehicles"])
    harness.check(summary["steps"] == 8001, "steps = %d, expected the whole mission" % summary["steps"])
    print("vehicle %d lost, run finished with %d steps, exit status 3" % (VICTIM, summary["steps"]))


if __name__ == "__main__":
    harness.main(test)
