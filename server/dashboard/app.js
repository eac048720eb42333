// The dashboard: a job list with live state (polled once a second; the HTTP API has no
// streaming, and one poll per second is cheap next to a simulation), and per job its
// results as charts. Views are chosen by the URL fragment: #/ (jobs), #/jobs/{id}.
// Every number shown comes from the JSON API (server/http_api.h); numbers drawn as marks
// also sit in data-* attributes at full precision for the browser test.
"use strict";

const POLL_MS = 1000;
const ACTIVATION_PAGE = 10000;
const MAX_ACTIVATION_PAGES = 50;  // at most 500,000 rows are drawn; the caption says so
let pollTimer = null;

function h(tag, attrs, ...children) {
  const node = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs || {})) {
    if (k === "class") node.className = v; else node.setAttribute(k, v);
  }
  for (const c of children.flat()) node.append(c instanceof Node ? c : String(c));
  return node;
}

async function api(path, post) {
  // A POST sends JSON (the API refuses other types: the CORS guard, server/http_api.h).
  const init = post === undefined ? { headers: authHeaders() }
    : { method: "POST", headers: Object.assign({ "Content-Type": "application/json" }, authHeaders()), body: JSON.stringify(post) };
  const res = await fetch("/api/v1/" + path, init);
  const body = await res.json();
  if (res.status === 401) {
    showTokenState();
    const el = document.getElementById("token");
    if (el) el.focus();
    throw new Error(sessionStorage.getItem(TOKEN_KEY)
      ? "the token was not accepted by this server; enter another one above"
      : "this server needs a bearer token: enter your tenant's token above");
  }
  if (!res.ok) throw new Error((body.error && body.error.message) || res.statusText);
  return body;
}

// ---- bearer token ------------------------------------------------------------------------
// The tenant's token is typed into the header's field (or given once as ?token=..., which
// is then removed from the address bar and history) and kept in this tab's sessionStorage
// only: it is gone when the tab closes, and other tabs and sites never see it. Every API
// call sends it as "Authorization: Bearer <token>", which sorterd forwards to gRPC as the
// same metadata sorterctl sends (server/http_api.h).
const TOKEN_KEY = "sorter.token";

function authHeaders() {
  const token = sessionStorage.getItem(TOKEN_KEY);
  return token ? { Authorization: "Bearer " + token } : {};
}

function setToken(token) {
  token = (token || "").trim();
  if (token) sessionStorage.setItem(TOKEN_KEY, token); else sessionStorage.removeItem(TOKEN_KEY);
  showTokenState();
}

function showTokenState() {
  const state = document.getElementById("token-state");
  if (state) state.textContent = sessionStorage.getItem(TOKEN_KEY) ? "token set" : "no token";
}

function setUpTokenForm() {
  const params = new URLSearchParams(location.search);
  if (params.has("token")) {
    setToken(params.get("token"));
    params.delete("token");
    const q = params.toString();
    history.replaceState(null, "", location.pathname + (q ? "?" + q : "") + location.hash);
  }
  const form = document.getElementById("auth");
  if (!form) return;
  form.addEventListener("submit", (e) => {
    e.preventDefault();
    const input = document.getElementById("token");
    setToken(input.value);
    input.value = "";
    route();
  });
  document.getElementById("token-forget").addEventListener("click", () => { setToken(""); route(); });
  showTokenState();
}

const num = (v) => (v === "NaN" || v === undefined || v === null ? NaN : Number(v));
const pct = (v) => (Number.isFinite(v) ? (100 * v).toFixed(1) + " %" : "n/a");
const short = (s) => s.replace(/^JOB_STATE_|^JOB_STAGE_/, "");
// DEAD_LETTER (retries used up; `sorterctl retry ID` queues it again) has its own colour.
const STATE_COLOURS = { DEAD_LETTER: "#6a1b9a" };
const stateAttrs = (s, extra) => Object.assign({ class: "state state-" + short(s) },
  STATE_COLOURS[short(s)] ? { style: "color:" + STATE_COLOURS[short(s)] } : {}, extra || {});
const setStatus = (t) => { document.getElementById("status").textContent = t; };

function figure(svg, caption) { return h("figure", {}, svg, h("figcaption", {}, caption)); }

// ---- job list ------------------------------------------------------------------------

async function showJobs(view, params) {
  const filter = params.get("filter") || "";
  const token = params.get("page_token") || "";
  const q = new URLSearchParams({ page_size: "50" });
  if (filter) q.set("filter", filter);
  if (token) q.set("page_token", token);
  const page = await api("jobs?" + q.toString());
  const rows = (page.jobs || []).map((j) => {
    const fraction = num(j.progress && j.progress.fraction) || 0;
    return h("tr", { "data-job": j.id },
      h("td", {}, h("a", { href: "#/jobs/" + j.id }, j.id)),
      h("td", {}, j.runKind), h("td", {}, (j.spec && j.spec.label) || (j.spec && j.spec.scenario && j.spec.scenario.name) || ""),
      h("td", stateAttrs(j.state), short(j.state)),
      h("td", {}, short(j.stage)),
      h("td", {}, h("span", { class: "progress", title: pct(fraction) }, h("div", { style: `width:${100 * fraction}%` })),
        " " + (100 * fraction).toFixed(0) + " %"),
      h("td", {}, (j.progress && j.progress.detail) || (j.error && j.error.message) || ""),
      h("td", {}, j.createTime ? j.createTime.replace("T", " ").replace(/\..*Z$/, "Z") : ""));
  });
  const select = h("select", { id: "filter" }, ["", "state=RUNNING", "state=QUEUED", "state=SUCCEEDED", "state=FAILED", "state=DEAD_LETTER",
    "kind=sorting", "kind=sweep", "kind=adjustment", "kind=transport"].map((f) => {
    const o = h("option", { value: f }, f || "all jobs");
    if (f === filter) o.selected = true;
    return o;
  }));
  select.onchange = () => { location.hash = "#/?" + new URLSearchParams(select.value ? { filter: select.value } : {}); };
  const controls = h("div", { class: "controls" }, "Show ", select, " · ", newJobForm());
  if (page.nextPageToken) {
    const next = new URLSearchParams(params);
    next.set("page_token", page.nextPageToken);
    controls.append(h("a", { href: "#/?" + next.toString(), id: "next-page" }, "next page →"));
  }
  view.replaceChildren(h("h1", {}, "Jobs"), controls,
    h("table", { id: "jobs" }, h("tr", {}, ["id", "kind", "label", "state", "stage", "progress", "detail", "created"].map((c) => h("th", {}, c))), rows));
  const live = (page.jobs || []).some((j) => j.state === "JOB_STATE_QUEUED" || j.state === "JOB_STATE_RUNNING");
  setStatus(live ? "live: refreshing every second" : "all shown jobs have ended");
  pollTimer = setTimeout(route, POLL_MS);
}

// A scenario file (scenarios/*.json, a sorter.v1.Scenario in JSON) becomes a job: POST
// /api/v1/jobs with {spec: {scenario}}. The server validates it as over gRPC; its error
// (the field and the allowed range) is shown as it comes.
function newJobForm() {
  const file = h("input", { type: "file", id: "new-job-file", accept: ".json,application/json" });
  const label = h("input", { type: "text", id: "new-job-label", placeholder: "label (optional)" });
  const out = h("span", { id: "new-job-result" });
  const submit = h("button", { type: "submit", id: "new-job-submit" }, "Create job");
  const form = h("form", { id: "new-job" }, "New job from a scenario file ", file, label, submit, out);
  form.onsubmit = async (ev) => {
    ev.preventDefault();
    if (!file.files.length) { out.textContent = " choose a scenario file first"; return; }
    try {
      const scenario = JSON.parse(await file.files[0].text());
      const spec = { scenario };
      if (label.value.trim()) spec.label = label.value.trim();
      const job = await api("jobs", { spec });
      location.hash = "#/jobs/" + job.name.split("/").pop();
    } catch (e) {
      out.textContent = " " + e.message;
      out.className = "error";
    }
  };
  return form;
}

// Cancel (queued or running) and retry (failed or dead-lettered): the job page's actions.
function jobActions(job) {
  const out = h("span", { id: "job-action-result" });
  const button = (id, text, verb) => {
    const b = h("button", { type: "button", id }, text);
    b.onclick = async () => {
      try {
        await api(`jobs/${encodeURIComponent(job.id)}:${verb}`, {});
        await route();
        // Marks the page as showing the job after the action (the browser test waits for it).
        document.body.dataset.lastAction = `${verb} ${job.id}`;
      } catch (e) {
        out.textContent = " " + e.message;
        out.className = "error";
      }
    };
    return b;
  };
  const live = job.state === "JOB_STATE_QUEUED" || job.state === "JOB_STATE_RUNNING";
  const failed = job.state === "JOB_STATE_FAILED" || job.state === "JOB_STATE_DEAD_LETTER";
  // A running job asked to stop keeps running until its worker sees the request at its next
  // heartbeat: say so instead of offering the button again.
  const cancel = !live ? "" : job.cancelRequested
    ? h("span", { id: "job-cancel-requested" }, "cancel requested: the worker stops the run at its next heartbeat")
    : button("job-cancel", "Cancel job", "cancel");
  return h("div", { class: "controls", id: "job-actions" },
    cancel, failed ? button("job-retry", "Retry job", "retry") : "", out);
}

// ---- one job -------------------------------------------------------------------------

async function showJob(view, id) {
  const job = await api("jobs/" + encodeURIComponent(id));
  const fraction = num(job.progress && job.progress.fraction) || 0;
  const head = [h("h1", {}, `Job ${job.id} · ${job.runKind} · `, h("span", stateAttrs(job.state, { id: "job-state" }), short(job.state))),
    h("div", {}, h("span", { class: "progress" }, h("div", { style: `width:${100 * fraction}%` })), ` ${(100 * fraction).toFixed(0)} % `,
      (job.progress && job.progress.detail) || "", job.error ? h("span", { class: "error" }, " " + job.error.message) : ""),
    jobActions(job)];
  if (job.state === "JOB_STATE_QUEUED" || job.state === "JOB_STATE_RUNNING") {
    view.replaceChildren(...head);
    setStatus("live: refreshing every second");
    pollTimer = setTimeout(route, POLL_MS);
    return;
  }
  setStatus("");
  const body = h("div", { id: "results" });
  view.replaceChildren(...head, body);
  if (job.state !== "JOB_STATE_SUCCEEDED" && !(job.runKind === "sweep" && job.resultFile)) return;
  const results = await api(`jobs/${encodeURIComponent(id)}/results`);
  if (results.sorting) await showSorting(body, id, results.sorting);
  else if (results.sweep) showSweep(body, results.sweep);
  else if (results.adjustment) showAdjustment(body, results.adjustment);
  else if (results.convergence) showConvergence(body, results.convergence);
  else body.append(h("pre", {}, JSON.stringify(results, null, 1).slice(0, 20000)));
  body.setAttribute("data-ready", "true");
}

// TNR (reject class) and TPR (accept class) with wrong-container and lost shares and the
// Wilson 95 % interval, like seed Figs. 13-18.
function rateBars(rates) {
  const byClass = Object.fromEntries(rates.map((r) => [r.particleClass, r]));
  const bars = [["reject", "TNR"], ["accept", "TPR"]].filter(([c]) => byClass[c]).map(([c, label]) => {
    const r = byClass[c];
    return { label, metric: label.toLowerCase(), lo: num(r.rateLo), hi: num(r.rateHi), parts: [
      { name: "correct", value: num(r.rate), color: c === "reject" ? "#b3261e" : "#1b7a2e" },
      { name: "wrong container", value: num(r.wrongShare), color: "#e0a030" },
      { name: "lost", value: num(r.lostShare), color: "#9e9e9e" }] };
  });
  return Charts.shareBars(bars, { id: "rate-bars", title: "TNR and TPR", width: 460 });
}

async function showSorting(body, id, sorting) {
  const s = (sorting.summary || [])[0] || {};
  const rates = sorting.rates || [];
  const table = h("table", { id: "rate-table" }, h("tr", {}, ["class", "rate", "95 % interval", "with fate", "correct", "wrong", "lost", "wrong share", "lost share"].map((c) => h("th", {}, c))),
    rates.map((r) => h("tr", { "data-class": r.particleClass },
      h("td", {}, r.particleClass === "reject" ? "reject (TNR)" : "accept (TPR)"),
      h("td", { class: "num", "data-field": "rate" }, pct(num(r.rate))),
      h("td", { class: "num", "data-field": "interval" }, `${pct(num(r.rateLo))} – ${pct(num(r.rateHi))}`),
      h("td", { class: "num", "data-field": "withFate" }, String(r.withFate)),
      h("td", { class: "num" }, String(r.correct)), h("td", { class: "num" }, String(r.wrong)), h("td", { class: "num" }, String(r.lost)),
      h("td", { class: "num", "data-field": "wrongShare" }, pct(num(r.wrongShare))),
      h("td", { class: "num", "data-field": "lostShare" }, pct(num(r.lostShare))))));

  const series = sorting.rateSeries || [];
  const conv = Charts.lines([
    { name: "TNR", color: "#b3261e", points: series.map((p) => [num(p.time), num(p.tnr)]), band: series.map((p) => [num(p.time), num(p.tnrLo), num(p.tnrHi)]) },
    { name: "TPR", color: "#1b7a2e", points: series.map((p) => [num(p.time), num(p.tpr)]), band: series.map((p) => [num(p.time), num(p.tprLo), num(p.tprHi)]) },
  ], { id: "rate-convergence", title: "Rate convergence", xLabel: "simulated time (s)", yLabel: "rate", y: [0, 1] });

  const charts = h("div", { class: "charts" },
    figure(rateBars(rates), "Bars: share of each class's particles with a fate in the right container, the wrong one, or lost; whiskers: Wilson 95 % interval of the rate."),
    figure(conv, "Running TNR and TPR after the warm-up with their Wilson 95 % bands, sampled every rate_sample_interval."));
  const warnings = (sorting.warnings || []).map((w) => h("p", { class: "warning" }, `warning: ${w}`));
  body.append(h("h2", {}, "Rates"), ...warnings, table, errorBudget(sorting.errorBudget), charts);
  const predictions = predictionErrors(sorting.predictionSummary || [], s.model);
  if (predictions) body.append(h("h2", {}, "Prediction errors (every model on the same particles)"), predictions);
  body.append(h("h2", {}, "Arrangement and run"), summaryTable(s));
  body.append(h("h2", {}, "Nozzle activity"));
  const activity = h("div", { class: "charts", id: "nozzle-activity" }, "loading the nozzle log…");
  body.append(activity);
  await showActivations(activity, id, num(s.simulatedTime));
}

// Shadow predictions (engine/sorting/run/shadow_predictions.h): per model the |error| at
// x_A of its predictions of the same particles, as a table and as bars of the RMS time and
// y errors; the tracker's diagnostics below. Null when the run had them off.
const MODEL_LABELS = { line_scan: "line scan", tracking: "tracking", ideal_constant_velocity: "ICV" };
function predictionErrors(rows, fired) {
  if (!rows.length) return null;
  const f3 = (v) => (Number.isFinite(num(v)) ? num(v).toFixed(3) : "–");
  const table = h("table", { id: "prediction-table" },
    h("tr", {}, ["model", "predictions", "with truth", "|Δt| mean (ms)", "RMS (ms)", "p95 (ms)", "|Δy| mean (mm)", "RMS (mm)", "p95 (mm)", "|Δy| > pitch/2"].map((c) => h("th", {}, c))),
    rows.map((r) => h("tr", { "data-model": r.model },
      h("td", {}, (MODEL_LABELS[r.model] || r.model) + (r.model === fired ? " (fires)" : "")),
      h("td", { class: "num" }, String(r.predictions || 0)), h("td", { class: "num" }, String(r.withTruth || 0)),
      h("td", { class: "num" }, f3(r.meanAbsTimeErrorMs)), h("td", { class: "num", "data-field": "rmsTimeErrorMs" }, f3(r.rmsTimeErrorMs)),
      h("td", { class: "num" }, f3(r.p95AbsTimeErrorMs)), h("td", { class: "num" }, f3(r.meanAbsYErrorMm)),
      h("td", { class: "num", "data-field": "rmsYErrorMm" }, f3(r.rmsYErrorMm)), h("td", { class: "num" }, f3(r.p95AbsYErrorMm)),
      h("td", { class: "num" }, pct(num(r.yErrorOverHalfPitchShare))))));
  const bars = Charts.groupedBars(rows.map((r) => ({ label: MODEL_LABELS[r.model] || r.model, values: [
    { name: "RMS time error (ms)", value: num(r.rmsTimeErrorMs), color: "#3b7dd8" },
    { name: "RMS y error (mm)", value: num(r.rmsYErrorMm), color: "#e0a030" }] })),
  { id: "prediction-bars", title: "Prediction error at x_A", yLabel: "ms / mm", width: 460 });
  const t = rows.find((r) => r.model === "tracking") || {};
  const tracker = h("p", { id: "tracker-diagnostics" },
    `tracker: ${t.cameraParticles || 0} particles seen, ${t.tracksStarted || 0} tracks started, ` +
    `${f3(t.tracksPerParticleMean)} tracks per particle (max ${t.tracksPerParticleMax || 0}), ${t.fragmentedParticles || 0} fragmented, ` +
    `${t.gateMisses || 0} gate misses, ${t.associationErrors || 0} association errors, ${t.neverTracked || 0} never tracked.`);
  return h("div", {}, table, tracker, h("div", { class: "charts" },
    figure(bars, "RMS of the time and y errors at the activation position x_A, per model, over the particles that crossed it; every model predicted the same particles, whichever fired the valves.")));
}

// The discretisation part of the error beside the rates' statistical one (README "Error
// budget"): particles flown again alone at the step and at half of it.
function errorBudget(b) {
  if (!b || !(num(b.sampled) > 0)) return h("p", { id: "error-budget" }, "error budget: no particles rechecked");
  const shift = Number.isFinite(num(b.meanCrossingShift)) ? `; opening crossings moved ${(1000 * num(b.meanCrossingShift)).toFixed(3)} mm on average (max ${(1000 * num(b.maxCrossingShift)).toFixed(3)} mm)` : "";
  return h("p", { id: "error-budget" },
    `error budget: halving the step changed the fate of ${b.fateChanges || 0} of ${b.sampled} particles flown again alone ` +
    `(${pct(num(b.fateChangeShare))}, 95 % interval ${pct(num(b.fateChangeLo))} – ${pct(num(b.fateChangeHi))})${shift}; ` +
    `${b.interactionChanges || 0} fates differ alone from the full run (collisions in flight); recheck ${num(b.wallTimeSeconds).toFixed(2)} s.`);
}

function summaryTable(s) {
  const fields = [["beltVelocity", "belt velocity (m/s)"], ["massFlow", "mass flow (kg/s)"], ["model", "model"], ["valveMode", "valve mode"],
    ["measuredParticleVelocity", "measured particle velocity (m/s)"], ["nozzleX", "nozzle x (m)"], ["jetAngleDeg", "jet angle β (°)"],
    ["rejectX", "reject x (m)"], ["openingAngleDeg", "opening angle α (°)"], ["acceptX", "accept x (m)"], ["activationX", "activation x_A (m)"],
    ["activationDuration", "activation Δt (s)"], ["inserted", "particles inserted"], ["activations", "activations"], ["narrowed", "narrowed"],
    ["blocked", "blocked"], ["simulatedTime", "simulated time (s)"], ["wallTimeSeconds", "wall time (s)"],
    ["jetsBuilt", "jets built (a valve fired)"], ["fluidSeconds", "wall time in jet drag (s)"]];
  return h("table", { id: "summary" }, fields.map(([k, label]) => h("tr", {}, h("th", {}, label),
    h("td", { class: "num", "data-field": k }, k === "jetsBuilt" ? (s[k] ? "yes" : "no")
      : typeof s[k] === "number" ? String(Number(s[k].toPrecision(6))) : String(s[k] ?? "")))));
}

// Activation counts over time and the distribution of effective open durations, split
// into normal, narrowed and blocked commands, like seed Fig. 19.
async function showActivations(container, id, simulatedTime) {
  let rows = [], token = "", total = 0, pages = 0;
  do {
    const q = new URLSearchParams({ page_size: String(ACTIVATION_PAGE) });
    if (token) q.set("page_token", token);
    const page = await api(`jobs/${encodeURIComponent(id)}/activations?${q}`);
    rows = rows.concat(page.rows || []);
    total = num(page.totalRows);
    token = page.nextPageToken;
  } while (token && ++pages < MAX_ACTIVATION_PAGES);
  const kind = (r) => (r.blocked ? "blocked" : r.narrowed ? "narrowed" : "normal");
  const kinds = [["normal", "#3b7dd8"], ["narrowed", "#e0a030"], ["blocked", "#b3261e"]];
  const tEnd = Number.isFinite(simulatedTime) && simulatedTime > 0 ? simulatedTime : Math.max(1e-3, ...rows.map((r) => num(r.issuedAt)));
  const nt = 40;
  const tEdges = Array.from({ length: nt + 1 }, (_, i) => (tEnd * i) / nt);
  const durations = rows.map((r) => 1000 * (num(r.effectiveEnd) - num(r.effectiveStart)));
  const dMax = Math.max(1, ...durations.filter(Number.isFinite));
  const nd = 30;
  const dEdges = Array.from({ length: nd + 1 }, (_, i) => (dMax * i) / nd);
  const binOf = (v, edges) => Math.min(edges.length - 2, Math.max(0, Math.floor(((v - edges[0]) / (edges[edges.length - 1] - edges[0])) * (edges.length - 1))));
  const over = kinds.map(([name, color]) => ({ name, color, counts: new Array(nt).fill(0) }));
  const dist = kinds.map(([name, color]) => ({ name, color, counts: new Array(nd).fill(0) }));
  rows.forEach((r, i) => {
    const k = kinds.findIndex(([name]) => name === kind(r));
    const start = r.blocked ? num(r.requestedStart) : num(r.effectiveStart);
    if (Number.isFinite(start)) over[k].counts[binOf(start, tEdges)]++;
    if (Number.isFinite(durations[i])) dist[k].counts[binOf(durations[i], dEdges)]++;
  });
  const shown = rows.length < total ? ` (the first ${rows.length} of ${total} commands)` : "";
  container.replaceChildren(
    figure(Charts.histogram(tEdges, over, { id: "activations-over-time", title: `Activations over time: ${total}`, xLabel: "simulated time (s)" }),
      "Nozzle commands by start time; a blocked command (its nozzle could not open in time) counts at its requested start" + shown + "."),
    figure(Charts.histogram(dEdges, dist, { id: "activation-durations", title: "Open durations", xLabel: "effective open duration (ms)" }),
      "Effective valve-open duration of each command: narrowed windows were shortened by a neighbouring command, blocked ones never opened" + shown + "."));
  container.setAttribute("data-total-rows", String(total));
}

// ---- sweeps and adjustment tables -----------------------------------------------------

function showSweep(body, sweep) {
  const rows = sweep.rows || [];
  const cols = [["beltVelocity", "v belt (m/s)"], ["massFlow", "mass flow (kg/s)"], ["mixture", "mixture"], ["model", "model"], ["valveMode", "valves"],
    ["state", "state"], ["tnr", "TNR"], ["tpr", "TPR"], ["rejectLostShare", "reject lost"], ["acceptLostShare", "accept lost"], ["activations", "activations"]];
  const fmt = (k, v) => (["tnr", "tpr", "rejectLostShare", "acceptLostShare"].includes(k) ? pct(num(v)) : String(v));
  body.append(h("h2", {}, "Sweep table"), h("table", { id: "sweep-table" }, h("tr", {}, cols.map(([, l]) => h("th", {}, l))),
    rows.map((r) => h("tr", {}, cols.map(([k]) => h("td", { class: "num", "data-field": k }, fmt(k, r[k])))))));
  const vs = [...new Set(rows.map((r) => num(r.beltVelocity)))].sort((a, b) => a - b);
  const ms = [...new Set(rows.map((r) => num(r.massFlow)))].sort((a, b) => a - b);
  // Several rows may share a (velocity, mass flow) cell (other axes: models, valves): the
  // map shows their mean and says so.
  const cell = (key) => (v, m) => {
    const vals = rows.filter((r) => num(r.beltVelocity) === v && num(r.massFlow) === m).map((r) => num(r[key])).filter(Number.isFinite);
    return vals.length ? vals.reduce((a, b) => a + b, 0) / vals.length : NaN;
  };
  const perCell = rows.length / Math.max(1, vs.length * ms.length);
  const note = perCell > 1 ? ` Each cell is the mean of ${perCell} points (other sweep axes).` : "";
  body.append(h("div", { class: "charts" },
    figure(Charts.heatMap(vs, ms, cell("tnr"), { id: "heat-tnr", title: "TNR (%)", xLabel: "belt velocity (m/s)", yLabel: "mass flow (kg/s)" }), "TNR over belt velocity × mass flow." + note),
    figure(Charts.heatMap(vs, ms, cell("tpr"), { id: "heat-tpr", title: "TPR (%)", xLabel: "belt velocity (m/s)", yLabel: "mass flow (kg/s)" }), "TPR over belt velocity × mass flow." + note)));
  showSeedFigures(body, rows);
}

// The sweep as the seed draws it. Figs. 13-18: one panel per sorting model × scenario
// (mixture, mass flow, valve mode), over belt velocity a TNR and a TPR bar each, stacked
// correct / wrong container / lost with the Wilson 95 % interval on the rate. Fig. 19:
// valve activations and the narrowed share over belt velocity, a line per valve mode and
// model, one chart per mixture and mass flow. Points without a class draw no bar.
function showSeedFigures(body, rows) {
  const done = rows.filter((r) => Number.isFinite(num(r.beltVelocity)));
  const key = (r) => [r.model, r.mixture || "-", num(r.massFlow), r.valveMode].join("|");
  const panels = [...new Set(done.map(key))];
  if (!panels.length) return;
  const parts = (rate, lost, good) => [
    { name: "correct", value: rate, color: good },
    { name: "wrong container", value: Number.isFinite(rate) ? Math.max(0, 1 - rate - (Number.isFinite(lost) ? lost : 0)) : NaN, color: "#e0a030" },
    { name: "lost", value: lost, color: "#9e9e9e" }];
  const figs = panels.map((p, i) => {
    const [model, mixture, massFlow, valveMode] = p.split("|");
    const points = done.filter((r) => key(r) === p).sort((a, b) => num(a.beltVelocity) - num(b.beltVelocity));
    const bars = [];
    for (const r of points) {
      const v = num(r.beltVelocity).toFixed(1);
      if (Number.isFinite(num(r.tnr))) bars.push({ label: v, metric: "tnr", lo: num(r.tnrLo), hi: num(r.tnrHi), parts: parts(num(r.tnr), num(r.rejectLostShare), "#b3261e") });
      if (Number.isFinite(num(r.tpr))) bars.push({ label: v, metric: "tpr", lo: num(r.tprLo), hi: num(r.tprHi), parts: parts(num(r.tpr), num(r.acceptLostShare), "#1b7a2e") });
    }
    const title = `${model}, ${mixture}, ${(1000 * Number(massFlow)).toFixed(0)} g/s, ${valveMode}`;
    const svg = Charts.shareBars(bars, { id: `seed-fig-${i}`, title, width: Math.max(360, 46 * bars.length + 120), height: 260, xLabel: "belt velocity (m/s): TNR (red), TPR (green)" });
    for (const [k, v] of Object.entries({ model, mixture, "mass-flow": massFlow, "valve-mode": valveMode })) svg.setAttribute("data-" + k, v);
    return figure(svg, `TNR and TPR over belt velocity, ${title}: correct, wrong container and lost shares; whiskers are Wilson 95 % intervals (as seed Figs. 13-18).`);
  });
  body.append(h("h2", {}, "Rates as in the seed's Figs. 13-18"), h("div", { class: "charts", id: "seed-figures" }, figs));

  const scen = [...new Set(done.map((r) => [r.mixture || "-", num(r.massFlow)].join("|")))];
  const series = (rowsOf, field) => [...new Set(rowsOf.map((r) => `${r.valveMode}, ${r.model}`))].map((name) => ({ name,
    points: rowsOf.filter((r) => `${r.valveMode}, ${r.model}` === name).sort((a, b) => num(a.beltVelocity) - num(b.beltVelocity))
      .map((r) => [num(r.beltVelocity), field(r)]) }));
  const charts = scen.flatMap((sc, i) => {
    const [mixture, massFlow] = sc.split("|");
    const of = done.filter((r) => (r.mixture || "-") === mixture && num(r.massFlow) === Number(massFlow));
    const label = `${mixture}, ${(1000 * Number(massFlow)).toFixed(0)} g/s`;
    return [
      figure(Charts.lines(series(of, (r) => num(r.activations)), { id: `fig19-activations-${i}`, title: `Activations, ${label}`, xLabel: "belt velocity (m/s)", yLabel: "valve activations", markers: true, width: 420, height: 260 }),
             `Valve activations over belt velocity, ${label}, per valve mode and model (seed Fig. 19).`),
      figure(Charts.lines(series(of, (r) => 100 * num(r.narrowedShare)), { id: `fig19-narrowed-${i}`, title: `Narrowed (%), ${label}`, xLabel: "belt velocity (m/s)", yLabel: "narrowed share of commands (%)", markers: true, width: 420, height: 260 }),
             `Share of valve commands narrowed by a neighbouring command, ${label} (seed Fig. 19).`)];
  });
  body.append(h("h2", {}, "Valves as in the seed's Fig. 19"), h("div", { class: "charts", id: "fig19" }, charts));
}

// Adjustment curves over belt velocity per material (seed Figs. 11-12), and the flight
// integrators' work-precision diagram.
function showAdjustment(body, adj) {
  const rows = adj.rows || [];
  const materials = [...new Set(rows.map((r) => r.material))];
  const curve = (key, label) => Charts.lines(materials.map((m) => ({ name: m,
    points: rows.filter((r) => r.material === m).map((r) => [num(r.beltVelocity), num(r[key])]) })),
    { title: label, xLabel: "belt velocity (m/s)", yLabel: label, markers: true, width: 420, height: 260 });
  body.append(h("h2", {}, "Adjustment"), h("div", { class: "charts" },
    figure(curve("deltaAlphaDeg", "Δα (°)"), "Opening angle change."), figure(curve("deltaBetaDeg", "Δβ (°)"), "Jet angle change."),
    figure(curve("deltaXC", "Δx_C (m)"), "Reject container shift."), figure(curve("deltaXN", "Δx_N (m)"), "Nozzle shift."),
    figure(curve("activationOffset", "τ (s)"), "Activation offset."), figure(curve("activationDuration", "Δt (s)"), "Activation duration.")));
  const wp = adj.workPrecision;
  if (wp && (wp.rows || []).length) {
    const integrators = [...new Set(wp.rows.map((r) => r.integrator))];
    body.append(h("h2", {}, "Work precision"), figure(Charts.lines(integrators.map((n) => ({ name: n,
      points: wp.rows.filter((r) => r.integrator === n && num(r.endPointError) > 0 && num(r.wallTimeSeconds) > 0)
        .map((r) => [num(r.wallTimeSeconds), num(r.endPointError)]) })),
      { title: "End-point error vs run time", xLabel: "wall time (s)", yLabel: "error (m)", logX: true, logY: true, markers: true }),
      `${wp.material} at ${wp.beltVelocity} m/s; reference uncertainty ${wp.referenceUncertainty} m.`));
  }
}

// The convergence run kind: error against step and against wall time, one line per
// quantity and integrator, and the fitted orders beside the formal ones.
function showConvergence(body, conv) {
  const rows = (conv.rows || []).filter((r) => num(r.error) > 0);
  const keys = [...new Set(rows.map((r) => `${r.quantity}|${r.integrator || ""}`))];
  const series = (x) => keys.map((k) => {
    const [q, i] = k.split("|");
    return { name: i ? `${q} (${i})` : q,
      points: rows.filter((r) => r.quantity === q && (r.integrator || "") === i).map((r) => [x(r), num(r.error)]) };
  });
  const chart = (x, id, title, xLabel) => Charts.lines(series(x).filter((s) => s.points.every((p) => p[0] > 0)),
    { id, title, xLabel, yLabel: "error", logX: true, logY: true, markers: true, width: 460, height: 300 });
  body.append(h("h2", {}, `Convergence: ${conv.subject}`),
    h("p", {}, `Reference: ${conv.reference} (uncertainty ${num(conv.referenceUncertainty).toPrecision(3)}).`),
    h("div", { class: "charts" },
      figure(chart((r) => num(r.timeStep), "convergence-step", "Error against step", "time step (s)"), "Each quantity's error at each rung of the ladder; on log axes the slope is the observed order."),
      figure(chart((r) => num(r.wallTimeSeconds), "convergence-work", "Error against run time", "wall time (s)"), "Work precision: what each halving of the step buys for its cost.")),
    h("table", { id: "convergence-orders" },
      h("tr", {}, ["quantity", "integrator", "fitted order", "formal order", "rows fitted", "smooth", "note"].map((c) => h("th", {}, c))),
      (conv.orders || []).map((o) => h("tr", {}, h("td", {}, o.quantity), h("td", {}, o.integrator || ""),
        h("td", { class: "num" }, Number.isFinite(num(o.fittedOrder)) ? num(o.fittedOrder).toFixed(2) : "–"),
        h("td", { class: "num" }, Number.isFinite(num(o.formalOrder)) ? num(o.formalOrder).toFixed(0) : "–"),
        h("td", { class: "num" }, String(o.rowsFitted || 0)), h("td", {}, o.smooth ? "yes" : "no"), h("td", {}, o.note || "")))));
}

// ---- routing ---------------------------------------------------------------------------

async function route() {
  clearTimeout(pollTimer);
  const view = document.getElementById("view");
  const [path, query] = (location.hash.slice(1) || "/").split("?");
  const params = new URLSearchParams(query || "");
  try {
    const m = path.match(/^\/jobs\/([^/]+)$/);
    if (m) await showJob(view, decodeURIComponent(m[1]));
    else await showJobs(view, params);
  } catch (e) {
    view.replaceChildren(h("p", { class: "error", id: "error" }, "Error: " + e.message));
  }
}

window.addEventListener("hashchange", route);
setUpTokenForm();
route();
