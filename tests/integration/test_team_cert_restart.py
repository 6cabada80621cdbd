"""A member killed inside a team-certificate session and restarted (issue 12; docs/design/restart.md §5).

Follower 3 loses its stern plane at t = 5 s; the team rejects its local re-design and it searches a
team-stable gain, one team-certificate session after another, the plant holding the step. A link of
vehicle 3 is killed with SIGKILL inside that search and restarted by `run_scenario --restart`, at two
moments: as soon as vehicle 3 logs the rejection (the link has voted in the first session, not yet in
the search's), and 250 ms later (some sessions into the search). The session the death stalls is
dropped for silence and vehicle 3 runs the same proposal again once its member is back: the team's
decision, every reconfiguration and J are bit for bit those of the undisturbed run, on a mixed team,
the killed agent on Cyclone DDS (vehicle 4) and on Fast DDS (vehicle 5). The summary says that
sessions were run again (the team certificate's reason) and lists the rejoin."""
import json
import os
import time

import harness

FAULT = "faults:\n  - {t: 5, vehicle: 3, actuator: 2, type: outage}\nfdi:\n"
PROPOSER_LOG = "auv_agent_3.log"


def kill_inside_search(path, out, domain, victim, delay):
    """Starts the run, SIGKILLs auv_agent_<victim> `delay` s after vehicle 3 logs its rejected proposal;
    returns (summary, the launcher's output, the restarted agent's log)."""
    proc = harness.start_run(path, out, domain, max_warp=1000.0, extra=["--restart", "--dds", "mixed"])
    log = os.path.join(out, "logs", PROPOSER_LOG)
    deadline = time.monotonic() + 60
    while proc.poll() is None and time.monotonic() < deadline and \
            not (os.path.exists(log) and "searching a team-stable gain" in open(log).read()):
        time.sleep(0.002)
    if proc.poll() is not None:
        harness.check(False, "the run ended before vehicle 3 searched:\n%s" % proc.communicate()[0])
    time.sleep(delay)
    output, new_log = harness.kill_and_finish(proc, out, "auv_agent_%d" % victim)
    return harness.load_json(os.path.join(out, "summary.json")), output, new_log


def test(domain, tmp):
    path = harness.write_scenario(tmp, harness.scenario_text(duration="6.5", lost_timeout="4.0").replace("fdi:\n", FAULT))
    code, reference, output = harness.run(path, tmp + "/ref", domain, dds="mixed")
    harness.check(code == 0 and reference, "undisturbed run failed (%d):\n%s" % (code, output))
    ref_team = reference["reconfigurations"][0]["team_certificate"]
    harness.check(ref_team["state"] == "searched_and_committed", "undisturbed decision: %s" % ref_team)

    def decisions(summary):  # what a reconfiguration decided (solve_ms is a wall time, the reason says more)
        return [{k: (v if k != "team_certificate" else {a: b for a, b in v.items() if a != "reason"})
                 for k, v in e.items() if k != "solve_ms"} for e in summary["reconfigurations"]]

    lines = []
    for victim, delay in ((4, 0.0), (5, 0.25)):
        out = "%s/kill_%d" % (tmp, victim)
        summary, output, new_log = kill_inside_search(path, out, domain, victim, delay)
        harness.check(summary["lost_vehicles"] == [], "vehicles lost: %s" % summary["lost_vehicles"])
        harness.check([r["vehicle"] for r in summary["rejoins"]] == [victim], "rejoins: %s" % summary["rejoins"])
        team = summary["reconfigurations"][0]["team_certificate"]
        proposer = open(os.path.join(out, "logs", PROPOSER_LOG)).read()
        reran = proposer.count("running the same proposal again")
        harness.check(reran >= 1 and "rerun(s) for a silent member" in team["reason"],
                      "vehicle 3 did not run a session again (%d):\n%s\n%s" % (reran, team, proposer[-3000:]))
        harness.check(decisions(summary) == decisions(reference),
                      "decisions differ with vehicle %d killed:\n%s\n%s" % (victim, summary["reconfigurations"],
                                                                          reference["reconfigurations"]))
        harness.check(summary["J"] == reference["J"],
                      "J %.17g with vehicle %d killed, %.17g undisturbed" % (summary["J"], victim, reference["J"]))
        lines.append("vehicle %d killed %.2f s into the search: %d session(s) run again, rejoined at step %d"
                     % (victim, delay, reran, summary["rejoins"][0]["step"]))
    print("; ".join(lines) + "; decision %s (team margin %.12g) and J %.12g identical to the undisturbed run"
          % (ref_team["state"], ref_team["margin"], reference["J"]))


if __name__ == "__main__":
    harness.main(test)
