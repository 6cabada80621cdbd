"""A vehicle's gains are replaced on line mid-run and the team still reaches
consensus: follower 1 loses its stern plane at t = 100 s (scenario C of
Table 3.1); the oracle FDI reports it Δ = 20 s later; the agent re-designs its
own gain (certified, local mode) and the team converges to the leader again.
Without the re-design the same fault leaves a lasting depth error: the test
checks that too, so it cannot pass by accident."""
import harness

FAULT = "faults:\n  - {t: 100, vehicle: 1, actuator: 2, type: outage}\nfdi:\n"


def worst_depth_error_after(out, t_from):
    traj = harness.read_trajectory(out)
    leader = {round(r["t"], 6): r["x3"] for r in traj[0]}
    return max(abs(r["x3"] - leader[round(r["t"], 6)]) for v in range(1, 7) for r in traj[v] if r["t"] >= t_from)


def test(domain, tmp):
    text = harness.scenario_text(duration="600.0").replace("fdi:\n", FAULT)
    oracle = harness.write_scenario(tmp, text.replace("  mode: estimator", "  mode: oracle\n  delay: 20"), "oracle.yaml")
    rc, summary, log = harness.run(oracle, tmp + "/oracle", domain)
    harness.check(rc == 0, "run_scenario exited %d:\n%s" % (rc, log))
    events = summary["reconfigurations"]
    harness.check(len(events) == 1, "expected one reconfiguration, got %s" % events)
    e = events[0]
    harness.check(e["vehicle"] == 1 and e["status"] == "certified" and e["fdi_mode"] == "oracle",
                  "unexpected reconfiguration %s" % e)
    harness.check(abs(e["t_fault"] - 100.0) < 1e-9 and abs(e["t_reconfigured"] - 120.0) < 1e-9,
                  "reconfigured at the wrong time: %s" % e)
    harness.check(e["certificate"] < 0, "applied an uncertified gain: %s" % e)
    recovered = worst_depth_error_after(tmp + "/oracle", 500.0)
    harness.check(recovered < 1.0, "after re-design a follower is still %.3f m off the leader's depth" % recovered)
    # The same fault, never reported (the oracle's delay is the mission's length): no re-design, no recovery.
    unreported = harness.write_scenario(tmp, text.replace("  mode: estimator", "  mode: oracle\n  delay: 600"),
                                        "unreported.yaml")
    rc, summary, log = harness.run(unreported, tmp + "/unreported", domain)
    harness.check(rc == 0 and summary["reconfigurations"] == [], "baseline run: %d %s" % (rc, log))
    stuck = worst_depth_error_after(tmp + "/unreported", 500.0)
    harness.check(stuck > 5 * max(recovered, 0.2),
                  "without re-design the error is %.3f m, with it %.3f m: the test does not discriminate" % (stuck, recovered))
    print("outage on vehicle 1: depth error after 500 s %.3g m with on-line re-design (%.3f ms), %.3g m without"
          % (recovered, e["solve_ms"], stuck))


if __name__ == "__main__":
    harness.main(test)
