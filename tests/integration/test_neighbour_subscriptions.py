"""Issue 17: under a switching topology a vehicle receives only the states of its
in-neighbours (those of the graph in force and, within the subscription lead before a
switch, those of the next graph). Each agent audits every state sample that reaches it
against the NeighbourSets the switcher announced and logs the count of the others; on
Cyclone DDS, Fast DDS and a mixed team that count is zero for every follower, readers are
created and removed at the switches, and a follower receives fewer states than the
all-to-all subscription of before (leader + every other follower at every step)."""
import re

import harness
import switching_scenario

AUDIT = re.compile(r"vehicle (\d+): state samples received (\d+), from vehicles not in-neighbours "
                   r"\(current or announced\) (\d+); readers created (\d+), removed (\d+); "
                   r"history retransmitted to a new reader \(discarded\) (\d+)")
DURATION = 300.0  # switches at 100 s (G1 -> G2) and 200 s (G2 -> G3)
STEPS = int(DURATION / 0.05) + 1
FOLLOWERS = range(1, 7)


def audit_of(out):
    found = {}
    for v in FOLLOWERS:
        with open("%s/logs/auv_agent_%d.log" % (out, v)) as f:
            m = AUDIT.search(f.read())
        harness.check(m is not None and int(m.group(1)) == v, "vehicle %d: no subscription audit in its log" % v)
        found[v] = tuple(int(m.group(k)) for k in range(2, 7))
    return found


def test(domain, tmp):
    path = harness.write_scenario(tmp, switching_scenario.text(duration=str(DURATION)))
    for dds in ("cyclone", "fast", "mixed"):
        out = "%s/%s" % (tmp, dds)
        status, summary, output = harness.run(path, out, domain, dds=dds)
        harness.check(status == 0 and summary and summary["status"] == "finished" and summary["lost_vehicles"] == [],
                      "%s: run failed (%d):\n%s" % (dds, status, output))
        audit = audit_of(out)
        for v, (received, foreign, created, removed, historical) in audit.items():
            harness.check(foreign == 0, "%s: vehicle %d received %d state samples from vehicles that were not its "
                                        "in-neighbours" % (dds, v, foreign))
            harness.check(0 < received < STEPS * 6, "%s: vehicle %d received %d state samples (all-to-all: %d)"
                          % (dds, v, received, STEPS * 6))
            # A state writer hands a new reader its history (transient-local, the newest
            # kStateHistoryDepth = 4 states): older than the reader's first step, discarded.
            harness.check(historical <= 4 * created, "%s: vehicle %d got %d old states for %d new readers"
                          % (dds, v, historical, created))
        harness.check(sum(a[3] for a in audit.values()) > 0 and sum(a[2] for a in audit.values()) > 0,
                      "%s: no reader was created or removed at the switches: %s" % (dds, audit))
        total = sum(a[0] for a in audit.values())
        print("%s: 0 foreign state samples; %.2f state samples per step received by the followers "
              "(all-to-all: %d); readers created %d, removed %d; old states handed to new readers %d "
              "(discarded); J = %.10g"
              % (dds, total / STEPS, 6 * 6, sum(a[2] for a in audit.values()), sum(a[3] for a in audit.values()),
                 sum(a[4] for a in audit.values()), summary["J"]))


if __name__ == "__main__":
    harness.main(test)
