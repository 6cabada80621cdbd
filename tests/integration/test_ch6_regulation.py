"""Chapter 6 through the runtime: scenario B (docs/design/ch6.md) on a heterogeneous team (two
Sentry model sets) regulates its depth to the exo-system's ramp, which only vehicle 1 hears: the
exo-system runs as a process and its state samples reach vehicle 1, one per step, and no other vehicle.
Vehicle 2 loses actuator 2 and vehicle 5 both at reduced effectiveness at t = 50 s; the oracle
reports them 3 s later and each faulty agent re-designs and certifies its own controller on line.
On a mixed Fast DDS / Cyclone DDS team the outputs recover; on Cyclone alone and on Fast DDS
alone the lockstep run gives the same numbers and the same trajectory; with the report withheld
(the oracle's delay, the mission's length (the most the loader takes), outlasts it) the team diverges, so the test discriminates."""
import math
import os

import harness

DURATION = "150.0"


def final_error(summary):
    e = summary["final_output_error"]
    return e if math.isfinite(e) else math.inf


def test(domain, tmp):
    text = harness.scenario_text(os.path.join("ch6", "ch6_B_d3.yaml"), duration=DURATION)
    reported = harness.write_scenario(tmp, text, "reported.yaml")
    rc, mixed, log = harness.run(reported, tmp + "/mixed", domain, dds="mixed")
    harness.check(rc == 0, "mixed run exited %d:\n%s" % (rc, log))
    events = sorted(mixed["reconfigurations"], key=lambda e: e["vehicle"])
    harness.check([e["vehicle"] for e in events] == [2, 5], "expected re-designs of vehicles 2 and 5, got %s" % events)
    for e in events:
        harness.check(e["status"] == "certified" and e["certificate"] < 0 and e["fdi_mode"] == "oracle",
                      "unexpected reconfiguration %s" % e)
        harness.check(abs(e["t_fault"] - 50.0) < 1e-9 and abs(e["t_reconfigured"] - 53.0) < 1e-9,
                      "reconfigured at the wrong time: %s" % e)
    # The exo-system is a process: its w(t_k) reached vehicle 1 (the only pinned one) at every step, no other.
    harness.check_exo_heard_by_pinned_only(tmp + "/mixed", 0, [1, 2, 3, 4, 5, 6], [1], round(float(DURATION) / 0.02) + 1)
    recovered = final_error(mixed)
    harness.check(recovered < 0.05, "after re-design an output is %.3g m off the exo reference" % recovered)

    for dds in ("cyclone", "fast"):
        rc, single, log = harness.run(reported, tmp + "/" + dds, domain, dds=dds)
        harness.check(rc == 0, "%s run exited %d:\n%s" % (dds, rc, log))
        harness.check(harness.figures(single) == harness.figures(mixed),
                      "lockstep figures differ: %s %s, mixed %s" % (dds, harness.figures(single), harness.figures(mixed)))
        with open(tmp + "/" + dds + "/trajectory.csv") as a, open(tmp + "/mixed/trajectory.csv") as b:
            harness.check(a.read() == b.read(), "lockstep trajectories differ between %s and mixed" % dds)

    withheld = harness.write_scenario(tmp, text.replace("  delay: 3\n", "  delay: %s\n" % DURATION), "withheld.yaml")
    rc, summary, log = harness.run(withheld, tmp + "/withheld", domain)
    harness.check(rc == 0 and summary["reconfigurations"] == [], "run without the report: %d %s" % (rc, log))
    diverged = final_error(summary)
    harness.check(diverged > 100 * max(recovered, 1e-3),
                  "without the report the output error is %.3g m, with it %.3g m: the test does not discriminate"
                  % (diverged, recovered))
    print("scenario B: final output error %.3g m with on-line re-design (J = %.10g, %.3f / %.3f ms), %.3g m without"
          % (recovered, mixed["J"], events[0]["solve_ms"], events[1]["solve_ms"], diverged))


if __name__ == "__main__":
    harness.main(test)
