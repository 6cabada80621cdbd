"""A killed plant ends the run at once (issue 12, item 2): every other process (agents, monitor,
graph_switcher) notices by itself within 1 s of wall time, says why and exits; the monitor writes
the partial summary; the launcher says "plant lost", exits 1 within a few seconds (not at its
timeout) and leaves no process behind. A switching team, so that the graph_switcher runs too."""
import datetime
import json
import os
import re
import signal
import time

import harness
import switching_scenario

STAMP = re.compile(r"^\[(\d\d):(\d\d):(\d\d)\.(\d{3})\]")


def noticed_at(log_path, phrase):
    """Wall time (epoch seconds) of the first log line containing `phrase`, or None."""
    today = datetime.date.today()
    with open(log_path) as f:
        for line in f:
            m = STAMP.match(line)
            if m and phrase in line:
                h, mi, sec, ms = (int(g) for g in m.groups())
                return datetime.datetime(today.year, today.month, today.day, h, mi, sec, ms * 1000).timestamp()
    return None


def test(domain, tmp):
    path = harness.write_scenario(tmp, switching_scenario.text(duration="400.0"))
    proc = harness.start_run(path, tmp + "/out", domain, max_warp=20.0, extra=["--shared-domain"])
    harness.check(proc.poll() is None, "the run ended before the plant could be killed")
    time.sleep(1.0)
    with open(tmp + "/out/pids.json") as f:
        pids = json.load(f)
    os.kill(pids["sim_plant"], signal.SIGKILL)
    killed, killed_wall = time.monotonic(), time.time()
    output, _ = proc.communicate(timeout=120)
    noticed = time.monotonic() - killed
    harness.check(proc.returncode == 1, "run_scenario exited %d, expected 1:\n%s" % (proc.returncode, output))
    harness.check("plant lost" in output, "the launcher does not say 'plant lost':\n%s" % output)
    harness.check("did not stop by itself" not in output, "a process did not notice the dead plant:\n%s" % output)
    harness.check(noticed < 5.0, "the launcher took %.1f s to notice the dead plant" % noticed)
    delays = {}
    for name in pids:
        if name == "sim_plant":
            continue
        log = os.path.join(tmp, "out", "logs", name + ".log")
        at = noticed_at(log, "plant is lost") or noticed_at(log, "plant lost")
        harness.check(at is not None, "%s does not say that the plant is lost:\n%s" % (name, open(log).read()[-1500:]))
        delays[name] = at - killed_wall
    worst = max(delays.values())
    harness.check(worst < 1.0, "noticed the dead plant after (s): %s" % delays)
    with open(tmp + "/out/summary.json") as f:
        summary = json.load(f)
    harness.check("plant_lost" in summary and summary["status"] == "aborted" and not summary["recording"]["complete"],
                  "the partial summary does not say the plant was lost: %s" % {k: summary.get(k) for k in ("status", "plant_lost", "recording")})
    print("plant killed: %d processes noticed by themselves within %.2f s (%s); the launcher said 'plant lost' and "
          "exited 1 after %.2f s; partial summary: %s" % (len(delays), worst,
                                                          ", ".join("%s %.2f" % kv for kv in sorted(delays.items())),
                                                          noticed, summary["plant_lost"]))


if __name__ == "__main__":
    harness.main(test)
