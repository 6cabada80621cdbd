"""The vehicles' own FDI, end to end (issue 4): an outage injected through the
fault_inject CLI into a running team is detected, isolated and classified by
the faulty vehicle's estimator FDI from its own noisy measurements and
commands, the vehicle re-designs its gain on line and the team reaches
consensus again; no other vehicle raises an alarm. A healthy 600 s mission
at the default sensor noise gives no alarm at all, with the excitation on
suspicion (fdi.excitation, on by default) dithering every follower now and
then: what it cost is in summary.json per vehicle and in every FDIR report."""
import json
import os

import harness

# fdi::DefaultNoiseStd(): heave 0.005 m/s, pitch rate 0.0005 rad/s, depth 0.01 m, pitch 0.001 rad.
NOISE = "disturbance:\n  measurement_noise_std: [0.005, 0.0005, 0.01, 0.001]\n  seed: 5\n"
T_FAULT = 200.0


def noisy_scenario(tmp, duration, name):
    text = harness.scenario_text(duration=duration) + NOISE
    return harness.write_scenario(tmp, text, name)


def fdir_events(out):
    """FDIR status lines the agents logged (detections, isolations)."""
    events = []
    logs = os.path.join(out, "logs")
    for name in sorted(os.listdir(logs)):
        if name.startswith("auv_agent"):
            events += [line for line in open(os.path.join(logs, name)) if ": FDI " in line]
    return events


def check_excitation(summary, followers, duration):
    """summary.json 'excitation': each follower was dithered (noise raises suspicions), within the bound."""
    exc = summary["excitation"]
    for v in followers:
        e = exc[str(v)]
        harness.check(e["probes"] > 0 and 0 < e["peak"] <= 0.15 + 1e-12 and 0 < e["seconds"] <= duration,
                      "vehicle %d: excitation %s" % (v, e))
        # A square wave of at most peak on each of 2 channels: energy <= 2 peak^2 seconds.
        harness.check(0 < e["energy"] <= 2 * e["peak"] ** 2 * e["seconds"] + 1e-12, "vehicle %d: excitation %s" % (v, e))
    harness.check(exc["0"]["probes"] == 0, "the leader has no FDI, yet dithered: %s" % exc["0"])
    return exc


def test(domain, tmp):
    healthy_path = noisy_scenario(tmp, "600.0", "healthy.yaml")
    rc, healthy, log = harness.run(healthy_path, tmp + "/healthy", domain)
    harness.check(rc == 0, "healthy run exited %d:\n%s" % (rc, log))
    alarms = fdir_events(tmp + "/healthy")
    harness.check(not healthy["reconfigurations"] and not alarms,
                  "false alarms in a healthy noisy mission: %s %s" % (healthy["reconfigurations"], alarms[:5]))
    exc = check_excitation(healthy, range(1, 7), 600.0)

    path = noisy_scenario(tmp, "400.0", "outage.yaml")
    out = tmp + "/outage"
    # 400 s of mission in 20 s of wall time: the command reaches the team before the fault time.
    proc = harness.start_run(path, out, domain, max_warp=20)
    inject = harness.tool(domain, "fault_inject", ["--vehicle", "1", "--actuator", "2", "--type", "outage", "--at", str(T_FAULT)])
    harness.check(inject.returncode == 0, "fault_inject: exit %d %s%s" % (inject.returncode, inject.stdout, inject.stderr))
    output, _ = proc.communicate(timeout=600)
    harness.check(proc.returncode == 0, "run exited %d:\n%s" % (proc.returncode, output))
    summary = json.load(open(out + "/summary.json"))
    check_excitation(summary, range(1, 7), 400.0)
    # Every FDIR report carries the dither's cost before its step: never more than the whole run's.
    reports = [json.loads(line) for line in open(out + "/events.jsonl")]
    reports = [r for r in reports if r["event"] in ("detection", "isolation", "reconfiguration") and r["vehicle"] == 1]
    harness.check(reports, "no FDIR report of vehicle 1 in events.jsonl")
    final = summary["excitation"]["1"]
    for r in reports:
        p = r["probe"]
        harness.check(p["probes"] <= final["probes"] and p["energy"] <= final["energy"] and p["seconds"] <= final["seconds"],
                      "vehicle 1's report at %.2f s: dither %s, more than the run's %s" % (r["t"], p, final))

    recs = summary["reconfigurations"]
    harness.check(recs and all(r["vehicle"] == 1 for r in recs), "reconfigurations: %s" % recs)
    first = recs[0]
    harness.check(first["fdi_mode"] == "estimator" and first.get("status", "certified") == "certified",
                  "first reconfiguration: %s" % first)
    detected = [e for e in fdir_events(out) if "detected actuator 2" in e]
    harness.check(detected, "no detection of actuator 2 in the agent log")
    delay = first["t_reconfigured"] - T_FAULT
    harness.check(0 <= delay <= 10.0, "reconfigured %.2f s after the fault (bound 10 s)" % delay)
    harness.check(summary["final_output_error"] < 1.0,
                  "no consensus after recovery: depth error %.3f m" % summary["final_output_error"])
    print("healthy 600 s: no alarm, dither per follower %s probes; outage at %.0f s: reconfigured after %.2f s, final "
          "depth error %.3f m" % ([exc[str(v)]["probes"] for v in range(1, 7)], T_FAULT, delay, summary["final_output_error"]))


if __name__ == "__main__":
    harness.main(test)
