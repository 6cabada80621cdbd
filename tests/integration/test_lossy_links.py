"""Issue 12 item 4: a realtime team across network namespaces, 10 % loss and 50 ms delay on every
link between two vehicles, holds consensus.

Each process has a namespace of its own with one veth (launch_scripts/netns_lab.py); run_scenario
--placement starts it there with --dds-interface (its veth's address) and --dds-peer (every other
host). The link emulator drops 10 % of the packets between two vehicles' hosts and delays the rest
by 50 ms; the plant's links stand for each vehicle's own sensors and actuators and are not
impaired (with 50 ms on them, two control periods of dead time in every vehicle's own loop, this
team diverges: bench/lossy_links --impair-plant). A mixed team: both vendors on lossy links.

Checked: the mission ends with no vehicle lost and no FDI event on the healthy team; the consensus
error at the end is below 5 % of its peak; the emulator did impair the vehicles' packets (and lost
about 10 % of them); no namespace, process or /dev/shm file is left behind; no host sent another host a packet
through its loopback. Needs root and /dev/net/tun (skipped otherwise, exit 77)."""
import csv
import json
import math
import os
import sys

import harness

import netns_lab

LOSS, DELAY = 0.10, 0.050
DURATION = 8.0  # s of simulated time at warp 1: the consensus error falls from ~180 m to ~5 m
VEHICLES = range(7)


def consensus_errors(out):
    """Per sample time, the largest norm of a vehicle's consensus error e (trajectory.csv)."""
    worst = {}
    with open(os.path.join(out, "trajectory.csv")) as f:
        for row in csv.DictReader(f):
            e = math.sqrt(sum(float(row["e%d" % k]) ** 2 for k in range(1, 5)))
            t = float(row["t"])
            worst[t] = max(worst.get(t, 0.0), e)
    return [worst[t] for t in sorted(worst)]


def test(domain, tmp):
    path = harness.write_scenario(tmp, harness.scenario_text(duration=str(DURATION)))
    names = ["sim_plant", "team_monitor"] + ["auv_agent_%d" % v for v in VEHICLES]
    shm_before = set(os.listdir("/dev/shm"))
    out = os.path.join(tmp, "lossy")
    with netns_lab.Lab(names, loss=LOSS, delay=DELAY, impaired=[n for n in names if n.startswith("auv_agent")]) as lab:
        # The lab's namespaces hear no other run: no need to listen to the domain first.
        status, summary, output = harness.run(path, out, domain, dds="mixed",
                                              extra=["--placement", lab.placement_file, "--shared-domain",
                                                     "--mode", "realtime", "--warp", "1"])
        loopback = {name: lab.counters(name)[1] for name in names}
    stats = lab.emulator_stats
    harness.check(not netns_lab.leftovers(), "namespaces left behind: %s" % netns_lab.leftovers())
    harness.check(set(os.listdir("/dev/shm")) <= shm_before, "files left in /dev/shm: %s" % (set(os.listdir("/dev/shm")) - shm_before))
    harness.check(status == 0 and summary and summary["status"] == "finished" and summary["lost_vehicles"] == [],
                  "lossy run failed (%d):\n%s" % (status, output))
    # A host has its loopback and its veth only, so a packet to another host can only take the veth;
    # on loopback at most one packet per host: Cyclone's wake-up of its own receive thread at exit.
    harness.check(all(rx == tx <= 1 for rx, tx in loopback.values()), "packets through a host's loopback: %s" % loopback)
    harness.check(stats and stats["impaired"] > 1000 and lab.tun_dropped == 0, "the emulator impaired too little: %s" % stats)
    lost = stats["dropped"] / stats["impaired"]
    harness.check(0.07 < lost < 0.13, "the emulator lost %.3f of the vehicles' packets, not ~%.2f" % (lost, LOSS))
    with open(os.path.join(out, "events.jsonl")) as f:
        fdi = [e for e in map(json.loads, f) if e.get("event") in ("detection", "isolation", "reconfiguration", "uncertified", "cleared")]
    harness.check(not fdi, "FDI events on a healthy team over lossy links: %s" % fdi[:5])
    errors = consensus_errors(out)
    peak, final = max(errors), errors[-1]
    harness.check(final < 0.05 * peak, "consensus not held: error %.3f at the end, peak %.3f" % (final, peak))
    print("realtime, %.0f %% loss and %.0f ms delay between vehicles (%d of %d packets impaired, %d lost): consensus "
          "error %.3f at t = %.0f s (peak %.1f), J = %.10g, %d deadline misses"
          % (100 * LOSS, 1000 * DELAY, stats["impaired"], stats["packets"], stats["dropped"], final, DURATION, peak,
             summary["J"], summary["deadline_misses"]))


if __name__ == "__main__":
    if not netns_lab.AVAILABLE:
        print("SKIPPED: needs root and /dev/net/tun")
        sys.exit(77)
    harness.main(test)
