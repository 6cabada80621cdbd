"""Realtime mode with a warp factor: 100 s of mission at warp 10 take about
10 s of wall time (5 ms per step: room for a loaded 2-core machine), and
deadline misses are counted and reported."""
import harness


def test(domain, tmp):
    path = harness.write_scenario(tmp, harness.scenario_text(duration="100.0"))
    rc, summary, log = harness.run(path, tmp + "/out", domain, extra=["--mode", "realtime", "--warp", "10"])
    harness.check(rc == 0, "run_scenario exited %d:\n%s" % (rc, log))
    harness.check(summary["mode"] == "realtime", "mode %s" % summary["mode"])
    harness.check(9.0 < summary["wall_seconds"] < 14.0, "100 s at warp 10 took %.2f s of wall time" % summary["wall_seconds"])
    harness.check(isinstance(summary["deadline_misses"], int), "deadline_misses missing")
    harness.check(summary["deadline_misses"] < 0.2 * 7 * 2001, "%d deadline misses" % summary["deadline_misses"])
    print("realtime: wall %.2f s, %d deadline misses" % (summary["wall_seconds"], summary["deadline_misses"]))


if __name__ == "__main__":
    harness.main(test)
