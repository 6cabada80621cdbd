"""Issue 5: graph_switch commands the graph_switcher must refuse -- a graph
without a spanning tree rooted at the leader, an unknown graph, a time in the
past -- are rejected with their reason while the run goes on, and change
nothing: the lockstep run ends with exactly the figures of an undisturbed run.
Without a graph_switcher, graph_switch says that no one answered (exit 3)."""
import json
import os

import harness
import switching_scenario

BAD = [
    (["--graph", "cut"], "graph 'cut' has no spanning tree rooted at the leader (vehicle 0): it cannot reach vehicle(s) 3, 4, 5, 6"),
    (["--graph", "G7"], "unknown graph 'G7'; known: G1, G2, G3, cut"),
    (["--graph", "G2", "--at", "-5"], "in the past"),
    (["--graph", "G2", "--at", "nan"], "not a finite time"),
]


def test(domain, tmp):
    path = harness.write_scenario(tmp, switching_scenario.text(schedule="[[0, G1], [200, G2]]", duration="400.0"))
    rc, clean, log = harness.run(path, tmp + "/clean", domain)
    harness.check(rc == 0, "clean run exited %d:\n%s" % (rc, log))

    out = tmp + "/bad"
    # 400 s of mission in 16 s of wall time: the commands reach a run that is still going.
    proc = harness.start_run(path, out, domain, max_warp=25)
    for (args, reason), r in zip(BAD, harness.tools_at_once(domain, "graph_switch", [a for a, _ in BAD])):
        harness.check(r.returncode == 1, "%s: exit %d, expected 1 (rejected):\n%s%s" % (args, r.returncode, r.stdout, r.stderr))
        harness.check("rejected" in r.stdout and reason in r.stdout, "%s: reason not given: %r" % (args, r.stdout))
    running = proc.poll() is None
    output, _ = proc.communicate(timeout=800)
    harness.check(proc.returncode == 0, "run_scenario exited %d:\n%s" % (proc.returncode, output))
    harness.check(running, "the run ended before the commands were answered: the test did not test a running team")
    bad = json.load(open(out + "/summary.json"))
    harness.check(harness.figures(bad) == harness.figures(clean),
                  "rejected switches changed the run:\n%s\n%s" % (harness.figures(bad), harness.figures(clean)))
    harness.check(bad["graph_switches"] == clean["graph_switches"] and
                  [(s["t"], s["graph"]) for s in bad["graph_switches"]] == [(0.0, "G1"), (200.0, "G2")],
                  "graph switches: %s vs %s" % (bad["graph_switches"], clean["graph_switches"]))

    # Usage errors and no switcher at all.
    r = harness.tool(domain, "graph_switch", ["--graph", "x" * 40])
    harness.check(r.returncode == 2, "a 40-character name: exit %d %s%s" % (r.returncode, r.stdout, r.stderr))
    r = harness.tool(domain, "graph_switch", ["--timeout", "2", "--graph", "G1"])
    harness.check(r.returncode == 3, "no switcher running: exit %d %s%s" % (r.returncode, r.stdout, r.stderr))
    print("%d bad switch commands rejected with their reasons, run unchanged (J = %r)" % (len(BAD), clean["J"]))


if __name__ == "__main__":
    harness.main(test)
