"""Issue 12: a lockstep switching team whose discovery is slow loses no neighbour at a switch.

At a switch a follower subscribes to its new in-neighbours; its reader matches the writer at once
(its participant already knows the writer), but the writer matches the reader only when the
reader's discovery reaches the writer's process. A volatile writer sends the state it writes
before then to nobody, and the follower dropped its neighbour after lost_timeout / 2: under load
(ch5_switching J 1187.37 -> 2211-11008), or here, where each process has a network namespace of
its own (launch_scripts/netns_lab.py) and every discovery packet is delayed by DISCOVERY_DELAY,
longer than the subscription lead takes in lockstep, while the data goes through undelayed.
Transient-local vehicle states (transport/src/message_types.h) are handed to the reader when the
writer matches it: no neighbour is dropped, no reader waits in vain, and the run ends with J
bit-identical to the same scenario on loopback. A mixed team, so that both vendors write and
read states. The main of before this change drops neighbours at every switch here.

Needs root and /dev/net/tun (skipped otherwise, exit 77); leaves no namespace behind."""
import os
import re
import sys

import harness
import switching_scenario

import netns_lab

DISCOVERY_DELAY = 0.15  # s; the lead of 10 steps takes ~0.05-0.1 s of wall time in this lab
# The chapter-3 switching team with a switch every second, G1 -> G2 -> G3.
SCHEDULE = "[[0, G1], [1, G2], [2, G3]]\n  period: 3"
DURATION = "3.0"
DROPPED = re.compile(r"no state from neighbour \d+ for step \d+|readers for step \d+ not matched")


def processes():
    return ["sim_plant", "team_monitor", "graph_switcher"] + ["auv_agent_%d" % v for v in range(7)]


def test(domain, tmp):
    path = harness.write_scenario(tmp, switching_scenario.text(schedule=SCHEDULE, duration=DURATION))
    # The loopback run, the reference (the test's domain is its own: no need to listen to it first).
    status, reference, output = harness.run(path, tmp + "/loopback", domain, dds="cyclone", extra=["--shared-domain"])
    harness.check(status == 0 and reference and reference["status"] == "finished", "loopback run failed (%d):\n%s" % (status, output))
    shm_before = set(os.listdir("/dev/shm"))
    with netns_lab.Lab(processes(), discovery_delay=DISCOVERY_DELAY) as lab:
        # The lab's namespaces hear no other run: no need to listen to the domain first.
        status, summary, output = harness.run(path, tmp + "/slow", domain, dds="mixed",
                                              extra=["--placement", lab.placement_file, "--shared-domain"])
    stats = lab.emulator_stats
    harness.check(not netns_lab.leftovers(), "namespaces left behind: %s" % netns_lab.leftovers())
    harness.check(set(os.listdir("/dev/shm")) <= shm_before, "files left in /dev/shm: %s" % (set(os.listdir("/dev/shm")) - shm_before))
    harness.check(status == 0 and summary and summary["status"] == "finished" and summary["lost_vehicles"] == [],
                  "slow-discovery run failed (%d):\n%s" % (status, output))
    harness.check(stats and stats["discovery"] > 0 and lab.tun_dropped == 0,
                  "the emulator delayed no discovery packet, or lost some: %s, %s" % (stats, lab.tun_dropped))
    drops = []
    for v in range(1, 7):
        with open("%s/slow/logs/auv_agent_%d.log" % (tmp, v)) as f:
            drops += [line.strip() for line in f if DROPPED.search(line)]
    harness.check(not drops, "neighbours dropped or readers unmatched with slow discovery:\n" + "\n".join(drops))
    created = sum(int(m.group(1)) for v in range(1, 7)
                  for m in [re.search(r"readers created (\d+)", open("%s/slow/logs/auv_agent_%d.log" % (tmp, v)).read())] if m)
    harness.check(created > 0, "no reader was created at the switches: the test cannot see the race")
    harness.check(harness.figures(summary) == harness.figures(reference),
                  "J with slow discovery %r != loopback %r" % (summary["J"], reference["J"]))
    print("slow discovery (+%.0f ms on %d of %d packets): %d readers created at the switches, 0 neighbours dropped; "
          "J = %r, bit-identical to loopback" % (1000 * DISCOVERY_DELAY, stats["discovery"], stats["packets"], created, summary["J"]))


if __name__ == "__main__":
    if not netns_lab.AVAILABLE:
        print("SKIPPED: needs root and /dev/net/tun")
        sys.exit(77)
    harness.main(test)
