"""Small parts of the launcher and the test harness, without a team:
- run_scenario's closing line for a summary whose J (or another figure) is null: "n/a", exit 0
  (it raised a TypeError before);
- harness.read_trajectory of a team of vehicles of different sizes (empty columns): each row holds
  only its vehicle's columns.

    test_launcher_helpers.py
"""
import contextlib
import importlib.machinery
import importlib.util
import io
import json
import os
import sys
import tempfile

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(REPO, "launch_scripts"))
sys.path.insert(0, os.path.join(REPO, "tests", "integration"))
import harness  # noqa: E402

loader = importlib.machinery.SourceFileLoader("run_scenario", os.path.join(REPO, "launch_scripts", "run_scenario"))
spec = importlib.util.spec_from_loader("run_scenario", loader)
run_scenario = importlib.util.module_from_spec(spec)
loader.exec_module(run_scenario)


class Ended:
    """A finished process as outcome() sees it."""

    def __init__(self, code):
        self.code = code

    def poll(self):
        return self.code


class FakeTeam:
    def __init__(self, codes):
        self.procs = {name: Ended(code) for name, code in codes.items()}


def main():
    failures = []

    def check(ok, what):
        if not ok:
            failures.append(what)
            print("FAIL: " + what)

    with tempfile.TemporaryDirectory() as out:
        with open(os.path.join(out, "summary.json"), "w") as f:
            json.dump({"scenario": "s", "J": None, "final_consensus_error": None, "wall_seconds": 3.5,
                       "real_time_factor": 20.0, "lost_vehicles": []}, f)
        stdout = io.StringIO()
        with contextlib.redirect_stdout(stdout):
            code = run_scenario.outcome(FakeTeam({"sim_plant": 0, "team_monitor": 0, "auv_agent_1": 0}), out)
        check(code == 0 and "J = n/a" in stdout.getvalue() and "final consensus error n/a" in stdout.getvalue()
              and "wall 3.50 s" in stdout.getvalue(), "closing line without J: exit %s, %r" % (code, stdout.getvalue()))

        with open(os.path.join(out, "trajectory.csv"), "w") as f:
            f.write("t,id,x1,x2,x3,x4,u1,fault1,fdi1\n"
                    "0,1,1,2,3,4,0.5,healthy,healthy\n"
                    "0,2,1,2,3,,0.25,healthy,healthy\n")
        rows = harness.read_trajectory(out)
        check(rows[1][0]["x4"] == 4.0 and "x4" not in rows[2][0] and rows[2][0]["x3"] == 3.0 and rows[2][0]["fault1"] == "healthy",
              "heterogeneous trajectory.csv: %s" % rows)
    print("%d failure(s)" % len(failures) if failures else "launcher helpers behave")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
