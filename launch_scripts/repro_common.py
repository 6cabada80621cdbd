"""Helpers shared by the reproduce_* suites: binaries, runs, summaries, number format, plots, and
the suite's progress and --resume (Suite)."""
import csv
import json
import math
import os
import subprocess
import time

import fdir_cli

REPO = fdir_cli.REPO
find_bin = fdir_cli.find_bin_dir


def run(cmd, log_path):
    """Runs cmd with its output in log_path; returns the exit status."""
    with open(log_path, "w") as log:
        return subprocess.run(cmd, stdout=log, stderr=subprocess.STDOUT).returncode


def load_json(path):
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, ValueError):
        return None


def load_summary(directory):
    return load_json(os.path.join(directory, "summary.json"))


def fmt(x):
    """Numbers as the thesis prints them: 3 significant digits, exponent for large values."""
    if x is None:
        return "–"
    if isinstance(x, str):
        return x
    if not math.isfinite(x):
        return "inf" if x > 0 else "nan"
    return f"{x:.3g}" if abs(x) < 1e4 else f"{x:.3e}".replace("e+0", "e+").replace("e+", "e")


def fmt_ratio(x):
    """A cost ratio J/J_A: four significant digits (the thesis prints 1.028), exponent when huge;
    a ratio within 5e-4 of 1 (but not 1) as 1 + 2.1e-08, so that its ordering stays visible."""
    if x is None or isinstance(x, str) or not math.isfinite(x) or abs(x) >= 1e4:
        return fmt(x)
    if x != 1 and abs(x - 1) < 5e-4:
        return f"1 {'+' if x > 1 else '−'} {abs(x - 1):.3g}"
    return f"{x:.4g}"


def columns(run_dir, names, every=20):
    """trajectory.csv -> ({id: {name: [values]}}, times), one sample per `every` steps per vehicle."""
    data, times = {}, {}
    with open(os.path.join(run_dir, "trajectory.csv")) as f:
        reader = csv.reader(f)
        header = next(reader)
        idx = {name: header.index(name) for name in names}
        t_col, id_col = header.index("t"), header.index("id")
        count = {}
        for rec in reader:
            vid = int(rec[id_col])
            k = count[vid] = count.get(vid, -1) + 1
            if k % every:
                continue
            times.setdefault(vid, []).append(float(rec[t_col]))
            series = data.setdefault(vid, {name: [] for name in names})
            for name in names:
                series[name].append(float(rec[idx[name]]))
    return data, (times[min(times)] if times else [])


def write_dat(path, times, data, name):
    ids = sorted(data)
    with open(path, "w") as f:
        f.write("# t " + " ".join(f"{name}_{i}" for i in ids) + "\n")
        for k, t in enumerate(times):
            f.write(f"{t} " + " ".join(repr(data[i][name][k]) if k < len(data[i][name]) else "nan" for i in ids) + "\n")
    return ids


def gq(text):
    """`text` as a single-quoted gnuplot string: ' doubled; control characters, ` and @ (gnuplot's
    command and macro substitutions) replaced by '?'. Same rule as fdir::monitor::GnuplotQuoted."""
    out = []
    for c in str(text):
        if c == "'":
            out.append("''")
        elif ord(c) < 0x20 or ord(c) == 0x7f or c in "`@":
            out.append("?")
        else:
            out.append(c)
    return "'" + "".join(out) + "'"


def gnuplot(script, cwd):
    """Runs gnuplot (no shell) inside `cwd`: scripts name their files relative to it, so no path is
    spliced into them; every title goes through gq()."""
    subprocess.run(["gnuplot"], input="\n".join(script), text=True, check=False, cwd=cwd,
                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)


def panel(dat, ids, title, ylabel, yrange=None, marks=()):
    """gnuplot lines of one multiplot panel: one curve per vehicle, vertical lines at `marks`.
    `dat` is read relative to the folder gnuplot() runs in (the PNG's folder)."""
    lines = [f"set title {gq(title)}", f"set ylabel {gq(ylabel)}", "unset arrow"]
    lines.append(f"set yrange [{float(yrange[0])!r}:{float(yrange[1])!r}]" if yrange else "set yrange [*:*]")
    for t in marks:
        t = float(t)  # from summary.json: a number, never text
        lines.append(f"set arrow from {t!r}, graph 0 to {t!r}, graph 1 nohead dt 3 lc rgb '#888888'")
    parts = [f"{gq(os.path.basename(dat))} using 1:{k + 2} with lines title {gq('leader' if vid == 0 else f'vehicle {int(vid)}')}"
             for k, vid in enumerate(ids)]
    lines.append("plot " + ", ".join(parts))
    return lines


class Suite:
    """The runs of one reproduce_* suite, one implementation for all of them: each run prints
    [k/N] with an estimate of the time left (the mean of the runs made so far times the runs
    left), and every finished run is recorded in OUT/suite_state.json with the settings of the
    suite. With resume=True a run recorded as finished (exit 0 or 3) whose summary.json is still
    there is not made again: its results are read from its folder, so the resumed suite writes the
    same tables. Failed runs are made again. A resume with other settings is refused."""

    STATE = "suite_state.json"

    def __init__(self, name, out_dir, total, settings, resume):
        self.name, self.total, self.settings = name, total, settings
        self.path = os.path.join(out_dir, self.STATE)
        self.rows, self.k, self.durations, self.last, self.to_skip = {}, 0, [], "", set()
        if resume:
            state = load_json(self.path)
            if state is not None and state.get("settings") != settings:
                raise ValueError("--resume: %s was made with %s, not %s (resume with the same flags, or use another --out)"
                                 % (out_dir, describe(state.get("settings")), describe(settings)))
            self.rows = (state or {}).get("rows", {})
        # Runs that a resume will skip: not counted in the time left.
        self.to_skip = {key for key, row in self.rows.items() if row.get("exit") in (0, 3)}

    def run(self, key, cmd, log_path, run_dir):
        """Makes run `key` (cmd, its output into log_path; results in run_dir) unless resumed and
        finished before; returns its exit status. Call line() after it."""
        self.k += 1
        self.to_skip.discard(key)
        done = self.rows.get(key)
        if done and done.get("exit") in (0, 3) and os.path.isfile(os.path.join(run_dir, "summary.json")):
            self.last = "finished before, skipped"
            return done["exit"]
        started = time.time()
        code = run(cmd, log_path)
        seconds = time.time() - started
        self.durations.append(seconds)
        self.rows[key] = {"exit": code, "seconds": round(seconds, 1)}
        self._save()
        self.last = "%.0f s" % seconds
        return code

    def line(self, text):
        """[k/N] text (this run's time; the time left)."""
        left = max(0, self.total - self.k - len(self.to_skip))
        if not left:
            eta = "no run left"
        elif self.durations:
            eta = "about %s left" % duration_text(left * sum(self.durations) / len(self.durations))
        else:
            eta = "time left known after the first run"
        print("[%*d/%d] %s (%s; %s)" % (len(str(self.total)), self.k, self.total, text, self.last, eta), flush=True)

    def _save(self):
        tmp = self.path + ".tmp"
        with open(tmp, "w") as f:
            json.dump({"suite": self.name, "settings": self.settings, "rows": self.rows}, f, indent=1, sort_keys=True)
        os.replace(tmp, self.path)


def describe(settings):
    return ", ".join("--%s %s" % (k.replace("_", "-"), v) for k, v in sorted((settings or {}).items())) or "no settings"


def duration_text(seconds):
    """12 s, 4 min, 1 h 05 min."""
    if seconds < 90:
        return "%.0f s" % seconds
    if seconds < 5400:
        return "%.0f min" % (seconds / 60)
    return "%d h %02d min" % (seconds // 3600, seconds % 3600 // 60)
