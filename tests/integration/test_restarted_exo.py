"""A killed chapter-6 exo node is restarted (issue 12, item 2; docs/design/restart.md §8).

Scenario ch6_A (the exo-system pins vehicle 1) for 6 s. The exo node's process is killed with
SIGKILL while the mission runs with `run_scenario --restart`: the launcher starts it again with
--rejoin, it publishes w(t) for the step the plant is at (its state is a function of time, nothing
is persisted) and then for every tick. The pinned vehicle waits for it meanwhile, no state is
skipped, and J is bit for bit that of the undisturbed run."""
import json
import os

import harness

EXO = "auv_agent_exo_0"
KILL_AFTER = 100  # steps recorded (of 300)


def test(domain, tmp):
    path = harness.write_scenario(tmp, harness.scenario_text(os.path.join("ch6", "ch6_A.yaml"), duration="6.0",
                                                             lost_timeout="5.0"))
    code, reference, output = harness.run(path, tmp + "/ref", domain)
    harness.check(code == 0 and reference and reference["status"] == "finished", "undisturbed run failed (%d):\n%s"
                  % (code, output))
    out = tmp + "/out"
    proc = harness.start_run(path, out, domain, max_warp=4.0, extra=["--restart"])
    harness.wait_for_recorded_steps(proc, out, KILL_AFTER, rows_per_step=6)
    output, new_log = harness.kill_and_finish(proc, out, EXO)
    harness.check("rejoined the running team at step" in new_log, "the restarted exo node did not rejoin:\n" + new_log[-3000:])
    for name in os.listdir(os.path.join(out, "logs")):
        with open(os.path.join(out, "logs", name)) as f:
            log = f.read()
        harness.check("; dropped" not in log and "computed without it" not in log,
                      "%s dropped or skipped a neighbour:\n%s" % (name, log[-2000:]))
    summary = json.load(open(os.path.join(out, "summary.json")))
    harness.check(summary["lost_vehicles"] == [], "vehicles lost: %s" % summary["lost_vehicles"])
    harness.check(summary["J"] == reference["J"], "J %.17g with the restart, %.17g undisturbed" % (summary["J"], reference["J"]))
    step = new_log.split("rejoined the running team at step ")[1].split(" ")[0]
    print("chapter 6: the exo node killed after step %d was recorded, restarted: rejoined at step %s; J %.12g identical "
          "to the undisturbed run" % (KILL_AFTER, step, summary["J"]))


if __name__ == "__main__":
    harness.main(test)
