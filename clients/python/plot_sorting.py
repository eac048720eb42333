#!/usr/bin/python3
"""Plots a sorting result file: the rates over simulated time and the nozzle activity.

    /usr/bin/python3 clients/python/plot_sorting.py RESULT.h5 [--out PREFIX] [--bin SECONDS]

writes PREFIX-sorting.png with three panels: (a) TNR (reject in the reject container) and
TPR (accept in the accept container) against simulated time from /sorting/rate_series,
each with its Wilson 95 % band, the warm-up shaded and the final rates of /sorting/rates
marked at the end; (b) the nozzle activity raster from /sorting/nozzle_log: nozzle
against time, each commanded window drawn from its effective start to its effective end
(a log of more than --max-segments rows is drawn as a raster of open time per nozzle and
time bin instead), narrowed windows orange, blocked ones as red crosses at their requested
start; (c) activations after the warm-up against time. The log is read a block at a time,
so a log of millions of rows does not have to fit in memory at once.
Uses Debian's python3-h5py and python3-matplotlib (hence /usr/bin/python3).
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

LOG = "/sorting/nozzle_log"
BLOCK = 1 << 18  # rows read at a time


def scenario_of(f):
    try:
        return json.loads(f["/scenario"][()])
    except (KeyError, ValueError, TypeError):
        return {}


def warmup_of(scenario):
    try:
        return float(scenario["sortingRun"]["warmup"])
    except (KeyError, ValueError, TypeError):
        return None


def nozzle_count_of(scenario, log):
    try:
        return int(scenario["sorter"]["nozzleBar"]["nozzleCount"])
    except (KeyError, ValueError, TypeError):
        counts = log.attrs.get("rows_per_nozzle")
        return len(counts) if counts is not None and len(counts) else 32


def log_blocks(log):
    """Yields the log's columns a block of rows at a time."""
    rows = log["nozzle"].shape[0]
    names = ["nozzle", "requested_start", "effective_start", "effective_end", "narrowed", "blocked"]
    for first in range(0, rows, BLOCK):
        yield {n: log[n][first:first + BLOCK] for n in names}


def plot_rates(ax, series, rates, warmup):
    t = series["time"]
    for name, key, colour, cls in (("TNR", "tnr", "C3", "reject"), ("TPR", "tpr", "C2", "accept")):
        rate, lo, hi = series[key], series[key + "_lo"], series[key + "_hi"]
        ok = np.isfinite(rate)
        if not ok.any():
            continue
        ax.plot(t[ok], 100 * rate[ok], color=colour, lw=1.2, label=name)
        ax.fill_between(t[ok], 100 * lo[ok], 100 * hi[ok], color=colour, alpha=0.18, lw=0)
        final = rates["particle_class"] == cls
        if final.any() and np.isfinite(rates["rate"][final][0]):
            r, rlo, rhi = rates["rate"][final][0], rates["rate_lo"][final][0], rates["rate_hi"][final][0]
            ax.errorbar([t[ok][-1]], [100 * r], yerr=[[100 * (r - rlo)], [100 * (rhi - r)]], fmt="o", color=colour,
                        capsize=3, ms=4, label="%s %.1f %% [%.1f, %.1f] (n = %d)" % (
                            name, 100 * r, 100 * rlo, 100 * rhi, rates["with_fate"][final][0]))
    if warmup:
        ax.axvspan(0, warmup, color="0.9", label="warm-up (no fates counted)")
    ax.set_ylim(-2, 102)
    ax.set_xlabel("simulated time [s]")
    ax.set_ylabel("rate [%]")
    ax.set_title("(a) rates with Wilson 95 % intervals")
    ax.legend(fontsize=7, loc="lower left")


def plot_activity(ax, log, nozzles, duration, max_segments, bin_width):
    rows = log["nozzle"].shape[0]
    if rows == 0:
        ax.text(0.5, 0.5, "no nozzle commands", ha="center", va="center", transform=ax.transAxes)
    elif rows <= max_segments:
        for b in log_blocks(log):
            open_ = b["blocked"] == 0
            plain = open_ & (b["narrowed"] == 0)
            narrowed = open_ & (b["narrowed"] != 0)
            ax.hlines(b["nozzle"][plain], b["effective_start"][plain], b["effective_end"][plain], color="C0", lw=2)
            ax.hlines(b["nozzle"][narrowed], b["effective_start"][narrowed], b["effective_end"][narrowed],
                      color="C1", lw=2)
            blocked = ~open_
            if blocked.any():
                ax.plot(b["requested_start"][blocked], b["nozzle"][blocked], "x", color="C3", ms=4)
        ax.plot([], [], color="C0", lw=2, label="window")
        ax.plot([], [], color="C1", lw=2, label="narrowed")
        ax.plot([], [], "x", color="C3", label="blocked")
        ax.legend(fontsize=7, loc="upper right")
    else:
        # Open time per (nozzle, time bin), accumulated block by block.
        bins = max(1, int(np.ceil(duration / bin_width)))
        raster = np.zeros((nozzles, bins))
        edges = np.arange(bins + 1) * bin_width
        for b in log_blocks(log):
            open_ = (b["blocked"] == 0) & (b["nozzle"] >= 0) & (b["nozzle"] < nozzles)
            start, end, nozzle = b["effective_start"][open_], b["effective_end"][open_], b["nozzle"][open_]
            first = np.clip((start / bin_width).astype(int), 0, bins - 1)
            last = np.clip((end / bin_width).astype(int), 0, bins - 1)
            for k in range(int((last - first).max(initial=0)) + 1):
                cell = np.minimum(first + k, bins - 1)
                lo = np.maximum(start, edges[cell])
                hi = np.minimum(end, edges[cell + 1])
                np.add.at(raster, (nozzle, cell), np.clip(hi - lo, 0, None) * (first + k <= last))
        image = ax.imshow(100 * raster / bin_width, aspect="auto", origin="lower", cmap="Blues",
                          extent=[0, bins * bin_width, -0.5, nozzles - 0.5], interpolation="nearest")
        plt.colorbar(image, ax=ax, label="open [% of bin]")
    ax.set_xlim(0, duration)
    ax.set_ylim(-0.5, nozzles - 0.5)
    ax.set_xlabel("simulated time [s]")
    ax.set_ylabel("nozzle (along y)")
    ax.set_title("(b) nozzle activity, %d commands" % rows)


def plot_activations(ax, series, warmup):
    ax.plot(series["time"], series["activations"], color="C0", lw=1.2)
    if warmup:
        ax.axvspan(0, warmup, color="0.9")
    ax.set_xlabel("simulated time [s]")
    ax.set_ylabel("activations after the warm-up")
    ax.set_title("(c) nozzle activations")


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("result")
    parser.add_argument("--out", default=None, help="output prefix (default: the result path without .h5)")
    parser.add_argument("--bin", type=float, default=0.005, help="time bin of the activity raster [s]")
    parser.add_argument("--max-segments", type=int, default=20000,
                        help="largest log drawn window by window; above it, a raster")
    args = parser.parse_args(argv)
    prefix = args.out or args.result.rsplit(".h5", 1)[0]
    with h5py.File(args.result, "r") as f:
        if f.attrs.get("run_kind") != "sorting":
            sys.exit("%s: not a sorting result" % args.result)
        series = read_table(f, "/sorting/rate_series")
        rates = read_table(f, "/sorting/rates")
        summary = read_table(f, "/sorting/summary")
        scenario = scenario_of(f)
        warmup = warmup_of(scenario)
        duration = float(summary["simulated_time"][0]) if len(summary["simulated_time"]) else 0.0
        if len(series["time"]):
            duration = max(duration, float(series["time"].max()))

        fig, axes = plt.subplots(3, 1, figsize=(10, 11), constrained_layout=True)
        plot_rates(axes[0], series, rates, warmup)
        plot_activity(axes[1], f[LOG], nozzle_count_of(scenario, f[LOG]), duration, args.max_segments, args.bin)
        plot_activations(axes[2], series, warmup)
    for ax in axes.flat:
        ax.grid(alpha=0.3)
    title = "sorting"
    if len(summary["model"]):
        title = "sorting: %s, %s valves, %.2f m/s, %g g/s" % (
            summary["model"][0], summary["valve_mode"][0], summary["belt_velocity"][0], 1e3 * summary["mass_flow"][0])
    fig.suptitle(title)
    path = prefix + "-sorting.png"
    fig.savefig(path, dpi=110)
    plt.close(fig)
    print(path)


if __name__ == "__main__":
    main(sys.argv[1:])
