"""Issue 14: two vehicles faulty at the same step are decided in ascending id, deterministically.

Chapter-3 leader-follower team, vehicles 3 and 4 each lose half of one plane (LOE 0.5) at t = 5 s, the
oracle reporting both 1 s later: both propose their re-designed gain to the team at the same step
(120). The same-step barrier (docs/design/team_certificate.md §4) makes the team decide vehicle 3's
proposal first (its team margin computed with vehicle 4 on its old gain), then vehicle 4's (with
vehicle 3's committed gain), whichever vehicle's FDI runs first. Checked on Cyclone DDS and on
Fast DDS:
  * both re-designs are team-certified and committed at step 120;
  * vehicle 4's team margin is that of the whole team after both gains (the monitor's centralised
    check after the last gain, to 1e-6): it saw vehicle 3's commit; vehicle 3's is not (it did not);
  * J, every team margin and the final centralised margin are bit-identical on both vendors."""
import json

import harness


def run(tmp, domain, dds):
    text = open(harness.SCENARIOS + "/ch3/lf_D_d10.yaml").read().replace("duration: 1000.0", "duration: 8.0")
    text = text.replace("  - {t: 200, vehicle: 3, actuator: 2, type: stuck, value: 1.0}\n",
                        "  - {t: 5, vehicle: 3, actuator: 1, type: loe, effectiveness: 0.5}\n"
                        "  - {t: 5, vehicle: 4, actuator: 2, type: loe, effectiveness: 0.5}\n")
    text = text.replace("  delay: 10\n", "  delay: 1\n")
    harness.check("vehicle: 4, actuator: 2, type: loe" in text and "delay: 1\n" in text, "scenario edit failed")
    path = harness.write_scenario(tmp, text)
    rc, summary, log = harness.run(path, tmp + "/" + dds, domain, dds=dds)
    harness.check(rc == 0, "%s: run_scenario exited %d:\n%s" % (dds, rc, log))
    events = {e["vehicle"]: e for e in summary["reconfigurations"]}
    harness.check(sorted(events) == [3, 4], "%s: expected re-designs of vehicles 3 and 4: %s" % (dds, events))
    for v in (3, 4):
        team = events[v].get("team_certificate") or {}
        harness.check(team.get("state") == "committed" and "committed at step 120" in team.get("reason", ""),
                      "%s: vehicle %d: %s" % (dds, v, events[v]))
    final = summary["team_margin_final"]
    m3, m4 = events[3]["team_certificate"]["margin"], events[4]["team_certificate"]["margin"]
    harness.check(abs(m4 - final) < 1e-6, "%s: vehicle 4's team margin %r is not the whole team's %r: it did not see "
                  "vehicle 3's commit" % (dds, m4, final))
    harness.check(abs(m3 - final) > 1e-4, "%s: vehicle 3's team margin %r equals the final one %r: it saw vehicle 4's "
                  "gain" % (dds, m3, final))
    preempted = sum(open(tmp + "/%s/logs/auv_agent_%d.log" % (dds, v)).read().count("pre-empted") for v in range(1, 7))
    return summary["J"], m3, m4, final, preempted


def test(domain, tmp):
    cyclone = run(tmp, domain, "cyclone")
    fast = run(tmp, domain, "fast")
    harness.check(cyclone[:4] == fast[:4], "Cyclone %r and Fast DDS %r differ" % (cyclone[:4], fast[:4]))
    print("vehicles 3 and 4 faulty at step 120: J %r, team margins v3 %r, v4 %r (= final %r) on Cyclone and Fast DDS; "
          "pre-emption log lines: %d / %d" % (cyclone[0], cyclone[1], cyclone[2], cyclone[3], cyclone[4], fast[4]))


if __name__ == "__main__":
    harness.main(test)
