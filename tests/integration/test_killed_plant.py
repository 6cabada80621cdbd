"""A killed plant ends the run at once (issue 12, item 2): the launcher says "plant lost", exits 1
within a few seconds (not at its timeout) and leaves no process behind."""
import json
import os
import signal
import subprocess
import time

import harness


def test(domain, tmp):
    path = harness.write_scenario(tmp, harness.scenario_text(duration="400.0"))
    proc = harness.start_run(path, tmp + "/out", domain, max_warp=20.0)
    harness.check(proc.poll() is None, "the run ended before the plant could be killed")
    time.sleep(1.0)
    with open(tmp + "/out/pids.json") as f:
        plant = json.load(f)["sim_plant"]
    os.kill(plant, signal.SIGKILL)
    killed = time.monotonic()
    output, _ = proc.communicate(timeout=120)
    noticed = time.monotonic() - killed
    harness.check(proc.returncode == 1, "run_scenario exited %d, expected 1:\n%s" % (proc.returncode, output))
    harness.check("plant lost" in output, "the launcher does not say 'plant lost':\n%s" % output)
    harness.check(noticed < 5.0, "the launcher took %.1f s to notice the dead plant" % noticed)
    print("plant killed: the launcher said 'plant lost' and exited 1 after %.2f s" % noticed)


if __name__ == "__main__":
    harness.main(test)
