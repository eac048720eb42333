#!/usr/bin/python3
"""The nightly velocity sweep (cron-able): submits the configured sweep to sorterd, waits
for it, writes a dated report and compares it with the previous night's.

    nightly_sweep.py --server HOST:PORT [--scenario scenarios/seed_sweep_section6.json]
                     [--reports reports/nightly] [--threshold 0.05] [--date YYYY-MM-DD]
                     [--token TOKEN] [--tls-ca CA.pem [--tls-server-name NAME]]

--server, --token and --tls-ca default to $SORTER_SERVER, $SORTER_TOKEN and $SORTER_TLS_CA
(as for sorterctl), which is how the Kubernetes CronJob passes them (docker/k8s/).

writes REPORTS/DATE/ with sweep.csv (the sweep table), tnr_tpr.png (TNR and TPR with
their Wilson 95 % intervals over belt velocity, one line per mass flow / valve mode /
model / mixture), lost.png (lost shares) and report.html (both plots, the table, and the
comparison with the latest earlier report in REPORTS).

Exit status: 0 = done, no regression; 2 = a rate fell by more than --threshold against
the previous night, or a point that succeeded then failed now (sorter_client/regression.py);
1 = the sweep could not be run (server unreachable, invalid scenario, sweep failed).

The sweep is created with request_id "nightly-DATE" (--request-id to change it), so a
re-run of the same night re-attaches to that night's sweep instead of submitting another.
Example crontab line (02:00 every night):
    0 2 * * * cd /srv/sorter && PYTHONPATH=build/python:clients/python \\
        /usr/bin/python3 clients/python/nightly_sweep.py --server 127.0.0.1:50051
Uses Debian's python3-grpcio, python3-numpy and python3-matplotlib (hence /usr/bin/python3).
"""
import argparse
import datetime
import html
import os
import sys

import grpc

from sorter_client import JobFailed, SorterClient, sweep_arrays
from sorter_client import regression

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))


def plot(rows, out_dir):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    groups = {}
    for r in rows:
        groups.setdefault((r["mass_flow"], r["valve_mode"], r["model"], r["mixture"]), []).append(r)
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2), sharey=True)
    for ax, rate, title in ((axes[0], "tnr", "TNR (reject → reject container)"),
                            (axes[1], "tpr", "TPR (accept → accept container)")):
        for (mass_flow, valves, model, mixture), rs in sorted(groups.items()):
            rs = sorted(rs, key=lambda r: r["belt_velocity"])
            v = np.array([r["belt_velocity"] for r in rs])
            y = np.array([r[rate] for r in rs])
            err = np.array([[r[rate] - r[rate + "_lo"] for r in rs], [r[rate + "_hi"] - r[rate] for r in rs]])
            label = f"{mass_flow * 1000:g} g/s, {valves}, {model}" + (f", {mixture}" if mixture else "")
            ax.errorbar(v, y, yerr=err, marker="o", capsize=3, label=label)
        ax.set_title(title)
        ax.set_xlabel("belt velocity (m/s)")
        ax.set_ylim(0, 1.02)
        ax.grid(alpha=0.3)
    axes[0].set_ylabel("rate (Wilson 95 % interval)")
    axes[1].legend(fontsize=8, loc="lower right")
    fig.tight_layout()
    fig.savefig(os.path.join(out_dir, "tnr_tpr.png"), dpi=110)
    plt.close(fig)

    fig, ax = plt.subplots(figsize=(6, 4))
    for (mass_flow, valves, model, mixture), rs in sorted(groups.items()):
        rs = sorted(rs, key=lambda r: r["belt_velocity"])
        v = [r["belt_velocity"] for r in rs]
        ax.plot(v, [r["reject_lost_share"] for r in rs], marker="o", label=f"reject, {mass_flow * 1000:g} g/s, {valves}")
        ax.plot(v, [r["accept_lost_share"] for r in rs], marker="s", ls="--", label=f"accept, {mass_flow * 1000:g} g/s, {valves}")
    ax.set_xlabel("belt velocity (m/s)")
    ax.set_ylabel("lost share")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(out_dir, "lost.png"), dpi=110)
    plt.close(fig)


def write_html(path, date, job, rows, previous, regressions, notes, threshold):
    def cell(v):
        return f"{v:.4f}" if isinstance(v, float) else html.escape(str(v))
    cols = ("belt_velocity", "mass_flow", "mixture", "model", "valve_mode", "state", "tnr", "tnr_lo", "tnr_hi",
            "tpr", "tpr_lo", "tpr_hi", "reject_lost_share", "accept_lost_share", "activations")
    verdict = (f"<p style='color:#b3261e'><b>{len(regressions)} regression(s)</b> against {html.escape(previous)} "
               f"(threshold {threshold}):</p><ul>" + "".join(f"<li>{html.escape(r)}</li>" for r in regressions) + "</ul>"
               if regressions else
               f"<p style='color:#1b7a2e'>No regression against {html.escape(previous)} (threshold {threshold}).</p>"
               if previous else "<p>No earlier report to compare with.</p>")
    verdict += "".join(f"<p>{html.escape(n)}</p>" for n in notes)
    body = f"""<!doctype html><html><head><meta charset="utf-8"><title>Nightly sweep {date}</title>
<style>body{{font-family:sans-serif}} table{{border-collapse:collapse}} td,th{{border:1px solid #ccc;padding:2px 6px}}</style>
</head><body><h1>Nightly sweep {date}</h1><p>Sweep job {html.escape(job.id)} ({html.escape(job.spec.scenario.name)}), {len(rows)} points.</p>
{verdict}<img src="tnr_tpr.png" alt="TNR and TPR over belt velocity"><br><img src="lost.png" alt="lost shares">
<h2>Sweep table</h2><p>Also as <a href="{regression.CSV_NAME}">{regression.CSV_NAME}</a>.</p>
<table><tr>{''.join(f'<th>{c}</th>' for c in cols)}</tr>
{''.join('<tr>' + ''.join(f'<td>{cell(r[c])}</td>' for c in cols) + '</tr>' for r in rows)}</table></body></html>"""
    with open(path, "w", encoding="utf-8") as f:
        f.write(body)


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--server", default=os.environ.get("SORTER_SERVER") or "127.0.0.1:50051",
                   help="HOST:PORT of sorterd (default $SORTER_SERVER, else 127.0.0.1:50051)")
    p.add_argument("--token", default=os.environ.get("SORTER_TOKEN"), help="bearer token (default $SORTER_TOKEN)")
    p.add_argument("--tls-ca", default=os.environ.get("SORTER_TLS_CA") or None,
                   help="PEM of the CA that signed the server certificate: connect with TLS (default $SORTER_TLS_CA)")
    p.add_argument("--tls-server-name", default=None, help="name to check in the server certificate")
    p.add_argument("--scenario", default=os.path.join(REPO, "scenarios", "seed_sweep_section6.json"))
    p.add_argument("--reports", default=os.path.join(REPO, "reports", "nightly"))
    p.add_argument("--threshold", type=float, default=0.05, help="largest allowed fall of a rate (absolute)")
    p.add_argument("--date", default=datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d"))
    p.add_argument("--request-id", default=None, help='default "nightly-DATE"')
    p.add_argument("--timeout", type=float, default=6 * 3600, help="seconds to wait for the sweep")
    args = p.parse_args(argv)
    if not regression.DATE_DIR.match(args.date):
        print(f"--date: must be YYYY-MM-DD, got {args.date!r}", file=sys.stderr)
        return 1

    try:
        with SorterClient(args.server, token=args.token or "", tls_ca=args.tls_ca or "",
                          tls_server_name=args.tls_server_name) as client:
            job = client.submit(args.scenario, label=f"nightly {args.date}",
                                request_id=args.request_id or f"nightly-{args.date}")
            print(f"sweep {job.id} submitted", file=sys.stderr)
            job = client.wait(job.id, timeout=args.timeout)
            columns = sweep_arrays(client.results(job.id))
    except JobFailed as e:
        print(f"error: {e}", file=sys.stderr)
        return 1
    except grpc.RpcError as e:
        print(f"error: {e.code().name}: {e.details()}", file=sys.stderr)
        return 1

    n = len(columns["child_job"])
    rows = [{k: (columns[k][i].item() if hasattr(columns[k][i], "item") else columns[k][i])
             for k in regression.CSV_FIELDS} for i in range(n)]
    for r in rows:
        for k in regression.CSV_FIELDS:
            if isinstance(r[k], str):
                continue
            r[k] = float(r[k]) if k != "activations" else int(r[k])

    out_dir = os.path.join(args.reports, args.date)
    os.makedirs(out_dir, exist_ok=True)
    previous = regression.previous_csv(args.reports, args.date)
    regressions, notes = regression.compare(rows, regression.read_csv(previous), args.threshold) if previous else ([], [])
    regression.write_csv(os.path.join(out_dir, regression.CSV_NAME), rows)
    plot(rows, out_dir)
    write_html(os.path.join(out_dir, "report.html"), args.date, job, rows, previous, regressions, notes, args.threshold)
    print(f"report: {os.path.join(out_dir, 'report.html')}")
    for r in regressions:
        print("REGRESSION:", r)
    return 2 if regressions else 0


if __name__ == "__main__":
    sys.exit(main())
