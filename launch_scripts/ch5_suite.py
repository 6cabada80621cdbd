"""The chapter-5 scenario suite: Table 5.1 (section 5.3 A-D, Δ = 10, 40, 80 s).

One row per (scenario, delay), written into scenarios/ch5/ by

    python3 launch_scripts/ch5_suite.py --write

from scenarios/ch5_switching.yaml (model, graphs G1/G2/G3 and their schedule,
leader reference, current, design choices of docs/design/ch5.md §5.3). Each
row runs twice, with K_2 from the convex hull (Algorithm 5.1, J^con) and from
the quadratic Lyapunov function (Lemma 5.3, J^quad); both designs are shared
by all rows (the faults do not enter them): scenarios/ch5/ch5.<k2>.design.json.
Faults act at t_f = 400 s and the oracle FDI reports them after Δ:
  B  agent 2 LOE Γ = diag(0.3, 0.5), agent 4 outage of actuator 2
  C  agent 6 actuator 2 stuck at 1 (the thesis prints u_3^2, docs/design/ch5.md §5.1), agent 3 outage of actuator 1
  D  agent 3 LOE Γ = diag(0.4, 0.3), agent 4 outage of actuator 2, agent 6 actuator 2 stuck at 1
The oracle's error is relative (Γ̂ = Γ (1 + e), ξ_M = e Γ̂): e = 0.2 gives
Γ̂ = 0.36 / 0.6 for B (docs/design/ch5.md §5.3: Γ + 0.08, ξ_M = 0.1 in the first design note) with a bound that covers the truth.
"""
import os
import re
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import ch3_suite  # noqa: E402  (shared helpers: fault rows, YAML lines)

REPO = ch3_suite.REPO
SUITE_DIR = os.path.join(REPO, "scenarios", "ch5")
BASE = os.path.join(REPO, "scenarios", "ch5_switching.yaml")
T_FAULT = 400
DELAYS = (10, 40, 80)
fault = ch3_suite.fault

# Table 5.1 as printed: (J^con, J^quad, percentage column).
THESIS = {
    "A": (1.4319e8, 5.8625e8, 309.42),
    ("B", 10): (2.85290e8, 8.5069e8, 66.7445), ("B", 40): (4.6336e8, 1.2193e9, 61.997), ("B", 80): (2.8363e9, 5.3597e9, 47.081),
    ("C", 10): (1.0823e9, 2.5618e9, 57.7549), ("C", 40): (8.9964e10, 1.737e11, 48.226), ("C", 80): (4.6880e11, 8.5470e11, 45.149),
    ("D", 10): (9.6067e8, 1.8192e9, 47.193), ("D", 40): (3.8690e10, 7.2626e10, 47.727), ("D", 80): (1.6346e11, 3.0603e11, 46.589),
}
FAULTS = {
    "B": ([fault(T_FAULT, 2, 1, "loe", 0.3), fault(T_FAULT, 2, 2, "loe", 0.5), fault(T_FAULT, 4, 2, "outage")], 0.2),
    "C": ([fault(T_FAULT, 6, 2, "stuck", value=1.0), fault(T_FAULT, 3, 1, "outage")], 0.0),
    "D": ([fault(T_FAULT, 3, 1, "loe", 0.4), fault(T_FAULT, 3, 2, "loe", 0.3), fault(T_FAULT, 4, 2, "outage"),
           fault(T_FAULT, 6, 2, "stuck", value=1.0)], 0.2),
}


def rows():
    """(label, stem, faults, delay, severity error, thesis (J^con, J^quad, %))."""
    out = [("A", "ch5_A", [], 0, 0.0, THESIS["A"])]
    for letter in ("B", "C", "D"):
        for d in DELAYS:
            faults, err = FAULTS[letter]
            out.append((f"{letter}; Δ = {d}", f"ch5_{letter}_d{d}", faults, d, err, THESIS[(letter, d)]))
    return out


def scenario_path(stem, k2="hull"):
    return os.path.join(SUITE_DIR, f"{stem}.yaml" if k2 == "hull" else f"{stem}.quad.yaml")


def body():
    """The base scenario without comments, name, fdi and design.ch5 (rewritten per variant)."""
    text = "".join(line for line in open(BASE) if not line.startswith("#") and not line.startswith("name:"))
    return text.split("\nfdi:")[0].rstrip() + "\n"


def scenario_text(row, k2):
    label, stem, faults, delay, err = row[:5]
    text = (f"# Thesis Table 5.1, row \"{label}\", K_2 by {'Algorithm 5.1 (M = 2)' if k2 == 'hull' else 'Lemma 5.3'}:\n"
            f"# written by launch_scripts/ch5_suite.py --write from scenarios/ch5_switching.yaml.\n"
            f"name: {stem.replace('_', '-')}{'' if k2 == 'hull' else '-quad'}\n" + body())
    text = re.sub(r"ch5: \{k2: \w+,", f"ch5: {{design_file: ch5.{k2}.design.json, k2: {k2},", text)
    if faults:
        text += "faults:\n" + "".join(ch3_suite.fault_yaml(f) for f in faults)
    return text + f"fdi:\n  mode: oracle\n  delay: {delay}\n  severity_error: {err}\n"


def write_all():
    ch3_suite.write_files(SUITE_DIR, ((scenario_path(row[1], k2), scenario_text(row, k2))
                                      for row in rows() for k2 in ("hull", "quad")))


if __name__ == "__main__":
    ch3_suite.main(sys.argv[1:], write_all, __doc__)
