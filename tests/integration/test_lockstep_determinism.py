"""(b) Two lockstep runs of the same scenario give identical figures, bit for bit,
also with seeded measurement noise and a random-walk ocean current."""
import harness


def test(domain, tmp):
    text = harness.scenario_text(duration="150.0").replace(
        "    C: [[0, 0, 1, 0]]\n", "    C: [[0, 0, 1, 0]]\n    Bw: [[1], [0], [0], [0]]\n")
    text += "disturbance: {measurement_noise_std: [0.01, 0.001, 0.05, 0.001], current_intensity: 0.0001, seed: 3}\n"
    path = harness.write_scenario(tmp, text)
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
