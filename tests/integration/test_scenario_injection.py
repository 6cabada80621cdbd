"""Issue 13: a scenario name written to run a command through gnuplot is refused before anything
starts (exit 2, the error names the field `name`), by run_scenario and by the processes themselves,
and no file is created."""
import os
import subprocess
import sys

import harness

ATTACK = "a';x=system('id>PWNED_BY_SCENARIO');#"
MARKER = "PWNED_BY_SCENARIO"


def no_marker(*dirs):
    for d in dirs:
        for root, _, files in os.walk(d):
            harness.check(MARKER not in files, "%s was created in %s: the scenario name ran a command" % (MARKER, root))


def test(domain, tmp):
    text = harness.scenario_text(duration="20.0")
    harness.check("name: ch3-leader-follower" in text, "test bug: the default scenario changed its name")
    path = harness.write_scenario(tmp, text.replace("name: ch3-leader-follower", 'name: "%s"' % ATTACK))
    out = os.path.join(tmp, "out")
    # cwd = tmp: a shell run by gnuplot would write the marker here or in the output folder.
    proc = subprocess.run([sys.executable, harness.RUN_SCENARIO, path, "--out", out, "--domain", str(domain)],
                          capture_output=True, text=True, cwd=tmp, timeout=120)
    harness.check(proc.returncode == 2, "run_scenario: exit %d, expected 2 (refused):\n%s" % (proc.returncode, proc.stdout + proc.stderr))
    harness.check("name" in proc.stderr and "[A-Za-z0-9_.-]" in proc.stderr,
                  "run_scenario: the error does not name the field `name`:\n" + proc.stderr)
    harness.check(not os.path.exists(os.path.join(out, "summary.json")), "a run was made")
    # The monitor, which draws the plots, refuses the scenario on its own too.
    monitor = os.path.join(os.environ.get("FDIR_BIN_DIR", os.path.join(harness.REPO, "build", "bin")), "team_monitor")
    proc = subprocess.run([monitor, "--scenario", path, "--out", out, "--domain", str(domain)],
                          capture_output=True, text=True, cwd=tmp, timeout=60)
    harness.check(proc.returncode != 0, "team_monitor accepted the scenario:\n" + proc.stdout + proc.stderr)
    harness.check("name" in proc.stdout + proc.stderr, "team_monitor: the error does not name `name`:\n" + proc.stdout + proc.stderr)
    no_marker(tmp, os.getcwd())
    harness.check(not harness.processes_of_domain(domain), "a process was started for a refused run")


if __name__ == "__main__":
    harness.main(test)
