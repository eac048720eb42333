#!/usr/bin/python3
"""Browser test of the dashboard (server/dashboard/): a real sorterd with its HTTP server
and one local worker runs scenarios/small_sorting.json to the end; Debian's headless
Chromium then loads the job list and the job's page from sorterd, and the numbers in the
rendered DOM (text and the charts' data-* attributes) are checked against the results
read over gRPC with the Python client (GetResults, ListActivations); likewise the sweep
table and heat maps of scenarios/small_sweep.json. Screenshots of the views are saved
into --out.

    dashboard_browser_test.py --sorterd build/bin/sorterd --scenarios scenarios --out DIR
        [--views sorting,jobs,sweep,adjustment,convergence,actions]   (default: all but adjustment)

Chromium runs with --dump-dom / --screenshot and a virtual time budget for the views: the
page's fetches complete and its scripts run before the DOM is taken. The actions (the New
job form, Cancel, Retry) are clicked in Chromium by puppeteer-core
(tools/browser/dashboard_clicks.mjs, installed by scripts/bootstrap.sh), and their effect
is read back over gRPC. Exit status 0 when every check passes, 1 otherwise (each failure printed).
"""
import argparse
import decimal
import html.parser
import json
import math
import os
import shutil
import subprocess
import sys
import tempfile
import urllib.error
import urllib.request

from sorter_client import SorterClient
from sorter_client.client import JobFailed
from sorter.v1 import job_pb2  # the stubs sorter_client puts on the path
from sorter_client.local_server import LocalServer

# Virtual time for the page's fetches and scripts; the wall-clock cap on one Chromium run.
VIRTUAL_TIME_MS = 15000
CHROMIUM_TIMEOUT_S = 45


class Dom(html.parser.HTMLParser):
    """Every element as {"tag", "attrs", "text"} (text: all text inside it), in order."""

    VOID = {"meta", "link", "br", "img", "input", "hr", "rect", "line", "circle", "path"}

    def __init__(self, text):
        super().__init__()
        self.elements, self._open = [], []
        self.feed(text)

    def handle_starttag(self, tag, attrs):
        el = {"tag": tag, "attrs": dict(attrs), "text": ""}
        self.elements.append(el)
        if tag not in self.VOID:
            self._open.append(el)

    def handle_startendtag(self, tag, attrs):
        self.elements.append({"tag": tag, "attrs": dict(attrs), "text": ""})

    def handle_endtag(self, tag):
        for i in range(len(self._open) - 1, -1, -1):
            if self._open[i]["tag"] == tag:
                del self._open[i:]
                break

    def handle_data(self, data):
        for el in self._open:
            el["text"] += data

    def find(self, **attrs):
        return [e for e in self.elements if all(e["attrs"].get(k.replace("_", "-")) == v for k, v in attrs.items())]

    def by_id(self, id_):
        found = self.find(id=id_)
        return found[0] if found else None


def chromium():
    for name in ("chromium", "chromium-browser", "google-chrome"):
        if shutil.which(name):
            return shutil.which(name)
    return None


def browse(url, screenshot=None):
    args = [chromium(), "--headless", "--no-sandbox", "--disable-gpu", "--hide-scrollbars", "--no-first-run",
            "--window-size=1280,1700", f"--virtual-time-budget={VIRTUAL_TIME_MS}"]
    args += [f"--screenshot={screenshot}"] if screenshot else ["--dump-dom"]
    out = subprocess.run(args + [url], capture_output=True, text=True, timeout=CHROMIUM_TIMEOUT_S)
    if out.returncode != 0:
        raise RuntimeError(f"chromium exited {out.returncode}: {out.stderr[-2000:]}")
    return out.stdout


class Checks:
    def __init__(self):
        self.failures, self.count = [], 0

    def equal(self, what, got, want):
        self.count += 1
        if got != want:
            self.failures.append(f"{what}: dashboard shows {got!r}, results say {want!r}")

    def true(self, what, cond):
        self.count += 1
        if not cond:
            self.failures.append(what)


def js_fixed(v, digits):
    """JavaScript's v.toFixed(digits): it rounds the exact binary value half up
    (81.25 -> "81.3"), where Python's format rounds half to even ("81.2"); Decimal
    reproduces JavaScript's rule."""
    return str(decimal.Decimal(v).quantize(decimal.Decimal(1).scaleb(-digits), rounding=decimal.ROUND_HALF_UP))


def pct(v):
    """The dashboard's percentage format (app.js pct: (100 * v).toFixed(1) + " %")."""
    if not math.isfinite(v):
        return "n/a"
    return js_fixed(100 * v, 1) + " %"


def as_float(text):
    return float("nan") if text in (None, "NaN") else float(text)


def same_number(a, b):
    return (math.isnan(a) and math.isnan(b)) or a == b


def check_sorting_page(dom, results, rows, checks):
    s = results.sorting
    checks.true("the job page finished rendering (data-ready)", dom.find(id="results", data_ready="true"))
    budget = dom.by_id("error-budget")
    b = s.error_budget
    want = f"{b.fate_changes} of {b.sampled} particles" if b.sampled > 0 else "no particles rechecked"
    checks.true(f"the error budget says '{want}'", budget is not None and want in budget["text"])
    metric_of = {"reject": "tnr", "accept": "tpr"}
    for rate in s.rates:
        metric = metric_of[rate.particle_class]
        bar = [e for e in dom.elements if e["tag"] == "g" and e["attrs"].get("class") == "bar"
               and e["attrs"].get("data-metric") == metric]
        checks.true(f"a {metric} bar is drawn", len(bar) == 1)
        # Exact: the data-* attributes hold JavaScript's shortest round-trip form.
        for part, want in (("correct", rate.rate), ("wrong container", rate.wrong_share), ("lost", rate.lost_share)):
            rects = [e for e in dom.find(data_part=part)
                     if e["tag"] == "rect" and _inside_bar(dom, e, metric)]
            checks.true(f"{metric} bar has a '{part}' part", len(rects) == 1)
            if rects:
                got = as_float(rects[0]["attrs"]["data-value"])
                checks.true(f"{metric} {part} share: bar {got!r} vs results {want!r}", same_number(got, want))
        bars_err = [e for e in dom.elements if e["attrs"].get("class") == "errorbar" and _inside_bar(dom, e, metric)]
        checks.true(f"{metric} has a Wilson error bar", len(bars_err) == 1)
        if bars_err:
            checks.true(f"{metric} interval low", same_number(as_float(bars_err[0]["attrs"]["data-lo"]), rate.rate_lo))
            checks.true(f"{metric} interval high", same_number(as_float(bars_err[0]["attrs"]["data-hi"]), rate.rate_hi))
        labels = [e for e in dom.find(data_metric=metric) if e["tag"] == "text"]
        checks.equal(f"{metric} bar label", labels[0]["text"] if labels else None, pct(rate.rate))
        row = [e for e in dom.find(data_class=rate.particle_class) if e["tag"] == "tr"]
        checks.true(f"a rate table row for {rate.particle_class}", len(row) == 1)
        cells = _cells(dom, row[0]) if row else {}
        checks.equal(f"{metric} in the rate table", cells.get("rate"), pct(rate.rate))
        checks.equal(f"{metric} interval in the rate table", cells.get("interval"),
                     f"{pct(rate.rate_lo)} – {pct(rate.rate_hi)}")
        checks.equal(f"{metric} particles with a fate", cells.get("withFate"), str(rate.with_fate))
        checks.equal(f"{metric} wrong share", cells.get("wrongShare"), pct(rate.wrong_share))
        checks.equal(f"{metric} lost share", cells.get("lostShare"), pct(rate.lost_share))

    last = s.rate_series[-1]
    for name, want in (("TNR", last.tnr), ("TPR", last.tpr)):
        series = [e for e in dom.find(data_series=name) if e["tag"] == "g"]
        checks.true(f"the convergence chart has a {name} line", len(series) == 1)
        if series:
            checks.true(f"{name} convergence ends at the last sample {want!r}",
                        same_number(as_float(series[0]["attrs"].get("data-last")), want))

    summary = s.summary[0]
    summary_cells = {e["attrs"]["data-field"]: e["text"] for e in dom.elements
                     if e["tag"] == "td" and "data-field" in e["attrs"] and _in_table(dom, e, "summary")}
    checks.equal("activations in the summary", summary_cells.get("activations"), str(summary.activations))
    checks.equal("particles inserted in the summary", summary_cells.get("inserted"), str(summary.inserted))

    check_predictions(dom, results, checks)

    activity = dom.by_id("nozzle-activity")
    checks.equal("nozzle log rows", activity and activity["attrs"].get("data-total-rows"), str(len(rows)))
    want = {"normal": sum(1 for r in rows if not r.narrowed and not r.blocked),
            "narrowed": sum(1 for r in rows if r.narrowed and not r.blocked),
            "blocked": sum(1 for r in rows if r.blocked)}
    for chart in ("activations-over-time", "activation-durations"):
        svg = dom.by_id(chart)
        checks.true(f"chart {chart} is drawn", svg is not None)
        if svg:
            checks.equal(f"{chart}: commands per kind", json.loads(svg["attrs"]["data-totals"]), want)


def fixed3(v):
    """app.js's f3: toFixed(3) of a finite value, an en dash otherwise."""
    return js_fixed(v, 3) if math.isfinite(v) else "\u2013"


def check_predictions(dom, results, checks):
    """The prediction-error table (app.js predictionErrors): a row per model of the run's
    shadow predictions, with its counts and RMS errors as GetResults has them, and the bars."""
    rows = results.sorting.prediction_summary
    checks.true("the run has shadow predictions to show", len(rows) > 0)
    for r in rows:
        tr = [e for e in dom.find(data_model=r.model) if e["tag"] == "tr"]
        checks.true(f"a prediction row for {r.model}", len(tr) == 1)
        if not tr:
            continue
        cells = [e["text"] for e in dom.elements if e["tag"] == "td" and tr[0] in e["ancestors"]]
        checks.equal(f"{r.model} predictions", cells[1] if len(cells) > 1 else None, str(r.predictions))
        checks.equal(f"{r.model} with truth", cells[2] if len(cells) > 2 else None, str(r.with_truth))
        checks.equal(f"{r.model} RMS time error", cells[4] if len(cells) > 4 else None, fixed3(r.rms_time_error_ms))
        checks.equal(f"{r.model} RMS y error", cells[7] if len(cells) > 7 else None, fixed3(r.rms_y_error_mm))
    checks.true("the prediction error bars are drawn", dom.by_id("prediction-bars") is not None)


def _inside_bar(dom, el, metric):
    return any(a["tag"] == "g" and a["attrs"].get("class") == "bar" and a["attrs"].get("data-metric") == metric
               for a in el["ancestors"])


def _in_table(dom, el, table_id):
    return any(a["tag"] == "table" and a["attrs"].get("id") == table_id for a in el["ancestors"])


def _cells(dom, row):
    return {e["attrs"]["data-field"]: e["text"] for e in dom.elements
            if e["tag"] == "td" and "data-field" in e["attrs"] and row in e["ancestors"]}


class TreeDom(Dom):
    """Dom with each element's open ancestors recorded."""

    def handle_starttag(self, tag, attrs):
        ancestors = list(self._open)
        super().handle_starttag(tag, attrs)
        self.elements[-1]["ancestors"] = ancestors

    def handle_startendtag(self, tag, attrs):
        ancestors = list(self._open)
        super().handle_startendtag(tag, attrs)
        self.elements[-1]["ancestors"] = ancestors


def check_sweep_page(dom, results, checks):
    """Each sweep table row as shown (app.js showSweep) against SweepResult, in order."""
    trs = [e for e in dom.elements if e["tag"] == "tr" and any(a["attrs"].get("id") == "sweep-table" for a in e["ancestors"])]
    shown = [{e["attrs"]["data-field"]: e["text"] for e in dom.elements if e["tag"] == "td" and tr in e["ancestors"]}
             for tr in trs[1:]]
    checks.equal("sweep table rows", len(shown), len(results.sweep.rows))
    for i, (cells, r) in enumerate(zip(shown, results.sweep.rows)):
        checks.equal(f"sweep row {i} TNR", cells.get("tnr"), pct(r.tnr))
        checks.equal(f"sweep row {i} TPR", cells.get("tpr"), pct(r.tpr))
        checks.equal(f"sweep row {i} state", cells.get("state"), r.state)
        checks.equal(f"sweep row {i} activations", cells.get("activations"), str(r.activations))
    # The heat maps' cells: the mean over the rows of each (belt velocity, mass flow).
    for metric in ("tnr", "tpr"):
        for cell in [e for e in dom.elements if e["tag"] == "rect" and "data-x" in e["attrs"]
                     and any(a["tag"] == "svg" and a["attrs"].get("id") == f"heat-{metric}" for a in e["ancestors"])]:
            v, m = float(cell["attrs"]["data-x"]), float(cell["attrs"]["data-y"])
            vals = [getattr(r, metric) for r in results.sweep.rows
                    if r.belt_velocity == v and r.mass_flow == m and math.isfinite(getattr(r, metric))]
            want = sum(vals) / len(vals) if vals else float("nan")
            got = as_float(cell["attrs"]["data-value"])
            checks.true(f"{metric} heat map at v={v}, m={m}: {got!r} vs {want!r}",
                        abs(got - want) <= 1e-12 or same_number(got, want))  # summation order may differ


def check_seed_figures(dom, results, checks):
    """The sweep laid out like seed Figs. 13-18 (app.js showSeedFigures): a panel per model x
    mixture x mass flow x valve mode, in each over belt velocity a TNR and a TPR bar whose
    correct, wrong and lost parts are the row's rate, 1 - rate - lost, and lost share, with
    the Wilson interval; and Fig. 19's activation and narrowed-share charts."""
    rows = results.sweep.rows
    # By identity: two bars of one panel can be equal as dicts (same attributes, same parents).
    def inside(e, parent):
        return any(x is parent for x in e["ancestors"])
    panels = [e for e in dom.elements if e["tag"] == "svg" and e["attrs"].get("id", "").startswith("seed-fig-")]
    combos = {(r.model, r.mixture or "-", r.mass_flow, r.valve_mode) for r in rows}
    checks.equal("seed figure panels", len(panels), len(combos))
    for panel in panels:
        a = panel["attrs"]
        mine = sorted((r for r in rows if (r.model, r.mixture or "-", r.mass_flow, r.valve_mode) ==
                       (a["data-model"], a["data-mixture"], float(a["data-mass-flow"]), a["data-valve-mode"])),
                      key=lambda r: r.belt_velocity)
        want = []
        for r in mine:
            for rate, lo, hi, lost in ((r.tnr, r.tnr_lo, r.tnr_hi, r.reject_lost_share), (r.tpr, r.tpr_lo, r.tpr_hi, r.accept_lost_share)):
                if math.isfinite(rate):
                    want.append((rate, max(0.0, 1.0 - rate - (lost if math.isfinite(lost) else 0.0)), lost, lo, hi))
        bars = [e for e in dom.elements if e["tag"] == "g" and e["attrs"].get("class") == "bar" and inside(e, panel)]
        checks.equal(f"{a['id']} bars", len(bars), len(want))
        for k, (bar, (rate, wrong, lost, lo, hi)) in enumerate(zip(bars, want)):
            parts = {e["attrs"]["data-part"]: as_float(e["attrs"]["data-value"]) for e in dom.elements
                     if e["tag"] == "rect" and inside(e, bar) and "data-part" in e["attrs"]}
            checks.true(f"{a['id']} bar {k} correct {parts.get('correct')!r} vs {rate!r}", same_number(parts.get("correct"), rate))
            checks.true(f"{a['id']} bar {k} wrong {parts.get('wrong container')!r} vs {wrong!r}",
                        abs(parts.get("wrong container", float("nan")) - wrong) <= 1e-12)
            checks.true(f"{a['id']} bar {k} lost {parts.get('lost')!r} vs {lost!r}", same_number(parts.get("lost"), lost))
            err = [e for e in dom.elements if e["tag"] == "g" and e["attrs"].get("class") == "errorbar" and inside(e, bar)]
            checks.true(f"{a['id']} bar {k} interval", len(err) == 1 and same_number(as_float(err[0]["attrs"]["data-lo"]), lo)
                        and same_number(as_float(err[0]["attrs"]["data-hi"]), hi))
    # Fig. 19: one activations chart per (mixture, mass flow); a line per valve mode and model
    # ending at the activations of its fastest point.
    scen = {(r.mixture or "-", r.mass_flow) for r in rows}
    charts = [e for e in dom.elements if e["tag"] == "svg" and e["attrs"].get("id", "").startswith("fig19-activations-")]
    checks.equal("Fig. 19 activation charts", len(charts), len(scen))
    for chart in charts:
        for line in [e for e in dom.elements if e["tag"] == "g" and e["attrs"].get("class") == "series" and inside(e, chart)]:
            mode, model = line["attrs"]["data-series"].split(", ")
            fastest = max((r for r in rows if r.valve_mode == mode and r.model == model), key=lambda r: r.belt_velocity)
            checks.true(f"Fig. 19 {mode}, {model} last activations", as_float(line["attrs"].get("data-last")) == fastest.activations)


def check_convergence_page(dom, results, checks):
    """The fitted and formal orders as shown (app.js showConvergence) against ConvergenceResult,
    and both log-log charts with a line per quantity and integrator."""
    c = results.convergence
    checks.true("the convergence page finished rendering", dom.find(id="results", data_ready="true"))
    trs = [e for e in dom.elements if e["tag"] == "tr" and any(a["attrs"].get("id") == "convergence-orders" for a in e["ancestors"])]
    shown = [[e["text"] for e in dom.elements if e["tag"] == "td" and tr in e["ancestors"]] for tr in trs[1:]]
    checks.equal("convergence order rows", len(shown), len(c.orders))
    for i, (cells, o) in enumerate(zip(shown, c.orders)):
        want = f"{o.fitted_order:.2f}" if math.isfinite(o.fitted_order) else "\u2013"
        checks.equal(f"order row {i} quantity", cells[0], o.quantity)
        checks.equal(f"order row {i} fitted order", cells[2], want)
    keys = {(r.quantity, r.integrator) for r in c.rows if r.error > 0}
    for chart in ("convergence-step", "convergence-work"):
        series = [e for e in dom.elements if e["tag"] == "g" and e["attrs"].get("class") == "series"
                  and any(a["tag"] == "svg" and a["attrs"].get("id") == chart for a in e["ancestors"])]
        checks.equal(f"{chart}: one line per quantity and integrator", len(series), len(keys))


def check_job_list(dom, job, checks):
    rows = [e for e in dom.find(data_job=job.id) if e["tag"] == "tr"]
    checks.true(f"the job list shows job {job.id}", len(rows) == 1)
    if rows:
        states = [e["text"] for e in dom.elements if e["tag"] == "td" and rows[0] in e["ancestors"]
                  and "state" in e["attrs"].get("class", "")]
        checks.equal("state in the job list", states[0] if states else None, "SUCCEEDED")
        checks.true("progress 100 % in the job list", "100 %" in rows[0]["text"])


def http_post(base, path, body):
    """A POST as the dashboard sends it (app.js api(): JSON with its content type)."""
    request = urllib.request.Request(base + "api/v1/" + path, data=json.dumps(body).encode(), method="POST",
                                     headers={"Content-Type": "application/json"})
    try:
        with urllib.request.urlopen(request, timeout=30) as r:
            return r.status, json.loads(r.read())
    except urllib.error.HTTPError as e:
        return e.code, json.loads(e.read())


CLICKS = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tools", "browser", "dashboard_clicks.mjs")
CLICKS_TIMEOUT_S = 120


def clicks(base, *action, screenshot=None):
    """One action in the page by puppeteer-core (tools/browser/dashboard_clicks.mjs): the
    form filled and submitted, or a button clicked, as a user does; what the page showed."""
    node = shutil.which("node") or shutil.which("nodejs")
    args = [node, CLICKS, "--chromium", chromium(), "--base", base, *action]
    if screenshot:
        args += ["--screenshot", screenshot]
    out = subprocess.run(args, capture_output=True, text=True, timeout=CLICKS_TIMEOUT_S)
    if out.returncode != 0:
        raise RuntimeError(f"dashboard_clicks {' '.join(action)} exited {out.returncode}: {out.stderr[-2000:]}")
    shown = json.loads(out.stdout.strip().splitlines()[-1])
    if shown.get("pageErrors"):
        raise RuntimeError(f"the page threw during {' '.join(action)}: {shown['pageErrors']}")
    return shown


def check_actions(base, client, scenarios, out_dir, checks):
    """Create, cancel and retry by the dashboard's own controls, clicked in Chromium: the job
    list's form with a scenario file, a running job's Cancel, a failed job's Retry; each
    effect read back over gRPC. The failed job is real: Hertz-Mindlin contacts at the linear
    law's step pass validation and are refused by the engine when it builds the scene (the
    step resolves the shortest Hertz contact too coarsely)."""
    long_run = os.path.join(scenarios, "seed_sorting_100gs.json")
    created = clicks(base, "create", long_run, "cancel me")
    job_id = created.get("jobId")
    checks.true(f"the form creates a job and routes to its page ({created})", bool(job_id))
    if not job_id:
        return
    job = client.get(job_id)
    checks.equal("the created job's label (typed into the form)", job.spec.label, "cancel me")
    with open(long_run) as f:
        checks.equal("the created job's scenario (the file chosen)", job.spec.scenario.name, json.load(f)["name"])
    clicked = clicks(base, "click", job_id, "job-cancel", screenshot=os.path.join(out_dir, "dashboard_cancel.png"))
    checks.true(f"a queued or running job has Cancel and no Retry ({clicked.get('buttons')})",
                "job-cancel" in clicked.get("buttons", []) and "job-retry" not in clicked.get("buttons", []))
    # A queued job is cancelled at once; a running one is asked to stop, and the page says so.
    checks.true(f"after Cancel the page shows the job cancelled or the request ({clicked})",
                clicked.get("state") == "CANCELLED" or
                (clicked.get("state") == "RUNNING" and clicked.get("cancelRequested")
                 and "job-cancel" not in clicked.get("buttonsAfter", [])))
    try:
        client.wait(job_id, timeout=120)
        checks.true("the cancelled job ends CANCELLED, not SUCCEEDED", False)
    except JobFailed as e:
        checks.true(f"the cancelled job ends CANCELLED ({e})", "JOB_STATE_CANCELLED" in str(e))

    with open(os.path.join(scenarios, "small_sorting_hertz.json")) as f:
        hertz = json.load(f)
    hertz["sortingRun"]["dem"]["timeStep"] = 2.5e-5
    with tempfile.NamedTemporaryFile("w", suffix=".json", delete=False) as f:
        json.dump(hertz, f)
        refused_run = f.name
    with tempfile.NamedTemporaryFile("w", suffix=".json", delete=False) as f:
        json.dump({"name": "no run kind"}, f)
        bad_scenario = f.name
    try:
        created = clicks(base, "create", refused_run, "fails")
        job_id = created.get("jobId")
        checks.true(f"the form creates the run the engine refuses ({created})", bool(job_id))
        if job_id:
            try:
                client.wait(job_id, timeout=120)
                checks.true("the refused run ends FAILED, not SUCCEEDED", False)
            except JobFailed as e:
                checks.true(f"the refused run ends FAILED naming the step ({e})",
                            "JOB_STATE_FAILED" in str(e) and "shortest Hertz contact" in str(e))
            attempts = client.get(job_id).attempts
            clicked = clicks(base, "click", job_id, "job-retry")
            checks.true(f"a failed job has Retry and no Cancel ({clicked.get('buttons')})",
                        "job-retry" in clicked.get("buttons", []) and "job-cancel" not in clicked.get("buttons", []))
            checks.true(f"after Retry the page shows the job queued or running ({clicked})",
                        clicked.get("state") in ("QUEUED", "RUNNING", "FAILED") and clicked.get("stateBefore") == "FAILED")
            retried = client.get(job_id)
            state = job_pb2.JobState.Name(retried.state)
            checks.true(f"Retry requeued the job, seen over gRPC (attempts {attempts} -> {retried.attempts}, {state})",
                        retried.attempts > attempts or state in ("JOB_STATE_QUEUED", "JOB_STATE_RUNNING"))
        before = len(list(client.list()))
        shown = clicks(base, "create", bad_scenario)
        status, refused = http_post(base, "jobs", {"spec": {"scenario": {"name": "no run kind"}}})
        checks.true(f"the form shows the server's message for a bad scenario ({shown}; HTTP {status})",
                    status == 400 and shown.get("error") == refused["error"]["message"])
        checks.equal("a refused scenario creates no job", len(list(client.list())), before)
    finally:
        os.unlink(refused_run)
        os.unlink(bad_scenario)


def run_job(client, scenario, label, timeout=120):
    job = client.submit(scenario, label=label)
    return client.wait(job.id, timeout=timeout)


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--sorterd", required=True)
    p.add_argument("--scenarios", required=True, help="the repository's scenarios/ folder")
    p.add_argument("--out", required=True, help="folder for the screenshots")
    p.add_argument("--views", default="sorting,jobs,sweep,convergence,actions",
                   help="comma list of sorting, jobs, sweep, adjustment, convergence, actions")
    args = p.parse_args()
    if chromium() is None:
        print("chromium not found (scripts/bootstrap.sh installs Debian's chromium)", file=sys.stderr)
        return 1
    views = set(args.views.split(","))
    if "actions" in views and not os.path.exists(os.path.join(os.path.dirname(CLICKS), "node_modules", "puppeteer-core")):
        print("tools/browser/node_modules/puppeteer-core is missing (scripts/bootstrap.sh installs it with npm ci)",
              file=sys.stderr)
        return 1
    os.makedirs(args.out, exist_ok=True)
    checks = Checks()
    data = tempfile.mkdtemp(prefix="sorter-dashboard-")
    server = LocalServer(args.sorterd, data, workers=1).start()
    try:
        client = SorterClient(server.grpc_address)
        base = f"http://{server.http_address}/"
        job = run_job(client, os.path.join(args.scenarios, "small_sorting.json"), "small sorting run")
        if "adjustment" in views:
            adj = run_job(client, os.path.join(args.scenarios, "small_adjustment.json"), "small adjustment study")
            browse(base + "#/jobs/" + adj.id, os.path.join(args.out, "dashboard_adjustment.png"))
        if "convergence" in views:
            conv = run_job(client, os.path.join(args.scenarios, "convergence_collision.json"), "collision convergence")
            check_convergence_page(TreeDom(browse(base + "#/jobs/" + conv.id)), client.results(conv.id), checks)
            browse(base + "#/jobs/" + conv.id, os.path.join(args.out, "dashboard_convergence.png"))
        if "sweep" in views:
            sweep = run_job(client, os.path.join(args.scenarios, "small_sweep.json"), "small sweep", timeout=300)
            sweep_dom = TreeDom(browse(base + "#/jobs/" + sweep.id))
            check_sweep_page(sweep_dom, client.results(sweep.id), checks)
            check_seed_figures(sweep_dom, client.results(sweep.id), checks)
            browse(base + "#/jobs/" + sweep.id, os.path.join(args.out, "dashboard_sweep.png"))
        results = client.results(job.id)
        rows = list(client.activations(job.id))

        check_sorting_page(TreeDom(browse(base + "#/jobs/" + job.id)), results, rows, checks)
        browse(base + "#/jobs/" + job.id, os.path.join(args.out, "dashboard_sorting.png"))
        if "jobs" in views:
            check_job_list(TreeDom(browse(base + "#/")), job, checks)
            browse(base + "#/", os.path.join(args.out, "dashboard_jobs.png"))
        if "actions" in views:
            check_actions(base, client, args.scenarios, args.out, checks)
    finally:
        code = server.stop()
        shutil.rmtree(data, ignore_errors=True)
    checks.true(f"sorterd exits cleanly (status {code})", code == 0)
    for f in checks.failures:
        print("FAIL:", f)
    print(f"{checks.count - len(checks.failures)} of {checks.count} checks passed; screenshots in {args.out}")
    return 1 if checks.failures else 0


if __name__ == "__main__":
    sys.exit(main())
