"""Faults over the topic: fault_inject publishes a fault command, the plant
validates it and answers. Bad commands (unknown vehicle, actuator out of
range, effectiveness outside (0, 1], non-finite value, time in the past or
after the end of the mission) are
rejected with their reason and change nothing: in lockstep the run is exactly
an undisturbed run until the one accepted command acts. An accepted command
acts from the requested time and is listed in summary.json."""
import json

import harness

BAD = [
    (["--vehicle", "9", "--actuator", "1", "--type", "outage"], "unknown vehicle 9"),
    (["--vehicle", "2", "--actuator", "3", "--type", "outage"], "actuator 3 out of range"),
    (["--vehicle", "2", "--actuator", "1", "--type", "loe", "--effectiveness", "1.5"], "outside (0, 1]"),
    (["--vehicle", "2", "--actuator", "1", "--type", "stuck", "--value", "nan"], "non-finite"),
    (["--vehicle", "2", "--actuator", "1", "--type", "outage", "--at", "0.0"], "in the past"),
    (["--vehicle", "2", "--actuator", "1", "--type", "outage", "--at", "5000"], "after the end of the mission (300 s)"),
]
T_OUTAGE = 250.0
# 300 s of mission in 15 s of wall time: the commands reach a run that is still going.
MAX_WARP = 20


def test(domain, tmp):
    path = harness.write_scenario(tmp, harness.scenario_text(duration="300.0"))
    rc, clean, log = harness.run(path, tmp + "/clean", domain)
    harness.check(rc == 0, "clean run exited %d:\n%s" % (rc, log))

    out = tmp + "/run"
    proc = harness.start_run(path, out, domain, MAX_WARP)
    for (args, reason), r in zip(BAD, harness.tools_at_once(domain, "fault_inject", [a for a, _ in BAD])):
        harness.check(r.returncode == 1, "%s: exit %d, expected 1 (rejected):\n%s%s" % (args, r.returncode, r.stdout, r.stderr))
        harness.check("rejected" in r.stdout and reason in r.stdout, "%s: reason not given: %r" % (args, r.stdout))
    r = harness.tool(domain, "fault_inject", ["--vehicle", "2", "--actuator", "2", "--type", "outage", "--at", str(T_OUTAGE)])
    harness.check(r.returncode == 0 and "accepted" in r.stdout, "outage command: exit %d %s%s" % (r.returncode, r.stdout, r.stderr))
    running = proc.poll() is None
    output, _ = proc.communicate(timeout=600)
    harness.check(proc.returncode == 0, "run_scenario exited %d:\n%s" % (proc.returncode, output))
    harness.check(running, "the run ended before the commands were answered: the test did not test a running team")
    run = json.load(open(out + "/summary.json"))

    injected = [f for f in run["faults"] if f["source"] == "fault_inject"]
    harness.check(len(injected) == 1 and injected[0]["vehicle"] == 2 and injected[0]["t"] == T_OUTAGE and
                  injected[0]["type"] == "outage" and injected[0]["actuator"] == 2,
                  "only the accepted fault may be recorded: %s" % run["faults"])
    harness.check(len(run["faults"]) == len(clean["faults"]) + 1, "faults %s vs clean %s" % (run["faults"], clean["faults"]))
    # Rejected commands changed nothing: every sample before the outage is the clean run's, bit for bit.
    before = lambda traj: {v: [row for row in rows if row["t"] < T_OUTAGE] for v, rows in traj.items()}
    clean_traj, run_traj = before(harness.read_trajectory(tmp + "/clean")), before(harness.read_trajectory(out))
    harness.check(clean_traj == run_traj and len(run_traj[2]) > 0, "the run differs from the clean run before %.0f s" % T_OUTAGE)
    harness.check(run["J"] != clean["J"], "the accepted outage did not change the run")
    print("%d bad commands rejected with their reasons; samples before %.0f s identical to the clean run "
          "(%d per vehicle); outage at %.0f s accepted, J %.10g -> %.10g"
          % (len(BAD), T_OUTAGE, len(run_traj[2]), T_OUTAGE, clean["J"], run["J"]))


if __name__ == "__main__":
    harness.main(test)
