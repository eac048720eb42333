#!/usr/bin/python3
"""Plots a transport result file like the seed's Fig. 8.

    /usr/bin/python3 clients/python/plot_transport.py RESULT.h5 [--out PREFIX]

writes PREFIX-transport.png with four panels: (a) mean v_x at the belt edge against belt
velocity per material and mass flow, with the 5-95 % band and the line v = v_belt;
(b) occupancy density against belt velocity per mass flow; (c) the v_x histograms at one
point; (d) the time series at that point (mean v_x of the crossings per bin, occupancy),
warm-up shaded. The point of (c) and (d) is the one nearest --velocity at the smallest
mass flow. Uses Debian's python3-h5py and python3-matplotlib (hence /usr/bin/python3).
"""
import argparse
import json
import sys

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from result_tables import read_table  # noqa: E402  (beside this script)


def select(table, mask, order_by=None):
    rows = {k: v[mask] for k, v in table.items()}
    if order_by is not None and len(rows[order_by]):
        order = np.argsort(rows[order_by], kind="stable")
        rows = {k: v[order] for k, v in rows.items()}
    return rows


def label(material):
    return material.replace("_", " ") if material else "all"


def plot_edge_velocity(ax, edge):
    # Colour by material, line style by mass flow (as in the seed's Fig. 8 (a)).
    colours = {m: "C%d" % i for i, m in enumerate(dict.fromkeys(edge["material"]))}
    styles = ["-", "--", ":", "-."]
    v_range = []
    for k, flow in enumerate(np.unique(edge["mass_flow"])):
        for material, colour in colours.items():
            rows = select(edge, (edge["mass_flow"] == flow) & (edge["material"] == material), "belt_velocity")
            ok = rows["count"] > 0
            if not ok.any():
                continue
            v = rows["belt_velocity"][ok]
            ax.plot(v, rows["mean_velocity"][ok], "o", ls=styles[k % len(styles)], color=colour, ms=4,
                    label="%s, %g g/s" % (label(material), 1e3 * flow))
            lo, hi = rows["velocity_p05"][ok], rows["velocity_p95"][ok]
            if len(v) > 1:
                ax.fill_between(v, lo, hi, color=colour, alpha=0.12)
            else:  # a band needs two points
                ax.errorbar(v, rows["mean_velocity"][ok], yerr=[rows["mean_velocity"][ok] - lo,
                                                                hi - rows["mean_velocity"][ok]],
                            color=colour, capsize=3, ls="none")
            v_range += [v.min(), v.max()]
    if v_range:
        ax.plot([min(v_range), max(v_range)], [min(v_range), max(v_range)], "k-", lw=0.8, label="v = v_belt")
    ax.set_xlabel("belt velocity [m/s]")
    ax.set_ylabel("mean v_x at the edge [m/s]")
    ax.set_title("(a) velocity entering the free flight (5-95 %)")
    ax.legend(fontsize=7)


def plot_occupancy(ax, points):
    for flow in np.unique(points["mass_flow"]):
        rows = select(points, points["mass_flow"] == flow, "belt_velocity")
        ax.errorbar(rows["belt_velocity"], 100 * rows["occupancy"], yerr=100 * rows["occupancy_std"], fmt="o-",
                    ms=4, capsize=2, label="%g g/s" % (1e3 * flow))
    ax.set_xlabel("belt velocity [m/s]")
    ax.set_ylabel("occupancy density [%]")
    ax.set_title("(b) covered fraction of the detection window")
    ax.legend(fontsize=7)


def plot_histograms(ax, hist, v_belt, flow):
    at = (hist["belt_velocity"] == v_belt) & (hist["mass_flow"] == flow)
    for material in dict.fromkeys(hist["material"][at]):
        rows = select(hist, at & (hist["material"] == material), "velocity_lo")
        edges = np.append(rows["velocity_lo"], rows["velocity_hi"][-1:])
        ax.stairs(rows["fraction"], edges, label=label(material))
    ax.axvline(v_belt, color="k", ls="--", lw=1, label="v_belt")
    ax.set_xlabel("v_x at the edge [m/s]")
    ax.set_ylabel("fraction of crossings")
    ax.set_title("(c) histogram at %.2f m/s, %g g/s" % (v_belt, 1e3 * flow))
    ax.legend(fontsize=7)


def plot_time_series(ax, series, v_belt, flow, warmup):
    at = (series["belt_velocity"] == v_belt) & (series["mass_flow"] == flow)
    for material in dict.fromkeys(series["material"][at]):
        rows = select(series, at & (series["material"] == material), "time")
        ok = np.isfinite(rows["mean_velocity"])
        ax.plot(rows["time"][ok], rows["mean_velocity"][ok], ".-", ms=3, lw=0.8, label="v_x, " + label(material))
    ax.set_xlabel("time [s]")
    ax.set_ylabel("mean v_x of the crossings [m/s]")
    if warmup is not None:
        ax.axvspan(0, warmup, color="0.9", label="warm-up")
    everything = select(series, at & (series["material"] == ""), "time")
    if len(everything["time"]):
        occ = ax.twinx()
        occ.plot(everything["time"], 100 * everything["occupancy"], color="0.4", lw=1)
        occ.set_ylabel("occupancy [%] (grey)")
    ax.set_title("(d) time series at %.2f m/s, %g g/s" % (v_belt, 1e3 * flow))
    ax.legend(fontsize=7, loc="lower right")


def warmup_of(f):
    try:
        scenario = json.loads(f["/scenario"][()])
        return float(scenario["transport"]["warmup"])
    except (KeyError, ValueError, TypeError):
        return None


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("result")
    parser.add_argument("--out", default=None, help="output prefix (default: the result path without .h5)")
    parser.add_argument("--velocity", type=float, default=1.5, help="belt velocity of panels (c), (d) [m/s]")
    args = parser.parse_args(argv)
    prefix = args.out or args.result.rsplit(".h5", 1)[0]
    with h5py.File(args.result, "r") as f:
        if f.attrs.get("run_kind") != "transport":
            sys.exit("%s: not a transport result" % args.result)
        edge = read_table(f, "/transport/edge")
        points = read_table(f, "/transport/points")
        hist = read_table(f, "/transport/histogram")
        series = read_table(f, "/transport/time_series")
        warmup = warmup_of(f)
    if not len(points["belt_velocity"]):
        sys.exit("%s: no transport points" % args.result)
    flow = points["mass_flow"].min()
    velocities = points["belt_velocity"][points["mass_flow"] == flow]
    v_belt = velocities[np.argmin(np.abs(velocities - args.velocity))]

    fig, axes = plt.subplots(2, 2, figsize=(11, 8.4), constrained_layout=True)
    plot_edge_velocity(axes[0, 0], edge)
    plot_occupancy(axes[0, 1], points)
    plot_histograms(axes[1, 0], hist, v_belt, flow)
    plot_time_series(axes[1, 1], series, v_belt, flow, warmup)
    for ax in axes.flat:
        ax.grid(alpha=0.3)
    fig.suptitle("transport on the belt (seed Fig. 8)")
    path = prefix + "-transport.png"
    fig.savefig(path, dpi=110)
    plt.close(fig)
    print(path)


if __name__ == "__main__":
    main(sys.argv[1:])
