"""Issue 17, item 2: an operator switch (graph_switch) acts only after every follower that gets new
in-neighbours has matched them. The switcher sends the switch pending, each such follower
confirms (ParticipantStatus kMatched), the lockstep plant holds meanwhile, and only then does the
switch get its step, which the acknowledgement gives and every process acts on:
  * accepted: every follower confirmed, and each one's graph changes at exactly the step of the
    acknowledgement; no follower received a state from a vehicle that was not an in-neighbour
    (current, announced or pending);
  * refused: with follower 4 stopped (SIGSTOP) it cannot confirm; the switch is withdrawn and
    refused naming vehicle 4, and the run ends with exactly the figures of an undisturbed run.
Usage: test_operator_switch_confirmed.py DOMAIN"""
import json
import os
import re
import signal

import harness
import switching_scenario

H = 0.05  # the scenario's control period


# In-neighbours of each follower in G2 (undirected: both ends of an edge hear each other).
G2_IN = {}
for a, b in ((0, 1), (1, 2), (2, 3), (3, 4), (4, 5), (5, 6), (6, 1)):
    G2_IN.setdefault(a, set()).add(b)
    G2_IN.setdefault(b, set()).add(a)


def follower_logs(out):
    return {v: open(os.path.join(out, "logs", "auv_agent_%d.log" % v)).read() for v in range(1, 7)}


def test(domain, tmp):
    # lost_timeout 20 s: the stopped follower is not declared lost while the switch waits for it.
    text = switching_scenario.text(schedule="[[0, G1], [150, G3]]", duration="200.0", lost_timeout="20.0")
    path = harness.write_scenario(tmp, text)
    rc, clean, log = harness.run(path, tmp + "/clean", domain)
    harness.check(rc == 0, "clean run exited %d:\n%s" % (rc, log))

    # Refused: follower 4 cannot confirm.
    out = tmp + "/refused"
    proc = harness.start_run(path, out, domain, max_warp=20)
    pids = json.load(open(out + "/pids.json"))
    os.kill(pids["auv_agent_4"], signal.SIGSTOP)
    try:
        r = harness.tool(domain, "graph_switch", ["--graph", "G2"])
    finally:
        os.kill(pids["auv_agent_4"], signal.SIGCONT)
    harness.check(r.returncode == 1 and "rejected" in r.stdout and "vehicle(s) 4 did not confirm" in r.stdout,
                  "switch with follower 4 stopped: exit %d %s%s" % (r.returncode, r.stdout, r.stderr))
    output, _ = proc.communicate(timeout=600)
    harness.check(proc.returncode == 0, "refused run exited %d:\n%s" % (proc.returncode, output))
    refused = json.load(open(out + "/summary.json"))
    harness.check(harness.figures(refused) == harness.figures(clean),
                  "the refused switch changed the run: %s vs %s" % (harness.figures(refused), harness.figures(clean)))
    harness.check([(s["t"], s["graph"]) for s in refused["graph_switches"]] == [(0.0, "G1"), (150.0, "G3")],
                  "graph switches after a refused switch: %s" % refused["graph_switches"])

    # Accepted: every follower confirms; the acknowledged step is where each one's graph changes.
    out = tmp + "/accepted"
    proc = harness.start_run(path, out, domain, max_warp=20)
    r = harness.tool(domain, "graph_switch", ["--graph", "G2"])
    m = re.search(r"accepted: .*: seq (\d+) from t = ([0-9.e+-]+) s", r.stdout)
    harness.check(r.returncode == 0 and m, "graph_switch --graph G2: exit %d %s%s" % (r.returncode, r.stdout, r.stderr))
    seq, t_apply = int(m.group(1)), float(m.group(2))
    step = round(t_apply / H)
    output, _ = proc.communicate(timeout=600)
    harness.check(proc.returncode == 0, "accepted run exited %d:\n%s" % (proc.returncode, output))
    summary = json.load(open(out + "/summary.json"))
    mine = [s for s in summary["graph_switches"] if s["seq"] == seq]
    harness.check(len(mine) == 1 and mine[0]["graph"] == "G2" and mine[0]["source"] == "graph_switch" and
                  abs(mine[0]["t"] - t_apply) < 1e-9, "the switch in the summary: %s (ack t = %r)" % (summary["graph_switches"], t_apply))
    switcher = open(os.path.join(out, "logs", "graph_switcher.log")).read()
    harness.check("(seq %d) from step %d" % (seq, step) in switcher and "confirmed by every follower" in switcher,
                  "switcher log:\n%s" % switcher)
    for v, text in follower_logs(out).items():
        harness.check("readers of pending graph %d matched" % seq in text, "vehicle %d did not confirm:\n%s" % (v, text))
        changes = [int(k) for k in re.findall(r"graph %d in force from step (\d+)" % seq, text)]
        harness.check(changes == [step], "vehicle %d: graph %d in force from steps %s, acknowledged %d" % (v, seq, changes, step))
        # A state of the switch's new in-neighbour (in G2) taken between the acknowledgement and the
        # switch is early, not foreign: the transient-local writer hands it to the reader made for the
        # pending switch. A state from any other vehicle, or after the switch, is foreign.
        early = re.findall(r"state of step (\d+) received from vehicle (\d+), not an in-neighbour", text)
        wrong = [(k, j) for k, j in early if int(k) >= step or int(j) not in G2_IN.get(v, set())]
        harness.check(not wrong, "vehicle %d: foreign state samples (step, vehicle) %s" % (v, wrong))
    print("refused with follower 4 stopped (figures = undisturbed run); accepted: seq %d acts from step %d "
          "(t = %.2f s) in every follower" % (seq, step, t_apply))


if __name__ == "__main__":
    harness.main(test)
