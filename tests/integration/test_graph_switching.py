"""Issue 5: the chapter-3 leader-follower team on a topology that switches
every 100 s between three undirected connected graphs (graph_switcher
publishes the schedule before the run; each vehicle learns only its own
in-neighbours). The team reaches consensus, summary.json lists every switch
in order (the schedule and one operator switch by graph_switch), and the
plots carry the switching instants."""
import json
import os

import harness
import switching_scenario


def test(domain, tmp):
    path = harness.write_scenario(tmp, switching_scenario.text())
    out = tmp + "/out"
    # 1000 s of mission in 20 s of wall time: the command reaches the switcher well before 950 s.
    proc = harness.start_run(path, out, domain, max_warp=50)
    # An operator switch well ahead of the run's clock: it acts at exactly 950 s, and the
    # schedule keeps its own times (nothing is scheduled after 900 s, so G2 stays to the end).
    r = harness.tool(domain, "graph_switch", ["--graph", "G2", "--at", "950"])
    output, _ = proc.communicate(timeout=800)
    harness.check(r.returncode == 0 and "accepted" in r.stdout and "seq 10" in r.stdout,
                  "graph_switch --graph G2 --at 950: exit %d %s%s" % (r.returncode, r.stdout, r.stderr))
    harness.check(proc.returncode == 0, "run_scenario exited %d:\n%s" % (proc.returncode, output))
    summary = json.load(open(out + "/summary.json"))
    pids = json.load(open(out + "/pids.json"))
    harness.check("graph_switcher" in pids, "graph_switcher not in pids.json: %s" % pids)
    harness.check(os.path.exists(out + "/logs/graph_switcher.log"), "no graph_switcher log")
    harness.check(summary["status"] == "finished" and summary["lost_vehicles"] == [], "run: %s" % summary)

    switches = [(s["t"], s["graph"]) for s in summary["graph_switches"]]
    expected = switching_scenario.EXPECTED + [(950.0, "G2")]
    harness.check(len(switches) == len(expected) and
                  all(abs(t - te) < 1e-9 and g == ge for (t, g), (te, ge) in zip(switches, expected)),
                  "graph_switches %s, expected %s" % (switches, expected))
    harness.check([s["seq"] for s in summary["graph_switches"]] == list(range(11)), "seqs: %s" % summary["graph_switches"])
    harness.check([s["source"] for s in summary["graph_switches"]] == ["schedule"] * 10 + ["graph_switch"],
                  "sources: %s" % summary["graph_switches"])

    traj = harness.read_trajectory(out)
    leader = {round(r["t"], 6): r["x3"] for r in traj[0]}
    worst = max(abs(r["x3"] - leader[round(r["t"], 6)]) for v in range(1, 7) for r in traj[v] if r["t"] >= 500.0)
    harness.check(worst < 1.0, "a follower is %.3f m from the leader's depth after 500 s" % worst)
    harness.check(summary["final_consensus_error"] < 1e-4, "final consensus error %g" % summary["final_consensus_error"])
    for name in ("outputs.png", "consensus_error.png"):
        with open(out + "/" + name, "rb") as f:
            harness.check(f.read(8) == b"\x89PNG\r\n\x1a\n", name + " is not a PNG")
    print("11 graph switches recorded (10 scheduled, 1 operator); worst depth error after 500 s %.3g m, "
          "final consensus error %.3g, J = %.6g" % (worst, summary["final_consensus_error"], summary["J"]))


if __name__ == "__main__":
    harness.main(test)
