"""Issue 14, bad input, and issue 12: a vehicle lost during a team-certificate session. Scenario D (the
fault at t = 20 s, reported at 30 s, to keep the test short) with timing.lost_timeout 1 s: vehicle 3's
first proposal is rejected by the team (+0.0064) and it starts its search; as soon as vehicle 3 says so
in its log, vehicle 5 (a link of vehicle 3 only) is killed (SIGKILL, no restart). The running session
hears nothing from it for lost_timeout / 2 and is dropped at every vehicle; vehicle 3 runs it again
until lost_timeout has passed (a restarting member would be back), then keeps the gain in force
(nothing applied, summary.json says so). The plant holds the step while vehicle 3 certifies (it keeps
sending ParticipantStatus kCertifying), so vehicle 3 is not declared lost although the step takes
longer than lost_timeout. At the next step the plant declares vehicle 5 lost; every vehicle takes the
loss at the same step, the team's rows drop vehicle 5, and vehicle 3 proposes its re-design again, to
the remaining team, which commits it at that step (docs/design/restart.md §5)."""
import json
import os
import signal
import time

import harness


def test(domain, tmp):
    text = open(harness.SCENARIOS + "/ch3/lf_D_d10.yaml").read().replace("duration: 1000.0", "duration: 40.0")
    text = text.replace("{t: 200, vehicle: 3", "{t: 20, vehicle: 3").replace("timing:\n", "timing:\n  lost_timeout: 1.0\n", 1)
    path = harness.write_scenario(tmp, text)
    out = tmp + "/lost"
    proc = harness.start_run(path, out, domain, max_warp=1000)
    pids = json.load(open(out + "/pids.json"))
    log3 = out + "/logs/auv_agent_3.log"
    killed = False
    deadline = time.monotonic() + 120
    while proc.poll() is None and time.monotonic() < deadline:
        if os.path.exists(log3) and "searching a team-stable gain" in open(log3).read():
            os.kill(pids["auv_agent_5"], signal.SIGKILL)
            killed = True
            break
        time.sleep(0.002)
    harness.check(killed, "vehicle 3 never started its search")
    output, _ = proc.communicate(timeout=600)
    harness.check(proc.returncode == 3, "run exited %d (3: a vehicle lost):\n%s" % (proc.returncode, output))
    summary = json.load(open(out + "/summary.json"))
    harness.check(summary["lost_vehicles"] == [5], "lost vehicles: %s" % summary["lost_vehicles"])
    events = [e for e in summary["reconfigurations"] if e["vehicle"] == 3 and e.get("team_certificate")]
    harness.check(len(events) == 2, "expected two team decisions of vehicle 3: %s" % summary["reconfigurations"])
    first, again = events
    team = first["team_certificate"]
    harness.check(first["status"] == "uncertified" and first["t_reconfigured"] is None, "a gain was applied: %s" % first)
    harness.check(team["state"] == "dropped" and "rerun(s) for a silent member" in team["reason"] and
                  "gain in force kept" in team["reason"], "team certificate: %s" % team)
    # The loss is taken at step 602 by every vehicle (the plant declared it while waiting for Command(601)).
    harness.check(again["team_certificate"]["state"] == "committed" and again["team_certificate"]["margin"] < 0 and
                  "committed at step 602" in again["team_certificate"]["reason"],
                  "vehicle 3's decision after the loss: %s" % again)
    in_force = summary["gain_in_force"]["3"]
    harness.check(in_force["gain"] == "re-design" and "committed at step 602" in in_force["why"],
                  "vehicle 3 in force: %s" % in_force)
    print("vehicle 5 killed during vehicle 3's search: session dropped (%s); vehicle 5 lost; vehicle 3's re-design "
          "proposed again to the remaining team: committed at step 602, team margin %.6f"
          % (team["reason"], again["team_certificate"]["margin"]))


if __name__ == "__main__":
    harness.main(test)
