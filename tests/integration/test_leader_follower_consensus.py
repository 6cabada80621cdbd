"""(a) The healthy leader-follower team of section 3.3.1 reaches consensus:
every follower ends within 1 m of the leader's depth after the transient,
and the team's figures are finite and plausible."""
import harness


def test(domain, tmp):
    out = tmp + "/out"
    rc, summary, log = harness.run(harness.SCENARIOS + "/ch3_leader_follower.yaml", out, domain)
    harness.check(rc == 0, "run_scenario exited %d:\n%s" % (rc, log))
    harness.check(summary["status"] == "finished" and summary["steps"] == 20001, "incomplete run: %s" % summary)
    harness.check(summary["lost_vehicles"] == [], "lost vehicles in a healthy run: %s" % summary["lost_vehicles"])
    traj = harness.read_trajectory(out)
    leader = {round(r["t"], 6): r["x3"] for r in traj[0]}
    worst = 0.0
    for vid in range(1, 7):
        for r in traj[vid]:
            if r["t"] >= 400.0:  # the slowest healthy mode has decayed by e^-64 by then
                worst = max(worst, abs(r["x3"] - leader[round(r["t"], 6)]))
    harness.check(worst < 1.0, "a follower is %.3f m from the leader's depth after 400 s" % worst)
    # At t = 0 the followers are up to 100 m away: the consensus really had to happen.
    initial = max(abs(traj[v][0]["x3"] - traj[0][0]["x3"]) for v in range(1, 7))
    harness.check(initial > 50, "initial depth spread %.1f m: the test would not test anything" % initial)
    harness.check(summary["final_consensus_error"] < 1e-6, "final consensus error %g" % summary["final_consensus_error"])
    # Q = 100 I: J is about 1.2e7 (the thesis reports J_A = 9.42e6 for its unstated weights).
    harness.check(1e6 < summary["J"] < 1e8, "implausible team cost J = %g" % summary["J"])
    for name in ("outputs.png", "consensus_error.png"):
        with open(out + "/" + name, "rb") as f:
            harness.check(f.read(8) == b"\x89PNG\r\n\x1a\n", name + " is not a PNG")
    print("worst follower depth error after 400 s: %.3g m, J = %.6g, wall %.2f s"
          % (worst, summary["J"], summary["wall_seconds"]))


if __name__ == "__main__":
    harness.main(test)
