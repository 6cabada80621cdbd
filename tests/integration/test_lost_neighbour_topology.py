"""A lost neighbour is a topology change (issue 12, item 2). Follower 3 is killed (kill -9) in a
lockstep run; once the plant declares it lost, every follower whose local rows of the graph change
(the ones that listened to 3: 1, 2, 4, 5; and 6, whose neighbours' rows change) re-designs for the
graph that remains, with the local certificate, and reports the loop in force. Follower 5 heard
only 3: it has nothing left to design with and keeps its gain (reported uncertified), and the
run says (event no_spanning_tree, summary.json topology_after_loss) that the remaining graph
has no spanning tree rooted at the leader. The lost vehicle is no team-certificate link any more
(issue 14): every follower logs its links without 3 (vehicle 5: none)."""
import json
import os
import signal
import time

import harness

VICTIM = 3


def test(domain, tmp):
    path = harness.write_scenario(tmp, harness.scenario_text(duration="60.0", lost_timeout="1.5").replace(
        "fdi:\n  mode: estimator", "fdi:\n  mode: oracle"))
    proc = harness.start_run(path, tmp + "/out", domain, max_warp=10.0, extra=["--shared-domain"])
    harness.check(proc.poll() is None, "the run ended before the vehicle could be killed")
    time.sleep(1.0)
    with open(tmp + "/out/pids.json") as f:
        os.kill(json.load(f)["auv_agent_%d" % VICTIM], signal.SIGKILL)
    output, _ = proc.communicate(timeout=120)
    harness.check(proc.returncode == 3, "run_scenario exited %d, expected 3 (vehicle lost):\n%s" % (proc.returncode, output))
    with open(tmp + "/out/summary.json") as f:
        summary = json.load(f)
    harness.check(summary["lost_vehicles"] == [VICTIM], "lost: %s" % summary["lost_vehicles"])
    topo = summary.get("topology_after_loss")
    harness.check(topo and topo["lost"] == [VICTIM] and topo["spanning_tree"] is False,
                  "summary.json topology_after_loss: %s" % topo)
    with open(tmp + "/out/events.jsonl") as f:
        events = [json.loads(line) for line in f if line.strip()]
    harness.check(any(e["event"] == "no_spanning_tree" and e["lost"] == [VICTIM] for e in events),
                  "no no_spanning_tree event in events.jsonl")
    loss_step = topo["step"]
    redesigned = sorted({e["vehicle"] for e in events if e["event"] == "reconfiguration" and e["certified"] and e["step"] >= loss_step})
    harness.check(redesigned == [1, 2, 4, 6], "re-designed (certified) after the loss: %s, want [1, 2, 4, 6]" % redesigned)
    logs = {v: open(os.path.join(tmp, "out", "logs", "auv_agent_%d.log" % v)).read() for v in (1, 2, 4, 5, 6)}
    for v in (1, 2, 4, 6):
        harness.check("re-designed for the graph without vehicle(s) 3" in logs[v], "vehicle %d log:\n%s" % (v, logs[v][-1500:]))
    harness.check("no certified gain for the graph without vehicle(s) 3" in logs[5] and "no spanning tree" in logs[5],
                  "vehicle 5 log:\n%s" % logs[5][-1500:])
    # Issue 14: the lost vehicle is no team-certificate link any more (no later session waits for it).
    for v in (1, 2, 4, 5, 6):
        line = [l for l in logs[v].splitlines() if "team certificate links now" in l]
        harness.check(len(line) == 1 and "(vehicle(s) 3 lost)" in line[0], "vehicle %d: %s" % (v, line))
        links = line[0].split("links now")[1].split("(")[0].split()
        harness.check("3" not in links, "vehicle %d still links 3: %s" % (v, line[0]))
    harness.check("team certificate links now none" in logs[5], "vehicle 5 (only 3 was its link): %s" % logs[5][-800:])
    print("vehicle %d lost at step %d: vehicles %s re-designed (certified) for the remaining graph; vehicle 5 kept its "
          "gain; no spanning tree reported (event and summary)" % (VICTIM, loss_step, redesigned))


if __name__ == "__main__":
    harness.main(test)
