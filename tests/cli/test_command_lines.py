"""Every binary in build/bin and every launch script answers --help (exit 0) and --version (exit 0,
"<name> (fdir_team) <VERSION>", the same version everywhere), refuses a malformed number, an
unknown flag and a flag it does not use with exit 2 naming the flag, and run_scenario refuses
bad values of the flags it passes on before anything starts.

    test_command_lines.py BIN_DIR

GoogleTest binaries (*_test, *_tests) in BIN_DIR are skipped: their --help is GoogleTest's.
Nothing here starts a team: every refused command line exits while parsing.
"""
import os
import subprocess
import sys

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SCENARIO = os.path.join(REPO, "scenarios", "ch3_leader_follower.yaml")
with open(os.path.join(REPO, "VERSION")) as f:
    VERSION = f.readline().strip()

# The programs a full build puts in build/bin (a missing one is a failure: the test would not see it).
PROGRAMS = ["sim_plant", "auv_agent", "team_monitor", "graph_switcher", "fault_inject", "graph_switch", "domain_runs", "fdir_design",
            "scenario_check", "hls_baseline", "design_bench", "fdi_bench", "transport_echo", "transport_discovery_check", "fdir_topic"]
SCRIPTS = ["launch_scripts/run_scenario", "launch_scripts/reproduce_ch3", "launch_scripts/reproduce_ch4", "launch_scripts/reproduce_ch5",
           "bench/run_benchmarks", "launch_scripts/reproduce_ch6", "launch_scripts/build", "launch_scripts/install_deps"]

# For each program taking numbers: a command line that is valid but for the flag under test
# (so the refusal can only come from that flag). A valid run of these would start a process that
# waits for a team: the test only ever passes malformed values.
BASE = {
    "sim_plant": ["--scenario", SCENARIO],
    "auv_agent": ["--scenario", SCENARIO, "--vehicle", "1"],
    "team_monitor": ["--scenario", SCENARIO, "--out", "/nonexistent-out"],
    "graph_switcher": ["--scenario", SCENARIO],
    "fault_inject": ["--vehicle", "1", "--actuator", "1", "--type", "outage"],
    "graph_switch": ["--graph", "G1"],
    "domain_runs": [],
    "transport_discovery_check": [],
    "fdir_topic": ["list", "--wait", "0.1"],
    "launch_scripts/run_scenario": [SCENARIO, "--out", "/nonexistent-out"],
    "launch_scripts/reproduce_ch3": ["--out", "/nonexistent-out"],
    "launch_scripts/reproduce_ch4": ["--out", "/nonexistent-out"],
    "launch_scripts/reproduce_ch5": ["--out", "/nonexistent-out"],
    "bench/run_benchmarks": [],
    "launch_scripts/reproduce_ch6": ["--out", "/nonexistent-out"],
}
# Valid command lines of the others, for the unknown-flag check (a missing required flag would
# otherwise be reported first).
VALID = dict(BASE, **{
    "fdir_design": [SCENARIO], "scenario_check": [SCENARIO], "hls_baseline": ["--scenario", SCENARIO, "--out", "/nonexistent-out"],
    "design_bench": ["1", "--no-ch5"], "fdi_bench": ["--hours", "0.001", "--seeds", "1"], "transport_echo": ["fast", "1"],
    "launch_scripts/reproduce_ch3": ["--out", "/nonexistent-out", "--tables-only"],
})
MALFORMED_INTEGERS = ["", "0x10", "1e3", "12abc", " 5", "1_0", "233", "-1"]

failures = []


def check(condition, message):
    if not condition:
        failures.append(message)
        print("FAIL: " + message)


def run(argv):
    """(exit status, stdout, stderr) of argv, which must end within 30 s."""
    cmd = ([sys.executable] if argv[0].endswith(("run_scenario", "reproduce_ch3", "reproduce_ch4", "reproduce_ch5", "run_benchmarks",
                                         "reproduce_ch6"))
           else []) + argv
    try:
        p = subprocess.run(cmd, capture_output=True, text=True, timeout=30, stdin=subprocess.DEVNULL)
    except subprocess.TimeoutExpired:
        return None, "", "timed out"
    return p.returncode, p.stdout, p.stderr


def path_of(name, bin_dir):
    return os.path.join(REPO, name) if "/" in name else os.path.join(bin_dir, name)


def refused(name, bin_dir, args, flag):
    argv = [path_of(name, bin_dir)] + args
    rc, out, err = run(argv)
    check(rc == 2, "%s: exit %s, expected 2 (bad input)\n%s%s" % (" ".join(repr(a) for a in [name] + args), rc, out, err))
    check(flag in err, "%s: the error does not name %s:\n%s" % (" ".join(repr(a) for a in [name] + args), flag, err))


def main(bin_dir):
    found = sorted(f for f in os.listdir(bin_dir) if os.access(os.path.join(bin_dir, f), os.X_OK)
                   and os.path.isfile(os.path.join(bin_dir, f)))
    programs = [f for f in found if not f.endswith(("_test", "_tests"))]
    for p in PROGRAMS:
        check(p in programs, "%s is not in %s (build every target)" % (p, bin_dir))
    versions = set()
    for name in programs + SCRIPTS:
        base = os.path.basename(name)
        rc, out, err = run([path_of(name, bin_dir), "--help"])
        check(rc == 0 and out.strip(), "%s --help: exit %s, stdout %r, stderr %r" % (name, rc, out[:200], err[:200]))
        check(base in out, "%s --help does not name the tool:\n%s" % (name, out[:300]))
        rc, out, err = run([path_of(name, bin_dir), "--version"])
        check(rc == 0, "%s --version: exit %s %s" % (name, rc, err))
        check(out == "%s (fdir_team) %s\n" % (base, VERSION), "%s --version printed %r" % (name, out))
        versions.add(out.strip().rsplit(" ", 1)[-1])
        rc, out, err = run([path_of(name, bin_dir)] + VALID.get(name, []) + ["--no-such-flag"])
        check(rc == 2 and "--no-such-flag" in err, "%s --no-such-flag: exit %s %s" % (name, rc, err))
    check(versions == {VERSION}, "versions differ: %s (VERSION says %s)" % (sorted(versions), VERSION))

    # Malformed numbers, named in the refusal.
    for name, base in BASE.items():
        for bad in MALFORMED_INTEGERS:
            refused(name, bin_dir, base + ["--domain", bad], "--domain")
    for name in ("auv_agent", "fault_inject"):
        args = [a for a in BASE[name]]
        i = args.index("--vehicle")
        for bad in ["", "0x1", "1e0", "64", "-1", "1.0", "2x"]:
            refused(name, bin_dir, args[:i] + args[i + 2:] + ["--vehicle", bad], "--vehicle")
    for bad in ["", "0x1", "1e0", "64", "2x"]:
        refused("fdir_design", bin_dir, [SCENARIO, "--vehicle", bad], "--vehicle")
    for name in ("sim_plant", "auv_agent", "launch_scripts/run_scenario"):
        for bad in ["", "nan", "inf", "0", "-2", "0x10", "1e999", "2x"]:
            refused(name, bin_dir, BASE[name] + ["--warp", bad], "--warp")
            refused(name, bin_dir, BASE[name] + ["--max-warp", bad], "--max-warp")
    for name in ("fault_inject", "graph_switch"):
        for bad in ["", "nan", "0", "-1", "0x10", "3s"]:
            refused(name, bin_dir, BASE[name] + ["--timeout", bad], "--timeout")
        for bad in ["", "0x10", "1.5.2", "t+1"]:
            refused(name, bin_dir, BASE[name] + ["--at", bad], "--at")
    for bad in ["", "0", "7", "x"]:
        refused("fault_inject", bin_dir, ["--vehicle", "1", "--type", "outage", "--actuator", bad], "--actuator")
    refused("fdi_bench", bin_dir, ["--hours", "inf"], "--hours")
    refused("fdi_bench", bin_dir, ["--seeds", "0x3"], "--seeds")
    refused("design_bench", bin_dir, ["0x5"], "RUNS")
    refused("transport_echo", bin_dir, ["fast", "1e3"], "DOMAIN")
    refused("transport_discovery_check", bin_dir, ["--count", "2", "--id", "2"], "--id")
    refused("bench/run_benchmarks", bin_dir, ["--duration", "nan"], "--duration")
    refused("bench/run_benchmarks", bin_dir, ["--fdi-hours", "-1"], "--fdi-hours")
    refused("launch_scripts/reproduce_ch3", bin_dir, ["--noise", "[0.01, nan]"], "--noise")
    refused("launch_scripts/reproduce_ch3", bin_dir, ["--rows", "A,Z"], "--rows")

    # Flags a tool does not use are refused, not ignored.
    for name, args in [("fault_inject", BASE["fault_inject"] + ["--mode", "lockstep"]),
                       ("fault_inject", BASE["fault_inject"] + ["--scenario", SCENARIO]),
                       ("fault_inject", BASE["fault_inject"] + ["--log-level", "info"]),
                       ("graph_switch", BASE["graph_switch"] + ["--warp", "2"]),
                       ("hls_baseline", ["--scenario", SCENARIO, "--out", "/nonexistent-out", "--domain", "1"]),
                       ("fdir_design", [SCENARIO, "--domain", "1"]),
                       ("scenario_check", [SCENARIO, "--mode", "lockstep"]),
                       ("sim_plant", BASE["sim_plant"] + ["--vehicle", "1"]),
                       ("launch_scripts/run_scenario", BASE["launch_scripts/run_scenario"] + ["--vehicle", "1"])]:
        refused(name, bin_dir, args, "--" + args[-2].lstrip("-"))
    refused("launch_scripts/run_scenario", bin_dir, BASE["launch_scripts/run_scenario"] + ["--dom", "1"], "--dom")

    # run_scenario checks what it passes on before anything starts.
    rs = "launch_scripts/run_scenario"
    for bad in ["loud", "", "INFO"]:
        refused(rs, bin_dir, BASE[rs] + ["--log-level", bad], "--log-level")
    for bad in ["nan", "-1", "0", "inf", "", "10s"]:
        refused(rs, bin_dir, BASE[rs] + ["--timeout", bad], "--timeout")
    refused(rs, bin_dir, BASE[rs] + ["--bin", os.path.join(REPO, "scenarios")], "--bin")
    refused(rs, bin_dir, BASE[rs] + ["--bin", "/nonexistent-bin"], "--bin")
    refused(rs, bin_dir, BASE[rs] + ["--dds-peer", "a;b"], "--dds-peer")
    refused(rs, bin_dir, BASE[rs] + ["--dds", "opensplice"], "--dds")
    refused(rs, bin_dir, BASE[rs] + ["--naming", "ros"], "--naming")
    refused(rs, bin_dir, BASE[rs] + ["--dds-log", "loud"], "--dds-log")
    # A value only the processes refuse (timing.warp is at least 0.001): refused by the launcher
    # before any process starts, in the processes' words (--check-flags).
    refused(rs, bin_dir, BASE[rs] + ["--mode", "realtime", "--warp", "0.0001"], "--warp")
    for name in ("sim_plant", "auv_agent", "team_monitor", "graph_switcher", "fdir_topic"):
        refused(name, bin_dir, BASE[name] + ["--naming", "ros"], "--naming")
        refused(name, bin_dir, BASE[name] + ["--dds-log", "loud"], "--dds-log")
    check(not os.path.exists("/nonexistent-out"), "a refused run created its --out folder")

    print("%d failure(s)" % len(failures) if failures else "all command lines behave")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1]))
