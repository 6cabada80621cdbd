"""A killed agent is restarted under a switching topology (issue 12, item 2; docs/design/restart.md).

The chapter-5 team (scenarios/ch5_switching.yaml, with the quadratic K_2 design) with its graphs
switching every 3 s. Follower 3's in-neighbours change at every switch (G1: 2; G3: 4; G2: 1 and 2).
Its agent is killed with SIGKILL after the first switch (the monitor has recorded step 70), while
the mission runs with `run_scenario --restart`: the new process rebuilds
its law from its journal, puts back the neighbour sets it followed and the readers it kept (the
journal's FollowedTopology), subscribes to its current in-neighbours and takes its vehicle back; the
next switches act on it as on the others. The run with the kill is a mixed team (vehicle 3 on Fast
DDS), the undisturbed one on Cyclone DDS. J is bit for bit that of the undisturbed run, no vehicle
is lost, no neighbour dropped or skipped, and the subscription audit finds no foreign state."""
import os
import re

import harness

KILLED = 3
SCHEDULE = "  schedule: [[0, G1], [3, G3], [6, G2]]\n  period: 9\n"  # G1 again at 9 s
KILL_AFTER = 70  # steps recorded (the switches act at steps 60, 120, 180)
AUDIT = re.compile(r"vehicle %d: state samples received (\d+), from vehicles not in-neighbours "
                   r"\(current or announced\) (\d+)" % KILLED)


def test(domain, tmp):
    text = harness.scenario_text("ch5_switching.yaml", duration="12.0", lost_timeout="5.0")
    old = "  schedule: [[0, G1], [100, G3], [200, G2], [300, G3]]\n  period: 400\n"
    harness.check(old in text, "test bug: the ch5 schedule changed")
    # K_2 by the common quadratic Lyapunov function (k2: quad), computed at start-up in well under a
    # second: the convex-hull design of the shipped scenario takes minutes of CPU, and a fresh clone
    # has no stored one. The restart does not depend on which K_2 the switching design is.
    harness.check("ch5: {k2: hull," in text, "test bug: the ch5 design line changed")
    path = harness.write_scenario(tmp, text.replace(old, SCHEDULE).replace("ch5: {k2: hull,", "ch5: {k2: quad,"))
    code, reference, output = harness.run(path, tmp + "/ref", domain)
    harness.check(code == 0 and reference and reference["status"] == "finished", "undisturbed run failed (%d):\n%s"
                  % (code, output))

    out = tmp + "/out"
    # A mixed team (vehicle 3 on Fast DDS, the plant on Cyclone): the numbers do not depend on the
    # vendors (integration.backends_agree), and a Cyclone writer hands a new Fast DDS reader its
    # history, so the restarted agent also sees its current measurement twice (it must compute it once).
    proc = harness.start_run(path, out, domain, max_warp=5.0, extra=["--restart", "--dds", "mixed"])
    harness.wait_for_recorded_steps(proc, out, KILL_AFTER, rows_per_step=7)
    output, new_log = harness.kill_and_finish(proc, out, "auv_agent_%d" % KILLED)
    harness.check("as the previous process left it after step" in new_log,
                  "the restarted agent did not put back the neighbour sets it followed:\n" + new_log[-3000:])
    summary = harness.load_json(os.path.join(out, "summary.json"))
    harness.check(summary["lost_vehicles"] == [], "vehicles lost: %s" % summary["lost_vehicles"])
    rejoins = summary["rejoins"]
    harness.check(len(rejoins) == 1 and rejoins[0]["vehicle"] == KILLED and KILL_AFTER <= rejoins[0]["step"] < 120,
                  "summary.json rejoins: %s (killed once step %d was recorded)" % (rejoins, KILL_AFTER))
    harness.check([(s["t"], s["graph"]) for s in summary["graph_switches"]] ==
                  [(s["t"], s["graph"]) for s in reference["graph_switches"]],
                  "graph switches %s, undisturbed %s" % (summary["graph_switches"], reference["graph_switches"]))
    for name in os.listdir(os.path.join(out, "logs")):
        with open(os.path.join(out, "logs", name)) as f:
            log = f.read()
        harness.check("; dropped" not in log and "computed without it" not in log and "not matched within" not in log,
                      "%s dropped, skipped or waited for a neighbour:\n%s" % (name, log[-2000:]))
    audit = AUDIT.search(new_log)
    harness.check(audit is not None and int(audit.group(2)) == 0,
                  "the restarted agent's subscription audit: %s" % (audit.group(0) if audit else "none in its log"))
    harness.check(summary["J"] == reference["J"], "J %.17g with the restart, %.17g undisturbed" % (summary["J"], reference["J"]))
    print("chapter 5, graphs switching every 3 s: vehicle %d killed, rejoined at step %d after %.2f s; "
          "%d switches as undisturbed; J %.12g identical to the undisturbed run"
          % (KILLED, rejoins[0]["step"], rejoins[0]["outage"]["seconds"], len(summary["graph_switches"]),
             summary["J"]))


if __name__ == "__main__":
    harness.main(test)
