"""Chapter 4, scenario 2 with the random-walk current on: two lockstep runs on Cyclone DDS and one
on Fast DDS give the same figures and the same trajectory, bit for bit (mission shortened to 35 s,
past the re-design at 30 s)."""
import harness


def test(domain, tmp):
    text = harness.scenario_text("ch4/s2_reconfiguration.yaml", duration="35.0")
    harness.check("current_intensity: 4.0e-4" in text, "scenario 2 no longer has the current on")
    path = harness.write_scenario(tmp, text)
    results, trajectories = [], []
    for i, dds in enumerate(("cyclone", "cyclone", "fast")):
        rc, summary, log = harness.run(path, "%s/run%d" % (tmp, i), domain, dds=dds)
        harness.check(rc == 0, "run %d (%s) exited %d:\n%s" % (i, dds, rc, log))
        results.append(harness.figures(summary))
        with open("%s/run%d/trajectory.csv" % (tmp, i)) as f:
            trajectories.append(f.read())
    harness.check(results[0] == results[1], "two lockstep runs differ:\n%s\n%s" % (results[0], results[1]))
    harness.check(results[0] == results[2], "Cyclone and Fast DDS differ:\n%s\n%s" % (results[0], results[2]))
    harness.check(trajectories[0] == trajectories[1] == trajectories[2], "trajectory.csv differs between the runs")
    # Only the pinned followers (1, 2) hear the leader's real state; follower 3 hears 1 and 4 only.
    leader_log = open("%s/run0/logs/auv_agent_0.log" % tmp).read()
    harness.check("2 listeners" in leader_log, "the leader does not have exactly the 2 pinned listeners:\n%s" % leader_log)
    log3 = open("%s/run0/logs/auv_agent_3.log" % tmp).read()
    harness.check("pinned false, 2 in-neighbours" in log3, "follower 3's neighbourhood:\n%s" % log3)
    print("identical figures on both backends: J = %r" % results[0]["J"])


if __name__ == "__main__":
    harness.main(test)
