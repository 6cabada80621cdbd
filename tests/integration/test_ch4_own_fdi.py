"""Chapter 4 through the runtime with every follower's own FDI (no oracle) on a mixed team (even ids
on Cyclone DDS, odd on Fast DDS), with the random-walk current: scenario 2's faults (follower 1 thruster 2 out; follower 2 thruster 1 at 70 %, thruster 2 stuck at 1) are found by the
agents themselves, reported as the thruster sets {1, 3}, {2, 4} with the member the FDI's zero-sum
dither told (docs/design/ch4.md §11.2), both re-designs are certified, the healthy followers report
nothing, and the team recovers: every surge within 10 % of the leader's over the last 4 s.
To keep it short the faults come at 15 s instead of 25 s and the mission ends at 30 s (the reports
come about 8 s after the faults)."""
import glob
import os
import re

import harness
from ch4_measures import surge_error

T_FAULT = 15.0  # scenario 2 has them at 25 s: moved earlier to keep the test short (the team is at cruise from 10 s)
DURATION = 30.0


def agent_log(out_dir, vehicle):
    """The text of vehicle `vehicle`'s agent log in the run directory ('' if there is none)."""
    text = ""
    for path in glob.glob(os.path.join(out_dir, "**", "*.log"), recursive=True):
        with open(path, errors="replace") as f:
            text += "".join(line for line in f if "vehicle %d:" % vehicle in line)
    return text


def test(domain, tmp):
    text = harness.scenario_text("ch4/s2_reconfiguration.yaml", duration="%.1f" % DURATION)
    text, count = re.subn(r"^fdi:\n  mode: oracle\n  delay: 5.0$", "fdi:\n  mode: estimator", text, flags=re.M)
    harness.check(count == 1, "the fdi section of scenario 2 was not found")
    text, count = re.subn(r"^  - \{t: 25, vehicle:", "  - {t: %g, vehicle:" % T_FAULT, text, flags=re.M)
    harness.check(count == 3, "the three faults of scenario 2 were not found (%d)" % count)
    path = harness.write_scenario(tmp, text, "s2_own_fdi.yaml")
    out = tmp + "/s2"
    rc, summary, log = harness.run(path, out, domain, dds="mixed")
    harness.check(rc == 0 and summary is not None, "scenario 2 (own FDI) exited %d:\n%s" % (rc, log))
    recs = summary.get("reconfigurations", [])
    harness.check(all(r.get("fdi_mode") == "estimator" for r in recs), "a report not from the own FDI: %s" % recs)
    vehicles = {r.get("vehicle") for r in recs}
    noisy = {e["vehicle"] for e in summary.get("fdi_events", [])} - {1, 2}
    harness.check(not noisy, "healthy followers %s raised FDI events: %s" % (sorted(noisy), summary.get("fdi_events")))
    harness.check(vehicles == {1, 2}, "reports from followers %s (expected exactly 1 and 2): %s" % (sorted(vehicles), recs))
    delays = {}
    for vid in (1, 2):
        mine = [r for r in recs if r.get("vehicle") == vid]
        harness.check(all(r.get("status") == "certified" for r in mine), "follower %d: an uncertified re-design: %s" % (vid, mine))
        first = mine[0]
        detected = [e["t"] for e in summary.get("fdi_events", []) if e["vehicle"] == vid and e["event"] == "detected"]
        harness.check(detected, "follower %d: no detection among the FDI events %s" % (vid, summary.get("fdi_events")))
        detect = detected[0] - T_FAULT
        report = first["t_reported"] - T_FAULT
        harness.check(0.0 < detect < 2.0, "follower %d: detected %.3f s after the fault" % (vid, detect))
        harness.check(0.0 < report < 20.0, "follower %d: re-designed %.3f s after the fault (member test max 20 s)" % (vid, report))
        delays[vid] = (detect, report)
    # Never one thruster by guess: the sets, with the member the dither told.
    log1, log2 = agent_log(out, 1), agent_log(out, 2)
    harness.check("set {2 or 4}: loe" in log1 and "member 2 (told by the dither)" in log1,
                  "follower 1 did not report {2 or 4} with member 2:\n%s" % log1[-3000:])
    harness.check("set {1 or 3}: loe" in log2 and "member 1 (told by the dither)" in log2 and
                  "set {2 or 4}: stuck" in log2 and "member 2 (told by the dither)" in log2,
                  "follower 2 did not report {1 or 3} (member 1) and {2 or 4} stuck (member 2):\n%s" % log2[-3000:])
    rows = harness.read_trajectory(out)
    err = surge_error(rows, DURATION - 4.0)
    harness.check(err < 0.10, "the team did not recover: surge error %.3g over the last 4 s" % err)
    print("own FDI: follower 1 detected %.2f s / re-designed %.2f s after the fault, follower 2 %.2f s / %.2f s; "
          "surge error %.4g over [%g, %g] s" % (delays[1] + delays[2] + (err, DURATION - 4.0, DURATION)))


if __name__ == "__main__":
    harness.main(test)
