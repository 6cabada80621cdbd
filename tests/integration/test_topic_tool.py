"""Issue 16 part 1: fdir_topic list | echo | hz on a live team, over the project's transport, from a
Fast DDS and a Cyclone DDS participant (the team is mixed, so both vendors write). An unknown
topic is refused with exit 2 and the known topics listed."""
import json
import subprocess

import harness


def test(domain, tmp):
    path = harness.write_scenario(tmp, harness.scenario_text(duration="200.0"))
    out = tmp + "/out"
    proc = harness.start_run(path, out, domain, max_warp=20, extra=["--dds", "mixed", "--shared-domain"])
    try:
        with open(out + "/run.json") as f:
            run_id = json.load(f)["run_id"]  # what echo prints of every sample
        # Every tool at once (the team is paced, so all of them see it running).
        lists = [["list", "--json", "--vehicles", "6", "--wait", "4", "--dds", dds] for dds in ("fast", "cyclone")]
        # echo: every sample as JSON; vehicle 1 runs on Fast DDS, 2 on Cyclone (--dds mixed).
        echoes = (("fdir_state_1", "cyclone", "vehicle", 1), ("fdir_command_2", "fast", "vehicle", 2),
                  ("fdir_plant_truth", "fast", "n", 4), ("fdir_run_status", "cyclone", "state", 1),
                  ("fdir_telemetry", "cyclone", "m", 2), ("fdir_measurement_5", "fast", "vehicle", 5))
        results = harness.tools_at_once(domain, "fdir_topic", lists + [["echo", name, "--json", "--count", "2", "--dds", dds]
                                                                     for name, dds, _, _ in echoes])
        for dds, listed in zip(("fast", "cyclone"), results):
            harness.check(listed.returncode == 0, "list --dds %s: exit %d\n%s" % (dds, listed.returncode, listed.stderr))
            found = {t["topic"]: t for t in json.loads(listed.stdout)}
            for name, type_name in (("fdir_plant_truth", "fdir_msgs::PlantTruth"), ("fdir_telemetry", "fdir_msgs::Telemetry"),
                                    ("fdir_run_status", "fdir_msgs::RunStatus"), ("fdir_state_3", "fdir_msgs::VehicleState"),
                                    ("fdir_command_6", "fdir_msgs::Command"), ("fdir_measurement_1", "fdir_msgs::Measurement"),
                                    ("fdir_fdir_status_2", "fdir_msgs::FdirStatus")):
                harness.check(name in found and found[name]["type"] == type_name,
                              "list --dds %s: %s (%s) not listed: %s" % (dds, name, type_name, sorted(found)))
            harness.check(found["fdir_telemetry"]["writers"] == 7, "fdir_telemetry writers: %s" % found["fdir_telemetry"])
        for (name, dds, field, want), echo in zip(echoes, results[2:]):
            harness.check(echo.returncode == 0, "echo %s: exit %d\n%s" % (name, echo.returncode, echo.stderr))
            samples = [json.loads(line) for line in echo.stdout.splitlines()]
            harness.check(len(samples) == 2 and all(s[field] == want and s["run_id"] == run_id for s in samples),
                          "echo %s --dds %s: %s" % (name, dds, echo.stdout[:500]))
        truth, hz, bad, silent = harness.tools_at_once(domain, "fdir_topic", [
            ["echo", "fdir_plant_truth", "--json", "--count", "1"], ["hz", "fdir_plant_truth", "--json", "--count", "2", "--dds", "fast"],
            ["echo", "fdir_no_such_topic"], ["hz", "fdir_graph_state", "--timeout", "1"]])
        truth = [json.loads(line) for line in truth.stdout.splitlines()]
        harness.check(len(truth[0]["x"]) == 4 and len(truth[0]["u_applied"]) == 2, "arrays not cut to n, m: %s" % truth)
        reports = [json.loads(line) for line in hz.stdout.splitlines()]
        harness.check(hz.returncode == 0 and len(reports) == 2 and all(r["rate_hz"] > 0 for r in reports),
                      "hz: exit %d\n%s%s" % (hz.returncode, hz.stdout, hz.stderr))
        harness.check(bad.returncode == 2 and "fdir_state_<id>" in bad.stderr and "fdir_plant_truth" in bad.stderr,
                      "unknown topic: exit %d\n%s" % (bad.returncode, bad.stderr))
        harness.check(silent.returncode == 3 and "no writer" in silent.stderr, "no writer: exit %d\n%s" % (silent.returncode, silent.stderr))
    finally:
        output, _ = proc.communicate(timeout=300)
    harness.check(proc.returncode == 0, "the team did not finish cleanly beside fdir_topic: exit %d\n%s" % (proc.returncode, output))
    harness.assert_no_process_left(domain)
    print("list on both vendors, echo of six types, hz %.0f Hz, unknown topic refused" % reports[-1]["rate_hz"])


if __name__ == "__main__":
    harness.main(test)
