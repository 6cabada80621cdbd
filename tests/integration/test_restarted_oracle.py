"""A restarted oracle agent gets the plant's fault-log record published while it was out (issue 12;
docs/design/restart.md §7).

The oracle FDI reads the plant's fault log (FaultApplied). Follower 3's stern plane fails at t = 2.5 s
(step 50). The run is paced (--max-warp 2, 25 ms a step) and vehicle 3's agent is killed with SIGKILL
as soon as the monitor has recorded step 49: it has sent Command(49), and the plant publishes the
record of step 50 while no process of vehicle 3 is up (its restart takes longer than the rest of the
step). The fault log is transient-local: the restarted agent's reader gets the record, skips none that
its previous process had not taken, re-designs at the same step, and J and every reconfiguration equal
the undisturbed run's bit for bit; no fault-log wait runs out. (With a volatile fault log the record was
lost, the wait ran out after lost_timeout + 1 s and the step went on without it.)"""
import os

import harness

KILLED = 3
FAULT = "faults:\n  - {t: 2.5, vehicle: 3, actuator: 2, type: outage}\nfdi:\n  mode: oracle\n"


def test(domain, tmp):
    text = harness.scenario_text(duration="4.0", lost_timeout="2.0")
    text = text.replace("fdi:\n  mode: estimator\n", FAULT)
    path = harness.write_scenario(tmp, text)
    code, reference, output = harness.run(path, tmp + "/ref", domain)
    harness.check(code == 0 and reference, "undisturbed run failed (%d):\n%s" % (code, output))
    harness.check([e["vehicle"] for e in reference["reconfigurations"]] == [KILLED],
                  "reference reconfigurations: %s" % reference["reconfigurations"])
    out = tmp + "/out"
    proc = harness.start_run(path, out, domain, max_warp=2.0, extra=["--restart"])
    rows = 7  # trajectory rows per step: every vehicle
    harness.wait_for_recorded_steps(proc, out, 50, rows)
    output, new_log = harness.kill_and_finish(proc, out, "auv_agent_%d" % KILLED)
    summary = harness.load_json(os.path.join(out, "summary.json"))
    harness.check([r["vehicle"] for r in summary["rejoins"]] == [KILLED], "rejoins: %s" % summary["rejoins"])
    harness.check("fault-log record(s)" not in new_log, "the restarted agent missed the fault log:\n" + new_log[-3000:])

    def decisions(s):  # solve_ms is a wall time; the team's reason may say that a session was run again
        return [{k: (v if k != "team_certificate" else {a: b for a, b in v.items() if a != "reason"})
                 for k, v in e.items() if k != "solve_ms"} for e in s["reconfigurations"]]
    harness.check(decisions(summary) == decisions(reference),
                  "reconfigurations differ:\n%s\n%s" % (summary["reconfigurations"], reference["reconfigurations"]))
    harness.check(summary["J"] == reference["J"], "J %.17g with the restart, %.17g undisturbed" % (summary["J"], reference["J"]))
    print("vehicle %d killed after step 49, its fault applied at step 50 while it was out; rejoined at step %d; "
          "re-design at t = %.2f s and J %.12g identical to the undisturbed run"
          % (KILLED, summary["rejoins"][0]["step"], summary["reconfigurations"][0]["t_reconfigured"], summary["J"]))


if __name__ == "__main__":
    harness.main(test)
