"""Chapter 4 through the runtime on a scenario issue 10 does not name, compared with an independent
implementation of the same procedures (tests/integration/ch4_reference.py: numpy/scipy/cvxopt,
written from docs/design/ch4.md, not from the C++ code).

The scenario (scenarios/ch4/independent_check.yaml): four followers on another graph (the leader
pins follower 3 only, d0* = 1; a directed cycle 1 -> 2 -> 4 -> 1 fed by 3), another reference and
current (seed 7), and other faults: follower 1's aft-port thruster stuck at 2.0 (compensated
through its fore-port twin), follower 4's fore-starboard thruster out and its aft-port one at 60 %,
at 12 s, reported by the oracle 3 s later. 30 s, lockstep, a mixed Cyclone/Fast team.

1. The run: both faulty followers re-design at the report step, certified.
2. The healthy design H1-H8: the reference's own (its gamma_min from its own bisection) against
   what fdir_design prints; then, at the runtime's gamma, P, K_1, u_0M, c_0, the layer width and
   the H8 margins, the sampled-data radii and the period limit.
3. The re-designs R1-R10: the reference solves its own LMI on cvxopt. The gains need not be equal
   (twin thrusters make the allocation non-unique), so what is compared is what the certificate
   claims: alpha, gamma_f, V*, B_r K_2r and B_r u^C, and for the runtime's gains, recomputed here:
   the invariance of V* (4.47), the matching (4.44), the stuck compensation (4.36), the closed-loop
   abscissa, and the H-inf norm from the current to xi against gamma_f.
4. The lockstep closed loop simulated here with the runtime's gains (fdir_design's) must give
   trajectory.csv (every state, command, applied input, tracking error, feedback part) and J; the
   same reference with the re-design one step late, or without it, is far away (it discriminates).
5. The whole loop with the reference's own gains (its gamma, its LMI solution): J within 1 %.
Prints the table of docs/design/ch4.md §12.
"""
import os
import sys


def _with_the_reference_modules():
    """CMake's Python may be another interpreter (e.g. pyenv) than the Debian one that
    launch_scripts/install_deps installs numpy, scipy, cvxopt and PyYAML for: re-run under it."""
    try:
        import numpy, scipy, cvxopt, yaml  # noqa: F401
    except ImportError as e:
        system = "/usr/bin/python3"
        if os.path.exists(system) and os.path.realpath(sys.executable) != os.path.realpath(system):
            os.execv(system, [system] + sys.argv)
        raise SystemExit("test_ch4_independent_check: %s (install python3-numpy python3-scipy python3-cvxopt "
                         "python3-yaml: launch_scripts/install_deps)" % e)


_with_the_reference_modules()

import json  # noqa: E402
import subprocess  # noqa: E402

import numpy as np  # noqa: E402

import ch4_reference as ref  # noqa: E402
import harness  # noqa: E402

SCENARIO = os.path.join(harness.SCENARIOS, "ch4", "independent_check.yaml")
FAULTY = (1, 4)


class Table:
    """Rows of (quantity, runtime, reference, difference, tolerance); every row is a check."""

    def __init__(self):
        self.rows = []

    def close(self, what, runtime, reference, tol, relative=False):
        runtime, reference = np.asarray(runtime, dtype=float), np.asarray(reference, dtype=float)
        diff = float(np.max(np.abs(runtime - reference)))
        if relative:
            diff /= max(float(np.max(np.abs(reference))), 1e-300)
        self.rows.append((what, self.fmt(runtime), self.fmt(reference), "%.1e%s" % (diff, " rel" if relative else ""),
                          "%.0e" % tol))
        harness.check(diff <= tol, "%s: runtime %s, reference %s, |diff| %.3g > %.1g" % (what, runtime, reference, diff, tol))

    def holds(self, what, runtime, reference, ok, claim):
        self.rows.append((what, self.fmt(runtime), self.fmt(reference), "", claim))
        harness.check(ok, "%s: runtime %s, reference %s: %s does not hold" % (what, runtime, reference, claim))

    @staticmethod
    def fmt(v):
        v = np.asarray(v, dtype=float)
        if v.size == 1:
            return "%.10g" % float(v)
        return "[" + ", ".join("%.6g" % x for x in v.flatten()[:5]) + (", ..." if v.size > 5 else "") + "]"

    def print(self):
        print("| quantity | runtime | reference | difference | tolerance |")
        print("|---|---|---|---|---|")
        for r in self.rows:
            print("| %s |" % " | ".join(r))


def design_json(args):
    r = subprocess.run([os.path.join(os.environ["FDIR_BIN_DIR"], "fdir_design")] + args + ["--json"],
                       capture_output=True, text=True, timeout=120)
    harness.check(r.returncode == 0, "fdir_design %s exited %d: %s" % (args, r.returncode, r.stdout[-400:] + r.stderr))
    return json.loads(r.stdout.strip().splitlines()[-1])


def trajectory_arrays(rows):
    cols = lambda name: np.array([[r["%s%d" % (name, k)] for k in range(1, 5)] for r in rows])
    return {"t": np.array([r["t"] for r in rows]), "x": cols("x"), "u": cols("u"), "xi": cols("e"),
            "u_applied": cols("u_applied"), "u_fb": cols("u_feedback")}


def test(domain, tmp):
    team = ref.Team.from_scenario(SCENARIO)
    table = Table()
    # 1. Through the runtime.
    rc, summary, log = harness.run(SCENARIO, tmp + "/run", domain, dds="mixed")
    harness.check(rc == 0, "the scenario exited %d:\n%s" % (rc, log[-2000:]))
    recs = sorted(summary["reconfigurations"], key=lambda e: e["vehicle"])
    t_r = min(f[0] for f in team.faults[FAULTY[0]]) + team.delay
    harness.check([e["vehicle"] for e in recs] == list(FAULTY) and all(e["status"] == "certified" for e in recs)
                  and all(abs(e["t_reconfigured"] - t_r) < 1e-9 for e in recs),
                  "expected certified re-designs of followers %s at %g s, got %s" % (FAULTY, t_r, recs))

    # 2. H1-H8.
    run = design_json([SCENARIO])["healthy"]
    own = ref.healthy_design(team)
    at = ref.healthy_design(team, gamma=run["gamma"])
    table.close("L22 (H1)", run["L22"], at["L22"], 0.0)
    table.close("d0*, lambda_m (H1)", [run["d0_star"], run["lambda_m"]], [at["d0"], at["lambda_m"]], 1e-12, True)
    table.close("c_2i (H2)", run["c2"], own["c2"], 1e-12, True)
    table.close("c_3, c_1, 1/c_4 (H2, H3)", [run["c3"], run["c1"], run["c4_inv"]], [own["c3"], own["c1"], own["c4_inv"]],
                1e-12, True)
    # The runtime bisects gamma_min to 1e-3 (geometric) and keeps the feasible end; the reference to 1e-7.
    table.close("gamma_min (H4)", run["gamma_min"], own["gamma_min"], 1.5e-3, True)
    harness.check(run["gamma_min"] >= own["gamma_min"] * (1 - 1e-7),
                  "the runtime's gamma_min %.9g is below the reference's boundary %.9g" % (run["gamma_min"], own["gamma_min"]))
    table.close("gamma = 1.5 gamma_min", run["gamma"], own["gamma"], 1.5e-3, True)
    table.close("P at the runtime's gamma (H4)", run["P"], at["P"], 1e-9, True)
    table.close("K_1 (H5)", run["K1"], at["K1"], 1e-9, True)
    table.close("u_0M (H6)", run["u0_bound"], at["u0M"], 1e-9, True)
    table.close("c_i0 (H7)", run["c0"], at["c0"], 1e-9, True)
    table.close("layer width phi", run["layer_width"], at["phi"], 1e-9, True)
    cert = run["certificate"]
    table.close("(4.24) max eig (H8)", cert["riccati_inequality_max_eig"], at["riccati_max_eig"], 1e-9)
    table.close("max Re A + B K_1 (H8)", cert["xi_loop_max_real"], at["xi_loop_max_real"], 1e-9)
    table.close("max Re auxiliary loop (H8)", cert["auxiliary_loop_max_real"], at["auxiliary_loop_max_real"], 1e-9)
    table.close("L22 c_0 - d0* u_0M margin (H7)", cert["l22_margin"], at["l22_margin"], 1e-9)
    radii = ref.sampled_radii(team, at, team.h)
    table.close("sampled radii xi, aux, layer at h", [run["sampled"][k] for k in ("xi_loop_radius", "auxiliary_radius", "layer_radius")],
                [radii[k] for k in ("xi", "auxiliary", "layer")], 1e-12)
    table.close("sampled-data limit of h", run["max_control_period"], ref.max_control_period(team, at), 2e-3, True)

    # 3. R1-R10 of each faulty follower.
    gains = {"K": np.array(run["K"]), "K1": np.array(run["K1"]), "c2": np.array(run["c2"]), "c0": np.array(run["c0"]),
             "phi": run["layer_width"]}
    gains["K0"], gains["F0"] = ref.leader_law(team, gains["K1"])
    own_gains = {k: own[k] for k in ("K", "K1", "c2", "c0", "phi", "K0", "F0")}  # at its own gamma
    runtime_laws, own_laws = {}, {}
    normB = float(np.linalg.norm(team.B, 2))
    for v in FAULTY:
        j = design_json([SCENARIO, "--vehicle", str(v)])["reconfiguration"]
        mine = ref.reconfiguration(team, at, team.faults[v])
        own_rec = ref.reconfiguration(team, own, team.faults[v])
        harness.check(mine["sdp_status"] == "optimal", "follower %d: cvxopt ended with %s" % (v, mine["sdp_status"]))
        harness.check(j["working"] == mine["working"] and j["stuck"] == mine["stuck"] and j["v_star_dimensions"][-1] == mine["nu"],
                      "follower %d: working %s/%s, stuck %s/%s, dim V* %s/%d" % (v, j["working"], mine["working"], j["stuck"],
                                                                              mine["stuck"], j["v_star_dimensions"], mine["nu"]))
        K1r, K2r, uC = np.array(j["K1r"]), np.array(j["K2r"]), np.array(j["uC"])
        theirs = ref.certificate(team, mine, K1r, K2r, uC)
        table.close("f%d: alpha (R7)" % v, j["alpha"], mine["alpha"], 1e-5, True)
        table.close("f%d: gamma_f (R8)" % v, j["gamma_f"], mine["gamma_f"], 1e-5, True)
        table.close("f%d: B_r K_2r (R5)" % v, mine["Br"] @ K2r, mine["Br"] @ mine["K2r"], 1e-9 * normB)
        table.close("f%d: B_r u^C (R6)" % v, mine["Br"] @ uC, mine["Br"] @ mine["uC"], 1e-9 * normB)
        table.close("f%d: max Re A + B_r K_1r (R9)" % v, j["closed_loop_max_real"], theirs["closed_loop_max_real"], 1e-9)
        table.close("f%d: max Re, the reference's K_1r" % v, j["closed_loop_max_real"], mine["closed_loop_max_real"], 1e-5)
        table.holds("f%d: V* invariant, matched, stuck cancelled (4.47, 4.44, 4.36)" % v,
                    [theirs["invariance_residual"], theirs["matching_residual"] / normB, theirs["stuck_residual"] / normB],
                    [mine["invariance_residual"], mine["matching_residual"] / normB, mine["stuck_residual"] / normB],
                    max(theirs["invariance_residual"], mine["invariance_residual"]) < 1e-9
                    and max(theirs["matching_residual"], mine["matching_residual"], theirs["stuck_residual"],
                            mine["stuck_residual"]) < 1e-12 * normB and theirs["output_leak"] < 1e-12, "< 1e-9, 1e-12 rel")
        table.holds("f%d: H-inf norm current -> xi <= gamma_f" % v, theirs["hinf_norm"], mine["hinf_norm"],
                    theirs["hinf_norm"] <= j["gamma_f"] and mine["hinf_norm"] <= mine["gamma_f"], "<= gamma_f")
        runtime_laws[v] = (j["working"], K1r, K2r, uC)
        own_laws[v] = (own_rec["working"], own_rec["K1r"], own_rec["K2r"], own_rec["uC"])

    # 4. The lockstep loop with the runtime's gains against trajectory.csv.
    sim, J = ref.simulate(team, gains, runtime_laws)
    got = harness.read_trajectory(tmp + "/run")
    worst = {}
    for vid, s in sim.items():
        g = trajectory_arrays(got[vid])
        harness.check(g["t"].shape == s["t"].shape and np.max(np.abs(g["t"] - s["t"])) < 1e-9,
                      "vehicle %d: %d rows, the reference has %d" % (vid, len(g["t"]), len(s["t"])))
        keys = ("x", "u", "u_applied") if vid == team.leader else ("x", "u", "xi", "u_applied", "u_fb")
        for key in keys:  # relative to the series' scale: commands reach 2e3, states 1
            scale = max(float(np.max(np.abs(s[key]))), 1.0)
            worst[key] = max(worst.get(key, 0.0), float(np.max(np.abs(g[key] - s[key]))) / scale)
    table.close("trajectories x, u, xi, u_applied, u_fb (max rel)", max(worst.values()), 0.0, 1e-9)
    table.close("J (runtime's gains)", summary["J"], J, 1e-9, True)
    # It discriminates: the re-design one step late, or none, is far from the run.
    apart = {}
    for label, kw in (("the re-design one step late", {"late": 1}), ("no re-design", {"redesign": False})):
        other, _ = ref.simulate(team, gains, runtime_laws, until=t_r + 2.0, **kw)
        apart[label] = max(float(np.max(np.abs(other[v]["x"] - sim[v]["x"][:len(other[v]["x"])]))) for v in FAULTY)
        table.holds("reference with %s: max |dx| from it" % label, apart[label], 0.0, apart[label] > 1e-6, "> 1e-6")

    # 5. Everything from the reference's own design.
    _, J_own = ref.simulate(team, own_gains, own_laws)
    table.close("J (the reference's own gains)", summary["J"], J_own, 1e-2, True)
    table.print()
    print("independent check: J = %.10g (reference %.10g, own gains %.10g); trajectories within %s; "
          "the re-design one step late moves x by %.3g, none by %.3g" % (summary["J"], J, J_own, worst,
                                                                         apart["the re-design one step late"], apart["no re-design"]))


if __name__ == "__main__":
    harness.main(test)
