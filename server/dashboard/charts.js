// SVG charts for the dashboard, drawn by hand: a few hundred lines give bars with error
// bars, lines with bands, stacked histograms and heat maps with no library to vendor or
// bundle, and every mark carries its exact value in data-* attributes, which is what the
// browser test (tests/integration/dashboard_browser_test.py) reads back.
"use strict";

const Charts = (() => {
  const NS = "http://www.w3.org/2000/svg";
  const COLORS = ["#3b7dd8", "#e07b39", "#4daf4a", "#984ea3", "#a65628", "#f781bf", "#999999", "#17becf"];

  function el(name, attrs, parent) {
    const node = document.createElementNS(NS, name);
    for (const [k, v] of Object.entries(attrs || {})) node.setAttribute(k, v);
    if (parent) parent.appendChild(node);
    return node;
  }

  function text(parent, x, y, content, attrs) {
    const node = el("text", Object.assign({ x, y }, attrs || {}), parent);
    node.textContent = content;
    return node;
  }

  // A linear (or log10) map from [d0, d1] onto [r0, r1].
  function scale(d0, d1, r0, r1, log) {
    const f = log ? Math.log10 : (v) => v;
    const a = f(d0), b = f(d1);
    const s = (v) => r0 + ((f(v) - a) / (b - a || 1)) * (r1 - r0);
    s.domain = [d0, d1];
    s.log = !!log;
    return s;
  }

  // About five round tick values over [lo, hi]; decades on a log axis.
  function ticks(lo, hi, log) {
    if (log) {
      const out = [];
      // Within two decades, 2x and 5x ticks too, so a short axis still has labels.
      const mults = Math.log10(hi / lo) < 2 ? [1, 2, 5] : [1];
      for (let e = Math.floor(Math.log10(lo)); e <= Math.ceil(Math.log10(hi)); e++) {
        for (const k of mults) out.push(k * Math.pow(10, e));
      }
      return out.filter((v) => v >= lo * 0.999 && v <= hi * 1.001);
    }
    const span = hi - lo || 1;
    const step0 = Math.pow(10, Math.floor(Math.log10(span / 5)));
    const step = [1, 2, 5, 10].map((m) => m * step0).find((s) => span / s <= 6);
    const out = [];
    for (let v = Math.ceil(lo / step) * step; v <= hi + step * 1e-9; v += step) out.push(Math.abs(v) < step * 1e-9 ? 0 : v);
    return out;
  }

  function fmtTick(v) {
    if (v === 0) return "0";
    const a = Math.abs(v);
    if (a >= 1e4 || a < 1e-3) return Number(v.toPrecision(3)).toExponential();
    return String(Number(v.toPrecision(4)));
  }

  // The frame of an x-y chart: axes, ticks, grid and labels. Returns {svg, x, y, plot}.
  function frame(opts) {
    const w = opts.width || 520, h = opts.height || 300;
    const m = { left: 58, right: 16, top: 38, bottom: 44 };
    const svg = el("svg", { width: w, height: h, viewBox: `0 0 ${w} ${h}`, role: "img" });
    if (opts.id) svg.setAttribute("id", opts.id);
    const x = scale(opts.x[0], opts.x[1], m.left, w - m.right, opts.logX);
    const y = scale(opts.y[0], opts.y[1], h - m.bottom, m.top, opts.logY);
    const axis = el("g", { class: "axis" }, svg);
    if (!opts.categoricalX) {
      for (const t of ticks(opts.x[0], opts.x[1], opts.logX)) {
        el("line", { x1: x(t), x2: x(t), y1: m.top, y2: h - m.bottom, class: "grid" }, axis);
        text(axis, x(t), h - m.bottom + 14, fmtTick(t), { "text-anchor": "middle" });
      }
    }
    for (const t of ticks(opts.y[0], opts.y[1], opts.logY)) {
      el("line", { x1: m.left, x2: w - m.right, y1: y(t), y2: y(t), class: "grid" }, axis);
      text(axis, m.left - 4, y(t) + 4, fmtTick(t), { "text-anchor": "end" });
    }
    el("line", { x1: m.left, x2: w - m.right, y1: h - m.bottom, y2: h - m.bottom }, axis);
    el("line", { x1: m.left, x2: m.left, y1: m.top, y2: h - m.bottom }, axis);
    if (opts.xLabel) text(svg, (m.left + w - m.right) / 2, h - 8, opts.xLabel, { "text-anchor": "middle" });
    if (opts.yLabel) {
      text(svg, 14, (m.top + h - m.bottom) / 2, opts.yLabel,
           { "text-anchor": "middle", transform: `rotate(-90 14 ${(m.top + h - m.bottom) / 2})` });
    }
    if (opts.title) text(svg, m.left, 14, opts.title, { "font-weight": "bold" });
    return { svg, x, y, plot: el("g", {}, svg), m, w, h };
  }

  // Below the title, above the plot (frame's top margin leaves the room).
  function legend(svg, entries, x0, y0) {
    entries.forEach((e, i) => {
      const g = el("g", { transform: `translate(${x0 + i * 120},${y0})` }, svg);
      el("rect", { width: 10, height: 10, y: -9, fill: e.color }, g);
      text(g, 14, 0, e.name);
    });
  }

  // Stacked bars of shares (each bar's parts sum to at most 1) with a Wilson interval on
  // the first part. bars: [{label, metric, parts: [{name, value, color}], lo, hi}].
  function shareBars(bars, opts) {
    const f = frame(Object.assign({ x: [0, bars.length], y: [0, 1], categoricalX: true, yLabel: "share" }, opts));
    const bw = (f.x(1) - f.x(0)) * 0.5;
    bars.forEach((bar, i) => {
      const cx = f.x(i + 0.5);
      const g = el("g", { class: "bar", "data-metric": bar.metric }, f.plot);
      let base = 0;
      for (const part of bar.parts) {
        const v = Number.isFinite(part.value) ? part.value : 0;
        el("rect", { x: cx - bw / 2, width: bw, y: f.y(base + v), height: Math.max(0, f.y(base) - f.y(base + v)),
                     fill: part.color, "data-part": part.name, "data-value": String(part.value) }, g);
        base += v;
      }
      if (Number.isFinite(bar.lo) && Number.isFinite(bar.hi)) {
        const e = el("g", { class: "errorbar", "data-lo": String(bar.lo), "data-hi": String(bar.hi), stroke: "#111" }, g);
        el("line", { x1: cx, x2: cx, y1: f.y(bar.lo), y2: f.y(bar.hi) }, e);
        el("line", { x1: cx - 8, x2: cx + 8, y1: f.y(bar.lo), y2: f.y(bar.lo) }, e);
        el("line", { x1: cx - 8, x2: cx + 8, y1: f.y(bar.hi), y2: f.y(bar.hi) }, e);
      }
      text(f.svg, cx, f.h - f.m.bottom + 14, bar.label, { "text-anchor": "middle" });
      const first = bar.parts[0].value;
      text(f.svg, cx + bw / 2 + 4, f.y(Number.isFinite(first) ? first : 0) + 4,
           Number.isFinite(first) ? (100 * first).toFixed(1) + " %" : "n/a", { class: "value-label", "data-metric": bar.metric });
    });
    legend(f.svg, bars[0] ? bars[0].parts : [], f.m.left, 30);
    return f.svg;
  }

  // Side-by-side bars per group (e.g. RMS time and y error per sorting model), on a
  // linear axis from 0. groups: [{label, values: [{name, value, color}]}]; a non-finite
  // value draws no bar and is labelled "n/a".
  function groupedBars(groups, opts) {
    const all = groups.flatMap((g) => g.values.map((v) => v.value)).filter(Number.isFinite);
    const top = Math.max(1e-9, ...all) * 1.15;
    const f = frame(Object.assign({ x: [0, groups.length], y: [0, top], categoricalX: true }, opts));
    const n = Math.max(1, ...groups.map((g) => g.values.length));
    const gw = (f.x(1) - f.x(0)) * 0.7, bw = gw / n;
    groups.forEach((group, i) => {
      const g = el("g", { class: "bar-group", "data-group": group.label }, f.plot);
      group.values.forEach((v, k) => {
        const x0 = f.x(i + 0.5) - gw / 2 + k * bw;
        const ok = Number.isFinite(v.value);
        if (ok) {
          el("rect", { x: x0, width: bw * 0.9, y: f.y(v.value), height: Math.max(0, f.y(0) - f.y(v.value)), fill: v.color,
                       "data-part": v.name, "data-value": String(v.value) }, g);
        }
        text(f.svg, x0 + bw * 0.45, f.y(ok ? v.value : 0) - 3, ok ? fmtTick(v.value) : "n/a",
             { "text-anchor": "middle", class: "value-label" });
      });
      text(f.svg, f.x(i + 0.5), f.h - f.m.bottom + 14, group.label, { "text-anchor": "middle" });
    });
    legend(f.svg, groups[0] ? groups[0].values : [], f.m.left, 30);
    return f.svg;
  }

  // Lines with optional bands. series: [{name, points: [[x, y]], band: [[x, lo, hi]]}].
  function lines(series, opts) {
    const xs = [], ys = [];
    for (const s of series) {
      for (const p of s.points) { if (Number.isFinite(p[0]) && Number.isFinite(p[1])) { xs.push(p[0]); ys.push(p[1]); } }
      for (const b of s.band || []) { if (Number.isFinite(b[1])) ys.push(b[1]); if (Number.isFinite(b[2])) ys.push(b[2]); }
    }
    const xr = opts.x || [Math.min(...xs), Math.max(...xs)];
    const yr = opts.y || [Math.min(...ys), Math.max(...ys)];
    const f = frame(Object.assign({}, opts, { x: xs.length ? xr : [0, 1], y: ys.length ? yr : [0, 1] }));
    series.forEach((s, i) => {
      const color = s.color || COLORS[i % COLORS.length];
      const g = el("g", { class: "series", "data-series": s.name }, f.plot);
      const band = (s.band || []).filter((b) => Number.isFinite(b[1]) && Number.isFinite(b[2]));
      if (band.length) {
        const d = band.map((b, k) => `${k ? "L" : "M"}${f.x(b[0])},${f.y(b[2])}`).join("") +
                  band.slice().reverse().map((b) => `L${f.x(b[0])},${f.y(b[1])}`).join("") + "Z";
        el("path", { d, fill: color, "fill-opacity": 0.15, stroke: "none" }, g);
      }
      const pts = s.points.filter((p) => Number.isFinite(p[0]) && Number.isFinite(p[1]));
      if (pts.length) {
        el("path", { d: pts.map((p, k) => `${k ? "L" : "M"}${f.x(p[0])},${f.y(p[1])}`).join(""),
                     fill: "none", stroke: color, "stroke-width": 1.8 }, g);
        if (opts.markers) for (const p of pts) el("circle", { cx: f.x(p[0]), cy: f.y(p[1]), r: 2.5, fill: color }, g);
        const last = pts[pts.length - 1];
        g.setAttribute("data-last", String(last[1]));
      }
    });
    legend(f.svg, series.map((s, i) => ({ name: s.name, color: s.color || COLORS[i % COLORS.length] })), f.m.left, 30);
    return f.svg;
  }

  // Stacked histogram. edges: n+1 bin edges; stacks: [{name, counts: [n], color}].
  function histogram(edges, stacks, opts) {
    const n = edges.length - 1;
    let top = 1;
    for (let i = 0; i < n; i++) top = Math.max(top, stacks.reduce((a, s) => a + s.counts[i], 0));
    const f = frame(Object.assign({ x: [edges[0], edges[n]], y: [0, top * 1.05], yLabel: "count" }, opts));
    stacks.forEach((s) => { s.total = s.counts.reduce((a, b) => a + b, 0); });
    for (let i = 0; i < n; i++) {
      let base = 0;
      for (const s of stacks) {
        const c = s.counts[i];
        if (c > 0) {
          el("rect", { x: f.x(edges[i]) + 0.5, width: Math.max(0.5, f.x(edges[i + 1]) - f.x(edges[i]) - 1),
                       y: f.y(base + c), height: f.y(base) - f.y(base + c), fill: s.color,
                       "data-stack": s.name, "data-count": c }, f.plot);
        }
        base += c;
      }
    }
    f.svg.setAttribute("data-totals", JSON.stringify(Object.fromEntries(stacks.map((s) => [s.name, s.total]))));
    legend(f.svg, stacks, f.m.left, 30);
    return f.svg;
  }

  // A heat map of values on a grid. xs, ys: sorted axis values; value(x, y) or NaN.
  function heatMap(xs, ys, value, opts) {
    const w = opts.width || 360, h = opts.height || 260;
    const m = { left: 64, right: 16, top: 24, bottom: 44 };
    const svg = el("svg", { width: w, height: h, viewBox: `0 0 ${w} ${h}`, role: "img" });
    if (opts.id) svg.setAttribute("id", opts.id);
    const cw = (w - m.left - m.right) / xs.length, ch = (h - m.top - m.bottom) / ys.length;
    const color = (v) => `hsl(${Math.round(120 * Math.max(0, Math.min(1, v)))}, 60%, ${Number.isFinite(v) ? 55 : 90}%)`;
    xs.forEach((xv, i) => {
      text(svg, m.left + (i + 0.5) * cw, h - m.bottom + 14, fmtTick(xv), { "text-anchor": "middle" });
      ys.forEach((yv, j) => {
        const v = value(xv, yv);
        const y0 = h - m.bottom - (j + 1) * ch;
        el("rect", { x: m.left + i * cw, y: y0, width: cw - 1, height: ch - 1, fill: color(v),
                     "data-x": xv, "data-y": yv, "data-value": String(v) }, svg);
        text(svg, m.left + (i + 0.5) * cw, y0 + ch / 2 + 4, Number.isFinite(v) ? (100 * v).toFixed(1) : "–",
             { "text-anchor": "middle" });
      });
    });
    ys.forEach((yv, j) => text(svg, m.left - 4, h - m.bottom - (j + 0.5) * ch + 4, fmtTick(yv), { "text-anchor": "end" }));
    text(svg, (m.left + w - m.right) / 2, h - 8, opts.xLabel || "", { "text-anchor": "middle" });
    text(svg, 12, (m.top + h - m.bottom) / 2, opts.yLabel || "",
         { "text-anchor": "middle", transform: `rotate(-90 12 ${(m.top + h - m.bottom) / 2})` });
    if (opts.title) text(svg, m.left, 14, opts.title, { "font-weight": "bold" });
    return svg;
  }

  return { shareBars, groupedBars, lines, histogram, heatMap, COLORS };
})();
