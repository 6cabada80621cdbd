"""Issue 16, ROS 2 naming and the vendors' own configuration, on a live mixed team.

A team started with --naming ros2 is read by a stock Cyclone DDS subscriber whose types come from
the ROS 2 message package alone (ros2/fdir_msgs/msg/*.msg -> the DDS IDL rosidl makes -> idlc):
topics rt/fdir_state_<id> and rt/fdir_plant_truth, types fdir_msgs::msg::dds_::VehicleState_ and
PlantTruth_, from a Fast DDS writer (vehicle 1) and a Cyclone DDS one (vehicle 2). Every field it
reads is the team's: the run id of run.json, n and m of the model, the state trajectory.csv records
for that step. Under the plain name nothing arrives.

The same run carries the user's vendor configuration: a Fast DDS XML default profile
(FASTRTPS_DEFAULT_PROFILES_FILE, with user data) reaches every Fast DDS participant, a
CYCLONEDDS_URI (tracing into files) is merged after the built-in configuration of every Cyclone DDS
one, and each participant carries its process's name (auv_agent_3, sim_plant, team_monitor).
--dds-log raises the vendors' logging. A malformed CYCLONEDDS_URI or profile file makes run_scenario
exit 2 with the vendor's reason, before anything starts."""
import glob
import json
import os
import subprocess
import sys

import harness

ECHO = os.path.join(os.path.dirname(os.environ["FDIR_BIN_DIR"]), "tests", "ros2", "fdir_ros2_echo")
# What a ROS 2 user gives Cyclone DDS to find a team that keeps to loopback.
LOOPBACK = ('<CycloneDDS><Domain id="any"><General><Interfaces><NetworkInterface address="127.0.0.1"/></Interfaces>'
            '<AllowMulticast>false</AllowMulticast></General><Discovery><ParticipantIndex>auto</ParticipantIndex>'
            '<MaxAutoParticipantIndex>100</MaxAutoParticipantIndex><Peers><Peer address="127.0.0.1"/></Peers>'
            '</Discovery></Domain></CycloneDDS>')
PROFILE = """<?xml version="1.0" encoding="UTF-8"?>
<profiles xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <participant profile_name="user_default" is_default_profile="true">
    <rtps><userData><value>%s</value></userData></rtps>
  </participant>
</profiles>
"""
USER_DATA = "fdirprofile"


def ros2_echo(domain, *args):
    """Starts fdir_ros2_echo with a loopback CYCLONEDDS_URI of its own; returns the Popen."""
    env = dict(os.environ, CYCLONEDDS_URI=LOOPBACK)
    env.pop("FASTRTPS_DEFAULT_PROFILES_FILE", None)
    return subprocess.Popen([ECHO, args[0], str(domain)] + [str(a) for a in args[1:]], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, env=env)


def finished(proc, timeout=60):
    out, err = proc.communicate(timeout=timeout)
    return proc.returncode, out, err


def test(domain, tmp):
    harness.check(os.access(ECHO, os.X_OK), "%s is not built (target fdir_ros2_echo)" % ECHO)
    path = harness.write_scenario(tmp, harness.scenario_text(duration="100.0"))
    out = tmp + "/out"
    profile = os.path.join(tmp, "profile.xml")
    with open(profile, "w") as f:
        f.write(PROFILE % ".".join("%02x" % ord(c) for c in USER_DATA))  # Fast DDS reads hex octets
    trace_dir = os.path.join(tmp, "cyclone_trace")
    os.makedirs(trace_dir)
    user_uri = ('<CycloneDDS><Domain id="any"><Tracing><Verbosity>config</Verbosity><OutputFile>%s/cdds.${CYCLONEDDS_PID}.log'
                '</OutputFile></Tracing></Domain></CycloneDDS>' % trace_dir)
    os.environ["FASTRTPS_DEFAULT_PROFILES_FILE"] = profile
    os.environ["CYCLONEDDS_URI"] = user_uri
    try:
        proc = harness.start_run(path, out, domain, max_warp=15, extra=["--dds", "mixed", "--naming", "ros2", "--shared-domain"])
    finally:
        del os.environ["FASTRTPS_DEFAULT_PROFILES_FILE"], os.environ["CYCLONEDDS_URI"]
    if proc.poll() is not None:
        harness.check(False, "the team did not start: exit %d\n%s" % (proc.returncode, proc.stdout.read()))
    try:
        with open(os.path.join(out, "run.json")) as f:
            run_id = json.load(f)["run_id"]
        # All at once: the stock subscribers on the ROS 2 names, one on the plain name, the participants.
        echoes = {topic: ros2_echo(domain, "echo", topic, type_name, 5, 20)
                  for topic, type_name in (("rt/fdir_state_1", "VehicleState"), ("rt/fdir_state_2", "VehicleState"),
                                           ("rt/fdir_plant_truth", "PlantTruth"))}
        plain = ros2_echo(domain, "echo", "fdir_state_2", "VehicleState", 1, 1.5)
        participants = ros2_echo(domain, "participants", 2)
        samples = {}
        for topic, echo in echoes.items():
            code, out_text, err = finished(echo)
            harness.check(code == 0, "stock subscriber on %s: exit %d\n%s" % (topic, code, err))
            samples[topic] = [json.loads(line) for line in out_text.splitlines()]
        code, out_text, _ = finished(plain)
        harness.check(code == 1 and not out_text, "the plain topic name was heard in ros2 naming:\n%s" % out_text)
        seen = [json.loads(line) for line in finished(participants)[1].splitlines()]
    finally:
        output, _ = proc.communicate(timeout=300)
    harness.check(proc.returncode == 0, "the team did not finish cleanly: exit %d\n%s" % (proc.returncode, output))

    # Every field read through the .msg-derived types is the team's.
    truth = harness.read_trajectory(out)
    for topic, vehicle in (("rt/fdir_state_1", 1), ("rt/fdir_state_2", 2)):
        for s in samples[topic]:
            # A follower shares no input (m = 0: only the leader carries u0).
            harness.check(s["vehicle"] == vehicle and s["run_id"] == run_id and s["n"] == 4 and s["m"] == 0 and len(s["x"]) == 4,
                          "%s: sample %s (run %s)" % (topic, s, run_id))
            harness.check(abs(s["t"] - 0.05 * s["step"]) < 1e-9, "%s: t %r at step %d" % (topic, s["t"], s["step"]))
            row = [r for r in truth[vehicle] if abs(r["t"] - s["t"]) < 1e-9]
            harness.check(len(row) == 1 and all(abs(row[0]["x%d" % (i + 1)] - s["x"][i]) <= 1e-9 * (1 + abs(s["x"][i])) for i in range(4)),
                          "%s: x at step %d is %s, trajectory.csv has %s" % (topic, s["step"], s["x"], row))
    for s in samples["rt/fdir_plant_truth"]:
        harness.check(s["run_id"] == run_id and s["n"] == 4 and s["m"] == 2 and 0 <= s["vehicle"] <= 6 and s["command_step"] <= s["step"],
                      "rt/fdir_plant_truth: sample %s" % s)

    # Participants named after their processes; the Fast DDS ones carry the profile's user data.
    names = {p["name"]: p["user_data"] for p in seen}
    want = ["sim_plant", "team_monitor"] + ["auv_agent_%d" % v for v in range(7)]
    harness.check(all(n in names for n in want), "participants seen: %s" % sorted(names))
    fast = ["team_monitor"] + ["auv_agent_%d" % v for v in (1, 3, 5)]
    cyclone = ["sim_plant"] + ["auv_agent_%d" % v for v in (0, 2, 4, 6)]
    harness.check(all(names[n] == USER_DATA for n in fast) and all(names[n] == "" for n in cyclone),
                  "the Fast DDS profile's user data: %s" % names)
    # CYCLONEDDS_URI merged after the built-in configuration: its tracing went into the user's files.
    traces = glob.glob(os.path.join(trace_dir, "cdds.*.log"))
    harness.check(len(traces) >= len(cyclone) and all("config:" in open(t).read() for t in traces[:len(cyclone)]),
                  "CYCLONEDDS_URI's tracing: %d files in %s" % (len(traces), trace_dir))

    # --dds-log raises the vendor's own logging (at info Cyclone DDS also says the configuration in force).
    quiet = harness.tool(domain, "fdir_topic", ["list", "--vehicles", "0", "--wait", "0.1", "--dds", "cyclone"])
    loud = harness.tool(domain, "fdir_topic", ["list", "--vehicles", "0", "--wait", "0.1", "--dds", "cyclone", "--dds-log", "info"])
    harness.check(quiet.returncode == 0 and loud.returncode == 0 and quiet.stderr == "" and "config: " in loud.stderr,
                  "--dds-log info: stderr %r, without: %r" % (loud.stderr[:300], quiet.stderr[:300]))

    # A malformed vendor configuration is refused with the vendor's reason; nothing starts.
    bad_xml = os.path.join(tmp, "bad.xml")
    with open(bad_xml, "w") as f:
        f.write("<CycloneDDS><Domain><General><NoSuchSetting>1</NoSuchSetting></General></Domain></CycloneDDS>")
    bad_profile = os.path.join(tmp, "bad_profile.xml")
    with open(bad_profile, "w") as f:
        f.write("<?xml version=\"1.0\"?><profiles><participant profile_name=\"p\"><rtps>")
    for variable, value, dds, reason in (("CYCLONEDDS_URI", "file://" + bad_xml, "cyclone", "NoSuchSetting: unknown element"),
                                         ("FASTRTPS_DEFAULT_PROFILES_FILE", bad_profile, "fast", "XMLPARSER")):
        env = dict(os.environ, **{variable: value})
        refused = subprocess.run([sys.executable, harness.RUN_SCENARIO, path, "--out", tmp + "/refused", "--domain", str(domain),
                                  "--dds", dds], capture_output=True, text=True, timeout=120, env=env)
        harness.check(refused.returncode == 2 and reason in refused.stderr and "nothing was started" in refused.stderr
                      and not os.path.exists(tmp + "/refused"),
                      "%s=%s: exit %d\n%s" % (variable, value, refused.returncode, refused.stderr[-800:]))
    harness.assert_no_process_left(domain)
    print("ros2 naming read by a stock subscriber from the .msg types (%d samples, Fast and Cyclone writers); "
          "%d participants named; profile and CYCLONEDDS_URI applied; bad configurations refused"
          % (sum(len(v) for v in samples.values()), len(names)))


if __name__ == "__main__":
    harness.main(test)
