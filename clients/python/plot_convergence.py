#!/usr/bin/python3
"""Plots a convergence result file: the work-precision table of one subject.

    /usr/bin/python3 clients/python/plot_convergence.py RESULT.h5 [--out PREFIX]

writes PREFIX-convergence.png and PREFIX-convergence.svg with two log-log panels from
/convergence/table (storage/FORMAT.md): (a) error against wall time, the work-precision
diagram (lower left is better); (b) error against the step (time_step; for an adaptive
integrator the mean step, flight time / steps, is not known, so its rows are drawn against
1/steps scaled to meet its first row's step), with the fitted order of each line from
/convergence/orders in the legend and a dashed slope of the formal order for comparison.
One line per quantity and integrator; rows with zero error (the reference itself) are
left out. Sorting rates also get their Wilson 95 % half-width as a dotted line beside the
error: below it, the discretisation error is hidden by the counting.
PREFIX defaults to the result file's path without ".h5".
Uses Debian's python3-h5py and python3-matplotlib (hence /usr/bin/python3).
"""
import argparse
import sys

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from result_tables import read_table  # noqa: E402  (beside this script)


def lines_of(table):
    """(quantity, integrator) -> row indices, in first-appearance order."""
    keys = []
    for q, i in zip(table["quantity"], table["integrator"]):
        if (q, i) not in keys:
            keys.append((q, i))
    return [(k, np.flatnonzero((table["quantity"] == k[0]) & (table["integrator"] == k[1]))) for k in keys]


def step_of(table, rows):
    h = table["time_step"][rows].astype(float)
    tol = table["tolerance"][rows]
    if (tol > 0).all():  # adaptive: 1/steps, scaled to the first row's trial step
        inv = 1.0 / table["steps"][rows].astype(float)
        return inv * (h[0] / inv[0])
    return h


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("result")
    ap.add_argument("--out", help="output prefix (default: the result path without .h5)")
    args = ap.parse_args(argv)
    prefix = args.out or (args.result[:-3] if args.result.endswith(".h5") else args.result)
    with h5py.File(args.result, "r") as f:
        table = read_table(f, "/convergence/table")
        orders = read_table(f, "/convergence/orders")
        subject = f["/convergence"].attrs.get("subject", "")
        if isinstance(subject, bytes):
            subject = subject.decode()
    fitted = {(q, i): (p, formal, smooth) for q, i, p, formal, smooth in zip(
        orders["quantity"], orders["integrator"], orders["fitted_order"], orders["formal_order"], orders["smooth"])}

    fig, (ax_w, ax_h) = plt.subplots(1, 2, figsize=(12, 4.8))
    for n, ((quantity, integrator), rows) in enumerate(lines_of(table)):
        err = table["error"][rows]
        keep = err > 0
        if not keep.any():
            continue
        colour = "C%d" % (n % 10)
        unit = table["unit"][rows][0]
        p, formal, smooth = fitted.get((quantity, integrator), (np.nan, np.nan, True))
        label = "%s, %s [%s]" % (quantity, integrator, unit)
        order_text = "p = %.2f" % p if np.isfinite(p) else "p = -"
        if np.isfinite(formal):
            order_text += " (formal %g%s)" % (formal, "" if smooth else ", not smooth")
        wall = table["wall_time_seconds"][rows]
        h = step_of(table, rows)
        ax_w.loglog(wall[keep], err[keep], "o-", color=colour, ms=4, label=label)
        ax_h.loglog(h[keep], err[keep], "o-", color=colour, ms=4, label=label + ": " + order_text)
        if np.isfinite(formal) and formal > 0 and keep.sum() >= 2:
            k = np.flatnonzero(keep)[0]
            hh = np.array([h[keep].min(), h[k]])
            ax_h.loglog(hh, err[k] * (hh / h[k]) ** formal, "--", color=colour, lw=0.8, alpha=0.6)
        lo, hi = table["interval_lo"][rows], table["interval_hi"][rows]
        if np.isfinite(lo).any():
            half = 0.5 * (hi - lo)
            ax_h.loglog(h, half, ":", color=colour, lw=1.2, label=quantity + ": Wilson 95 % half-width")
    ax_w.set_xlabel("wall time per run [s]")
    ax_w.set_ylabel("error against the reference")
    ax_w.set_title("(a) work-precision: %s" % subject)
    ax_h.set_xlabel("step [s]")
    ax_h.set_ylabel("error against the reference")
    ax_h.set_title("(b) error against step (dashed: formal order)")
    for ax in (ax_w, ax_h):
        ax.grid(True, which="both", lw=0.3, alpha=0.5)
        ax.legend(fontsize=7, loc="best")
    fig.tight_layout()
    for ext in ("png", "svg"):
        path = "%s-convergence.%s" % (prefix, ext)
        fig.savefig(path, dpi=120)
        print(path)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
