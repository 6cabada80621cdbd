"""The command line of the python launch scripts, with the conventions of the C++ binaries
(runtime/include/fdir/runtime/cli.h): --help exits 0, --version prints
"<name> (fdir_team) <version>" from the VERSION file at the repository root (the one CMake reads),
numbers are read strictly (an integer is decimal digits, a number is decimal with an optional
exponent: no hex, no blanks, no "1_000", no nan/inf), flags are never abbreviated, and every
refusal exits with kBadInput naming the flag.

The exit statuses have the names of runtime/include/fdir/runtime/exit_codes.h; keep the two in step.
"""
import argparse
import json
import math
import os
import re
import sys

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

kOk = 0            # done: the run ended, every run of a suite finished
kFailed = 1        # the run or a run of the suite failed
kBadInput = 2      # bad command line or scenario: nothing was started
kVehicleLost = 3   # run_scenario: the mission ended but a vehicle was lost
kNoAnswer = 3      # fault_inject, graph_switch: no server answered in time
kUncertified = 3   # fdir_design: no mode certified
kDeclaredLost = 4  # auv_agent: the plant declared this vehicle lost

MAX_VEHICLE_ID = 63  # vehicle ids are 0..63, as in runtime/cli.h
MAX_DOMAIN_ID = 232  # DDS domain ids are 0..232 (the RTPS port formula)
LOG_LEVELS = ("trace", "debug", "info", "warn", "error", "off")

_INTEGER = re.compile(r"[+-]?[0-9]+\Z")
_NUMBER = re.compile(r"[+-]?([0-9]+(\.[0-9]*)?|\.[0-9]+)([eE][+-]?[0-9]+)?\Z")
_HOST = re.compile(r"[A-Za-z0-9.-]{1,253}\Z")  # as transport/src/address.cc accepts a host


# What every run starts or asks (launch_scripts/run_scenario); graph_switcher (switching topologies) and
# fdir_design (chapter 5) are checked once the scenario says it needs them.
BINARIES = ("scenario_check", "domain_runs", "sim_plant", "auv_agent", "team_monitor")


def missing_binaries(directory, names=BINARIES):
    """The names in `names` that are not executables in `directory`."""
    return [n for n in names if not os.access(os.path.join(directory, n), os.X_OK)]


def installed_bin_dir():
    """The binaries of an installed copy (cmake --install writes launch_scripts/fdir_install.json
    beside the installed scripts: where P/bin is from there); None in a source tree."""
    here = os.path.dirname(os.path.abspath(__file__))
    try:
        with open(os.path.join(here, "fdir_install.json")) as f:
            return os.path.normpath(os.path.join(here, json.load(f)["bin"]))
    except (OSError, ValueError, KeyError, TypeError):
        return None


def find_bin_dir(explicit, search_path=False):
    """The folder of the binaries: `explicit` (--bin) exactly when given, else $FDIR_BIN_DIR, else
    the installed ones (an installed copy of the scripts), else <repo>/build/bin, else (search_path)
    a folder of PATH; None when none has BINARIES."""
    if explicit:
        return explicit if not missing_binaries(explicit) else None
    candidates = [os.environ.get("FDIR_BIN_DIR"), installed_bin_dir(), os.path.join(REPO, "build", "bin")]
    if search_path:
        candidates += os.environ.get("PATH", "").split(os.pathsep)
    for d in candidates:
        if d and not missing_binaries(d):
            return d
    return None


def check_bin_flag(parser, directory):
    """Refuses (through parser.error) a --bin folder that is missing or lacks BINARIES."""
    if directory is None:
        return
    if not os.path.isdir(directory):
        parser.error("argument --bin: %s is not a folder" % directory)
    missing = missing_binaries(directory)
    if missing:
        parser.error("argument --bin: %s has no %s (build first)" % (directory, ", ".join(missing)))


def version():
    """The project's version: the first line of VERSION."""
    with open(os.path.join(REPO, "VERSION")) as f:
        return f.readline().strip()


def version_line(name):
    return "%s (fdir_team) %s" % (name, version())


class _Parser(argparse.ArgumentParser):
    def error(self, message):
        self.print_usage(sys.stderr)
        self.exit(kBadInput, "%s: %s\n" % (self.prog, message))


def parser(name, doc):
    """An ArgumentParser with --version, no abbreviations, the module doc as its help."""
    p = _Parser(prog=name, description=doc, formatter_class=argparse.RawDescriptionHelpFormatter, allow_abbrev=False)
    p.add_argument("--version", action="version", version=version_line(name), help="print the version and exit")
    return p


def integer(lo, hi):
    """An argparse type: a decimal integer in [lo, hi]."""
    def parse(text):
        if not _INTEGER.match(text):
            raise argparse.ArgumentTypeError("'%s' is not an integer (decimal digits, in %d..%d)" % (text, lo, hi))
        value = int(text)
        if not lo <= value <= hi:
            raise argparse.ArgumentTypeError("%s is outside %d..%d" % (text, lo, hi))
        return value
    parse.__name__ = "integer"
    return parse


def number(positive=False, maximum=None):
    """An argparse type: a finite decimal number (with positive=True: > 0; with maximum: at most it)."""
    def parse(text):
        if not _NUMBER.match(text):
            raise argparse.ArgumentTypeError("'%s' is not a number" % text)
        value = float(text)
        if not math.isfinite(value):
            raise argparse.ArgumentTypeError("%s is not a finite number" % text)
        if positive and not value > 0:
            raise argparse.ArgumentTypeError("must be > 0, got %s" % text)
        if maximum is not None and value > maximum:
            raise argparse.ArgumentTypeError("must be at most %g, got %s" % (maximum, text))
        return value
    parse.__name__ = "number"
    return parse


def number_list(text):
    """An argparse type: "[a, b, ...]" of finite numbers, returned in the same YAML flow form."""
    inner = text.strip()
    if inner.startswith("[") and inner.endswith("]"):
        inner = inner[1:-1]
    items = [item.strip() for item in inner.split(",")]
    parse = number()
    try:
        values = [parse(item) for item in items]
    except argparse.ArgumentTypeError as e:
        raise argparse.ArgumentTypeError("'%s': expected a list of finite numbers like [0.01, 0.001] (%s)" % (text, e))
    return "[" + ", ".join(repr(v) for v in values) + "]"


def choice_list(valid):
    """An argparse type: comma-separated items, each one of `valid`; returns the set."""
    def parse(text):
        items = {item.strip() for item in text.split(",")}
        unknown = sorted(items - set(valid))
        if unknown:
            raise argparse.ArgumentTypeError("unknown %s (expected a comma-separated list of %s)"
                                             % (", ".join("'%s'" % u for u in unknown), ", ".join(sorted(valid))))
        return items
    parse.__name__ = "list"
    return parse


def host(text):
    """An argparse type: a host name or an IPv4 address, as the C++ --dds-interface/--dds-peer take it."""
    if not _HOST.match(text):
        raise argparse.ArgumentTypeError("'%s' is not a host name or an IPv4 address" % text)
    return text


def text(value):
    """An argparse type: any non-empty text."""
    if not value:
        raise argparse.ArgumentTypeError("empty value")
    return value


domain = integer(0, MAX_DOMAIN_ID)
domain.__name__ = "domain"
