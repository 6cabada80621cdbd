"""Bad input to run_scenario is refused before any process starts, with an
error naming the field and the value (or the limit)."""
import os
import subprocess
import sys

import harness


def refused(args, words):
    proc = subprocess.run([sys.executable, harness.RUN_SCENARIO] + args, capture_output=True, text=True, timeout=60)
    harness.check(proc.returncode == 2, "%s: exit %d, expected 2" % (args, proc.returncode))
    for w in words:
        harness.check(w in proc.stderr, "%s: error does not say %r:\n%s" % (args, w, proc.stderr))


def test(domain, tmp):
    good = harness.SCENARIOS + "/ch3_leader_follower.yaml"
    out = ["--out", tmp + "/o", "--domain", str(domain)]
    refused([good, "--out", tmp + "/o", "--dds", "opensplice", "--domain", str(domain)], ["--dds", "opensplice"])
    bad = harness.write_scenario(tmp, harness.scenario_text(duration=".nan"))
    refused([bad] + out, ["timing.duration", "finite"])
    bad = harness.write_scenario(tmp, harness.scenario_text().replace("x0: [2, 0, 450, -1]", "x0: [2, 0, 450]"))
    refused([bad] + out, ["vehicles[1].x0", "expected 4 numbers"])
    # Issue 12, item 5: numbers against what the run can do, duplicate keys, the size of the file.
    for text, words in (
            (harness.scenario_text(lost_timeout="1e300"), ["timing.lost_timeout", "magnitude at most"]),
            (harness.scenario_text(lost_timeout="1e5"), ["timing.lost_timeout", "3600"]),
            (harness.scenario_text(control_period="2000.0"), ["timing.control_period", "at most timing.duration"]),
            (harness.scenario_text().replace("x0: [2, 0, 450, -1]", "x0: [2, 0, 1e300, -1]"), ["vehicles[1].x0[2]", "magnitude"]),
            (harness.scenario_text().replace("  mode: estimator", "  mode: oracle\n  severity_error: -5"),
             ["fdi.severity_error", "|e| < 1"]),
            (harness.scenario_text().replace("  Q: 100", "  Q: [[1e200, 1, 0, 0], [0, 1e200, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]"),
             ["design.Q[0][0]", "magnitude"]),
            (harness.scenario_text().replace("  Q: 100", "  Q: 100\n  Q: 1"), ["design.Q", "duplicate key"]),
            (harness.scenario_text() + "\n#" + "x" * (1 << 20) + "\n", ["larger than 1048576 bytes"])):
        refused([harness.write_scenario(tmp, text)] + out, words)
    refused(["/dev/zero"] + out, ["/dev/zero", "larger than"])
    # Command-line numbers: finite and in range; --bin a folder with the binaries.
    refused([good] + out + ["--timeout", "nan"], ["--timeout", "nan"])
    refused([good] + out + ["--timeout", "1e300"], ["--timeout", "at most"])
    refused([good] + out + ["--warp", "1e9"], ["--warp", "at most"])
    refused([good] + out + ["--bin", "/nonexistent"], ["--bin", "/nonexistent"])
    refused([good] + out + ["--run-id", "0"], ["--run-id"])
    harness.check(not harness.processes_of_domain(domain), "a process was started for a refused run")
    harness.check(not os.path.exists(tmp + "/o/logs"), "a refused run left process logs")


if __name__ == "__main__":
    harness.main(test)
