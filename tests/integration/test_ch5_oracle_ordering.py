"""Chapter 5 through the real runtime (issue 5): the switching topology of
section 5.3 (graph_switcher, G1 -> G3 -> G2 -> G3 every 100 s), the
virtual-system law with K_2 from the stored off-line design (Lemma 5.3), and
scenario B of Table 5.1 with the oracle FDI (agent 2 LOE, agent 4 outage of
its stern plane at 400 s). Without reconfiguration agent 4 diverges (the
team cost explodes); with the on-board R1 redesign the team is back in depth
consensus, and J grows with the delay Δ = 10, 40, 80 s."""
import os

import harness

SCENARIO_DIR = os.path.join(harness.REPO, "scenarios", "ch5")
DURATION = 700


def scenario(tmp, stem, delay=None):
    with open(os.path.join(SCENARIO_DIR, stem + ".quad.yaml")) as f:
        text = f.read()
    # 700 s of the 1000 s mission: the faults at 400 s and every report (at most 80 s later) with
    # 220 s left to settle.
    text = text.replace("  duration: 1000.0\n", "  duration: %s\n" % DURATION)
    if delay is not None:
        text = text.replace("  delay: 10\n", "  delay: %s\n" % delay)
    return harness.write_scenario(tmp, text, "%s_%s.yaml" % (stem, delay))


def test(domain, tmp):
    runs = {}
    for label, delay in (("d10", None), ("d40", 40), ("d80", 80), ("never", DURATION)):  # the mission's length: the report never comes
        out = os.path.join(tmp, label)
        rc, summary, log = harness.run(scenario(tmp, "ch5_B_d10", delay), out, domain)
        harness.check(rc == 0 and summary, "%s: run exited %d:\n%s" % (label, rc, log[-3000:]))
        harness.check(len(summary["graph_switches"]) == DURATION // 100, "%s: switches %s" % (label, summary["graph_switches"]))
        runs[label] = summary
    for label in ("d10", "d40", "d80"):
        recs = runs[label]["reconfigurations"]
        harness.check(sorted(r["vehicle"] for r in recs) == [2, 4] and all(r["status"] == "certified" for r in recs),
                      "%s reconfigurations: %s" % (label, recs))
        harness.check(runs[label]["final_output_error"] < 0.5,
                      "%s: depth error %.3f m at the end" % (label, runs[label]["final_output_error"]))
    harness.check(not runs["never"]["reconfigurations"], "reconfigured without a report")
    harness.check(runs["never"]["final_output_error"] > 100.0,
                  "without reconfiguration agent 4 should diverge: depth error %.3g m" % runs["never"]["final_output_error"])
    j = [runs[k]["J"] for k in ("d10", "d40", "d80", "never")]
    harness.check(j[0] < j[1] < j[2] < j[3], "J does not grow with Δ: %s" % j)
    print("scenario B: J = %.4g (Δ 10), %.4g (40), %.4g (80), %.3g (never reconfigured)" % tuple(j))


if __name__ == "__main__":
    harness.main(test)
