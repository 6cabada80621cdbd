"""Chapter 6 through the runtime on a team the issue does not name, with models of different state
dimensions, compared with an independent implementation written here.

The team: four vehicles of three models -- the 4-state Sentry (odd set), a 3-state pitch/depth
model with two parallel planes, a 3-state single-input model -- all with one output (the depth),
on another graph (the exo node pins vehicles 1 and 3), following a sinusoidal exo-system
v = cos(0.1 t) (not the thesis' ramp), with other faults: vehicle 1 loses half of its bow plane
and vehicle 2's stern plane sticks at 0.1 rad (exactly compensated through its bow plane, the
columns being parallel); the oracle reports both 2 s later.

1. A model whose output dimension differs from the exo-system's is refused before anything starts,
   with the reason (output regulation needs every y_i of the size of v).
2. The mixed team runs through the runtime on a mixed Fast DDS / Cyclone DDS team; both faulty
   vehicles re-design on board and the outputs follow the exo reference again.
3. The reference: the gains fdir_design prints (P1: C_c; P2: B_c^1; B_c^2; u^r) are assembled here
   into the controllers of Theorem 6.3 from the formulas of docs/design/ch6.md §2, both plants and
   controllers are discretised with a matrix exponential written here (scaling and squaring), the
   exchange (y_j, yhat_j), the pinning to v = R e^{St} w0, the faults and the re-design at the report
   are simulated step by step. Every state, command and regulation error of the run must match it.
4. The own FDI (estimator) on these vehicles: refused with the reason where a model's input columns
   are parallel (channels not separable), and with separable planes it finds both faults and the
   vehicles re-design on board.
"""
import json
import math
import os
import subprocess

import harness

DURATION = 60.0
H = 0.02
T_FAULT, DELAY = 20.0, 2.0

SCENARIO = """name: ch6-mixed-dimensions
timing:
  control_period: 0.02
  duration: %(duration)s
  mode: lockstep
models:
  sentry_odd:
    A: [[-0.509, 0.566, 0, 0.001], [0.225, -0.355, 0, -0.0105], [1.00, 0, 0, 1.00], [0, 1.00, 0, 0]]
    B: [[0.146, 0.120], [-0.128, 0.160], [0, 0], [0, 0]]
    C: [[0, 0, 1, 0]]
  pitch3:
    A: [[-0.337, 0, -0.0134], [0, 0, 1.00], [1.00, 0, 0]]
    B: [[-0.117, 0.146], [0, 0], [0, 0]]
    C: %(pitch3_C)s
  small:
    A: [[-0.5, 0.1, 0], [1, 0, 0.2], [0, 0, -1]]
    B: [[0.2], [0], [0.1]]
    C: [[0, 1, 0]]
vehicles:
  - {id: 1, model: sentry_odd, x0: [0, 0, 1.5, 0]}
  - {id: 2, model: pitch3, x0: [0, -1, 0]}
  - {id: 3, model: small, x0: [0, 0.5, 0]}
  - {id: 4, model: pitch3, x0: [0, 2, 0]}
exo:
  id: 0
  S: [[0, 0.1], [-0.1, 0]]
  R: [[1, 0]]
  w0: [1, 0]
topology:
  directed: true
  edges: [[0, 1], [0, 3], [1, 2], [3, 2], [2, 4], [3, 4], [4, 1]]
design:
  method: ch6_output_regulation
  Q: 1
  R: 0.01
  ch6: {q: 0.01, eta1: 1.01, cost_scale: 1.0e-4, kappa: auto, Bc2: [[0], [1]], observer_lmi: corrected}
faults:
  - {t: 20, vehicle: 1, actuator: 1, type: loe, effectiveness: 0.5}
  - {t: 20, vehicle: 2, actuator: 2, type: stuck, value: 0.1}
fdi:
  mode: oracle
  delay: 2
"""
MODELS = {"sentry_odd": ([[-0.509, 0.566, 0, 0.001], [0.225, -0.355, 0, -0.0105], [1.0, 0, 0, 1.0], [0, 1.0, 0, 0]],
                         [[0.146, 0.120], [-0.128, 0.160], [0, 0], [0, 0]], [[0, 0, 1, 0]]),
          "pitch3": ([[-0.337, 0, -0.0134], [0, 0, 1.0], [1.0, 0, 0]], [[-0.117, 0.146], [0, 0], [0, 0]], [[0, 1, 0]]),
          "small": ([[-0.5, 0.1, 0], [1, 0, 0.2], [0, 0, -1]], [[0.2], [0], [0.1]], [[0, 1, 0]])}
VEHICLES = {1: ("sentry_odd", [0, 0, 1.5, 0]), 2: ("pitch3", [0, -1, 0]), 3: ("small", [0, 0.5, 0]), 4: ("pitch3", [0, 2, 0])}
IN_NEIGHBOURS = {1: [4], 2: [1, 3], 3: [], 4: [2, 3]}
PINNED = {1, 3}
S, R, W0 = [[0, 0.1], [-0.1, 0]], [[1, 0]], [1, 0]
# vehicle: (fault spec for fdir_design, applied input u -> plant input)
FAULTS = {1: ("actuator=1,type=loe,effectiveness=0.5", lambda u: [0.5 * u[0], u[1]]),
          2: ("actuator=2,type=stuck,value=0.1", lambda u: [u[0], 0.1])}


# --- a small dense linear algebra of lists, independent of the project's C++ -----------------

def zeros(r, c):
    return [[0.0] * c for _ in range(r)]


def mat_mul(A, B):
    Bt = list(zip(*B))
    return [[sum(a * b for a, b in zip(row, col)) for col in Bt] for row in A]


def mat_vec(A, x):
    return [sum(a * b for a, b in zip(row, x)) for row in A]


def add(A, B):
    return [[a + b for a, b in zip(r, s)] for r, s in zip(A, B)]


def scale(A, k):
    return [[k * a for a in r] for r in A]


def expm(A):
    """exp(A) by scaling and squaring with a Taylor series (norm scaled below 1/2, 24 terms)."""
    n = len(A)
    norm = max(sum(abs(a) for a in row) for row in A) if n else 0.0
    s = max(0, int(math.ceil(math.log2(norm))) + 1) if norm > 0.5 else 0
    As = scale(A, 1.0 / (2 ** s))
    E = [[1.0 if i == j else 0.0 for j in range(n)] for i in range(n)]
    term = [row[:] for row in E]
    for k in range(1, 25):
        term = scale(mat_mul(term, As), 1.0 / k)
        E = add(E, term)
    for _ in range(s):
        E = mat_mul(E, E)
    return E


def blocks(rows):
    """A block matrix from rows of blocks (lists of lists)."""
    out = []
    for brow in rows:
        for i in range(len(brow[0])):
            out.append([v for b in brow for v in b[i]])
    return out


def zoh(A, B, h):
    """(Ad, Bd) of x' = A x + B u with u held over h: exp([[A, B], [0, 0]] h)."""
    n, p = len(A), len(B[0])
    E = expm(scale(blocks([[A, B], [zeros(p, n), zeros(p, p)]]), h))
    return [row[:n] for row in E[:n]], [row[n:] for row in E[:n]]


class Controller:
    """Theorem 6.3 (docs/design/ch6.md §2) from the printed gains of one vehicle."""

    def __init__(self, model, design, p):
        A, _, C = model
        n, r, m = len(A), len(S), len(C)
        Br, Cc1, Cc2 = design["Br"], design["Cc1"], design["Cc2"]
        Bc1, Bc2, d = design["Bc1"], design["Bc2"], design["degree"]
        Ac = blocks([[add(add(A, mat_mul(Br, Cc1)), scale(mat_mul(Bc1, C), -d)), mat_mul(Br, Cc2)], [zeros(r, n), S]])
        Be = Bc1 + Bc2
        Bn = Bc1 + zeros(r, m)
        rho = n + r
        E = expm(scale(blocks([[Ac, Be, Bn], [zeros(2 * m, rho), zeros(2 * m, m), zeros(2 * m, m)]]), H))
        self.Phi = [row[:rho] for row in E[:rho]]
        self.Ge = [row[rho:rho + m] for row in E[:rho]]
        self.Gn = [row[rho + m:] for row in E[:rho]]
        self.Cc = [c1 + c2 for c1, c2 in zip(Cc1, Cc2)]
        self.usable = [k - 1 for k in design["channels"]["usable"]]
        self.ur = design["ur"]
        self.p, self.n = p, n

    def command(self, xc):
        u = [0.0] * self.p
        for row, k, ur in zip(self.Cc, self.usable, self.ur):
            u[k] = sum(a * b for a, b in zip(row, xc)) + ur
        return u

    def advance(self, xc, e, s):
        return [a + b + c for a, b, c in zip(mat_vec(self.Phi, xc), mat_vec(self.Ge, e), mat_vec(self.Gn, s))]


def design_json(args):
    r = subprocess.run([os.path.join(os.environ["FDIR_BIN_DIR"], "fdir_design")] + args + ["--json"],
                       capture_output=True, text=True, timeout=120)
    harness.check(r.returncode == 0, "fdir_design %s exited %d: %s" % (args, r.returncode, r.stdout[-400:] + r.stderr))
    return json.loads(r.stdout.strip().splitlines()[-1])


def reference(path, redesign_at_report=True, until=DURATION):
    """{id: [(t, x, u, e)]} of the independent simulation of the sampled team."""
    healthy = {v["id"]: v for v in design_json([path])["vehicles"]}
    redesign = {}
    for vid, (spec, _) in FAULTS.items():
        j = design_json([path, "--vehicle", str(vid), "--fault", spec])
        harness.check(j["status"] == "certified", "re-design of vehicle %d: %s" % (vid, j["reason"]))
        redesign[vid] = j["vehicles"][0]
    ctrl, plant = {}, {}
    for vid, (name, _) in VEHICLES.items():
        A, B, C = MODELS[name]
        harness.check(len(healthy[vid]["X2"]) == len(A), "vehicle %d: the design's X_2 is not n_i x n_i" % vid)
        ctrl[vid] = Controller(MODELS[name], healthy[vid], len(B[0]))
        plant[vid] = zoh(A, B, H)
    x = {vid: list(map(float, x0)) for vid, (_, x0) in VEHICLES.items()}
    xc = {vid: [0.0] * (len(MODELS[VEHICLES[vid][0]][0]) + len(S)) for vid in VEHICLES}
    out = {vid: [] for vid in VEHICLES}
    steps = int(round(until / H))
    for k in range(steps + 1):
        t = k * H
        if redesign_at_report and abs(t - (T_FAULT + DELAY)) < 1e-9:
            for vid in FAULTS:  # the controller state keeps its value
                ctrl[vid] = Controller(MODELS[VEHICLES[vid][0]], redesign[vid], len(MODELS[VEHICLES[vid][0]][1][0]))
        y = {vid: mat_vec(MODELS[VEHICLES[vid][0]][2], x[vid]) for vid in VEHICLES}
        yhat = {vid: mat_vec(MODELS[VEHICLES[vid][0]][2], xc[vid][:ctrl[vid].n]) for vid in VEHICLES}
        v = mat_vec(R, mat_vec(expm(scale(S, t)), W0))
        nxt, nxc = {}, {}
        for vid in VEHICLES:
            nb = IN_NEIGHBOURS[vid]
            d = len(nb) + (1 if vid in PINNED else 0)
            e = [d * y[vid][0] - sum(y[j][0] for j in nb) - (v[0] if vid in PINNED else 0.0)]
            s = [sum(yhat[j][0] for j in nb)]
            u = ctrl[vid].command(xc[vid])
            out[vid].append((t, x[vid], u, e))
            applied = FAULTS[vid][1](u) if (vid in FAULTS and t >= T_FAULT - 1e-9) else u
            Ad, Bd = plant[vid]
            nxt[vid] = [a + b for a, b in zip(mat_vec(Ad, x[vid]), mat_vec(Bd, applied))]
            nxc[vid] = ctrl[vid].advance(xc[vid], e, s)
        x, xc = nxt, nxc
    return out


def test(domain, tmp):
    # 1. Refused before start: an output of two rows against v = R w of one.
    bad = harness.write_scenario(tmp, SCENARIO % {"duration": DURATION, "pitch3_C": "[[0, 1, 0], [0, 0, 1]]"}, "bad.yaml")
    rc, summary, log = harness.run(bad, tmp + "/bad", domain)
    harness.check(rc == 2 and summary is None, "a two-output model was not refused (exit %d)" % rc)
    harness.check("models.pitch3.C" in log and "every vehicle exchanges an output of the exo-system's dimension" in log,
                  "the refusal does not name the field and the reason:\n%s" % log[-800:])
    harness.assert_no_process_left(domain)

    # 2. The team through the runtime, mixed vendors.
    path = harness.write_scenario(tmp, SCENARIO % {"duration": DURATION, "pitch3_C": "[[0, 1, 0]]"}, "team.yaml")
    rc, summary, log = harness.run(path, tmp + "/run", domain, dds="mixed")
    harness.check(rc == 0, "the mixed-dimension team exited %d:\n%s" % (rc, log[-2000:]))
    events = sorted(summary["reconfigurations"], key=lambda e: e["vehicle"])
    harness.check([e["vehicle"] for e in events] == [1, 2] and all(e["status"] == "certified" for e in events),
                  "expected certified re-designs of vehicles 1 and 2, got %s" % events)
    harness.check(all(abs(e["t_reconfigured"] - (T_FAULT + DELAY)) < 1e-9 for e in events), "re-design times %s" % events)
    # The exo-system is a process heard by the pinned vehicles 1 and 3 only, one state per step.
    harness.check_exo_heard_by_pinned_only(tmp + "/run", 0, [1, 2, 3, 4], [1, 3], round(DURATION / 0.02) + 1)
    harness.check(summary["final_output_error"] < 0.2,
                  "outputs %.3g m off the exo reference at the end" % summary["final_output_error"])

    # 3. The independent reference.
    ref = reference(path)
    run = harness.read_trajectory(tmp + "/run")  # a vehicle's rows leave out the columns it does not have
    worst = {"x": 0.0, "u": 0.0, "e": 0.0}
    for vid, rows in ref.items():
        got = run[vid]
        harness.check(len(got) == len(rows), "vehicle %d: %d rows in the run, %d in the reference" % (vid, len(got), len(rows)))
        n, p = len(rows[0][1]), len(rows[0][2])
        harness.check(all(got[0].get("x%d" % (i + 1)) is None for i in range(n, 4)),
                      "vehicle %d (n = %d) has values in columns beyond its state" % (vid, n))
        for (t, x, u, e), g in zip(rows, got):
            harness.check(abs(g["t"] - t) < 1e-9, "vehicle %d: time %g against %g" % (vid, g["t"], t))
            worst["x"] = max(worst["x"], max(abs(g["x%d" % (i + 1)] - x[i]) for i in range(n)))
            worst["u"] = max(worst["u"], max(abs(g["u%d" % (i + 1)] - u[i]) for i in range(p)))
            worst["e"] = max(worst["e"], abs(g["e1"] - e[0]))
    harness.check(max(worst.values()) < 1e-6, "the run and the independent reference differ: max |diff| %s" % worst)
    # The comparison discriminates: without the re-design the reference is far from the run.
    kept = reference(path, redesign_at_report=False, until=T_FAULT + DELAY + 10.0)
    apart = max(abs(a[1][i] - b[1][i]) for vid in ref for a, b in zip(ref[vid], kept[vid]) for i in range(len(a[1])))
    harness.check(apart > 1e-2, "the re-design changes the reference by only %.3g: the comparison does not discriminate" % apart)
    # 4. The own FDI on these vehicles, each with its own nominal model: it needs B_i of full column
    # rank (it isolates a channel by its column), so parallel planes are refused with the reason ...
    estimator = (SCENARIO % {"duration": 40.0, "pitch3_C": "[[0, 1, 0]]"}).replace("  mode: oracle\n  delay: 2\n",
                                                                                      "  mode: estimator\n")
    parallel = harness.write_scenario(tmp, estimator, "estimator_parallel.yaml")
    rc, _, log = harness.run(parallel, tmp + "/estimator_parallel", domain)
    harness.check(rc != 0 and "B must have full column rank" in log,
                  "the estimator took parallel input columns (exit %d):\n%s" % (rc, log[-800:]))
    harness.assert_no_process_left(domain)
    # ... and with the planes not parallel it finds both faults and each vehicle re-designs on board.
    separable = harness.write_scenario(tmp, estimator.replace("B: [[-0.117, 0.146], [0, 0], [0, 0]]",
                                                              "B: [[-0.117, 0.146], [0, 0], [0.05, 0.02]]"),
                                       "estimator.yaml")
    rc, est, log = harness.run(separable, tmp + "/estimator", domain)
    harness.check(rc == 0, "the estimator run exited %d:\n%s" % (rc, log[-2000:]))
    found = {e["vehicle"] for e in est["reconfigurations"] if e["status"] == "certified" and e["fdi_mode"] == "estimator"}
    harness.check(found == {1, 2}, "the estimator re-designs %s, expected vehicles 1 and 2" % est["reconfigurations"])
    harness.check(est["final_output_error"] < 0.5, "estimator run: outputs %.3g m off" % est["final_output_error"])
    first = {v: min(e["t_detected"] - e["t_fault"] for e in est["reconfigurations"] if e["vehicle"] == v) for v in found}

    print("estimator: first reports after %s s; final output error %.3g m" % (first, est["final_output_error"]))
    print("mixed dimensions (n = 4, 3, 3, 3): J = %.10g, final output error %.3g m; run = reference within %s; "
          "the reference without the re-design is %.3g away" % (summary["J"], summary["final_output_error"], worst, apart))


if __name__ == "__main__":
    harness.main(test)
