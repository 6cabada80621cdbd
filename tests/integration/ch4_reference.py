"""An independent implementation of the chapter-4 procedures, for tests/integration/test_ch4_independent_check.py.

Written from docs/design/ch4.md (the design note of the thesis' chapter 4), not from the C++ code,
with other numerical methods wherever there is a choice, so that an error shared by both is
unlikely:

* H1-H8 (Theorem 4.1): the ARE of H4 by the ordered real Schur form of the Hamiltonian
  (scipy.linalg.schur; the runtime uses a matrix sign function), gamma_min by a bisection to
  1e-7 relative (the runtime: 1e-3), c_0 by a linear solve, the sampled-data radii by scipy's
  matrix exponential;
* R1-R10 (Theorem 4.2): V* from subspace primitives on numpy's SVD, K_2r from the KKT system of
  the design note (the runtime: a null-space formula), u^C by the pseudo-inverse, and the
  regularised LMI (4.45)/(4.54) on cvxopt's SDP solver with the equality (4.47) passed as an
  equality (the runtime: CSDP, the equality eliminated);
* the lockstep closed loop of the team: exact ZOH plants with the true faults, the random-walk
  current (the plant's documented stream: std::mt19937_64 per vehicle, seeded seed*1000003 +
  2 id + 1, one libstdc++ polar-method normal distribution per plant step), the leader law, the
  auxiliary systems, the boundary-layer sign term, the re-designed law from the report step on,
  and the chapter's team cost J = sum_i 1/2 int (xi' Q xi + u_fb' R u_fb) dt (trapezoid).

Needs numpy, scipy and cvxopt (Debian: python3-numpy, python3-scipy, python3-cvxopt, installed by
launch_scripts/install_deps for the system interpreter).
"""
import math

import numpy as np
import scipy.linalg as sla

# --- the scenario's data ----------------------------------------------------------------------


class Team:
    """The chapter-4 data of a scenario given as plain numbers (the test writes them once)."""

    def __init__(self, A, B, C, Bw, x0, edges, leader, reference, h, duration, faults, delay, current, seed,
                 c3=1.0e6, eps_q=0.05, gamma_factor=1.5, u0_margin=1.2, delta0=0.05, layer_eps=0.01,
                 sigma_u=1000.0, gain_bound=1.0, x_lower=0.1):
        self.A, self.B, self.C, self.Bw = (np.array(M, dtype=float) for M in (A, B, C, Bw))
        self.x0 = {int(i): np.array(v, dtype=float) for i, v in x0.items()}
        self.leader = leader
        self.ids = sorted(i for i in self.x0 if i != leader)        # followers, in id order
        self.edges = [tuple(e) for e in edges]
        self.reference = reference
        self.h, self.duration, self.delay = h, duration, delay
        self.faults = faults              # {vehicle: [(t, actuator 1-based, type, value)]}
        self.current, self.seed = current, seed
        self.c3, self.eps_q, self.gamma_factor, self.u0_margin = c3, eps_q, gamma_factor, u0_margin
        self.delta0, self.layer_eps = delta0, layer_eps
        self.sigma_u, self.gain_bound, self.x_lower = sigma_u, gain_bound, x_lower

    @classmethod
    def from_scenario(cls, path):
        """The data of a chapter-4 scenario file (docs/scenario-format.md), read here with PyYAML."""
        import yaml
        with open(path) as f:
            s = yaml.safe_load(f)
        (model,) = s["models"].values()
        leader = next(v["id"] for v in s["vehicles"] if v.get("role") == "leader")
        faults = {}
        for f in s.get("faults", []):
            value = f.get("effectiveness", f.get("value", 0.0))
            faults.setdefault(int(f["vehicle"]), []).append((float(f["t"]), int(f["actuator"]), f["type"], float(value)))
        ch4 = s["design"].get("ch4", {})
        lmi = ch4.get("lmi", {})
        dist = s.get("disturbance", {})
        return cls(model["A"], model["B"], model["C"], model["Bw"], {v["id"]: v["x0"] for v in s["vehicles"]},
                   s["topology"]["edges"], leader, [(p[0], p[1]) for p in s["leader"]["reference"]["points"]],
                   float(s["timing"]["control_period"]), float(s["timing"]["duration"]), faults,
                   float(s["fdi"]["delay"]), float(dist.get("current_intensity", 0.0)), int(dist.get("seed", 1)),
                   c3=float(ch4.get("c3", 1e6)), eps_q=float(ch4.get("epsilon_Q", 0.05)),
                   gamma_factor=float(ch4.get("gamma_factor", 1.5)), u0_margin=float(ch4.get("u0_margin", 1.2)),
                   delta0=float(ch4.get("delta0", 0.05)), layer_eps=float(ch4.get("layer_epsilon", 0.01)),
                   sigma_u=float(lmi.get("sigma_u", 1000.0)), gain_bound=float(lmi.get("gain_bound", 1.0)),
                   x_lower=float(lmi.get("x_lower", 0.1)))

    def r(self, t):
        pts = self.reference
        if t <= pts[0][0]:
            return pts[0][1]
        for (ta, ya), (tb, yb) in zip(pts, pts[1:]):
            if t <= tb:
                return ya + (yb - ya) * (t - ta) / (tb - ta)
        return pts[-1][1]

    def in_neighbours(self, i):
        return [a for a, b in self.edges if b == i and a != self.leader]

    def pinned(self, i):
        return (self.leader, i) in self.edges


# --- H1-H8 --------------------------------------------------------------------------------------

def laplacian(team):
    """H1: L21 = -col(g_i0), L22 = diag(d_i) - [g_ij] over the followers, d_i with the leader link."""
    N = len(team.ids)
    L22 = np.zeros((N, N))
    L21 = np.zeros(N)
    for a, i in enumerate(team.ids):
        for j in team.in_neighbours(i):
            L22[a, team.ids.index(j)] -= 1.0
            L22[a, a] += 1.0
        if team.pinned(i):
            L21[a] = -1.0
            L22[a, a] += 1.0
    return L21, L22


def zoh(A, B, h):
    """(Ad, Bd) of x' = Ax + Bu, u held over h: exp([[A, B], [0, 0]] h)."""
    n, m = B.shape
    M = np.zeros((n + m, n + m))
    M[:n, :n], M[:n, n:] = A, B
    E = sla.expm(M * h)
    return E[:n, :n], E[:n, n:]


def hamiltonian_are(A, S, Q):
    """Stabilising P of A'P + PA - P S P + Q = 0 (S indefinite) from the ordered Schur form of
    H = [[A, -S], [-Q, -A']]; None when H has eigenvalues on the imaginary axis, V1 is singular,
    or P is not positive definite."""
    n = A.shape[0]
    H = np.block([[A, -S], [-Q, -A.T]])
    ev = np.linalg.eigvals(H)
    if np.min(np.abs(ev.real)) < 1e-9 * max(1.0, np.max(np.abs(ev))):
        return None
    T, Z, sdim = sla.schur(H, output="real", sort="lhp")
    if sdim != n:
        return None
    V1, V2 = Z[:n, :n], Z[n:, :n]
    if np.linalg.cond(V1) > 1e12:
        return None
    P = np.linalg.solve(V1.T, V2.T).T
    P = 0.5 * (P + P.T)
    if np.min(np.linalg.eigvalsh(P)) <= 0:
        return None
    return P


def riccati_S(team, c3, c4_inv, gamma):
    return c3 * team.B @ team.B.T - 2.0 * c4_inv / gamma ** 2 * team.Bw @ team.Bw.T


def leader_law(team, K1):
    """u_0 = K0 x0 + F0 r, K0 = K1, F0 = Gamma - K0 Pi from the minimum-norm solution of
    A Pi + B Gamma = 0, C Pi = I."""
    n, m = team.B.shape
    q = team.C.shape[0]
    M = np.block([[team.A, team.B], [team.C, np.zeros((q, m))]])
    rhs = np.vstack([np.zeros((n, q)), np.eye(q)])
    sol = np.linalg.pinv(M) @ rhs
    Pi, Gam = sol[:n], sol[n:]
    return K1, Gam - K1 @ Pi


def healthy_design(team, gamma=None):
    """H1-H8 of docs/design/ch4.md §2. gamma: the attenuation (default gamma_factor x gamma_min)."""
    n = team.A.shape[0]
    L21, L22 = laplacian(team)
    N = len(team.ids)
    out = {"L22": L22, "L21": L21}
    out["spanning_tree"] = bool(np.min(np.linalg.eigvals(L22).real) > 0)
    d0 = float(-np.sum(L21))
    lam_m = float(np.min(np.linalg.eigvalsh(L22.T @ L22)))
    # H2: closed form, then the bandwidth scaling to c3*.
    y = np.linalg.solve(L22, np.ones(N))
    x = np.linalg.solve(L22.T, np.ones(N))
    c2 = y / x
    C2 = np.diag(c2)
    c3 = (1 - 1e-3) * float(np.min(np.linalg.eigvalsh(C2 @ L22.T + L22 @ C2)))
    s = team.c3 / c3
    c2, c3 = c2 * s, team.c3
    C2 = np.diag(c2)
    coupling_margin = float(np.min(np.linalg.eigvalsh(C2 @ L22.T + L22 @ C2))) - c3
    # H3
    c1 = c3 / 2.0
    c4_inv = max(1.0, 1.0 / (N * lam_m))
    # H4: gamma_min by bisection on the existence of the stabilising P > 0.
    Q = (d0 + team.eps_q) * np.eye(n)

    def feasible(g):
        return hamiltonian_are(team.A, riccati_S(team, c3, c4_inv, g), Q) is not None

    lo, hi = 1e-6, 1.0
    while not feasible(hi):
        hi *= 2.0
    while hi / lo > 1 + 1e-7:
        mid = math.sqrt(lo * hi)
        lo, hi = (lo, mid) if feasible(mid) else (mid, hi)
    gamma_min = hi
    if gamma is None:
        gamma = team.gamma_factor * gamma_min
    P = hamiltonian_are(team.A, riccati_S(team, c3, c4_inv, gamma), Q)
    # H5
    K = -team.B.T @ P
    K1 = c1 * K
    # H6: u_0M from the disturbance-free leader run at the control period.
    K0, F0 = leader_law(team, K1)
    Ad, Bd = zoh(team.A, team.B, team.h)
    x0 = team.x0[team.leader].copy()
    umax = 0.0
    for k in range(int(round(team.duration / team.h)) + 1):
        u0 = K0 @ x0 + F0 @ np.atleast_1d(team.r(k * team.h))
        umax = max(umax, float(np.max(np.abs(u0))))
        x0 = Ad @ x0 + Bd @ u0
    u0M = team.u0_margin * umax
    # H7
    c0 = np.linalg.solve(L22, (d0 * u0M + team.delta0) * np.ones(N))
    # H8
    ric = team.A.T @ P + P @ team.A - c3 * P @ team.B @ team.B.T @ P \
        + 2.0 * c4_inv / gamma ** 2 * P @ team.Bw @ team.Bw.T @ P + d0 * np.eye(n)
    aux = np.kron(np.eye(N), team.A) + np.kron(L22 @ C2, team.B @ K)
    out.update(d0=d0, lambda_m=lam_m, c2=c2, c3=c3, c1=c1, c4_inv=c4_inv, gamma_min=gamma_min, gamma=gamma, P=P,
               K=K, K1=K1, K0=K0, F0=F0, u0M=u0M, c0=c0, phi=team.layer_eps * float(np.linalg.norm(K, 2)),
               coupling_margin=coupling_margin,
               riccati_max_eig=float(np.max(np.linalg.eigvalsh(0.5 * (ric + ric.T)))),
               xi_loop_max_real=float(np.max(np.linalg.eigvals(team.A + team.B @ K1).real)),
               auxiliary_loop_max_real=float(np.max(np.linalg.eigvals(aux).real)),
               l22_margin=float(np.min(L22 @ c0 - d0 * u0M)))
    return out


def sampled_radii(team, d, h):
    """Spectral radii of the three sampled loops of docs/design/ch4.md §5 at period h."""
    N = len(team.ids)
    Ad, Bd = zoh(team.A, team.B, h)
    C2, C0 = np.diag(d["c2"]), np.diag(d["c0"])
    rho = lambda M: float(np.max(np.abs(np.linalg.eigvals(M))))
    return {"xi": rho(Ad + Bd @ d["K1"]),
            "auxiliary": rho(np.kron(np.eye(N), Ad) + np.kron(d["L22"] @ C2, Bd @ d["K"])),
            "layer": rho(np.kron(np.eye(N), Ad) + np.kron(d["L22"] @ (C2 + C0 / d["phi"]), Bd @ d["K"]))}


def max_control_period(team, d):
    lo, hi = 1e-4, 1.0
    while hi / lo > 1 + 1e-6:
        mid = math.sqrt(lo * hi)
        lo, hi = (mid, hi) if max(sampled_radii(team, d, mid).values()) < 1 else (lo, mid)
    return lo


# --- subspaces and V* (R2) ----------------------------------------------------------------------

def orth(M, tol=1e-10):
    if M.size == 0:
        return np.zeros((M.shape[0], 0))
    U, s, _ = np.linalg.svd(M, full_matrices=True)
    r = int(np.sum(s > tol * s[0])) if s.size and s[0] > 0 else 0
    return U[:, :r]


def null(M, atol):
    _, s, Vt = np.linalg.svd(M, full_matrices=True)
    r = int(np.sum(s > atol))
    return Vt[r:].T


def subspace_sum(U, W):
    return orth(np.hstack([U, W]))


def intersection(U, W):
    if U.shape[1] == 0 or W.shape[1] == 0:
        return np.zeros((U.shape[0], 0))
    Nm = null(np.hstack([U, -W]), 1e-10)
    return orth(U @ Nm[:U.shape[1]])


def preimage(A, W):
    n = A.shape[0]
    return null((np.eye(n) - W @ W.T) @ A, 1e-10 * max(1.0, np.linalg.norm(A, 2)))


def v_star(A, Br, C):
    kerC = null(C, 1e-10 * np.linalg.norm(C, 2))
    V, dims = kerC, []
    imB = orth(Br)
    for _ in range(A.shape[0] + 1):
        Vn = intersection(kerC, preimage(A, subspace_sum(V, imB)))
        dims.append(Vn.shape[1])
        if Vn.shape[1] == V.shape[1]:
            return Vn, dims
        V = Vn
    return V, dims


# --- R1-R10 -------------------------------------------------------------------------------------

def fault_sets(team, faults, estimates=True):
    """(working indices, gains on them, stuck indices, stuck values) from [(t, k, type, value)]."""
    m = team.B.shape[1]
    gain = np.ones(m)
    stuck, value, out = [], [], []
    for _, k, kind, v in faults:
        if kind == "outage":
            out.append(k - 1)
        elif kind == "stuck":
            stuck.append(k - 1)
            value.append(v)
        else:
            gain[k - 1] = v
    working = [k for k in range(m) if k not in out and k not in stuck]
    return working, gain[working], stuck, np.array(value)


def lmi_gain(Abar, Bbar_r, W, nu, team):
    """R7/R8: the regularised SDP (4.45) = (4.54) + (4.47) on cvxopt; returns (alpha, Kbar, status)."""
    import cvxopt
    from cvxopt import solvers
    n, mr = Bbar_r.shape
    Bs = team.sigma_u * Bbar_r
    n2 = n - nu
    tri = lambda d: [(i, j) for i in range(d) for j in range(i, d)]
    t1, t2 = tri(nu), tri(n2)
    nvar = len(t1) + len(t2) + mr * nu + mr * n2 + 1

    def unpack(x):
        X1, X2 = np.zeros((nu, nu)), np.zeros((n2, n2))
        o = 0
        for (i, j) in t1:
            X1[i, j] = X1[j, i] = x[o]
            o += 1
        for (i, j) in t2:
            X2[i, j] = X2[j, i] = x[o]
            o += 1
        Y1 = np.array(x[o:o + mr * nu]).reshape(mr, nu)
        o += mr * nu
        Y2 = np.array(x[o:o + mr * n2]).reshape(mr, n2)
        return X1, X2, Y1, Y2, x[o + mr * n2]

    A11, A12, A21, A22 = Abar[:nu, :nu], Abar[:nu, nu:], Abar[nu:, :nu], Abar[nu:, nu:]
    B1, B2 = Bs[:nu], Bs[nu:]
    W1, W2 = W[:nu], W[nu:]
    strict = 1e-7

    def blocks(x):
        X1, X2, Y1, Y2, al = unpack(x)
        T1 = A11 @ X1 + X1 @ A11.T + B1 @ Y1 + Y1.T @ B1.T + al * W1 @ W1.T
        T2 = A12 @ X2 + B1 @ Y2 + al * W1 @ W2.T
        T3 = A22 @ X2 + X2 @ A22.T + B2 @ Y2 + Y2.T @ B2.T + al * W2 @ W2.T
        X = sla.block_diag(X1, X2)
        Th = np.block([[T1, T2], [T2.T, T3]])
        main = np.block([[Th, X], [X, np.zeros((n, n))]])
        Y = np.hstack([Y1, Y2])
        cap = np.block([[np.zeros((n, n)), Y.T], [Y, np.zeros((mr, mr))]])
        return [main, -X1, -X2, cap], A21 @ X1 + B2 @ Y1

    zero = np.zeros(nvar)
    F0, _ = blocks(zero)
    consts = [np.block([[np.zeros((n, n)), np.zeros((n, n))], [np.zeros((n, n)), -np.eye(n)]]) + strict * np.eye(2 * n),
              team.x_lower * np.eye(nu), team.x_lower * np.eye(n2),
              sla.block_diag(-team.gain_bound * np.eye(n), -np.eye(mr))]
    Gs = [np.zeros((F.size, nvar)) for F in F0]
    Eq = np.zeros((n2 * nu, nvar))
    for k in range(nvar):
        e = zero.copy()
        e[k] = 1.0
        Fk, Ek = blocks(e)
        for g, F in zip(Gs, Fk):
            g[:, k] = F.flatten(order="F")
        Eq[:, k] = Ek.flatten(order="F")
    # cvxopt: sum_k x_k G_k + S = h, S >= 0, i.e. F(x) = sum x_k G_k - h <= 0 with h = -const.
    Gs_c = [cvxopt.matrix(g) for g, c in zip(Gs, consts) if c.size]
    hs_c = [cvxopt.matrix(-c) for c in consts if c.size]
    Ur, sr, Vr = np.linalg.svd(Eq)
    rank = int(np.sum(sr > 1e-12 * max(sr[0], 1.0))) if sr.size else 0
    Aeq = (np.diag(sr[:rank]) @ Vr[:rank]) if rank else None  # full row rank form of Eq x = 0
    c = np.zeros(nvar)
    c[-1] = -1.0
    solvers.options.update({"show_progress": False, "maxiters": 200})
    kw = {}
    if Aeq is not None:
        kw = {"A": cvxopt.matrix(Aeq), "b": cvxopt.matrix(np.zeros(rank))}
    sol = solvers.sdp(cvxopt.matrix(c), Gs=Gs_c, hs=hs_c, **kw)
    x = np.array(sol["x"]).flatten()
    X1, X2, Y1, Y2, al = unpack(x)
    Kbar = team.sigma_u * np.hstack([Y1 @ np.linalg.inv(X1), Y2 @ np.linalg.inv(X2)])
    return al, Kbar, sol["status"]


def reconfiguration(team, d, faults):
    """R1-R10 of docs/design/ch4.md §4.1 from exact estimates; the reference's own gains and
    certificate."""
    A, B, C, Bw = team.A, team.B, team.C, team.Bw
    n, m = B.shape
    working, gam, stuck, uval = fault_sets(team, faults)
    Br = B[:, working] * gam                                  # R1
    Bsk = B[:, stuck]
    V, dims = v_star(A, Br, C)                                # R2
    nu = V.shape[1]
    T2 = null(V.T, 1e-10) if nu else np.eye(n)                # R3: orthonormal complement
    T = np.hstack([V, T2])
    Abar, Bbr, Bb, Wb = T.T @ A @ T, T.T @ Br, T.T @ B, T.T @ Bw   # R4
    B2r, B2 = Bbr[nu:], Bb[nu:]
    mr = len(working)
    # R5: min ||Br K - B||_F s.t. B2r K = B2 by the KKT system (inputs scaled to O(1) first).
    s = 1.0 / np.linalg.norm(Br, 2)
    KKT = np.block([[2 * (s * Br).T @ (s * Br), (s * B2r).T], [s * B2r, np.zeros((n - nu, n - nu))]])
    rhs = np.vstack([2 * (s * Br).T @ (s * B), s * B2])
    K2r = (np.linalg.pinv(KKT, rcond=1e-12) @ rhs)[:mr]
    # R6
    uC = -np.linalg.pinv(Br) @ (Bsk @ uval) if stuck else np.zeros(mr)
    # R7-R8
    alpha, Kbar, status = lmi_gain(Abar, Bbr, Wb, nu, team)
    K1r = Kbar @ T.T
    out = {"working": [k + 1 for k in working], "stuck": [k + 1 for k in stuck], "nu": nu, "v_star_dims": dims,
           "V": V, "Br": Br, "Bs": Bsk, "stuck_values": uval, "K1r": K1r, "K2r": K2r, "uC": uC, "alpha": alpha,
           "gamma_f": math.sqrt(float(np.max(np.linalg.eigvalsh(T @ T.T))) / alpha) if alpha > 0 else float("nan"),
           "sdp_status": status}
    out.update(certificate(team, out, K1r, K2r, uC))
    return out


def certificate(team, rec, K1r, K2r, uC):
    """R9 (and the H-inf bound) for any gains on the re-design's working set: the quantities the
    runtime's certificate claims, computed here for the runtime's gains and for the reference's."""
    A, B, C, Bw = team.A, team.B, team.C, team.Bw
    V, Br, Bs = rec["V"], rec["Br"], rec["Bs"]
    Ac = A + Br @ K1r
    P_perp = np.eye(A.shape[0]) - V @ V.T
    return {"invariance_residual": float(np.linalg.norm(P_perp @ Ac @ V)),        # (4.47): Ac V* in V*
            "matching_residual": float(np.linalg.norm(P_perp @ (Br @ K2r - B))),  # (4.44)
            "stuck_residual": float(np.linalg.norm(Br @ uC + Bs @ rec["stuck_values"])) if Bs.size else 0.0,
            "closed_loop_max_real": float(np.max(np.linalg.eigvals(Ac).real)),
            "output_leak": float(np.linalg.norm(C @ V)),                          # V* in Ker C
            "hinf_norm": hinf_norm(Ac, Bw)}


def hinf_norm(Ac, Bw):
    """sup_w sigma_max((jwI - Ac)^-1 Bw): a frequency grid, then a golden-section refinement."""
    n = Ac.shape[0]
    g = lambda w: float(np.linalg.svd(np.linalg.solve(1j * w * np.eye(n) - Ac, Bw), compute_uv=False)[0])
    ws = np.concatenate([[0.0], np.logspace(-4, 4, 400)])
    vals = [g(w) for w in ws]
    k = int(np.argmax(vals))
    a, b = ws[max(k - 1, 0)], ws[min(k + 1, len(ws) - 1)]
    phi = (math.sqrt(5) - 1) / 2
    for _ in range(80):
        c1, c2 = b - phi * (b - a), a + phi * (b - a)
        if g(c1) > g(c2):
            b = c2
        else:
            a = c1
    return max(max(vals), g(0.5 * (a + b)))


# --- the plant's current stream ------------------------------------------------------------------

class MT19937_64:
    """std::mt19937_64 (C++11 [rand.predef])."""
    M64 = (1 << 64) - 1

    def __init__(self, seed):
        self.mt = [0] * 312
        self.mt[0] = seed & self.M64
        for i in range(1, 312):
            self.mt[i] = (6364136223846793005 * (self.mt[i - 1] ^ (self.mt[i - 1] >> 62)) + i) & self.M64
        self.i = 312

    def __call__(self):
        if self.i >= 312:
            mt = self.mt
            for k in range(312):
                y = (mt[k] & 0xFFFFFFFF80000000) | (mt[(k + 1) % 312] & 0x7FFFFFFF)
                mt[k] = mt[(k + 156) % 312] ^ (y >> 1) ^ (0xB5026F5AA96619E9 if y & 1 else 0)
            self.i = 0
        y = self.mt[self.i]
        self.i += 1
        y ^= (y >> 29) & 0x5555555555555555
        y ^= (y << 17) & 0x71D67FFFEDA60000
        y ^= (y << 37) & 0xFFF7EEE000000000
        y ^= y >> 43
        return y & self.M64


class PolarNormal:
    """libstdc++'s std::normal_distribution<double>(0, 1): the Marsaglia polar method, the second
    value of a pair kept for the next call (whichever engine that call passes)."""

    def __init__(self):
        self.saved = None

    def __call__(self, eng):
        if self.saved is not None:
            v, self.saved = self.saved, None
            return v
        while True:
            x = 2.0 * self.canonical(eng) - 1.0
            y = 2.0 * self.canonical(eng) - 1.0
            r2 = x * x + y * y
            if r2 <= 1.0 and r2 != 0.0:
                break
        mult = math.sqrt(-2.0 * math.log(r2) / r2)
        self.saved = x * mult
        return y * mult

    @staticmethod
    def canonical(eng):
        u = float(eng()) / 18446744073709551616.0
        return u if u < 1.0 else math.nextafter(1.0, 0.0)


# --- the lockstep closed loop ------------------------------------------------------------------------

def sat(z):
    return np.minimum(np.maximum(z, -1.0), 1.0)


def simulate(team, gains, redesigns, redesign=True, late=0, until=None):
    """The team step by step as docs/architecture.md "Time" and docs/design/ch4.md §§1-5 describe it.

    gains: the healthy design (K, K1, c2, c0, phi, K0, F0); redesigns: {vehicle: (working 1-based,
    K1r, K2r, uC)} switched on at the step of the report (t_f + delay), or `late` steps after it
    (the test's discrimination check); until: end time (default the mission's). Returns {id: arrays
    t, x, u, xi, u_applied, u_fb} and J."""
    A, B, Bw = team.A, team.B, team.Bw
    n, m = B.shape
    Ad, Bd = zoh(A, np.hstack([B, Bw]), team.h)
    Bd, Bwd = Bd[:, :m], Bd[:, m:]
    order = sorted(team.x0)                      # the plant's vehicle order (scenario order, ids ascending here)
    x = {i: team.x0[i].copy() for i in order}
    xa = {i: team.x0[i].copy() for i in team.ids}
    w = {i: np.zeros(Bw.shape[1]) for i in order}
    rng = {i: MT19937_64(team.seed * 1000003 + 2 * i + 1) for i in order}
    step_std = math.sqrt(team.current * team.h)
    pos = {i: a for a, i in enumerate(team.ids)}
    rec = {i: {"t": [], "x": [], "u": [], "xi": [], "u_applied": [], "u_fb": []} for i in order}
    steps = int(round((team.duration if until is None else until) / team.h))
    for k in range(steps + 1):
        t = k * team.h
        u = {}
        fb = {}
        xi = {i: x[i] - xa[i] for i in team.ids}
        u[team.leader] = gains["K0"] @ x[team.leader] + gains["F0"] @ np.atleast_1d(team.r(t))
        fb[team.leader] = np.zeros(m)
        ua = {}
        for i in team.ids:
            ea = sum((xa[i] - xa[j] for j in team.in_neighbours(i)), np.zeros(n))
            if team.pinned(i):
                ea = ea + xa[i] - x[team.leader]
            s = gains["K"] @ ea
            ua[i] = gains["c2"][pos[i]] * s + gains["c0"][pos[i]] * sat(s / gains["phi"])
            f = team.faults.get(i, [])
            if redesign and i in redesigns and f and t >= min(e[0] for e in f) + team.delay + late * team.h - 1e-9:
                working, K1r, K2r, uC = redesigns[i]
                ui, fi = np.zeros(m), np.zeros(m)
                idx = [k_ - 1 for k_ in working]
                fi[idx] = K1r @ xi[i]
                ui[idx] = fi[idx] + K2r @ ua[i] + uC
            else:
                fi = gains["K1"] @ xi[i]
                ui = fi + ua[i]
            u[i], fb[i] = ui, fi
        normal = PolarNormal()
        for i in order:
            h_ = u[i].copy()
            for (tf, a, kind, v) in team.faults.get(i, []):
                if t >= tf - 1e-9:
                    h_[a - 1] = 0.0 if kind == "outage" else (v if kind == "stuck" else v * h_[a - 1])
            r = rec[i]
            r["t"].append(t)
            r["x"].append(x[i].copy())
            r["u"].append(u[i])
            r["xi"].append(xi[i] if i in xi else np.zeros(n))
            r["u_applied"].append(h_)
            r["u_fb"].append(fb[i])
            x[i] = Ad @ x[i] + Bd @ h_ + Bwd @ w[i]
            if step_std > 0:
                for c in range(w[i].size):
                    w[i][c] += step_std * normal(rng[i])
        for i in team.ids:
            xa[i] = Ad @ xa[i] + Bd @ ua[i]
    out = {i: {key: np.array(v) for key, v in r.items()} for i, r in rec.items()}
    J = 0.0
    for i in team.ids:
        stage = 0.5 * (np.sum(out[i]["xi"] ** 2, axis=1) + np.sum(out[i]["u_fb"] ** 2, axis=1))
        J += team.h * (np.sum(stage) - 0.5 * (stage[0] + stage[-1]))
    return out, J
