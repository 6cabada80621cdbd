"""A vehicle that cannot start stops the run at once, with its reason.

Every follower of a chapter-5 team is started on a stale off-line design file
(computed for other inputs). Each agent refuses it, tells the plant why
(ParticipantStatus kFailed with the reason), and the plant aborts the run for
everyone: the whole team is gone within seconds, not after
timing.start_timeout (60 s here), and the plant's log names the vehicle and
the reason. The processes are started by hand, as run_scenario would, since
run_scenario itself brings a stale design up to date before it starts a team.
"""
import os
import subprocess
import time

import harness

START_TIMEOUT = 60.0


def test(domain, tmp):
    bin_dir = os.environ["FDIR_BIN_DIR"]
    base = harness.scenario_text("ch5/ch5_B_d10.quad.yaml", start_timeout=str(START_TIMEOUT))
    base = base.replace("design_file: ch5.quad.design.json", "design_file: shared.design.json")
    written_for = harness.write_scenario(tmp, base, "a.yaml")
    design = subprocess.run([os.path.join(bin_dir, "fdir_design"), written_for, "--ch5-offline"],
                            capture_output=True, text=True, timeout=300)
    harness.check(design.returncode == 0, "fdir_design --ch5-offline failed:\n" + design.stdout + design.stderr)
    # Same design file, other inputs: stale for this scenario.
    stale = harness.write_scenario(tmp, base.replace("epsilon2: 0.01", "epsilon2: 0.02"), "b.yaml")

    out = os.path.join(tmp, "out")
    logs = os.path.join(out, "logs")
    os.makedirs(logs)
    common = ["--scenario", stale, "--domain", str(domain), "--dds", "cyclone"]
    commands = {"team_monitor": ["team_monitor", "--out", out] + common,
                "graph_switcher": ["graph_switcher"] + common}
    for v in range(7):
        commands["auv_agent_%d" % v] = ["auv_agent", "--vehicle", str(v)] + common
    commands["sim_plant"] = ["sim_plant"] + common
    procs = {}
    try:
        for name, argv in commands.items():
            with open(os.path.join(logs, name + ".log"), "w") as log:
                procs[name] = subprocess.Popen([os.path.join(bin_dir, argv[0])] + argv[1:], stdout=log,
                                               stderr=subprocess.STDOUT)
        started = time.monotonic()
        while time.monotonic() - started < START_TIMEOUT and any(p.poll() is None for p in procs.values()):
            time.sleep(0.05)
        elapsed = time.monotonic() - started
        codes = {name: p.poll() for name, p in procs.items()}
    finally:
        if os.environ.get("KEEP_LOGS"):
            subprocess.run(["cp", "-r", logs, os.environ["KEEP_LOGS"]])
        for p in procs.values():
            if p.poll() is None:
                p.kill()
                p.wait()
    print("team gone %.2f s after the plant started; exit codes %s" % (elapsed, codes))
    harness.check(all(rc is not None for rc in codes.values()),
                  "processes still running %.0f s after start: %s" % (elapsed, [n for n, rc in codes.items() if rc is None]))
    harness.check(elapsed < START_TIMEOUT / 4, "the team took %.1f s to stop (start_timeout %.0f s)" % (elapsed, START_TIMEOUT))
    harness.check(codes["sim_plant"] == 1, "sim_plant exited %s, expected 1 (aborted)" % codes["sim_plant"])
    for v in range(1, 7):
        harness.check(codes["auv_agent_%d" % v] == 1, "vehicle %d exited %s, expected 1 (cannot start)" % (v, codes["auv_agent_%d" % v]))
        with open(os.path.join(logs, "auv_agent_%d.log" % v)) as f:
            harness.check("stale" in f.read(), "vehicle %d does not say why it cannot start" % v)
    with open(os.path.join(logs, "sim_plant.log")) as f:
        plant = f.read()
    harness.check("cannot start" in plant and "stale" in plant and "aborting the run" in plant,
                  "the plant does not name the failing vehicle and its reason:\n" + plant[-2000:])


if __name__ == "__main__":
    harness.main(test)
