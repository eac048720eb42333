"""The nightly sweep's regression check: tonight's sweep table against the previous
night's CSV (the one nightly_sweep.py wrote), row by row.

Rows are matched on the grid point (belt_velocity, mass_flow, mixture, model,
valve_mode). A regression is a matched point whose TNR or TPR fell by more than
`threshold` (an absolute difference of rates, e.g. 0.05 = five percentage points), or a
point that SUCCEEDED last night and did not tonight. Points new tonight, or gone, are
reported but are not regressions (the sweep's grid may be changed on purpose). A rate
that is NaN on either night (no particle of that class had a fate) is not compared.
"""
import csv
import math
import os
import re

KEY = ("belt_velocity", "mass_flow", "mixture", "model", "valve_mode")
RATES = ("tnr", "tpr")
# What the CSV holds, in this order (a subset of sorter.v1.SweepRow's fields).
CSV_FIELDS = ("child_job", "belt_velocity", "mass_flow", "mixture", "model", "valve_mode", "state",
              "tnr", "tnr_lo", "tnr_hi", "tpr", "tpr_lo", "tpr_hi", "reject_lost_share", "accept_lost_share",
              "activations", "narrowed_share", "measured_particle_velocity", "wall_time_seconds")
DATE_DIR = re.compile(r"^\d{4}-\d{2}-\d{2}$")
CSV_NAME = "sweep.csv"


def _key(row):
    return tuple(f"{float(row[k]):.9g}" if k in ("belt_velocity", "mass_flow") else str(row[k]) for k in KEY)


def write_csv(path, rows):
    """rows: dicts with CSV_FIELDS keys (floats written with repr, so they read back exactly)."""
    with open(path, "w", newline="", encoding="utf-8") as f:
        w = csv.DictWriter(f, fieldnames=CSV_FIELDS)
        w.writeheader()
        for r in rows:
            w.writerow({k: repr(r[k]) if isinstance(r[k], float) else r[k] for k in CSV_FIELDS})


def read_csv(path):
    with open(path, newline="", encoding="utf-8") as f:
        rows = list(csv.DictReader(f))
    for r in rows:
        for k in CSV_FIELDS:
            if k not in ("child_job", "mixture", "model", "valve_mode", "state"):
                r[k] = float(r[k])
    return rows


def previous_csv(reports_dir, date):
    """The CSV of the latest dated report folder before `date` (YYYY-MM-DD), or None."""
    if not os.path.isdir(reports_dir):
        return None
    earlier = sorted(d for d in os.listdir(reports_dir)
                     if DATE_DIR.match(d) and d < date and os.path.isfile(os.path.join(reports_dir, d, CSV_NAME)))
    return os.path.join(reports_dir, earlier[-1], CSV_NAME) if earlier else None


def compare(tonight, previous, threshold):
    """Returns (regressions, notes): lists of human-readable lines."""
    before = {_key(r): r for r in previous}
    regressions, notes = [], []
    for row in tonight:
        key = _key(row)
        old = before.pop(key, None)
        where = ", ".join(f"{k}={v}" for k, v in zip(KEY, key))
        if old is None:
            notes.append(f"new point: {where}")
            continue
        if old["state"] == "SUCCEEDED" and row["state"] != "SUCCEEDED":
            regressions.append(f"{where}: {row['state']} (was SUCCEEDED)")
            continue
        for rate in RATES:
            a, b = float(old[rate]), float(row[rate])
            if math.isnan(a) or math.isnan(b):
                continue
            if a - b > threshold:
                regressions.append(f"{where}: {rate.upper()} {b:.4f} (was {a:.4f}, fell {a - b:.4f} > {threshold})")
    for key in before:
        notes.append("point gone: " + ", ".join(f"{k}={v}" for k, v in zip(KEY, key)))
    return regressions, notes
