"""An FDI report that every actuator of a vehicle is lost does not stop its agent (issue 12): the
design has nothing to reconfigure with, so the agent keeps the gain in force, reports the
reconfiguration uncertified with the reason, and runs to the end of the mission with the team
(before, it exited with "AnalyseFaults: every actuator is lost")."""
import json

import harness

FAULTS = """faults:
  - {t: 5.0, vehicle: 2, actuator: 1, type: outage}
  - {t: 5.0, vehicle: 2, actuator: 2, type: outage}
"""


def test(domain, tmp):
    text = harness.scenario_text(duration="20.0").replace("fdi:\n  mode: estimator", "fdi:\n  mode: oracle")
    harness.check("mode: oracle" in text and "faults:" not in text, "test bug: the scenario changed")
    path = harness.write_scenario(tmp, text + FAULTS)
    code, summary, output = harness.run(path, tmp + "/out", domain, extra=["--shared-domain"])
    with open(tmp + "/out/logs/auv_agent_2.log") as f:
        log = f.read()
    harness.check(code == 0, "run_scenario exited %d (vehicle 2's agent must keep running):\n%s\n%s" % (code, output, log[-2000:]))
    harness.check(summary["status"] == "finished" and summary["lost_vehicles"] == [], "summary: %s, lost %s"
                  % (summary["status"], summary["lost_vehicles"]))
    harness.check("every actuator is lost" in log and "keeping the current gain" in log,
                  "vehicle 2 does not report the uncertified re-design:\n%s" % log[-2000:])
    with open(tmp + "/out/events.jsonl") as f:
        events = [json.loads(line) for line in f if line.strip()]
    uncertified = [e for e in events if e.get("vehicle") == 2 and "uncertified" in json.dumps(e)]
    harness.check(uncertified, "no uncertified FDIR event of vehicle 2 in events.jsonl")
    print("every actuator of vehicle 2 out at t = 5 s: the agent kept its gain, reported it uncertified and ran to the end")


if __name__ == "__main__":
    harness.main(test)
