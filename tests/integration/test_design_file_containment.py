"""Issue 13: a scenario's design.ch5.design_file cannot write outside the scenario's folder, and an
existing file that is not a design file of this project is never overwritten."""
import os
import subprocess
import sys

import harness


def base_text(design_file):
    with open(os.path.join(harness.SCENARIOS, "ch5_switching.yaml")) as f:
        text = f.read()
    harness.check("ch5: {k2: hull," in text, "test bug: ch5_switching.yaml changed its design.ch5 line")
    return text.replace("ch5: {k2: hull,", "ch5: {k2: quad, design_file: '%s'," % design_file, 1)


def launch(path, out, domain):
    return subprocess.run([sys.executable, harness.RUN_SCENARIO, path, "--out", out, "--domain", str(domain)],
                          capture_output=True, text=True, timeout=300)


def test(domain, tmp):
    victim = os.path.join(tmp, "victim.txt")
    with open(victim, "w") as f:
        f.write("precious\n")
    scen_dir = os.path.join(tmp, "scen")
    os.makedirs(scen_dir)
    out = os.path.join(tmp, "out")
    # Absolute and escaping paths: refused before anything starts, naming the field.
    for bad in (victim, "../victim.txt", "sub/../../victim.txt"):
        path = harness.write_scenario(scen_dir, base_text(bad))
        proc = launch(path, out, domain)
        harness.check(proc.returncode == 2, "%s: exit %d, expected 2:\n%s" % (bad, proc.returncode, proc.stdout + proc.stderr))
        harness.check("design.ch5.design_file" in proc.stderr, "%s: the error does not name the field:\n%s" % (bad, proc.stderr))
    # Inside the folder but an existing foreign file: the design is not written over it.
    foreign = os.path.join(scen_dir, "notes.txt")
    with open(foreign, "w") as f:
        f.write("precious\n")
    path = harness.write_scenario(scen_dir, base_text("notes.txt"))
    proc = launch(path, out, domain)
    harness.check(proc.returncode == 1, "foreign file: exit %d, expected 1:\n%s" % (proc.returncode, proc.stdout + proc.stderr))
    harness.check("refusing to overwrite" in proc.stderr, "foreign file: no refusal in:\n" + proc.stderr)
    for f in (victim, foreign):
        with open(f) as fh:
            harness.check(fh.read() == "precious\n", "%s was overwritten" % f)
    harness.check(sorted(os.listdir(scen_dir)) == ["notes.txt", "scenario.yaml"], "files left in %s: %s" % (scen_dir, os.listdir(scen_dir)))
    harness.check(not harness.processes_of_domain(domain), "a process was started for a refused run")


if __name__ == "__main__":
    harness.main(test)
