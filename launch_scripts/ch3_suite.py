"""The chapter-3 scenario suite: Tables 3.1 (leader-follower) and 3.2 (leaderless).

One row per (scenario, delay) of the thesis' tables, with the scenario file it
runs and the thesis' printed values to compare with. The files in
scenarios/ch3/ are written from these rows by

    python3 launch_scripts/ch3_suite.py --write

and committed; edit the rows here, not the files. Fault data follow
docs/design/ch3.md §9: faults at t_f = 200 s (LF) / 10 s (LL); B is an
LOE of agent 5 with Gamma = diag(0.5, 0.3) reported as Gamma_hat = 1.1 Gamma,
xi_M = 0.1 Gamma_hat (severity_error 0.1); C an outage of agent 1's stern
plane; D agent 3's stern plane stuck at 1 rad; E an outage of agent 4 (200 s)
then a 50 % LOE of agent 3 (500 s), each with its own delay; F an outage of
agent 1 and a 50 % LOE of agent 4 at 200 s reported 0 s and 1 s later.
"""
import os
import sys

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SUITE_DIR = os.path.join(REPO, "scenarios", "ch3")
LF_BASE = os.path.join(REPO, "scenarios", "ch3_leader_follower.yaml")
LL_BASE = os.path.join(REPO, "scenarios", "ch3_leaderless.yaml")
FDI_MARKER = "# --- fdi (reproduce_ch3 replaces from here on for estimator runs) ---"


def fault(t, vehicle, actuator, kind, effectiveness=None, value=None, delay=None):
    f = {"t": t, "vehicle": vehicle, "actuator": actuator, "type": kind}
    if effectiveness is not None:
        f["effectiveness"] = effectiveness
    if value is not None:
        f["value"] = value
    if delay is not None:
        f["delay"] = delay
    return f


def lf_rows():
    """(label, file stem, faults, fdi delay, severity error, thesis J_1..J_6, J, J/J_A, HLS J/J_A)."""
    rows = [("A", "lf_A", [], 0, 0.0,
             [4.29e6, 4.81e5, 2.41e6, 1.93e6, 7.75e4, 2.38e5], 9.42e6, 1.0, 1.0)]
    thesis_b = {250: ([4.31e6, 5.08e5, 2.44e6, 1.94e6, 2.60e5, 2.38e5], 9.69e6, 1.028, 1.022),
                400: ([4.31e6, 5.15e5, 2.44e6, 1.95e6, 2.65e5, 2.41e5], 9.72e6, 1.030, 1.027),
                500: ([4.32e6, 5.19e5, 2.44e6, 1.95e6, 2.73e5, 2.41e5], 9.74e6, 1.034, 1.032)}
    for d, (js, j, r, h) in thesis_b.items():
        rows.append((f"B; Δ={d}", f"lf_B_d{d}", [fault(200, 5, 1, "loe", 0.5), fault(200, 5, 2, "loe", 0.3)], d, 0.1,
                     js, j, r, h))
    thesis_c = {20: ([1.94e7, 5.13e5, 2.43e6, 1.94e6, 8.94e4, 2.36e5], 2.47e7, 2.62, 2.48),
                40: ([2.60e7, 5.19e5, 2.43e6, 1.95e6, 9.76e4, 2.40e5], 3.12e7, 3.31, 2.94),
                60: ([6.58e7, 5.54e5, 2.45e6, 2.01e6, 1.60e5, 2.69e5], 7.12e7, 7.55, 4.87)}
    for d, (js, j, r, h) in thesis_c.items():
        rows.append((f"C; Δ={d}", f"lf_C_d{d}", [fault(200, 1, 2, "outage")], d, 0.0, js, j, r, h))
    thesis_d = {10: ([4.23e6, 5.09e5, 3.10e6, 4.53e6, 1.15e5, 2.55e5], 1.29e7, 1.36, 1.182),
                25: ([4.43e6, 5.11e5, 3.15e6, 5.05e6, 1.19e5, 2.57e5], 1.35e7, 1.43, 1.23),
                35: ([4.59e6, 4.54e5, 4.70e6, 2.47e7, 2.19e5, 2.95e5], 3.51e7, 3.72, 2.97)}
    for d, (js, j, r, h) in thesis_d.items():
        rows.append((f"D; Δ={d}", f"lf_D_d{d}", [fault(200, 3, 2, "stuck", value=1.0)], d, 0.0, js, j, r, h))
    thesis_e = {(50, 100): ([4.33e6, 4.93e5, 2.45e6, 3.82e8, 8.81e4, 2.38e5], 3.90e8, 40.5, 36.23),
                (100, 200): ([4.59e6, 5.73e5, 2.49e6, 4.34e8, 2.08e5, 2.97e5], 4.42e8, 45.89, 40.85),
                (150, 300): ([1.28e7, 3.02e6, 3.62e6, 2.14e9, 3.91e6, 2.17e6], 2.17e9, 225.5, 158.14)}
    for (d1, d2), (js, j, r, h) in thesis_e.items():
        rows.append((f"E; Δ1={d1}, Δ2={d2}", f"lf_E_d{d1}_{d2}",
                     [fault(200, 4, 2, "outage", delay=d1), fault(500, 3, 2, "loe", 0.5, delay=d2)], 0, 0.0, js, j, r, h))
    rows.append(("F; Δ1=0, Δ2=1", "lf_F_d0_1", [fault(200, 1, 2, "outage", delay=0), fault(200, 4, 2, "loe", 0.5, delay=1)],
                 0, 0.0, [1.45e7, 6.04e5, 2.50e6, 1.11e7, 1.66e5, 4.67e5], 3.04e7, 3.23, 3.02))
    return rows


def ll_rows():
    """Table 3.2; the thesis does not name the faulty agents, docs/design/ch3.md §9: the same as LF; t_f = 10 s."""
    rows = [("A", "ll_A", [], 0, 0.0, [7.14e5, 2.78e6, 9.87e6, 2.71e6, 1.35e6, 2.41e6], 1.98e7, 1.0, None)]
    thesis = {
        "B": {10: ([7.88e5, 3.00e6, 1.06e7, 3.14e6, 1.93e6, 2.52e6], 2.19e7, 1.106),
              30: ([7.80e5, 3.02e6, 1.06e7, 3.14e6, 1.96e6, 2.54e6], 2.21e7, 1.115),
              60: ([8.32e5, 3.03e6, 1.07e7, 3.19e6, 2.10e6, 2.54e6], 2.24e7, 1.131)},
        "C": {10: ([7.41e5, 2.99e6, 1.06e7, 3.09e6, 1.58e6, 2.27e6], 2.13e7, 1.075),
              30: ([8.24e5, 3.00e6, 1.06e7, 3.26e6, 1.73e6, 2.52e6], 2.19e7, 1.106),
              60: ([8.27e5, 3.00e6, 1.06e7, 3.26e5, 1.73e6, 2.53e4], 2.23e7, 1.126)},
        "D": {10: ([7.38e5, 3.00e6, 1.07e7, 3.16e6, 1.60e6, 2.40e6], 2.16e7, 1.091),
              30: ([1.45e6, 3.65e7, 1.17e7, 4.08e6, 2.40e6, 3.11e6], 2.64e7, 1.333),
              60: ([1.97e6, 4.15e6, 1.23e7, 4.64e6, 2.89e6, 3.59e6], 2.95e7, 1.490)},
    }
    faults = {"B": ([fault(10, 5, 1, "loe", 0.5), fault(10, 5, 2, "loe", 0.3)], 0.1),
              "C": ([fault(10, 1, 2, "outage")], 0.0),
              "D": ([fault(10, 3, 2, "stuck", value=1.0)], 0.0)}
    for letter, by_delay in thesis.items():
        for d, (js, j, r) in by_delay.items():
            rows.append((f"{letter}; Δ={d}", f"ll_{letter}_d{d}", faults[letter][0], d, faults[letter][1], js, j, r, None))
    return rows


def architectures():
    """(key, title, base scenario, rows)."""
    return [("lf", "Leader-follower (Table 3.1)", LF_BASE, lf_rows()),
            ("ll", "Leaderless (Table 3.2)", LL_BASE, ll_rows())]


def scenario_path(stem):
    return os.path.join(SUITE_DIR, stem + ".yaml")


def base_body(path):
    """The base scenario without its comments, name and fdi section."""
    out = []
    skipping_fdi = False
    for line in open(path):
        if line.startswith("#") or line.startswith("name:"):
            continue
        if line.startswith("fdi:"):
            skipping_fdi = True
            continue
        if skipping_fdi and line.startswith(" "):
            continue
        skipping_fdi = False
        out.append(line)
    return "".join(out)


def fault_yaml(f):
    return "  - {" + ", ".join(f"{k}: {v}" for k, v in f.items()) + "}\n"


def scenario_text(arch, title, base, row):
    label, stem, faults, delay, severity_error = row[:5]
    text = (f"# Thesis {title}, row \"{label}\": written by launch_scripts/ch3_suite.py --write\n"
            f"# from {os.path.relpath(base, REPO)} (see that file for the model, topology and weights).\n"
            f"name: ch3-{stem.replace('_', '-')}\n" + base_body(base))
    if faults:
        text += "faults:\n" + "".join(fault_yaml(f) for f in faults)
    text += FDI_MARKER + "\n"
    text += f"fdi:\n  mode: oracle\n  delay: {delay}\n  severity_error: {severity_error}\n"
    return text


def estimator_variant(text, disturbance):
    """The same scenario with the agents' own FDI and sensor noise (for estimator runs)."""
    head = text.split(FDI_MARKER)[0]
    return head + "fdi:\n  mode: estimator\n" + disturbance


def write_files(suite_dir, files):
    """Writes (path, text) pairs into suite_dir (shared with ch5_suite)."""
    os.makedirs(suite_dir, exist_ok=True)
    written = 0
    for path, text in files:
        with open(path, "w") as f:
            f.write(text)
        written += 1
    print(f"wrote {written} scenarios into {os.path.relpath(suite_dir, REPO)}")


def main(argv, write_all, doc):
    """`SUITE.py --write` writes the suite; anything else prints the module's help."""
    if argv == ["--write"]:
        write_all()
    else:
        print(doc)
        sys.exit(2)


def write_all():
    write_files(SUITE_DIR, ((scenario_path(row[1]), scenario_text(arch, title, base, row))
                            for arch, title, base, rows in architectures() for row in rows))


if __name__ == "__main__":
    main(sys.argv[1:], write_all, __doc__)
