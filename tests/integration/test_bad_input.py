"""Bad input to run_scenario is refused before any process starts, with an
error naming the field and the value."""
import subprocess
import sys

import harness


def refused(args, words):
    proc = subprocess.run([sys.executable, harness.RUN_SCENARIO] + args, capture_output=True, text=True)
    harness.check(proc.returncode == 2, "%s: exit %d, expected 2" % (args, proc.returncode))
    for w in words:
        harness.check(w in proc.stderr, "%s: error does not say %r:\n%s" % (args, w, proc.stderr))


def test(domain, tmp):
    good = harness.SCENARIOS + "/ch3_leader_follower.yaml"
    refused([good, "--out", tmp + "/o", "--dds", "opensplice", "--domain", str(domain)], ["--dds", "opensplice"])
    bad = harness.write_scenario(tmp, harness.scenario_text(duration=".nan"))
    refused([bad, "--out", tmp + "/o", "--domain", str(domain)], ["timing.duration", "finite"])
    bad = harness.write_scenario(tmp, harness.scenario_text().replace("x0: [2, 0, 450, -1]", "x0: [2, 0, 450]"))
    refused([bad, "--out", tmp + "/o", "--domain", str(domain)], ["vehicles[1].x0", "expected 4 numbers"])
    harness.check(not harness.processes_of_domain(domain), "a process was started for a refused run")


if __name__ == "__main__":
    harness.main(test)
