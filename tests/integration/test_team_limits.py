"""Issue 14 item 4: the team certificate accounts for the actuator limits (docs/design/team_certificate.md §7).

scenarios/ch3_limited_planes_fault.yaml (planes limited to +-0.5 rad, nearby initial states; 12 s here),
mixed team (vehicles 0, 2, 4, 6 on Cyclone DDS, the others on Fast DDS), two oracle reports:
  * vehicle 4 at t = 2 s: its re-design is team-certified, but the team's transient query predicts a
    command beyond the limits for every factor tried (vehicle 3's own command among them): refused,
    healthy gain kept, the predicted peak and "gain in force kept" in summary.json;
  * vehicle 3 at t = 6 s: the certified re-design predicts 3.62 x u_max; the same gain x 0.25 is
    team-certified and predicts at most 0.91 x u_max over the horizon with a tail bound below 1:
    committed, the figures in summary.json, and the whole team stays stable (monitor's check)."""
import re

import harness


def test(domain, tmp):
    text = open(harness.SCENARIOS + "/ch3_limited_planes_fault.yaml").read().replace("duration: 100.0", "duration: 12.0")
    path = harness.write_scenario(tmp, text)
    rc, summary, log = harness.run(path, tmp + "/mixed", domain, dds="mixed")
    harness.check(rc == 0, "run_scenario exited %d:\n%s" % (rc, log))
    events = {e["vehicle"]: e for e in summary["reconfigurations"]}
    harness.check(sorted(events) == [3, 4], "expected re-designs of vehicles 3 and 4: %s" % summary["reconfigurations"])
    refused = events[4]["team_certificate"]
    harness.check(refused["state"] == "rejected" and events[4]["status"] == "uncertified", "vehicle 4: %s" % events[4])
    m = re.search(r"refused for the limits: best x([0-9.]+) predicts \|u\|/u_max ([0-9.]+) \(v(\d) ch(\d)", refused["reason"])
    harness.check(m is not None and float(m.group(2)) > 1 and refused["reason"].endswith("gain in force kept"),
                  "vehicle 4's refusal does not give the predicted peak: %s" % refused["reason"])
    harness.check(summary["gain_in_force"]["4"]["gain"] == "healthy", "vehicle 4 in force: %s" % summary["gain_in_force"]["4"])
    fitted = events[3]["team_certificate"]
    harness.check(fitted["state"] == "searched_and_committed" and events[3]["status"] == "certified", "vehicle 3: %s" % events[3])
    m = re.search(r"x0\.25 for the limits: \|u\|/u_max ([0-9.]+) \(v\d ch\d t=[0-9.]+s\), tail ([0-9.]+)", fitted["reason"])
    harness.check(m is not None and float(m.group(1)) <= 1 and float(m.group(2)) <= 1,
                  "vehicle 3's committed gain is not within the limits: %s" % fitted["reason"])
    harness.check(-0.07 < fitted["margin"] < -0.05, "x0.25 gain's team margin %s (expected -0.061)" % fitted["margin"])
    harness.check(summary["team_margin_final"] < 0, "team_margin_final %s" % summary["team_margin_final"])
    harness.check(summary["gain_in_force"]["3"]["gain"] == "team-searched re-design", "vehicle 3 in force: %s" %
                  summary["gain_in_force"]["3"])
    # Every follower took part in the transient queries (they vote with their predicted commands).
    for v in (1, 2, 5, 6):
        agent_log = open(tmp + "/mixed/logs/auv_agent_%d.log" % v).read()
        harness.check("for step 120: committed" in agent_log, "vehicle %d did not take part in the commit" % v)
    print("limits: vehicle 4 refused (%s); vehicle 3 committed x0.25 (%s), team margin %.4f, monitor %.4f" %
          (refused["reason"][-70:], m.group(0), fitted["margin"], summary["team_margin_final"]))


if __name__ == "__main__":
    harness.main(test)
