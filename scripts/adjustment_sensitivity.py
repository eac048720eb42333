#!/usr/bin/env python3
"""The sensitivity study of the 2D adjustment model (PHYSICS.md §6; issue "The seed's answers").

Runs the seed's adjustment scenario (scenarios/seed_adjustment.json) through sorter-sim, the
same path a job takes, for every cell of

    pairing {envelope, physical} x (clearance, opening margin) x jet source

and reports per material: the pulse Δt at 1.1 m/s, the Spearman rank correlation of Δt
against belt velocity, τ at 1.1 m/s, the lift the pulse must give at 1.1 m/s, the fewest of
the 12 representatives that hit the reject opening with the pulse over all velocities, and
the jet's momentum flux per outlet (from the result's provenance).

The lift is the height of the O.2 window's lower end (the reject pivot P0 moved the opening
margin up along the opening) above the undeflected parabola z = h - g x^2 / (2 v_p^2) at
that x: how far the pulse must raise the stream's lowest particle.

Usage:
  python3 scripts/adjustment_sensitivity.py [--sim build/bin/sorter-sim] [--out docs/adjustment-sensitivity]
      [--quick] [--seeds 1,2] [--jobs 1]
--quick runs 3 velocities with a small GA (a smoke test of the script, not a study).
Writes <out>.md (tables) and <out>.csv (every cell and velocity).
"""
import argparse
import copy
import csv
import json
import math
import os
import subprocess
import sys
import tempfile
import time
from concurrent.futures import ThreadPoolExecutor

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
PAIRINGS = ["REPRESENTATIVE_PAIRING_ENVELOPE", "REPRESENTATIVE_PAIRING_PHYSICAL"]
# (clearance, opening margin). A 30 mm margin leaves no window in the 58.6 mm opening (the
# margin comes off both ends), so the largest margin is 25 mm.
LIFTS_MM = [(5, 5), (15, 5), (30, 5), (5, 15), (5, 25)]
SOURCES = [
    "JET_SOURCE_SONIC_AT_AMBIENT_DENSITY",
    "JET_SOURCE_CHOKED_MOMENTUM",
    "JET_SOURCE_INCOMPRESSIBLE_GAUGE",
    "JET_SOURCE_INCOMPRESSIBLE_ABSOLUTE",
]
VELOCITIES = [0.9, 1.1, 1.5, 1.9, 2.3, 2.9]
GRAVITY = 9.81


def short(name):
    for prefix in ("REPRESENTATIVE_PAIRING_", "JET_SOURCE_"):
        if name.startswith(prefix):
            return name[len(prefix):].lower()
    return name


def ranks(values):
    order = sorted(range(len(values)), key=lambda i: values[i])
    r = [0.0] * len(values)
    i = 0
    while i < len(order):  # average ranks of ties
        j = i
        while j + 1 < len(order) and values[order[j + 1]] == values[order[i]]:
            j += 1
        for k in range(i, j + 1):
            r[order[k]] = (i + j) / 2.0
        i = j + 1
    return r


def spearman(x, y):
    a, b = ranks(x), ranks(y)
    n = len(a)
    ma, mb = sum(a) / n, sum(b) / n
    sab = sum((p - ma) * (q - mb) for p, q in zip(a, b))
    saa = sum((p - ma) ** 2 for p in a)
    sbb = sum((q - mb) ** 2 for q in b)
    return sab / math.sqrt(saa * sbb) if saa > 0 and sbb > 0 else float("nan")


def lift_m(row, scenario, margin):
    rc = scenario["sorter"]["rejectContainer"]
    alpha = math.radians(row.get("alphaDeg", 0.0))
    x_w = row.get("xC", 0.0) - margin * math.cos(alpha)
    z_w = rc["z"] + margin * math.sin(alpha)
    v = row.get("particleVelocity", 0.0)
    return z_w + GRAVITY * x_w * x_w / (2.0 * v * v)


def cell_scenario(base, pairing, clearance_mm, margin_mm, source, seed, quick):
    s = copy.deepcopy(base)
    s["seed"] = str(seed)
    s["jet"]["analyticTwinJet"]["source"] = source
    a = s["adjustment"]
    a["representativePairing"] = pairing
    a["clearance"] = clearance_mm / 1000.0
    a["openingMargin"] = margin_mm / 1000.0
    a["integration"] = {"integrator": "INTEGRATOR_RK4"}  # the default step: 1 ms or the stable one
    a["workPrecision"] = {"enabled": False}
    if quick:
        a["beltVelocities"] = [0.9, 1.1, 2.9]
        a["geneticAlgorithm"] = {"population": 24, "minGenerations": 3, "maxGenerations": 4, "stallGenerations": 2}
    else:
        a["beltVelocities"] = VELOCITIES  # the scenario's own GA (the default: 300, 30-50 generations)
    return s


def run_cell(sim, scenario, threads):
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "scenario.json")
        with open(path, "w") as f:
            json.dump(scenario, f)
        started = time.time()
        out = subprocess.run([sim, "run", path, "--out", os.path.join(tmp, "result.h5"), "--quiet",
                              "--threads", str(threads)], capture_output=True, text=True)
        if out.returncode != 0:
            raise RuntimeError(out.stderr.strip() or out.stdout.strip())
        return json.loads(out.stdout), time.time() - started


def summarise(result, scenario, margin):
    rows = result["adjustment"]["rows"]
    prov = result.get("provenance", {})
    out = {}
    for material in sorted({r["material"] for r in rows}):
        mine = [r for r in rows if r["material"] == material]
        v = [r["beltVelocity"] for r in mine]
        dt = [r.get("activationDuration", 0.0) for r in mine]
        at = min(mine, key=lambda r: abs(r["beltVelocity"] - 1.1))
        out[material] = {
            "dt_ms": 1e3 * at.get("activationDuration", 0.0),
            "rho": spearman(v, dt),
            "tau_ms": 1e3 * at.get("activationOffset", 0.0),
            "lift_mm": 1e3 * lift_m(at, scenario, margin),
            "hits": min(r.get("hitsTiming", 0) for r in mine),
            "dt_first_last_ms": (1e3 * dt[0], 1e3 * dt[-1]),
            "rows": mine,
        }
    return out, prov.get("jetMomentumFluxPerOutlet", float("nan"))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--sim", default=os.path.join(ROOT, "build", "bin", "sorter-sim"))
    ap.add_argument("--scenario", default=os.path.join(ROOT, "scenarios", "seed_adjustment.json"))
    ap.add_argument("--out", default=os.path.join(ROOT, "docs", "adjustment-sensitivity"))
    ap.add_argument("--seeds", default="1", help="GA seeds, comma separated; the default cell runs with each")
    ap.add_argument("--jobs", type=int, default=1, help="cells run at once")
    ap.add_argument("--threads", type=int, default=0, help="threads per cell (0 = all cores / jobs)")
    ap.add_argument("--quick", action="store_true")
    args = ap.parse_args()
    with open(args.scenario) as f:
        base = json.load(f)
    seeds = [int(s) for s in args.seeds.split(",")]
    threads = args.threads or max(1, (os.cpu_count() or 1) // max(1, args.jobs))
    cells = [(p, c, m, src, seeds[0]) for p in PAIRINGS for (c, m) in LIFTS_MM for src in SOURCES]
    default = ("REPRESENTATIVE_PAIRING_ENVELOPE", 5, 5, "JET_SOURCE_CHOKED_MOMENTUM")
    cells += [default + (s,) for s in seeds[1:]]

    results = {}
    started = time.time()

    def work(cell):
        pairing, clearance, margin, source, seed = cell
        scenario = cell_scenario(base, pairing, clearance, margin, source, seed, args.quick)
        result, wall = run_cell(args.sim, scenario, threads)
        summary, flux = summarise(result, scenario, margin / 1000.0)
        return cell, summary, flux, wall

    with ThreadPoolExecutor(max_workers=max(1, args.jobs)) as pool:
        for done, (cell, summary, flux, wall) in enumerate(pool.map(work, cells), 1):
            results[cell] = (summary, flux)
            print(f"[{done}/{len(cells)}] {short(cell[0])} clearance {cell[1]} mm margin {cell[2]} mm "
                  f"{short(cell[3])} seed {cell[4]}: {wall:.0f} s", file=sys.stderr, flush=True)

    materials = sorted({m for summary, _ in results.values() for m in summary})
    with open(args.out + ".csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["pairing", "clearance_mm", "margin_mm", "source", "seed", "momentum_flux_n", "material",
                    "belt_velocity", "activation_duration_ms", "activation_offset_ms", "hits_timing",
                    "lift_mm"])
        for cell, (summary, flux) in results.items():
            for material in materials:
                for r in summary[material]["rows"]:
                    w.writerow([short(cell[0]), cell[1], cell[2], short(cell[3]), cell[4], f"{flux:.4f}", material,
                                r["beltVelocity"], f"{1e3 * r.get('activationDuration', 0.0):.4f}",
                                f"{1e3 * r.get('activationOffset', 0.0):.4f}", r.get("hitsTiming", 0),
                                f"{1e3 * lift_m(r, cell_scenario(base, *cell, args.quick), cell[2] / 1000.0):.2f}"])
    lines = [
        "# Adjustment model: sensitivity of the pulse to pairing, lift and jet source",
        "",
        f"Made by `/usr/bin/python3 scripts/adjustment_sensitivity.py{' --quick' if args.quick else ''}"
        f" --seeds {args.seeds}` from `scenarios/seed_adjustment.json` through sorter-sim "
        f"({len(cells)} cells, {time.time() - started:.0f} s). Velocities "
        f"{', '.join(str(v) for v in (VELOCITIES if not args.quick else [0.9, 1.1, 2.9]))} m/s; "
        "the scenario's GA (population 300, 30-50 generations); RK4 at its default step.",
        "",
        "Columns: Δt and τ at 1.1 m/s (ms); ρ: Spearman rank correlation of Δt against belt velocity "
        "(seed: Δt falls, ρ < 0); lift at 1.1 m/s (mm, the window's lower end above the undeflected "
        "stream); hits: the fewest of 12 representatives in the opening with the pulse, over all "
        "velocities; J: momentum flux per outlet (N). Seed: Δt 4.4 ms at 1.1 m/s, falling with velocity.",
        "",
    ]
    for material in materials:
        lines += [f"## {material}", "",
                  "| pairing | clearance / margin (mm) | jet source | J (N) | seed | Δt 1.1 (ms) | Δt 0.9 → 2.9 (ms) | ρ | τ 1.1 (ms) | lift 1.1 (mm) | hits |",
                  "|---|---|---|---|---|---|---|---|---|---|---|"]
        for cell, (summary, flux) in results.items():
            s = summary[material]
            lines.append(
                f"| {short(cell[0])} | {cell[1]} / {cell[2]} | {short(cell[3])} | {flux:.3f} | {cell[4]} | "
                f"{s['dt_ms']:.2f} | {s['dt_first_last_ms'][0]:.2f} → {s['dt_first_last_ms'][1]:.2f} | "
                f"{s['rho']:+.2f} | {s['tau_ms']:.2f} | {s['lift_mm']:.1f} | {s['hits']} |")
        lines.append("")
    with open(args.out + ".md", "w") as f:
        f.write("\n".join(lines))
    print(f"wrote {args.out}.md and {args.out}.csv", file=sys.stderr)


if __name__ == "__main__":
    main()
