#!/usr/bin/python3
"""Plots an adjustment result file like the seed's Figs. 11-12, plus the work-precision
diagram of the flight integrators.

    /usr/bin/python3 clients/python/plot_adjustment.py RESULT.h5 [--out PREFIX]

writes PREFIX-arrangement.png (O.1: displacements and rotations of reject container and
nozzle against particle velocity), PREFIX-timing.png (O.2: activation duration, offset and
x_A) and PREFIX-work-precision.png (end-point error against wall time per integrator).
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


def by_material(table):
    for material in dict.fromkeys(table["material"]):
        mask = table["material"] == material
        order = np.argsort(table["particle_velocity"][mask])
        yield material, {k: v[mask][order] for k, v in table.items()}


def plot_panels(table, panels, title, path):
    fig, axes = plt.subplots(1, len(panels), figsize=(4.2 * len(panels), 3.6), constrained_layout=True)
    for ax, (column, scale, label) in zip(np.atleast_1d(axes), panels):
        for material, rows in by_material(table):
            ax.plot(rows["particle_velocity"], scale * rows[column], "o-", label=material.replace("_", " "))
        ax.set_xlabel("particle velocity [m/s]")
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
    np.atleast_1d(axes)[0].legend()
    fig.suptitle(title)
    fig.savefig(path, dpi=110)
    plt.close(fig)


def plot_work_precision(f, path):
    wp = read_table(f, "/adjustment/work_precision")
    attrs = f["/adjustment/work_precision"].attrs
    fig, ax = plt.subplots(figsize=(6.4, 4.4), constrained_layout=True)
    for integrator in dict.fromkeys(wp["integrator"]):
        m = wp["integrator"] == integrator
        ax.loglog(1e6 * wp["wall_time_seconds"][m], wp["end_point_error"][m], "o-", label=integrator)
    seed = wp["seed_setting"] > 0
    if seed.any():
        ax.loglog(1e6 * wp["wall_time_seconds"][seed], wp["end_point_error"][seed], "k*", ms=14,
                  label="seed: Euler, 0.1 ms")
    ax.set_xlabel("wall time, 12 flights [us]")
    ax.set_ylabel("end-point error [m]")
    ax.set_title("work-precision, %s at %.2f m/s" % (attrs["material"], attrs["belt_velocity"]))
    ax.grid(alpha=0.3, which="both")
    ax.legend()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("result")
    parser.add_argument("--out", default=None, help="output prefix (default: the result path without .h5)")
    args = parser.parse_args(argv)
    prefix = args.out or args.result.rsplit(".h5", 1)[0]
    with h5py.File(args.result, "r") as f:
        if f.attrs.get("run_kind") != "adjustment":
            sys.exit("%s: not an adjustment result" % args.result)
        table = read_table(f, "/adjustment/table")
        plot_panels(table, [("delta_alpha_deg", 1, "reject container rotation [deg]"),
                            ("delta_x_c", 1e3, "reject container displacement [mm]"),
                            ("delta_beta_deg", 1, "nozzle rotation [deg]"),
                            ("delta_x_n", 1e3, "nozzle displacement [mm]")],
                    "O.1: arrangement (jet permanently open)", prefix + "-arrangement.png")
        plot_panels(table, [("activation_duration", 1e3, "activation duration [ms]"),
                            ("activation_offset", 1e3, "activation offset [ms]"),
                            ("activation_x", 1e3, "activation position x_A [mm]"),
                            ("deflection_angle_deg", 1, "deflection angle [deg]")],
                    "O.2: valve timing", prefix + "-timing.png")
        plot_work_precision(f, prefix + "-work-precision.png")
    for suffix in ("arrangement", "timing", "work-precision"):
        print("%s-%s.png" % (prefix, suffix))


if __name__ == "__main__":
    main(sys.argv[1:])
