"""Issue 14 item 2: cooperative reconfiguration, when the faulty vehicle's own rows cannot do it.

Chapter-3 leader-follower scenario D (vehicle 3's stern plane stuck at 1 rad, here at t = 20 s, reported
10 s later by the oracle) with a team certificate that asks more than the own rows can give:
design.team_certificate {gain_bound: 1.6317 (a fifth of the healthy gain's largest entry), min_decay: 0.12}.
  * the team rejects the locally certified gain (+0.0064);
  * vehicle 3's own-row search (60 team certificates) stays above -0.12 (unit test: -0.1173);
  * with its links 1, 2, 4, 5 re-tuned x1.5 (each accepts: within 3 x its healthy gain, its own block
    stable) the team certifies a gain below -0.12, and every vehicle switches at step 601 (the step after
    the report: the re-tuned vehicles had sent Command(600) already);
  * the monitor's centralised check of the team after all switches agrees with the team's margin;
  * summary.json says who re-tuned, by whose proposal, and why.
Cyclone team (the mixed team is covered by integration.team_certificate)."""
import harness


def test(domain, tmp):
    text = open(harness.SCENARIOS + "/ch3/lf_D_d10.yaml").read().replace("duration: 1000.0", "duration: 35.0")
    text = text.replace("{t: 200, vehicle: 3", "{t: 20, vehicle: 3")
    text = text.replace("  R: identity\n", "  R: identity\n  team_certificate: {gain_bound: 1.6317, min_decay: 0.12}\n")
    path = harness.write_scenario(tmp, text)
    rc, summary, log = harness.run(path, tmp + "/run", domain)
    harness.check(rc == 0, "run_scenario exited %d:\n%s" % (rc, log))
    events = {e["vehicle"]: e for e in summary["reconfigurations"]}
    harness.check(sorted(events) == [1, 2, 3, 4, 5], "expected re-designs of 1..5: %s" % summary["reconfigurations"])
    e = events[3]
    team = e.get("team_certificate")
    harness.check(team is not None and team["state"] == "cooperative_committed", "vehicle 3: %s" % e)
    harness.check("local re-design rejected (team margin +0.0064)" in team["reason"], "reason: %s" % team["reason"])
    harness.check("links re-tuned x1.50" in team["reason"] and "committed at step 601" in team["reason"],
                  "reason: %s" % team["reason"])
    harness.check(team["margin"] < -0.12, "committed team margin %s" % team["margin"])
    final = summary["team_margin_final"]
    harness.check(final < -0.12 and abs(final - team["margin"]) < 1e-3,
                  "monitor's check %s vs the team's own certificate %s" % (final, team["margin"]))
    in_force = summary["gain_in_force"]
    harness.check(in_force["3"]["gain"] == "team-searched re-design, links re-tuned", "vehicle 3: %s" % in_force["3"])
    for v in (1, 2, 4, 5):
        harness.check(in_force[str(v)]["gain"] == "re-tuned by the team" and
                      "re-tuned x1.50 by vehicle 3's proposal" in in_force[str(v)]["why"] and
                      "committed at step 601" in in_force[str(v)]["why"], "vehicle %d: %s" % (v, in_force[str(v)]))
        harness.check(abs(events[v]["t_reconfigured"] - 30.05) < 1e-9, "vehicle %d switched at %s" % (v, events[v]))
    harness.check(in_force["6"]["gain"] == "healthy", "vehicle 6 (not a link of 3): %s" % in_force["6"])
    harness.check(abs(e["t_reconfigured"] - 30.0) < 1e-9 or abs(e["t_reconfigured"] - 30.05) < 1e-9, "vehicle 3: %s" % e)
    print("scenario D, own rows bounded to 1.6317 and min_decay 0.12: cooperative gain committed at step 601 with "
          "links 1, 2, 4, 5 re-tuned x1.5, team margin %.4f, monitor %.4f, %d team certificates"
          % (team["margin"], final, team["evaluations"]))


if __name__ == "__main__":
    harness.main(test)
