"""Measures of the chapter-4 integration tests on trajectory.csv rows (harness.read_trajectory):
the success criterion of section 4.3 is a steady surge error below 10 %."""


def surge_error(rows, t_from):
    """max over followers and t >= t_from of |u_i - u_0| / |u_0|."""
    lead = {r["t"]: r["x1"] for r in rows[0]}
    worst = 0.0
    for vid, series in rows.items():
        if vid == 0:
            continue
        for r in series:
            if r["t"] >= t_from and abs(lead.get(r["t"], 0.0)) > 1e-9:
                worst = max(worst, abs(r["x1"] - lead[r["t"]]) / abs(lead[r["t"]]))
    return worst
