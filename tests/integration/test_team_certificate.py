"""Issue 14: a re-design acts only once the team itself has certified the whole team's loop with it.

Chapter-3 leader-follower scenario D (vehicle 3's stern plane stuck at 1 rad; here at t = 20 s instead
of 200 s, to keep the test short: the certificate depends on the gains, not on the state), the oracle
reporting it 10 s later, on a mixed team (vehicles 0, 2, 4, 6 on Cyclone DDS, the others on Fast DDS):
  * the locally certified re-design leaves the real team unstable (+0.0064): the team computes that
    margin itself, rejects the proposal, and the gain is never applied;
  * vehicle 3 then searches within bounded gains (each evaluation one team certificate) and the
    gain it commits is team-stable: the monitor's centralised check after the gain (team_margin_final)
    is negative and agrees with the team's own margin to 1e-3;
  * summary.json says, per vehicle, what is in force and why;
  * the stuck compensation in force is the one with the smaller steady cost rate the team predicts
    for the committed gain (here: none; issue 14 item 3)."""
import json

import harness


def test(domain, tmp):
    text = open(harness.SCENARIOS + "/ch3/lf_D_d10.yaml").read().replace("duration: 1000.0", "duration: 40.0")
    text = text.replace("{t: 200, vehicle: 3", "{t: 20, vehicle: 3")
    path = harness.write_scenario(tmp, text)
    rc, summary, log = harness.run(path, tmp + "/mixed", domain, dds="mixed")
    harness.check(rc == 0, "run_scenario exited %d:\n%s" % (rc, log))
    events = summary["reconfigurations"]
    harness.check(len(events) == 1 and events[0]["vehicle"] == 3, "expected one re-design of vehicle 3: %s" % events)
    e = events[0]
    team = e.get("team_certificate")
    harness.check(team is not None and team["state"] == "searched_and_committed", "team certificate: %s" % e)
    harness.check("local re-design rejected (team margin +0.0064)" in team["reason"],
                  "the team did not reject the local gain with its margin: %s" % team["reason"])
    harness.check(e["status"] == "certified" and abs(e["t_reconfigured"] - 30.0) < 1e-9, "re-design: %s" % e)
    harness.check(team["margin"] < -0.05, "committed gain's team margin %s" % team["margin"])
    final = summary["team_margin_final"]
    harness.check(final < 0 and abs(final - team["margin"]) < 1e-3,
                  "monitor's check %s vs the team's own certificate %s" % (final, team["margin"]))
    # Issue 14 item 3: the team predicted the steady cost rate with the design's stuck compensation and
    # without it, for the committed gain; without is smaller in this row, so no compensation is in force.
    stuck = team.get("stuck_compensation")
    harness.check(stuck is not None and stuck["in_force"] == "none" and
                  0 < stuck["steady_rate_uncompensated"] < stuck["steady_rate_compensated"],
                  "stuck compensation: %s" % stuck)
    harness.check(abs(stuck["steady_rate_uncompensated"] - 18394.9) < 1 and abs(stuck["steady_rate_compensated"] - 20112.1) < 1,
                  "predicted steady cost rates (bench/stuck_compensation, row lf_D_d10: 18394.9 / 20112.1): %s" % stuck)
    # The rejected local gain never acted: the check right after the gain is the searched gain's.
    harness.check(e["team_margin"] is not None and e["team_margin"] < 0, "margin right after the gain: %s" % e)
    in_force = summary["gain_in_force"]
    harness.check(in_force["3"]["gain"] == "team-searched re-design" and "committed at step 600" in in_force["3"]["why"],
                  "vehicle 3 in force: %s" % in_force["3"])
    harness.check(all(in_force[str(v)]["gain"] == "healthy" for v in (1, 2, 4, 5, 6)), "others: %s" % in_force)
    # Every follower heard the sessions over its links only, and saw the same decision.
    for v in (1, 2, 4, 5, 6):
        agent_log = open(tmp + "/mixed/logs/auv_agent_%d.log" % v).read()
        harness.check("team certificate on, links" in agent_log and "for step 600: committed" in agent_log,
                      "vehicle %d did not take part in the commit" % v)
    print("scenario D, mixed team: local gain rejected by the team (+0.0064); searched gain committed at step 600, "
          "team margin %.4f, monitor %.4f, %d team certificates" % (team["margin"], final, team["evaluations"]))


if __name__ == "__main__":
    harness.main(test)
