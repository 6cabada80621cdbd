"""(c) A Cyclone-only, a Fast-DDS-only and a mixed team (even ids Cyclone, odd
ids Fast DDS) give the same figures (to 1e-9 relative; lockstep makes them
identical in practice)."""
import harness


def test(domain, tmp):
    path = harness.write_scenario(tmp, harness.scenario_text(duration="150.0"))
    results = {}
    for dds in ("cyclone", "fast", "mixed"):
        rc, summary, log = harness.run(path, "%s/%s" % (tmp, dds), domain, dds=dds)
        harness.check(rc == 0, "%s run exited %d:\n%s" % (dds, rc, log))
        if dds == "mixed":
            harness.check(summary["backends"]["1"] == "fast" and summary["backends"]["2"] == "cyclone",
                          "mixed run did not mix: %s" % summary["backends"])
        results[dds] = harness.figures(summary)
    reference = results["cyclone"]
    for dds, fig in results.items():
        for key, value in reference.items():
            tolerance = 1e-9 * max(abs(value), 1e-300)
            harness.check(abs(fig[key] - value) <= tolerance,
                          "%s differs on %s: %r vs cyclone %r" % (dds, key, fig[key], value))
    print("cyclone, fast and mixed agree: J = %r" % reference["J"])


if __name__ == "__main__":
    harness.main(test)
