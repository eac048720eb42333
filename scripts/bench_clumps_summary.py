#!/usr/bin/python3
"""The table of scripts/bench_clumps_vs_lammps.sh from its results file (lines
"code N threads sphere_steps_per_s cpu_percent mean_z ke"): median rates over the rounds,
per core, ours against LAMMPS, the 1 -> 2 thread gains, and the physics check.

Physics check: the scene is a granular collapse, which is chaotic: two codes that integrate
the same model with other operations (LAMMPS's rigid-body update is not ours) follow
different trajectories from the same lattice, so what must agree is the bulk state after the
same steps, not the bits. The margins: the mean height of the centres of mass within 1 %
(the pack's depth, which gravity and the contact stiffness set), the kinetic energy within
10 % (mid-collapse it is carried by the fastest clumps, so it is the noisier of the two).
Each code's own 1 vs 2 thread difference is printed beside."""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from bench_rate_tables import print_rate_tables  # noqa: E402

HEIGHT_MARGIN, KE_MARGIN = 0.01, 0.10


def main(path):
    rates, physics = {}, {}
    for line in open(path):
        code, n, t, rate, _cpu, z, ke = line.split()
        key = (code, int(n), int(t))
        rates.setdefault(key, []).append(float(rate) / 1e6)
        physics[key] = (float(z), float(ke))  # the same every round (deterministic per code and threads)
    med = print_rate_tables(rates)
    sizes = sorted({k[1] for k in med})
    print()
    print(f"== physics after the same steps (margins: mean height {HEIGHT_MARGIN:.0%}, kinetic energy {KE_MARGIN:.0%})")
    print(f"{'N':>6} {'thr':>3} | {'mean z ours':>11} {'LAMMPS':>9} {'diff':>7} | {'KE ours':>9} {'LAMMPS':>9} {'diff':>7} | ok")
    failed = False
    for n in sizes:
        for t in (1, 2):
            o, l = physics.get(("ours", n, t)), physics.get(("lammps", n, t))
            if o is None or l is None:
                continue
            dz, dk = o[0] / l[0] - 1.0, o[1] / l[1] - 1.0
            ok = abs(dz) <= HEIGHT_MARGIN and abs(dk) <= KE_MARGIN
            failed |= not ok
            print(f"{n:>6} {t:>3} | {o[0]:11.5f} {l[0]:9.5f} {dz:+7.2%} | {o[1]:9.5f} {l[1]:9.5f} {dk:+7.2%} | {'yes' if ok else 'NO'}")
        for code in ("ours", "lammps"):
            a, b = physics.get((code, n, 1)), physics.get((code, n, 2))
            if a and b:
                print(f"{n:>6}     {code} 1 vs 2 threads: mean z {a[0] / b[0] - 1.0:+.2%}, KE {a[1] / b[1] - 1.0:+.2%}")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1]))
