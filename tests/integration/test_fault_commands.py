"""Faults over the topic: fault_inject publishes a fault command, the plant
validates it and answers. Bad commands (unknown vehicle, actuator out of
range, effectiveness outside (0, 1], non-finite value, time in the past) are
rejected with their reason and change nothing: the lockstep run ends with
exactly the figures of an undisturbed run. An accepted command acts from the
requested time and is listed in summary.json."""
import os
import subprocess

import harness

BAD = [
    (["--vehicle", "9", "--actuator", "1", "--type", "outage"], "unknown vehicle 9"),
    (["--vehicle", "2", "--actuator", "3", "--type", "outage"], "actuator 3 out of range"),
    (["--vehicle", "2", "--actuator", "1", "--type", "loe", "--effectiveness", "1.5"], "outside (0, 1]"),
    (["--vehicle", "2", "--actuator", "1", "--type", "stuck", "--value", "nan"], "non-finite"),
    (["--vehicle", "2", "--actuator", "1", "--type", "outage", "--at", "0.0"], "in the past"),
]


def fault_inject(domain, args):
    cmd = [os.path.join(os.environ["FDIR_BIN_DIR"], "fault_inject"), "--domain", str(domain)] + args
    return subprocess.run(cmd, capture_output=True, text=True, timeout=60)


def finish(proc, out):
    output, _ = proc.communicate(timeout=600)
    harness.check(proc.returncode == 0, "run_scenario exited %d:\n%s" % (proc.returncode, output))
    import json
    return json.load(open(out + "/summary.json"))


def test(domain, tmp):
    # Slow the lockstep down enough that commands arrive mid-run: a long mission.
    path = harness.write_scenario(tmp, harness.scenario_text(duration="1500.0"))
    rc, clean, log = harness.run(path, tmp + "/clean", domain)
    harness.check(rc == 0, "clean run exited %d:\n%s" % (rc, log))

    proc = harness.start_run(path, tmp + "/bad", domain)
    for args, reason in BAD:
        r = fault_inject(domain, args)
        harness.check(r.returncode == 1, "%s: exit %d, expected 1 (rejected):\n%s%s" % (args, r.returncode, r.stdout, r.stderr))
        harness.check("rejected" in r.stdout and reason in r.stdout, "%s: reason not given: %r" % (args, r.stdout))
    bad = finish(proc, tmp + "/bad")
    harness.check(harness.figures(bad) == harness.figures(clean),
                  "rejected commands changed the run:\n%s\n%s" % (harness.figures(bad), harness.figures(clean)))
    harness.check(all(f["source"] == "scenario" for f in bad["faults"]), "a rejected fault is listed: %s" % bad["faults"])

    proc = harness.start_run(path, tmp + "/good", domain)
    r = fault_inject(domain, ["--vehicle", "2", "--actuator", "2", "--type", "outage", "--at", "1400"])
    harness.check(r.returncode == 0 and "accepted" in r.stdout, "outage command: exit %d %s%s" % (r.returncode, r.stdout, r.stderr))
    good = finish(proc, tmp + "/good")
    injected = [f for f in good["faults"] if f["source"] == "fault_inject"]
    harness.check(len(injected) == 1 and injected[0]["vehicle"] == 2 and injected[0]["t"] == 1400.0 and
                  injected[0]["type"] == "outage", "injected fault not recorded: %s" % good["faults"])
    harness.check(good["J"] != clean["J"], "an accepted outage did not change the run")
    print("5 bad commands rejected with their reasons, run unchanged (J = %r); outage at 1400 s accepted" % clean["J"])


if __name__ == "__main__":
    harness.main(test)
