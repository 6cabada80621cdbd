"""An operator switch after the graph_switcher died (issue 12, item 2): kill -9 of the switcher
once its schedule is out does not stop the team (the run finishes, exit 0), and graph_switch then
answers "no switcher" with exit status 3 within a bounded time (--timeout 2: at most 2 s to find
the run, 2 s to find the switcher, 1 s for the monitor, 3 s for the answer)."""
import json
import os
import signal
import time

import harness
import switching_scenario

NO_ANSWER = 3  # exit_codes.h kNoAnswer
BOUND = 2.0 + 2.0 + 1.0 + 3.0 + 2.0  # the tool's waits, and 2 s to start a DDS participant under load


def test(domain, tmp):
    path = harness.write_scenario(tmp, switching_scenario.text(duration="120.0"))
    proc = harness.start_run(path, tmp + "/out", domain, max_warp=20.0, extra=["--shared-domain"])
    harness.check(proc.poll() is None, "the run ended before the switcher could be killed")
    with open(tmp + "/out/pids.json") as f:
        os.kill(json.load(f)["graph_switcher"], signal.SIGKILL)
    started = time.monotonic()
    result = harness.tool(domain, "graph_switch", ["--graph", "G2", "--timeout", "2"])
    took = time.monotonic() - started
    harness.check(result.returncode == NO_ANSWER, "graph_switch exited %d, expected %d:\n%s%s"
                  % (result.returncode, NO_ANSWER, result.stdout, result.stderr))
    harness.check("no switcher" in result.stderr, "graph_switch does not say 'no switcher':\n%s" % result.stderr)
    harness.check(took < BOUND, "graph_switch took %.1f s (bound %.0f s)" % (took, BOUND))
    output, _ = proc.communicate(timeout=120)
    harness.check(proc.returncode == 0, "the team did not finish without its switcher (%d):\n%s" % (proc.returncode, output))
    with open(tmp + "/out/summary.json") as f:
        summary = json.load(f)
    harness.check(summary["status"] == "finished" and summary["lost_vehicles"] == [], "summary: %s %s"
                  % (summary["status"], summary["lost_vehicles"]))
    print("switcher killed: graph_switch said '%s' (exit %d) after %.2f s; the team finished"
          % (result.stderr.strip(), result.returncode, took))


if __name__ == "__main__":
    harness.main(test)
