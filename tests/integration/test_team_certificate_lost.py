"""Issue 14, bad input: a vehicle lost during a team-certificate session. Scenario D (the fault at
t = 20 s, reported at 30 s, to keep the test short) with timing.lost_timeout 1 s: vehicle 3's first
proposal is rejected by the team (+0.0064) and it starts its search; as soon as vehicle 3 says so in
its log, vehicle 5 (a link of vehicle 3 only) is stopped (SIGSTOP). The running session hears nothing
from it for lost_timeout / 2 and is dropped at every vehicle; the gain in force (the healthy gain)
is kept, nothing is applied, and summary.json says so. The plant holds the step while vehicle 3
certifies (it keeps sending ParticipantStatus kCertifying), so vehicle 3 is not declared lost
although the step takes longer than lost_timeout."""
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
    stopped = False
    deadline = time.monotonic() + 120
    try:
        while proc.poll() is None and time.monotonic() < deadline:
            if os.path.exists(log3) and "searching a team-stable gain" in open(log3).read():
                os.kill(pids["auv_agent_5"], signal.SIGSTOP)
                stopped = True
                break
            time.sleep(0.002)
        harness.check(stopped, "vehicle 3 never started its search")
        while proc.poll() is None and time.monotonic() < deadline and \
                not (os.path.exists(log3) and "no team-certified gain" in open(log3).read()):
            time.sleep(0.01)
    finally:
        if stopped:
            os.kill(pids["auv_agent_5"], signal.SIGCONT)
    output, _ = proc.communicate(timeout=600)
    # 0, or 3 if the plant declared the stopped vehicle lost before it was continued.
    harness.check(proc.returncode in (0, 3), "run exited %d:\n%s" % (proc.returncode, output))
    summary = json.load(open(out + "/summary.json"))
    events = summary["reconfigurations"]
    harness.check(len(events) == 1 and events[0]["vehicle"] == 3, "expected one report of vehicle 3: %s" % events)
    e = events[0]
    team = e.get("team_certificate") or {}
    harness.check(e["status"] == "uncertified" and e["t_reconfigured"] is None, "a gain was applied: %s" % e)
    harness.check(team.get("state") == "dropped" and "vehicle lost" in team.get("reason", ""), "team certificate: %s" % team)
    harness.check(summary["gain_in_force"]["3"]["gain"] == "healthy" and "kept" in summary["gain_in_force"]["3"]["why"],
                  "vehicle 3 in force: %s" % summary["gain_in_force"]["3"])
    print("vehicle 5 stopped during vehicle 3's search: session dropped (%s), healthy gain kept" % team["reason"])


if __name__ == "__main__":
    harness.main(test)
