"""One run, one team (issue 12, item 3). While a run uses a DDS domain, a second run_scenario on
that domain is refused at once, naming the run it heard; --domain auto takes the next silent
domain instead; both runs give exactly their solo results."""
import json
import os
import subprocess
import sys
import time

import harness


def solo_and_beside(domain, tmp):
    a = harness.write_scenario(tmp, harness.scenario_text(duration="40.0"), "a.yaml")
    b = harness.write_scenario(tmp, harness.scenario_text("ch3_leaderless.yaml", duration="5.0"), "b.yaml")
    # Run A goes on for ~20 s of wall time (same numbers, paced), so B meets it on the domain.
    proc_a = harness.start_run(a, tmp + "/a", domain, max_warp=2.0)
    harness.check(proc_a.poll() is None, "run A ended before the test could meet it on the domain")
    with open(tmp + "/a/run.json") as f:
        run_a = json.load(f)["run_id"]

    started = time.monotonic()
    rc, _, out = harness.run(b, tmp + "/b_refused", domain, probe=True)
    waited = time.monotonic() - started
    harness.check(rc == 2, "a second run on a domain in use exited %d, expected 2 (refused):\n%s" % (rc, out))
    harness.check("another run" in out and run_a in out, "the refusal does not name run A (%s):\n%s" % (run_a, out))
    harness.check(not os.path.exists(tmp + "/b_refused/logs"), "a process was started for the refused run")
    harness.check(waited < 15, "the refusal took %.1f s" % waited)

    # --domain auto skips the domain in use and takes the next silent one.
    rc, beside_b, out = harness.run(b, tmp + "/b", "auto", extra=["--auto-domains", "%d-%d" % (domain, domain + 1)])
    harness.check(rc == 0 and beside_b, "--domain auto exited %d:\n%s" % (rc, out))
    with open(tmp + "/b/run.json") as f:
        chosen = json.load(f)["domain"]
    harness.check(chosen == domain + 1, "--domain auto chose %d, expected %d (the first silent one)" % (chosen, domain + 1))
    harness.check(proc_a.poll() is None, "run A ended before run B did: B did not meet it")
    out_a, _ = proc_a.communicate(timeout=600)
    harness.check(proc_a.returncode == 0, "run A exited %d:\n%s" % (proc_a.returncode, out_a))
    with open(tmp + "/a/summary.json") as f:
        beside_a = json.load(f)
    harness.assert_no_process_left(domain + 1)

    # Solo, one after the other: the very same numbers (lockstep), bit for bit.
    for name, path, beside in (("A", a, beside_a), ("B", b, beside_b)):
        rc, solo, out = harness.run(path, tmp + "/solo_" + name, domain)
        harness.check(rc == 0 and solo, "solo run %s exited %d:\n%s" % (name, rc, out))
        harness.check(harness.figures(solo) == harness.figures(beside),
                      "run %s beside the other differs from its solo run:\n%s\n%s" % (name, harness.figures(beside), harness.figures(solo)))
        print("run %s: J = %r solo and beside the other run" % (name, solo["J"]))


def test(domain, tmp):
    solo_and_beside(domain, tmp)


if __name__ == "__main__":
    harness.main(test)
