"""Issue 13, secure mode (run_scenario --secure, DDS Security on both vendors): while a secure team
runs, nobody without the operator identity can command it and no forged sample reaches it:
  * fault_inject without credentials (unauthenticated) and with an identity that may not publish
    fault commands (guest) are not answered: no fault is applied;
  * a forged run status "finished" and a forged leader state (depth 600 m), published
    unauthenticated, as guest, and as another vehicle (vehicle_3 forging vehicle 0), are ignored;
so the team's J equals an undisturbed plain run exactly. Then the operator identity's fault is
accepted, applied and recovered from. Usage: test_secure_mode.py DOMAIN cyclone|fast|mixed"""
import json
import os
import subprocess
import sys

import harness

DURATION = 200.0
MAX_WARP = 20  # 200 s of mission in about 10 s of wall time: the attacks reach a running team
T_FAULT = 100.0


def forge(domain, args, run_id):
    return harness.tool_command(domain, "fdir_forge", args + TOOL_DDS + run_id)


TOOL_DDS = []  # the operator and the attacker use the plant's vendor (set by test())


def test(domain, tmp):
    dds = sys.argv[2]
    TOOL_DDS[:] = ["--dds", "cyclone" if dds == "mixed" else dds]
    path = harness.write_scenario(tmp, harness.scenario_text(duration=str(DURATION)))
    rc, clean, log = harness.run(path, tmp + "/plain", domain, dds=dds)
    harness.check(rc == 0, "plain run exited %d:\n%s" % (rc, log))

    out = tmp + "/secure"
    proc = harness.start_run(path, out, domain, MAX_WARP, extra=["--secure", "--dds", dds])
    certs = os.path.join(out, "security")
    # The attackers know the run id (it is no secret): what stops them must be DDS Security, not the
    # run filter that drops samples of another run.
    run_id = ["--run-id", json.load(open(out + "/run.json"))["run_id"]]
    guest = ["--security", certs, "--identity", "guest"]
    fault = ["--vehicle", "1", "--actuator", "2", "--type", "outage", "--timeout", "4"] + TOOL_DDS + run_id
    attacks = [
        ("unauthenticated fault_inject", harness.tool_command(domain, "fault_inject", fault)),
        ("guest fault_inject", harness.tool_command(domain, "fault_inject", fault + guest)),
        ("unauthenticated run status", forge(domain, ["--what", "run_status", "--seconds", "4"], run_id)),
        ("guest run status", forge(domain, ["--what", "run_status", "--seconds", "4"] + guest, run_id)),
        ("unauthenticated leader state", forge(domain, ["--what", "vehicle_state", "--vehicle", "0", "--seconds", "4"], run_id)),
        ("guest leader state", forge(domain, ["--what", "vehicle_state", "--vehicle", "0", "--seconds", "4"] + guest, run_id)),
        ("vehicle_3 forging the leader's state",
         forge(domain, ["--what", "vehicle_state", "--vehicle", "0", "--seconds", "4", "--security", certs,
                        "--identity", "vehicle_3"], run_id)),
    ]
    procs = [(name, subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)) for name, cmd in attacks]
    results = {name: (p.wait(timeout=60), p.stdout.read()) for name, p in procs}
    running = proc.poll() is None
    output, _ = proc.communicate(timeout=600)
    harness.check(proc.returncode == 0, "secure run exited %d:\n%s" % (proc.returncode, output))
    harness.check(running, "the secure run ended before the attacks were over: the test did not test a running team")
    for name in ("unauthenticated fault_inject", "guest fault_inject"):
        rc, text = results[name]
        harness.check(rc != 0 and "accepted" not in text, "%s: exit %d, not refused:\n%s" % (name, rc, text))
    secure = json.load(open(out + "/summary.json"))
    harness.check(secure["status"] == "finished" and secure["steps"] == clean["steps"],
                  "secure run: status %s after %s steps (plain: %s)" % (secure["status"], secure["steps"], clean["steps"]))
    harness.check(secure["faults"] == clean["faults"], "a fault reached the secure team: %s" % secure["faults"])
    harness.check(harness.figures(secure) == harness.figures(clean),
                  "the attacks changed the secure run: %s vs plain %s" % (harness.figures(secure), harness.figures(clean)))

    # The operator identity commands the team: its fault is accepted, applied and recovered from.
    out = tmp + "/operator"
    proc = harness.start_run(path, out, domain, MAX_WARP, extra=["--secure", "--dds", dds])
    r = harness.tool(domain, "fault_inject", ["--vehicle", "1", "--actuator", "2", "--type", "outage", "--at", str(T_FAULT),
                                              "--security", os.path.join(out, "security"), "--identity", "operator"] + TOOL_DDS)
    output, _ = proc.communicate(timeout=600)
    harness.check(r.returncode == 0 and "accepted" in r.stdout, "operator fault: exit %d %s%s" % (r.returncode, r.stdout, r.stderr))
    harness.check(proc.returncode == 0, "operator run exited %d:\n%s" % (proc.returncode, output))
    run = json.load(open(out + "/summary.json"))
    injected = [f for f in run["faults"] if f["source"] == "fault_inject"]
    harness.check(len(injected) == 1 and injected[0]["vehicle"] == 1 and injected[0]["t"] == T_FAULT,
                  "the operator's fault is not recorded: %s" % run["faults"])
    recovered = [r for r in run["reconfigurations"] if r["vehicle"] == 1 and r["t_reconfigured"] is not None]
    harness.check(recovered, "vehicle 1 did not recover from the operator's fault: %s" % run["reconfigurations"])
    harness.check(run["final_consensus_error"] < 1.0, "the team did not recover: final consensus error %g" % run["final_consensus_error"])
    for name, (rc, text) in results.items():
        print("  %s: exit %d, %s" % (name, rc, text.strip().splitlines()[-1] if text.strip() else ""))
    print("%s: 7 attacks refused (J %.10g = plain run exactly); operator fault at %.0f s accepted, reconfigured at %.2f s, "
          "final consensus error %.3g" % (dds, secure["J"], T_FAULT, recovered[0]["t_reconfigured"], run["final_consensus_error"]))


if __name__ == "__main__":
    harness.main(test)
