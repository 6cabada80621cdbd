"""No tracked source outside tests/ starts a shell or hands text to one: no system(), popen(),
os.system, os.popen, shell=True, "sh -c" (issue 13). Programs are started directly (posix_spawn,
subprocess with an argument list), so no text from an input file can reach a shell."""
import os
import re
import subprocess
import sys

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))

FORBIDDEN = [
    (re.compile(r"(?<![A-Za-z0-9_])(std::|::)?system\s*\("), "system("),
    (re.compile(r"(?<![A-Za-z0-9_])popen\s*\("), "popen("),
    (re.compile(r"os\.(system|popen)\b"), "os.system/os.popen"),
    (re.compile(r"shell\s*=\s*True"), "shell=True"),
    (re.compile(r"""["']sh["']\s*,\s*["']-c["']|/bin/sh\s+-c"""), "sh -c"),
]
SOURCE_EXT = (".cc", ".cpp", ".h", ".hpp", ".c", ".py", ".sh", ".cmake", ".txt")


def tracked_sources():
    files = subprocess.run(["git", "-C", REPO, "ls-files", "-z"], capture_output=True, text=True, check=True).stdout
    for rel in filter(None, files.split("\0")):
        if rel.startswith("tests/"):
            continue
        path = os.path.join(REPO, rel)
        if not os.path.isfile(path):
            continue
        if rel.endswith(SOURCE_EXT) or os.path.basename(rel) == "CMakeLists.txt":
            yield rel, path
            continue
        with open(path, "rb") as f:
            if f.read(2) == b"#!":  # scripts without an extension (launch_scripts/run_scenario ...)
                yield rel, path


def main():
    hits, scanned = [], 0
    for rel, path in tracked_sources():
        scanned += 1
        with open(path, errors="replace") as f:
            for number, line in enumerate(f, 1):
                code = line.strip()
                if code.startswith(("//", "#", "*", "/*")) and not code.startswith("#include"):
                    continue  # prose in comments ("the virtual system (exact ZOH)") is not a call
                for pattern, what in FORBIDDEN:
                    if pattern.search(line):
                        hits.append("%s:%d: %s: %s" % (rel, number, what, line.strip()))
    if scanned < 50:
        print("FAIL: only %d tracked sources found under %s (is this a git checkout?)" % (scanned, REPO))
        return 1
    if hits:
        print("FAIL: shell entry points in tracked sources:\n" + "\n".join(hits))
        return 1
    print("ok: %d tracked sources, no system()/popen()/os.system/shell=True/sh -c" % scanned)
    return 0


if __name__ == "__main__":
    sys.exit(main())
