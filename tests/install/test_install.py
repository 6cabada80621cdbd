"""`cmake --install` and the CMake package (issue 16): installs the build tree into a temporary
prefix, builds a small project outside the repository with find_package(fdir_team) that calls the
installed design library (tests/install/consumer), runs it, and runs the installed launch scripts:
run_scenario --version and --help, finding the installed binaries (not the build tree's), and a
refused command line that only the installed processes can refuse (--check-flags).

    test_install.py BUILD_DIR CMAKE CXX_COMPILER
"""
import os
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))


def main(build_dir, cmake, cxx):
    failures = []

    def check(ok, what):
        if not ok:
            failures.append(what)
            print("FAIL: " + what)

    def run(argv, **kw):
        return subprocess.run(argv, capture_output=True, text=True, timeout=600, **kw)

    with open(os.path.join(REPO, "VERSION")) as f:
        version = f.readline().strip()
    with tempfile.TemporaryDirectory(prefix="fdir-install-") as tmp:
        prefix = os.path.join(tmp, "prefix")
        inst = run([cmake, "--install", build_dir, "--prefix", prefix])
        check(inst.returncode == 0, "cmake --install: exit %d\n%s" % (inst.returncode, inst.stderr[-2000:]))
        if failures:
            return 1
        share = os.path.join(prefix, "share", "fdir-team")
        for path in ["bin/sim_plant", "bin/auv_agent", "bin/team_monitor", "bin/fdir_topic", "bin/scenario_check",
                     "lib/libfdir_supervisor_free.a", "lib/libfdir_fdi.a", "include/fdir_team/supervisor_free/healthy_design.h",
                     "include/fdir_team/fdi/estimator_fdi.h", "lib/cmake/fdir_team/fdir_teamConfig.cmake",
                     "lib/cmake/fdir_team/fdir_teamConfigVersion.cmake", "share/fdir-team/LICENSE",
                     "share/fdir-team/scenarios/ch3_leader_follower.yaml", "share/fdir-team/launch_scripts/run_scenario",
                     "share/fdir-team/launch_scripts/fdir_cli.py"]:
            check(os.path.exists(os.path.join(prefix, path)), "not installed: %s" % path)

        # A project of its own: find_package(fdir_team), one design call.
        consumer = os.path.join(tmp, "consumer-build")
        conf = run([cmake, "-S", os.path.join(HERE, "consumer"), "-B", consumer, "-DCMAKE_PREFIX_PATH=" + prefix,
                    "-DCMAKE_CXX_COMPILER=" + cxx, "-DCMAKE_BUILD_TYPE=Release"])
        check(conf.returncode == 0, "consumer configure: exit %d\n%s" % (conf.returncode, conf.stderr[-2000:]))
        build = run([cmake, "--build", consumer])
        check(build.returncode == 0, "consumer build: exit %d\n%s%s" % (build.returncode, build.stdout[-2000:], build.stderr[-2000:]))
        if build.returncode == 0:
            design = run([os.path.join(consumer, "fdir_consumer")])
            check(design.returncode == 0 and "theorem_3_1 certified 1" in design.stdout,
                  "the consumer's design: exit %d\n%s%s" % (design.returncode, design.stdout, design.stderr))

        # The installed scripts, with neither the build tree nor FDIR_BIN_DIR in sight.
        env = {k: v for k, v in os.environ.items() if k != "FDIR_BIN_DIR"}
        env["PATH"] = os.pathsep.join(p for p in env.get("PATH", "").split(os.pathsep) if not p.startswith(os.path.abspath(build_dir)))
        rs = os.path.join(share, "launch_scripts", "run_scenario")
        v = run([sys.executable, rs, "--version"], env=env, cwd=tmp)
        check(v.returncode == 0 and v.stdout == "run_scenario (fdir_team) %s\n" % version, "installed run_scenario --version: %r" % v.stdout)
        linked = run([os.path.join(prefix, "bin", "run_scenario"), "--version"], env=env, cwd=tmp)
        check(linked.returncode == 0 and linked.stdout == v.stdout, "P/bin/run_scenario --version: %r %r" % (linked.stdout, linked.stderr))
        h = run([sys.executable, rs, "--help"], env=env, cwd=tmp)
        check(h.returncode == 0 and "run_scenario" in h.stdout, "installed run_scenario --help: exit %d" % h.returncode)
        found = run([sys.executable, "-c", "import fdir_cli; print(fdir_cli.find_bin_dir(None, search_path=True))"],
                    env=env, cwd=os.path.join(share, "launch_scripts"))
        check(found.stdout.strip() == os.path.join(prefix, "bin"), "the installed scripts find %r, not %s/bin" % (found.stdout, prefix))
        refused = run([sys.executable, rs, os.path.join(share, "scenarios", "ch3_leader_follower.yaml"), "--out", os.path.join(tmp, "out"),
                       "--mode", "realtime", "--warp", "0.0001"], env=env, cwd=tmp)
        check(refused.returncode == 2 and "refuses its command line" in refused.stderr and "timing.warp" in refused.stderr
              and not os.path.exists(os.path.join(tmp, "out")),
              "installed run_scenario with a bad --warp: exit %d\n%s" % (refused.returncode, refused.stderr[-1000:]))
    print("%d failure(s)" % len(failures) if failures else "installed, found by find_package, design called, scripts find the installed binaries")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main(*sys.argv[1:4]))
