"""(b) Two lockstep runs of the same scenario give identical figures, bit for bit."""
import harness


def test(domain, tmp):
    path = harness.write_scenario(tmp, harness.scenario_text(duration="150.0"))
    results = []
    for i in range(2):
        rc, summary, log = harness.run(path, "%s/run%d" % (tmp, i), domain)
        harness.check(rc == 0, "run %d exited %d:\n%s" % (i, rc, log))
        results.append(harness.figures(summary))
    harness.check(results[0] == results[1], "lockstep runs differ:\n%s\n%s" % tuple(results))
    with open(tmp + "/run0/trajectory.csv") as a, open(tmp + "/run1/trajectory.csv") as b:
        harness.check(a.read() == b.read(), "trajectory.csv differs between two lockstep runs")
    print("identical figures: J = %r" % results[0]["J"])


if __name__ == "__main__":
    harness.main(test)
