"""The reproduce_* suites' progress and --resume (launch_scripts/repro_common.py Suite, the one
implementation they share), with stand-in runs that count how often they are made: [k/N] and the
time left on every line; a resumed suite makes only the runs that did not finish (a failed one, a
new one, one whose summary.json is gone) and reads the others' results as they were; a resume
with other settings is refused. Starts no team.

    test_suite_resume.py
"""
import contextlib
import io
import json
import os
import sys
import tempfile

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(REPO, "launch_scripts"))
import repro_common as common  # noqa: E402

# A stand-in run: counts itself in its folder, writes summary.json unless told to fail.
RUN = ("import json, os, sys; d = sys.argv[1]; n = os.path.join(d, 'made');"
       "c = int(open(n).read()) + 1 if os.path.exists(n) else 1; open(n, 'w').write(str(c));"
       "fail = sys.argv[2] == 'fail';"
       "fail or json.dump({'J': float(len(d))}, open(os.path.join(d, 'summary.json'), 'w'));"
       "sys.exit(1 if fail else 0)")


def suite_pass(out, keys, resume, failing=(), settings=None):
    """Runs the suite once; returns (printed lines, {key: exit}, {key: J read from the folder})."""
    buf = io.StringIO()
    codes, js = {}, {}
    with contextlib.redirect_stdout(buf):
        suite = common.Suite("test", out, len(keys), settings or {"dds": "cyclone"}, resume)
        for key in keys:
            run_dir = os.path.join(out, "runs", key)
            os.makedirs(run_dir, exist_ok=True)
            codes[key] = suite.run(key, [sys.executable, "-c", RUN, run_dir, "fail" if key in failing else "ok"],
                                   os.path.join(run_dir, "log"), run_dir)
            summary = common.load_summary(run_dir)
            js[key] = summary["J"] if summary and codes[key] == 0 else None
            suite.line("%s exit %d" % (key, codes[key]))
    return buf.getvalue().splitlines(), codes, js


def made(out, key):
    return int(open(os.path.join(out, "runs", key, "made")).read())


def main():
    failures = []

    def check(ok, what):
        if not ok:
            failures.append(what)
            print("FAIL: " + what)

    with tempfile.TemporaryDirectory() as out:
        lines, codes, first = suite_pass(out, ["a", "b", "c"], resume=False, failing={"b"})
        check([line.split("]")[0] + "]" for line in lines] == ["[1/3]", "[2/3]", "[3/3]"], "k/N: %s" % lines)
        check("left" in lines[0] and "left" in lines[1] and "no run left" in lines[2], "time left: %s" % lines)
        check(codes == {"a": 0, "b": 1, "c": 0}, "exits: %s" % codes)
        state = json.load(open(os.path.join(out, common.Suite.STATE)))
        check(sorted(state["rows"]) == ["a", "b", "c"] and state["rows"]["b"]["exit"] == 1, "state: %s" % state)

        os.remove(os.path.join(out, "runs", "c", "summary.json"))
        lines, codes, again = suite_pass(out, ["a", "b", "c", "d"], resume=True)
        check(made(out, "a") == 1, "a finished run was made again on --resume")
        check(made(out, "b") == 2 and made(out, "c") == 2 and made(out, "d") == 1,
              "failed, results-lost and new runs: made %s" % [made(out, k) for k in "bcd"])
        check("skipped" in lines[0] and lines[0].startswith("[1/4]"), "the skipped run's line: %s" % lines[0])
        check(again["a"] == first["a"] and codes == {"a": 0, "b": 0, "c": 0, "d": 0}, "resumed results: %s %s" % (again, codes))

        lines, codes, third = suite_pass(out, ["a", "b", "c", "d"], resume=True)
        check(all(made(out, k) == n for k, n in zip("abcd", (1, 2, 2, 1))) and third == again,
              "a second resume made runs again: %s" % [made(out, k) for k in "abcd"])
        check(all("skipped" in line for line in lines), "second resume: %s" % lines)

        try:
            suite_pass(out, ["a"], resume=True, settings={"dds": "fast"})
            check(False, "a resume with other settings was accepted")
        except ValueError as e:
            check("--dds cyclone" in str(e) and "--dds fast" in str(e), "the refusal does not say the settings: %s" % e)
        lines, _, _ = suite_pass(out, ["a"], resume=False)
        check(made(out, "a") == 2, "without --resume a finished run is made again")
    print("%d failure(s)" % len(failures) if failures else "progress and --resume behave")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
