"""Shared helpers of the distributed integration tests.

Every test launches the real processes through launch_scripts/run_scenario,
exactly as a user does, on loopback, in a DDS domain of its own (passed by
CTest), and checks that no process of its domain is left behind.
"""
import csv
import json
import os
import re
import signal
import subprocess
import sys
import tempfile
import time

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
RUN_SCENARIO = os.path.join(REPO, "launch_scripts", "run_scenario")
# The launch scripts' helpers (netns_lab, repro_common) are the tests' helpers too.
sys.path.insert(0, os.path.join(REPO, "launch_scripts"))
from repro_common import load_json  # noqa: E402  (None while the file is not there or half-written)
SCENARIOS = os.path.join(REPO, "scenarios")


class TestFailure(AssertionError):
    pass


def check(condition, message):
    if not condition:
        raise TestFailure(message)


def scenario_text(name="ch3_leader_follower.yaml", **replacements):
    """The text of a shipped scenario with `key: value` lines replaced (e.g. duration='200.0')."""
    with open(os.path.join(SCENARIOS, name)) as f:
        text = f.read()
    for key, value in replacements.items():
        pattern = re.compile(r"^(\s*)%s:.*$" % re.escape(key), re.M)
        if pattern.search(text):
            text = pattern.sub(lambda m: "%s%s: %s" % (m.group(1), key, value), text, count=1)
        else:  # add it under timing:
            text = text.replace("timing:\n", "timing:\n  %s: %s\n" % (key, value), 1)
    return text


def write_scenario(directory, text, filename="scenario.yaml"):
    path = os.path.join(directory, filename)
    with open(path, "w") as f:
        f.write(text)
    return path


def own_domain(domain, extra, probe):
    """Each test owns its DDS domain, so run_scenario need not listen 3 s for another run before each
    launch (--shared-domain); probe=True keeps that listen (the tests of it)."""
    if probe or domain == "auto" or "--shared-domain" in extra:
        return list(extra)
    return list(extra) + ["--shared-domain"]


def run(scenario_path, out_dir, domain, dds="cyclone", extra=(), timeout=900, probe=False):
    """Runs run_scenario; returns (exit status, summary dict or None, stderr+stdout)."""
    cmd = [sys.executable, RUN_SCENARIO, scenario_path, "--out", out_dir, "--domain", str(domain), "--dds", dds] + \
        own_domain(domain, extra, probe)
    proc = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)
    summary = None
    path = os.path.join(out_dir, "summary.json")
    if os.path.exists(path):
        with open(path) as f:
            summary = json.load(f)
    return proc.returncode, summary, proc.stdout + proc.stderr


def start_run(scenario_path, out_dir, domain, max_warp, extra=(), probe=False):
    """Starts run_scenario in the background; returns once the monitor records (the team runs).

    A lockstep run goes as fast as the machine allows, so a test that sends
    operator commands to it caps its pace (--max-warp, same numbers): the run
    must still be going when the commands arrive, however fast or loaded the
    machine is."""
    proc = subprocess.Popen([sys.executable, RUN_SCENARIO, scenario_path, "--out", out_dir, "--domain", str(domain),
                             "--max-warp", str(max_warp)] + own_domain(domain, extra, probe),
                            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    log = os.path.join(out_dir, "logs", "team_monitor.log")
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline and proc.poll() is None and \
            not (os.path.exists(log) and "recording" in open(log).read()):
        time.sleep(0.05)
    return proc


def wait_for_recorded_steps(proc, out_dir, steps, rows_per_step, timeout=60):
    """Waits until the monitor's streamed trajectory.csv (a header, then rows_per_step rows a step)
    holds `steps` steps while the run started by start_run goes on; fails the test otherwise."""
    trajectory = os.path.join(out_dir, "trajectory.csv")
    deadline = time.monotonic() + timeout
    recorded = 0
    while proc.poll() is None and time.monotonic() < deadline and recorded < steps:
        if os.path.exists(trajectory):
            with open(trajectory) as f:
                recorded = (sum(1 for _ in f) - 1) // rows_per_step
        time.sleep(0.005)
    if proc.poll() is not None:
        check(False, "the run ended before step %d was recorded:\n%s" % (steps, proc.communicate()[0]))
    check(recorded >= steps, "the monitor did not record step %d within %d s" % (steps, timeout))


def kill_and_finish(proc, out_dir, name, timeout=120):
    """SIGKILLs the run's process `name` (pids.json); run_scenario --restart must start it again
    (logging to logs/<name>_2.log) and the run end with exit 0. Returns (the launcher's output, that log)."""
    with open(os.path.join(out_dir, "pids.json")) as f:
        os.kill(json.load(f)[name], signal.SIGKILL)
    output, _ = proc.communicate(timeout=timeout)
    log_path = os.path.join(out_dir, "logs", name + "_2.log")
    new_log = open(log_path).read() if os.path.exists(log_path) else "(no log)"
    check(proc.returncode == 0, "the run with %s killed exited %d:\n%s\nrestarted process:\n%s"
          % (name, proc.returncode, output, new_log[-3000:]))
    check("%s killed by signal 9; restarting it with --rejoin" % name in output,
          "run_scenario did not say it restarted %s:\n%s" % (name, output))
    return output, new_log


def tool_command(domain, name, args):
    """The command line of the operator CLI build/bin/<name> (fault_inject, graph_switch) against `domain`."""
    return [os.path.join(os.environ["FDIR_BIN_DIR"], name), "--domain", str(domain)] + list(args)


def tool(domain, name, args, timeout=60):
    """Runs one operator CLI; returns the CompletedProcess."""
    return subprocess.run(tool_command(domain, name, args), capture_output=True, text=True, timeout=timeout)


def tools_at_once(domain, name, arg_lists, timeout=60):
    """Runs one CLI per argument list, all at the same time; CompletedProcess-like results in order."""
    procs = [subprocess.Popen(tool_command(domain, name, args), stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
             for args in arg_lists]
    results = []
    for args, proc in zip(arg_lists, procs):
        out, err = proc.communicate(timeout=timeout)
        results.append(subprocess.CompletedProcess(args, proc.returncode, out, err))
    return results


def processes_of_domain(domain):
    """PIDs of project processes started with --domain <domain> (none may survive a test)."""
    out = subprocess.run(["ps", "-eo", "pid,args"], capture_output=True, text=True).stdout
    pids = []
    for line in out.splitlines()[1:]:
        pid, _, args = line.strip().partition(" ")
        if re.search(r"(sim_plant|auv_agent|team_monitor|graph_switcher)\b", args) and \
                re.search(r"--domain %d(\s|$)" % domain, args):
            pids.append(int(pid))
    return pids


def assert_no_process_left(domain):
    time.sleep(0.2)
    left = processes_of_domain(domain)
    check(not left, "processes left behind in domain %d: %s" % (domain, left))


def read_trajectory(out_dir):
    """{vehicle id: list of row dicts} from trajectory.csv: numbers as floats, the per-actuator
    fault and FDI states (fault1.., fdi1..) as their words. A team of vehicles of different sizes
    leaves the columns a vehicle does not have empty (x4 of a three-state vehicle): those are
    left out of its rows."""
    rows = {}
    with open(os.path.join(out_dir, "trajectory.csv")) as f:
        for row in csv.DictReader(f):
            rows.setdefault(int(row["id"]), []).append(
                {k: (v if re.match(r"(fault|fdi)\d+$", k) else float(v)) for k, v in row.items() if v not in ("", None)})
    return rows


def figures(summary):
    """The numbers of a summary that must not depend on timing or backend."""
    keys = ("J", "final_consensus_error", "final_output_error", "steps")
    out = {k: summary[k] for k in keys}
    out.update({"J_" + k: v for k, v in summary["J_per_vehicle"].items()})
    return out


def main(test):
    """Runs test(domain, tmpdir) and prints a CTest-friendly verdict."""
    domain = int(sys.argv[1])
    with tempfile.TemporaryDirectory(prefix="fdir-it-") as tmp:
        try:
            test(domain, tmp)
        except TestFailure as e:
            print("FAILED: %s" % e)
            print_log_warnings(tmp)
            assert_quietly_clean(domain)
            print("0 passed, 1 failed")
            sys.exit(1)
        assert_no_process_left(domain)
    print("1 passed, 0 failed")


def print_log_warnings(tmp, per_file=12):
    """After a failure: the warnings and errors of every process log under tmp (the cause is in them,
    and tmp is removed afterwards)."""
    for root, _, files in sorted(os.walk(tmp)):
        if os.path.basename(root) != "logs":
            continue
        for name in sorted(files):
            try:
                lines = [l.rstrip() for l in open(os.path.join(root, name), errors="replace")
                         if "[warning]" in l or "[error]" in l or "[critical]" in l]
            except OSError:
                continue
            if lines:
                print("--- %s: %d warning/error line(s)%s" % (os.path.relpath(os.path.join(root, name), tmp), len(lines),
                                                           ", the last %d" % per_file if len(lines) > per_file else ""))
                print("\n".join(lines[-per_file:]))


def assert_quietly_clean(domain):
    for pid in processes_of_domain(domain):
        try:
            os.kill(pid, 9)
        except OSError:
            pass


def state_samples(out_dir):
    """{vehicle: {source: samples}} from each agent's end-of-run line "state samples taken per source"."""
    pattern = re.compile(r"vehicle (\d+): state samples taken per source \(id:count\)((?: \d+:\d+)*)")
    found = {}
    logs = os.path.join(out_dir, "logs")
    for name in sorted(os.listdir(logs)):
        if not name.startswith("auv_agent_"):
            continue
        with open(os.path.join(logs, name), errors="replace") as f:
            for line in f:
                m = pattern.search(line)
                if m:
                    found[int(m.group(1))] = {int(a): int(b) for a, b in (p.split(":") for p in m.group(2).split())}
    return found


def check_exo_heard_by_pinned_only(out_dir, exo, vehicles, pinned, steps):
    """Chapter 6: the exo node's state samples (one per step) reached the pinned vehicles and no other;
    the exo node published one per step to as many matched readers as there are pinned vehicles."""
    samples = state_samples(out_dir)
    check(sorted(samples) == sorted(vehicles), "sample counts logged by vehicles %s, expected %s" % (sorted(samples), vehicles))
    for v in vehicles:
        got = samples[v].get(exo, 0)
        want = steps if v in pinned else 0
        check(got == want, "vehicle %d took %d exo states, expected %d (pinned: %s)" % (v, got, want, pinned))
    with open(os.path.join(out_dir, "logs", "auv_agent_exo_%d.log" % exo), errors="replace") as f:
        text = f.read()
    check("published %d exo states to %d matched readers" % (steps, len(pinned)) in text,
          "the exo node's log does not say it published %d states to %d readers:\n%s" % (steps, len(pinned), text[-2000:]))
    return samples
