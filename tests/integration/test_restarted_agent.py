"""A killed agent is restarted and rejoins (issue 12, item 2, restart; docs/design/restart.md).

Follower 3 loses its stern plane at t = 5 s and follower 1 (one of its in-neighbours) at t = 6 s;
both re-design on line with the team certificate (3's local gain is rejected and a searched gain
committed). Well after that, follower 3's agent is killed with SIGKILL while the mission runs with
`run_scenario --restart`: the launcher starts it again with --rejoin, it rebuilds its law and FDI
from its journal (checked against its state file), the plant and its neighbours take it back, no
vehicle is lost, and J and every reconfiguration are bit for bit those of an undisturbed run
without persistence. summary.json `rejoins` and events.jsonl list the outage and the rejoin.

Then the bad input: the agent refuses, exit 2 naming the file, a state file of another run, a
state file that is not JSON, and a journal with a corrupt record."""
import json
import os
import shutil
import subprocess
import time

import harness

KILLED = 3
FAULTS = ("faults:\n  - {t: 5, vehicle: 3, actuator: 2, type: outage}\n"
          "  - {t: 6, vehicle: 1, actuator: 2, type: outage}\nfdi:\n")


def rejoin(domain, path, out_dir, run_id):
    """auv_agent of vehicle KILLED started by hand with --rejoin on `out_dir`'s state: (exit, output)."""
    cmd = [os.path.join(os.environ["FDIR_BIN_DIR"], "auv_agent"), "--vehicle", str(KILLED), "--scenario", path,
           "--domain", str(domain), "--run-id", run_id, "--dds", "cyclone", "--persist", out_dir, "--rejoin"]
    proc = subprocess.run(cmd, capture_output=True, text=True, timeout=60)
    return proc.returncode, proc.stdout + proc.stderr


def test(domain, tmp):
    path = harness.write_scenario(tmp, harness.scenario_text(duration="25.0", lost_timeout="5.0").replace("fdi:\n", FAULTS))
    code, reference, output = harness.run(path, tmp + "/ref", domain)
    harness.check(code == 0 and reference, "undisturbed run failed (%d):\n%s" % (code, output))
    harness.check(len(reference["reconfigurations"]) == 2, "reference reconfigurations: %s" % reference["reconfigurations"])

    out = tmp + "/out"
    proc = harness.start_run(path, out, domain, max_warp=20.0, extra=["--restart"])
    state_path = os.path.join(out, "agent_state", "vehicle_%d.state" % KILLED)
    # Kill it once its re-design and its neighbour's are behind it (its state file says so).
    deadline = time.monotonic() + 60
    state = None
    while proc.poll() is None and time.monotonic() < deadline:
        state = harness.load_json(state_path)
        if state and state["step"] >= 200 and state["fdir_reports"] >= 1:
            break
        time.sleep(0.02)
    if proc.poll() is not None:
        harness.check(False, "the run ended before the agent could be killed:\n%s" % proc.communicate()[0])
    harness.check(state and state["step"] >= 200, "the state file never reached step 200: %s" % state)
    output, new_log = harness.kill_and_finish(proc, out, "auv_agent_%d" % KILLED)
    harness.check("auv_agent_%d killed by signal 9; restarting it with --rejoin (restart 1 of 3" % KILLED in output,
                  "run_scenario did not say it restarted the agent:\n" + output)
    harness.check("equals the state file's" in new_log,
                  "the restarted agent did not check its replay against the state file:\n" + new_log[-3000:])
    summary = harness.load_json(os.path.join(out, "summary.json"))
    harness.check(summary["lost_vehicles"] == [], "vehicles lost: %s" % summary["lost_vehicles"])
    rejoins = summary["rejoins"]
    harness.check(len(rejoins) == 1 and rejoins[0]["vehicle"] == KILLED, "summary.json rejoins: %s" % rejoins)
    r = rejoins[0]
    # The restarted agent resumes right after the last step its previous process committed; that
    # process may or may not have sent that step's telemetry before it died.
    harness.check(r["step"] > state["step"] and r["step"] - 1 <= r["outage"]["step"] <= r["step"],
                  "rejoin %s (state file at step %d when killed)" % (r, state["step"]))
    harness.check(0.0 < r["outage"]["seconds"] < 5.0, "outage of %s s" % r["outage"]["seconds"])
    with open(os.path.join(out, "events.jsonl")) as f:
        events = [json.loads(line) for line in f]
    harness.check(any(e["event"] == "rejoin" and e["vehicle"] == KILLED and e["step"] == r["step"] for e in events),
                  "events.jsonl has no rejoin of vehicle %d" % KILLED)
    for name in os.listdir(os.path.join(out, "logs")):
        with open(os.path.join(out, "logs", name)) as f:
            log = f.read()
        harness.check("; dropped" not in log and "computed without it" not in log,
                      "%s dropped or skipped a neighbour:\n%s" % (name, log[-2000:]))
    def decisions(summary):  # what a reconfiguration decided (solve_ms is a wall time)
        return [{k: v for k, v in e.items() if k != "solve_ms"} for e in summary["reconfigurations"]]
    harness.check(decisions(summary) == decisions(reference),
                  "reconfigurations differ:\n%s\n%s" % (summary["reconfigurations"], reference["reconfigurations"]))
    harness.check(summary["J"] == reference["J"], "J %.17g with the restart, %.17g undisturbed" % (summary["J"], reference["J"]))

    # Bad input: each refused before the agent joins anything, exit 2, naming the file.
    run_id = harness.load_json(os.path.join(out, "run.json"))["run_id"]
    code, text = rejoin(domain, path, out, "00000000000000ff")
    harness.check(code == 2 and state_path in text and "is another run" in text,
                  "a state file of another run: exit %d\n%s" % (code, text))
    bad = tmp + "/bad"
    shutil.copytree(os.path.join(out, "agent_state"), os.path.join(bad, "agent_state"))
    bad_state = os.path.join(bad, "agent_state", "vehicle_%d.state" % KILLED)
    with open(bad_state, "r+") as f:
        f.truncate(40)
    code, text = rejoin(domain, path, bad, run_id)
    harness.check(code == 2 and bad_state in text and "not valid JSON" in text,
                  "a truncated state file: exit %d\n%s" % (code, text))
    shutil.copy(state_path, bad_state)
    bad_journal = os.path.join(bad, "agent_state", "vehicle_%d.journal" % KILLED)
    with open(bad_journal, "r+b") as f:
        f.seek(os.path.getsize(bad_journal) // 2)
        byte = f.read(1)
        f.seek(-1, os.SEEK_CUR)
        f.write(bytes([byte[0] ^ 0xff]))
    code, text = rejoin(domain, path, bad, run_id)
    harness.check(code == 2 and bad_journal in text and "corrupt (checksum)" in text,
                  "a corrupt journal: exit %d\n%s" % (code, text))
    print("vehicle %d killed at step >= %d, restarted: rejoined at step %d after %.2f s; J %.12g and %d reconfigurations "
          "identical to the undisturbed run; foreign, truncated and corrupt state refused"
          % (KILLED, state["step"], r["step"], r["outage"]["seconds"], summary["J"], len(summary["reconfigurations"])))


if __name__ == "__main__":
    harness.main(test)
