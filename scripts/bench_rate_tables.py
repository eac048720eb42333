"""The rate tables of the benchmarks against LAMMPS (scripts/bench_dem_vs_lammps.sh,
scripts/bench_clumps_vs_lammps.sh): medians over the rounds, per core, ours against
LAMMPS, and the gains from one to two threads (ours) and ranks (LAMMPS)."""
import statistics


def print_rate_tables(runs):
    """runs: {("ours" | "lammps", N, threads): [M sphere-steps/s of each round]}.
    Returns the medians by the same keys."""
    med = {k: statistics.median(v) for k, v in runs.items()}
    sizes = sorted({k[1] for k in med})
    print(f"== medians over the rounds, M sphere-steps/s (per core = total / threads)")
    print(f"{'N':>6} {'thr':>3} | {'ours':>7} {'LAMMPS':>7} | {'ours/core':>9} {'LAMMPS/core':>11} | {'ours/LAMMPS':>11}")
    for n in sizes:
        for t in (1, 2):
            o, l = med.get(("ours", n, t)), med.get(("lammps", n, t))
            if o is not None and l is not None:
                print(f"{n:>6} {t:>3} | {o:7.2f} {l:7.2f} | {o / t:9.2f} {l / t:11.2f} | {o / l:10.2f}x")
    print()
    print(f"{'N':>6} | {'ours 1->2 threads':>17} {'LAMMPS 1->2 ranks':>17}")
    for n in sizes:
        o1, o2, l1, l2 = (med.get((c, n, t)) for c in ("ours", "lammps") for t in (1, 2))
        if None not in (o1, o2, l1, l2):
            print(f"{n:>6} | {o2 / o1:16.2f}x {l2 / l1:16.2f}x")
    return med
