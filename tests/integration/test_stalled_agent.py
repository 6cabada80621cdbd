"""A stalled agent is tolerated and counted (issue 12, item 2): follower 3 (four neighbours listen
to it) is stopped with SIGSTOP for 3 s, below lost_timeout 5 s, in the middle of a lockstep run.
Nobody drops it, no vehicle is lost, J is bit for bit that of an undisturbed run, and summary.json
`stalls` lists the stall of vehicle 3 with its step and duration."""
import json
import os
import signal
import time

import harness

STALLED = 3
PAUSE = 3.0


def test(domain, tmp):
    text = harness.scenario_text(duration="40.0", lost_timeout="5.0")
    path = harness.write_scenario(tmp, text)
    # The test owns its domain: no 3 s listen for another run before each launch.
    code, reference, output = harness.run(path, tmp + "/ref", domain, extra=["--shared-domain"])
    harness.check(code == 0 and reference, "undisturbed run failed (%d):\n%s" % (code, output))
    harness.check(reference["stalls"] == [], "an undisturbed run counts stalls: %s" % reference["stalls"])

    proc = harness.start_run(path, tmp + "/out", domain, max_warp=8.0, extra=["--shared-domain"])
    harness.check(proc.poll() is None, "the run ended before the agent could be stopped")
    time.sleep(1.0)
    with open(tmp + "/out/pids.json") as f:
        agent = json.load(f)["auv_agent_%d" % STALLED]
    os.kill(agent, signal.SIGSTOP)
    time.sleep(PAUSE)
    os.kill(agent, signal.SIGCONT)
    output, _ = proc.communicate(timeout=120)
    with open(tmp + "/out/logs/sim_plant.log") as f:
        plant_log = f.read()
    harness.check(proc.returncode == 0, "the stalled run exited %d:\n%s\nsim_plant:\n%s" % (proc.returncode, output, plant_log[-3000:] + "\nagent:\n" + open(tmp + "/out/logs/auv_agent_%d.log" % STALLED).read()[-3000:]))
    with open(tmp + "/out/summary.json") as f:
        summary = json.load(f)
    harness.check(summary["lost_vehicles"] == [], "vehicles lost: %s" % summary["lost_vehicles"])
    stalls = summary["stalls"]
    harness.check(len(stalls) == 1 and stalls[0]["vehicle"] == STALLED and stalls[0]["end"] == "back",
                  "summary.json stalls: %s (want one of vehicle %d, back)" % (stalls, STALLED))
    harness.check(PAUSE - 0.6 <= stalls[0]["seconds"] <= PAUSE + 1.5,
                  "stall of %.2f s counted for a %.1f s pause" % (stalls[0]["seconds"], PAUSE))
    harness.check(0 < stalls[0]["step"] < 800, "stall step %s" % stalls[0]["step"])
    for name in os.listdir(tmp + "/out/logs"):
        with open(os.path.join(tmp + "/out/logs", name)) as f:
            log = f.read()
        harness.check("; dropped" not in log and "computed without it" not in log,
                      "%s dropped or skipped a neighbour:\n%s" % (name, log[-2000:]))
    harness.check(summary["J"] == reference["J"], "J %.17g with the stall, %.17g without" % (summary["J"], reference["J"]))
    print("vehicle %d stopped %.1f s: stall counted at step %d, %.2f s; J %.12g identical to the undisturbed run"
          % (STALLED, PAUSE, stalls[0]["step"], stalls[0]["seconds"], summary["J"]))


if __name__ == "__main__":
    harness.main(test)
