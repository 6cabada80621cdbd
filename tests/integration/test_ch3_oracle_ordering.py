"""Table 3.1 rows B through the real runtime (issue 4): launch_scripts/reproduce_ch3
runs scenario A and the three B rows (LOE of vehicle 5, oracle FDI reporting
after Δ = 250, 400, 500 s with a 10 % severity error) and writes the table; J
grows with Δ as in the thesis, and every row is above J_A. The monitor's
check of the true team closed loop finds it stable after both faults and after
the reconfiguration.

With Q = 100 I the team is at rest between the ramps (300-600 s): e = 0 there,
so a gain replaced at 450 s (Δ = 250) or at 600 s (Δ = 400) costs exactly the
same, J(250) = J(400) to the last digit. The LOE costs only while the
reference moves, so J grows strictly from A to Δ = 250 (the 200-300 s ramp with
the healthy gain on weakened actuators) and from Δ = 400 to Δ = 500 (the report
at 700 s leaves the 600-700 s ramp to the healthy gain)."""
import json
import os
import subprocess
import sys

import harness


def test(domain, tmp):
    out = os.path.join(tmp, "ch3")
    cmd = [sys.executable, os.path.join(harness.REPO, "launch_scripts", "reproduce_ch3"), "--out", out, "--fdi", "oracle",
           "--only", "lf", "--rows", "B", "--no-hls", "--domain", str(domain)]
    proc = subprocess.run(cmd, capture_output=True, text=True, timeout=900)
    harness.check(proc.returncode == 0, "reproduce_ch3 exited %d:\n%s%s" % (proc.returncode, proc.stdout, proc.stderr))
    j = {}
    for stem in ("lf_A", "lf_B_d250", "lf_B_d400", "lf_B_d500"):
        with open(os.path.join(out, "runs", "oracle", stem, "summary.json")) as f:
            s = json.load(f)
        j[stem] = s["J"]
        if stem != "lf_A":
            recs = s["reconfigurations"]
            harness.check(len(recs) == 1 and recs[0]["vehicle"] == 5 and recs[0]["fdi_mode"] == "oracle",
                          "%s reconfigurations: %s" % (stem, recs))
            # The monitor's check of the true team: stable throughout (an LOE keeps the healthy gain
            # stabilising), and the reconfigured team too.
            checks = s["team_checks"]
            harness.check([c["event"] for c in checks] == ["healthy", "fault", "fault", "gain"] and
                          all(c["stable"] for c in checks) and recs[0]["team_margin"] == checks[-1]["margin"] < 0,
                          "%s team checks: %s" % (stem, checks))
    harness.check(j["lf_A"] < j["lf_B_d250"] <= j["lf_B_d400"] < j["lf_B_d500"], "J does not grow with Δ: %s" % j)
    table = open(os.path.join(out, "ch3_tables.md")).read()
    harness.check("| B; Δ=400 |" in table and "thesis J/J_A" in table, "table missing rows:\n%s" % table)
    print("J/J_A: " + ", ".join("%s %.4f" % (k, v / j["lf_A"]) for k, v in j.items()))


if __name__ == "__main__":
    harness.main(test)
