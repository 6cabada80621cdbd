"""Section 3.3.2: the leaderless team agrees on a common state."""
import harness


def test(domain, tmp):
    path = harness.write_scenario(tmp, harness.scenario_text("ch3_leaderless.yaml", duration="400.0"))
    rc, summary, log = harness.run(path, tmp + "/out", domain)
    harness.check(rc == 0, "run_scenario exited %d:\n%s" % (rc, log))
    traj = harness.read_trajectory(tmp + "/out")
    start_spread = max(r[0]["x3"] for r in traj.values()) - min(r[0]["x3"] for r in traj.values())
    end_spread = max(r[-1]["x3"] for r in traj.values()) - min(r[-1]["x3"] for r in traj.values())
    harness.check(start_spread > 100, "initial spread %.1f m" % start_spread)
    harness.check(end_spread < 1e-3, "depths still %.3g m apart at the end" % end_spread)
    harness.check(summary["final_consensus_error"] < 1e-3, "final consensus error %g" % summary["final_consensus_error"])
    print("depth spread %.1f m -> %.3g m" % (start_spread, end_spread))


if __name__ == "__main__":
    harness.main(test)
