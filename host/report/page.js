// gnclab report: draws every chart listed in the embedded data with uPlot (bundled above).
// When all are drawn it sets <body data-charts-rendered="N">, which the browser test reads.
"use strict";
window.addEventListener("error", e => { document.body.dataset.error = e.message; });
(() => {
  const report = JSON.parse(document.getElementById("report-data").textContent);
  const groups = report.groups;
  const single = groups.length === 1;
  const palette = ["#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd",
                   "#8c564b", "#e377c2", "#17becf", "#bcbd22", "#7f7f7f"];
  // One group: colour tells the kind of curve. Several: colour tells the group, dash the kind.
  const kindColour = {truth: "#1f77b4", estimate: "#ff7f0e", reference: "#222222", error: "#d62728",
                      command: "#ff7f0e", actual: "#1f77b4", signal: "#6a3d9a"};
  const kindDash = {estimate: [6, 3], reference: [2, 3], command: [6, 3]};
  // Monte Carlo: the median over every run (with its 10-90 % band and a few runs' own traces).
  const values = d => report.band ? d.median : d;
  // Each group's own reference: drawn where it differs from every group's before it (variants
  // may fly other waypoints). When all groups share one it is drawn once, in its own colour.
  const sameCurve = (g, k, signals) => JSON.stringify(groups[g].t) === JSON.stringify(groups[k].t) &&
      signals.every(x => JSON.stringify(values(groups[g].data[x])) === JSON.stringify(values(groups[k].data[x])));
  const referenceCache = {};
  const referenceGroups = s => {
    const signals = [s.signal, s.signal_y].filter(x => x), key = signals.join("|");
    return referenceCache[key] ??= groups.map((group, g) => g).filter(g =>
      signals.every(x => groups[g].data[x]) && !groups.slice(0, g).some((o, k) =>
        signals.every(x => o.data[x]) && sameCurve(g, k, signals)));
  };
  const shared = s => single || (s.kind === "reference" && referenceGroups(s).length <= 1);
  const style = (s, g) => ({
    stroke: shared(s) ? kindColour[s.kind] : palette[g % palette.length], dash: kindDash[s.kind], width: 1.5,
  });
  // Long variant names would make every legend as wide as the page: the charts then say V1,
  // V2, ... and one table above them gives the full names.
  const shortNames = groups.length > 1 && groups.some(g => g.name.length > 12);
  const groupName = g => shortNames ? `V${g + 1}` : groups[g].name;
  const label = (s, group, g) => shared(s) ? s.label : `${groupName(g)} ${s.label}`;
  const drawn = (s, g) => s.kind !== "reference" || referenceGroups(s).includes(g);
  // With several runs per group the band shows the spread; for reference and estimate the
  // mean alone keeps the chart readable.
  const banded = kind => kind !== "reference" && kind !== "estimate";
  const traceStyle = g => ({class: "trace", stroke: palette[g % palette.length] + "40", width: 0.6, spanGaps: true});
  // Four significant digits at any magnitude (uPlot's default rounds 0.0004 N m to 0).
  const number = v => v == null ? "--" : v === 0 ? "0" : Math.abs(v) < 1e-3 || Math.abs(v) >= 1e6
      ? v.toExponential(2) : String(+v.toPrecision(4));
  const ticks = (u, splits) => splits.map(number);

  // An axis as wide as its widest tick label (in the axis's own font) plus the tick and gap:
  // a fixed size clipped "-1.00e-6" to "1.00e-6".
  const labelWidth = (u, axis, values) => {
    u.ctx.font = axis.font[0];
    return Math.max(0, ...(values || []).map(v => u.ctx.measureText(String(v)).width)) / devicePixelRatio;
  };
  const axisSize = (u, values, i, cycle) => {
    const axis = u.axes[i];
    const size = Math.ceil(axis.ticks.size + axis.gap + labelWidth(u, axis, values) + 2);
    // uPlot asks again after re-ticking with the new size: only growing keeps this converging
    // and never narrower than the labels it finally draws.
    return cycle > 1 ? Math.max(axis._size, size) : size;
  };

  // The smallest span a quantity's axis shows: an all-zero series or float noise of 1e-12
  // draws as the flat line it is, not as a signal autoscaled to fill the chart.
  const minimumSpan = {"m": 0.05, "m/s": 0.05, "m/s^2": 0.05, "deg": 0.5, "deg/s": 1, "uT": 0.5, "N": 0.05,
                       "N m": 0.001, "s": 0.1, "mode": 3};
  const spanned = (lo, hi, span) => {
    if (lo == null || hi == null || !isFinite(lo) || !isFinite(hi)) return [-span / 2, span / 2];
    const width = hi - lo;
    if (width < span) return [(lo + hi) / 2 - span / 2, (lo + hi) / 2 + span / 2];
    return [lo - 0.05 * width, hi + 0.05 * width];
  };
  const extent = arrays => {
    let lo = Infinity, hi = -Infinity;
    for (const a of arrays) for (const v of a || []) if (v != null) { lo = Math.min(lo, v); hi = Math.max(hi, v); }
    return lo <= hi ? [lo, hi] : null;
  };
  // Robust limits: a group whose curves reach beyond the others' extent by more than twice that
  // extent (a diverged variant) is left off the scale, and named in the title, so the others
  // stay readable. Nothing is left off when every group would be.
  // Within five minimum spans of the others nothing is off scale: near-flat curves (a yaw
  // rate of 1e-3 deg/s against 0.4) are not a divergence.
  const offScale = (perGroup, span) => {
    const known = perGroup.filter(e => e.extent);
    const out = known.filter(e => {
      const others = extent(known.filter(o => o !== e).map(o => o.extent));
      if (!others) return false;
      const room = Math.max(2 * (others[1] - others[0]), 5 * span);
      return e.extent[0] < others[0] - room || e.extent[1] > others[1] + room;
    });
    return out.length < known.length ? out : [];
  };

  // What the browser test reads (uPlot draws on a canvas): per axis its size, its widest tick
  // label's measured width, the room the label has, and which way its scale grows on screen.
  function recordAxes(u, el) {
    u.axes.forEach((axis, i) => {
      if (!axis.show) return;
      const scale = u.scales[axis.scale], horizontal = axis.side % 2 === 0;
      const a = u.valToPos(scale.min, axis.scale), b = u.valToPos(scale.max, axis.scale);
      const d = el.dataset, n = `axis${i}`;
      d[`${n}Size`] = String(axis._size);
      d[`${n}LabelWidth`] = labelWidth(u, axis, axis._values).toFixed(1);
      // A y axis's labels are right-aligned against the tick: they have the size less tick and gap.
      d[`${n}LabelRoom`] = String(horizontal ? axis._size : axis._size - axis.ticks.size - axis.gap);
      d[`${n}Grows`] = horizontal ? (b > a ? "right" : "left") : (b < a ? "up" : "down");
      d[`${n}Min`] = String(scale.min);
      d[`${n}Max`] = String(scale.max);
    });
    // The values drawn (non-null), over every series: a chart without data shows 0.
    let points = 0;
    u.data.forEach((d, i) => {
      if (!d || (i === 0 && u.mode !== 2)) return;
      for (const v of (u.mode === 2 ? d[1] : d) || []) if (v != null) points++;
    });
    el.dataset.points = String(points);
    el.dataset.plotLeft = String(u.bbox.left / devicePixelRatio);
    el.dataset.plotTop = String(u.bbox.top / devicePixelRatio);
    el.dataset.plotWidth = String(u.bbox.width / devicePixelRatio);
    el.dataset.plotHeight = String(u.bbox.height / devicePixelRatio);
  }

  // Every chart exports what it draws: PNG (the canvas, as drawn) and CSV (its data: one row per
  // x for a time chart, one row per point for the x-y view and the CDFs). The browser test calls
  // the same functions (el.exportPng, el.exportCsv) that the links use.
  function chartCsv(u) {
    const quote = t => /[",\n]/.test(t) ? `"${t.replace(/"/g, '""')}"` : t;
    const cell = v => v == null ? "" : String(v);
    const lines = [];
    if (u.mode === 2) {
      lines.push("series,x,y");
      u.series.forEach((s, i) => {
        if (i === 0 || !u.data[i]) return;
        const [xs, ys] = u.data[i];
        xs.forEach((x, j) => { if (x != null && ys[j] != null) lines.push(`${quote(s.label)},${x},${ys[j]}`); });
      });
    } else {
      lines.push(u.series.map(s => quote(String(s.label))).join(","));
      u.data[0].forEach((x, j) => lines.push(u.data.map(d => cell(d[j])).join(",")));
    }
    return lines.join("\n") + "\n";
  }
  function exportable(el, u, name) {
    el.exportPng = () => u.ctx.canvas.toDataURL("image/png");
    el.exportCsv = () => chartCsv(u);
    const bar = document.createElement("div");
    bar.className = "export";
    for (const [kind, make] of [["png", () => el.exportPng()],
                                ["csv", () => URL.createObjectURL(new Blob([el.exportCsv()], {type: "text/csv"}))]]) {
      const a = bar.appendChild(document.createElement("a"));
      a.textContent = kind.toUpperCase();
      a.download = `${name}.${kind}`;
      a.href = "#";
      a.title = kind === "png" ? "the chart as a picture" : "the chart's data as CSV";
      // Made when asked for: a page of 50 charts keeps no 50 pictures in memory.
      a.addEventListener("click", () => { a.href = make(); });
      bar.append(" ");
    }
    el.appendChild(bar);
    return u;
  }

  // A single run's recovery (mode 2) and shutdown (mode 3) windows, [mode, from, to] in s,
  // shaded on every time chart: what the supervisor did, beside what it did it to.
  const modeWindows = (() => {
    const mode = !report.band && groups.length === 1 && groups[0].data.mode, t = groups[0]?.t, windows = [];
    if (!mode) return windows;
    for (let j = 0; j < mode.length; j++) {
      const m = mode[j] >= 2 ? mode[j] : null, last = windows[windows.length - 1];
      if (m == null) continue;
      if (last && last[0] === m && last.end === j - 1) { last[2] = t[j]; last.end = j; } else {
        const w = [m, t[j], t[j]];
        w.end = j;
        windows.push(w);
      }
    }
    return windows.map(([m, from, to]) => [m, from, to]);
  })();
  const modeShade = {2: "rgba(255, 165, 0, 0.15)", 3: "rgba(120, 120, 120, 0.2)"};
  // The scenario's fault windows, [from, to] in s at the log's full rate (report.cpp): shaded
  // red when every group flew the same ones (one run, or an overlay of run, SITL and PIL).
  const faultWindows = (() => {
    if (report.band || !groups.length) return [];
    const first = JSON.stringify(groups[0].faults || []);
    return groups.every(g => JSON.stringify(g.faults || []) === first) ? groups[0].faults || [] : [];
  })();
  // A fault window is a red ribbon along the top of the plot with a line at each end: the
  // recovery and shutdown shades (full height) stay their own colour where they overlap it.
  const faultShade = "rgba(214, 39, 40, 0.5)", faultEdge = "rgba(214, 39, 40, 0.8)", faultRibbon = 10;
  function shadeModes(u) {
    const {top, height} = u.bbox;
    for (const [m, from, to] of modeWindows) {
      const a = u.valToPos(from, "x", true), b = u.valToPos(to, "x", true);
      u.ctx.fillStyle = modeShade[m];
      u.ctx.fillRect(a, top, Math.max(b - a, 1), height);
    }
    const r = devicePixelRatio;
    for (const [from, to] of faultWindows) {
      const a = u.valToPos(from, "x", true), b = u.valToPos(to, "x", true);
      u.ctx.fillStyle = faultShade;
      u.ctx.fillRect(a, top, Math.max(b - a, 1), faultRibbon * r);
      u.ctx.fillStyle = faultEdge;
      for (const x of [a, b]) u.ctx.fillRect(x - r / 2, top, r, height);
    }
  }

  function timeChart(el, chart) {
    const series = [{label: "t [s]", value: (u, v) => number(v)}], tables = [], bands = [], edges = {};
    const perGroup = [], references = [];
    groups.forEach((group, g) => {
      const table = [group.t], mine = [], medians = [];
      for (const s of chart.series) {
        const d = group.data[s.signal];
        if (!d || !drawn(s, g)) continue;
        if (s.kind === "bound") {
          // +-3 sigma around zero error: the filter's own claim of how far off it may be.
          const up = values(d), down = up.map(v => v == null ? null : -v);
          const stroke = single ? "#555555" : palette[g % palette.length];
          table.push(up, down);
          series.push({label: `${single ? "" : groupName(g) + " "}+${s.label}`, class: "bound",
                       value: (u, v) => number(v), stroke: stroke + "99", width: 1, dash: [4, 2]},
                      {label: `${single ? "" : groupName(g) + " "}-${s.label}`, class: "band-edge",
                       value: (u, v) => number(v), stroke: stroke + "99", width: 1, dash: [4, 2]});
          bands.push({series: [series.length - 2, series.length - 1], fill: stroke + "1a"});
          edges[series.length - 2] = [series.length - 1];
          mine.push(up, down);
          el.dataset.sigmaBounds = String(+(el.dataset.sigmaBounds || 0) + 1);
          continue;
        }
        const st = style(s, g);
        table.push(values(d));
        series.push({label: label(s, group, g), value: (u, v) => number(v), ...st});
        (s.kind === "reference" ? references : mine).push(values(d));
        if (report.band && banded(s.kind)) mine.push(d.low, d.high);
        if (!report.band || !banded(s.kind)) continue;
        const median = series.length - 1, edge = {class: "band-edge", stroke: st.stroke + "55", width: 0.5};
        table.push(d.high, d.low);
        // Named in full (the legend hides them): the CSV export's columns say whose they are.
        series.push({label: `${label(s, group, g)} 90 %`, ...edge}, {label: `${label(s, group, g)} 10 %`, ...edge});
        bands.push({series: [median + 1, median + 2], fill: st.stroke + "2a"});
        edges[median] = [median + 1, median + 2];
        medians.push([s, median]);
      }
      if (table.length > 1) tables.push(table);
      // A few runs as they flew, thin, under the median; hidden with it from the legend.
      for (const trace of group.traces || []) {
        const own = [trace.t];
        for (const [s, median] of medians) {
          if (!trace.data[s.signal]) continue;
          own.push(trace.data[s.signal]);
          series.push({label: `${groupName(g)} seed ${trace.seed} ${s.label}`, value: (u, v) => number(v), ...traceStyle(g)});
          edges[median].push(series.length - 1);
        }
        if (own.length > 1) tables.push(own);
      }
      perGroup.push({g, extent: extent(mine)});
    });
    // For the browser test: how many per-seed traces and percentile bands this chart holds.
    el.dataset.traces = String(series.filter(x => x.class === "trace").length);
    el.dataset.references = String(references.length);
    el.dataset.bands = String(bands.length);
    const span = minimumSpan[chart.unit] ?? 1e-6;
    el.dataset.minimumSpan = String(span);
    const off = offScale(perGroup, span);
    const kept = extent([...perGroup.filter(e => !off.includes(e) && e.extent).map(e => e.extent),
                         ...references.map(r => extent([r])).filter(e => e)]);
    // Off-scale groups aside, the data's own extent (what uPlot passes) decides.
    const yRange = (u, lo, hi) => off.length && kept ? spanned(kept[0], kept[1], span) : spanned(lo, hi, span);
    let title = `${chart.title} [${chart.unit}]`.replace(" []", "");
    if (off.length) {
      title += ` (off scale: ${off.map(e => groupName(e.g)).join(", ")})`;
      el.dataset.offScale = off.map(e => groups[e.g].name).join(",");
    }
    exportable(el, new uPlot({
      width: el.clientWidth, height: 240, title,
      scales: {x: {time: false}, y: {range: yRange}}, series, bands,
      axes: [{label: "t [s]", labelSize: 20}, {size: axisSize, values: ticks}],
      cursor: {sync: {key: "time"}},
      // Hiding a mean through the legend hides its band too.
      hooks: {setSeries: [(u, i, opts) => {
        if (opts.show != null) for (const e of edges[i] || []) u.setSeries(e, {show: opts.show});
      }], drawClear: [shadeModes], draw: [u => recordAxes(u, el)]},
    }, tables.length === 1 ? tables[0] : uPlot.join(tables), el), chart.id);
    el.dataset.modeWindows = JSON.stringify(modeWindows);
    el.dataset.faultWindows = JSON.stringify(faultWindows);
  }

  // Straight segments in data order: uPlot's line path assumes x sorted, a trajectory is not.
  function polyline(u, i) {
    const [xs, ys] = u.data[i], path = new Path2D();
    let pen = false;
    for (let j = 0; j < xs.length; j++) {
      if (xs[j] == null || ys[j] == null) { pen = false; continue; }
      const px = u.valToPos(xs[j], "x", true), py = u.valToPos(ys[j], "y", true);
      pen ? path.lineTo(px, py) : path.moveTo(px, py);
      pen = true;
    }
    return {stroke: path};
  }

  // Dots with "<t> s" every few seconds along the first group's truth.
  function timeLabels(u, xs, ys, t) {
    const end = t[t.length - 1] || 0;
    const step = [1, 2, 5, 10, 15, 20, 30, 60, 120, 300, 600, 1200, 1800, 3600]
        .find(s => end / s <= 12) || 3600;
    const ctx = u.ctx, r = devicePixelRatio;
    ctx.save();
    ctx.fillStyle = "#000";
    ctx.font = `${11 * r}px sans-serif`;
    const placed = [], marks = [];
    for (let mark = 0, j = 0; mark <= end; mark += step) {
      while (j < t.length && (t[j] < mark || xs[j] == null || ys[j] == null)) j++;
      if (j === t.length) break;
      const px = u.valToPos(xs[j], "x", true), py = u.valToPos(ys[j], "y", true);
      // While hovering in place the marks pile up: keep the first of those closer than 30 px.
      if (placed.some(([x, y]) => Math.hypot(px - x, py - y) < 30 * r)) continue;
      placed.push([px, py]);
      ctx.fillRect(px - 2 * r, py - 2 * r, 4 * r, 4 * r);
      ctx.fillText(`${mark} s`, px + 4 * r, py - 4 * r);
      // Where each mark landed, in CSS pixels of the plot box, for the browser test.
      marks.push([mark, +((px - u.bbox.left) / r).toFixed(1), +((py - u.bbox.top) / r).toFixed(1)]);
    }
    ctx.restore();
    u.root.parentElement.dataset.timeMarks = JSON.stringify(marks);
  }

  // A projection with the same metres per pixel both ways. Seen from above with z down: north (x)
  // up, east (y) to the right of it (the mirror image, x to the right and y up, is the view from
  // below); the side views have the height (-z) up. A series' signal is drawn up, its signal_y
  // across; the chart's horizontal and vertical name them.
  function xyChart(el, chart) {
    const series = [{}], data = [null];
    let lo = [Infinity, Infinity], hi = [-Infinity, -Infinity], labelled = null;  // [east, north]
    const perGroup = [];
    let referenceCount = 0;
    const add = (xy, t, s, g, props) => {
      if (s.kind === "reference") referenceCount++;
      let e = perGroup.find(p => p.g === g);
      if (!e) perGroup.push(e = {g, paths: []});
      e.paths.push(xy);
      if (!labelled && s.kind === "truth") labelled = [...xy, t];
      data.push(xy);
      series.push({...props, paths: polyline, points: {show: false},
                   facets: [{scale: "x", auto: true}, {scale: "y", auto: true}]});
    };
    groups.forEach((group, g) => {
      for (const s of chart.series) {
        const north = group.data[s.signal], east = group.data[s.signal_y];
        if (!north || !east || !drawn(s, g)) continue;
        if (report.band) {
          // Monte Carlo: the runs' own paths, truth only; a median of positions is a path
          // nobody flew.
          if (s.kind !== "truth") {
            if (s.kind === "reference") add([values(east), values(north)], group.t, s, -1, {label: label(s, group, g), ...style(s, g)});
            continue;
          }
          (group.traces || []).forEach((trace, k) => {
            const n = trace.data[s.signal], e = trace.data[s.signal_y];
            // The group's first trace stands for it in the legend.
            const legend = k === 0 ? {class: undefined, label: `${groupName(g)} (${group.traces.length} runs)`} : {};
            if (n && e) add([e, n], trace.t, s, g, {label: `${groupName(g)} seed ${trace.seed}`, ...traceStyle(g), width: 1, ...legend});
          });
          continue;
        }
        add([values(east), values(north)], group.t, s, g, {label: label(s, group, g), ...style(s, g)});
      }
    });
    // Robust limits as on the time charts: a diverged group is left off the scale and named.
    const extents = perGroup.map(p => ({g: p.g, extent: extent(p.paths.flatMap(xy => [xy[0], xy[1]]))}));
    const off = offScale(extents.filter(e => e.g >= 0), minimumSpan.m);
    for (const p of perGroup)
      if (!off.some(o => o.g === p.g))
        for (const xy of p.paths) xy.forEach((v, a) => v.forEach(x => {
          if (x != null) { lo[a] = Math.min(lo[a], x); hi[a] = Math.max(hi[a], x); }
        }));
    let title = chart.title;
    if (off.length) {
      title += ` (off scale: ${off.map(e => groupName(e.g)).join(", ")})`;
      el.dataset.offScale = off.map(e => groups[e.g].name).join(",");
    }
    // The data's extent with a margin, widened on one axis so that a metre is as many pixels
    // across as up; the plot box is what is left of the square after the axes.
    const equal = (u, a) => {
      const w = u.bbox.width || 1, h = u.bbox.height || 1;
      const perPixel = Math.max(1.1 * (hi[0] - lo[0]) / w, 1.1 * (hi[1] - lo[1]) / h, 0.2 / Math.min(w, h));
      const half = perPixel * (a === 0 ? w : h) / 2, mid = (lo[a] + hi[a]) / 2;
      return [mid - half, mid + half];
    };
    const size = Math.min(el.clientWidth || el.parentElement.clientWidth, 560);
    exportable(el, new uPlot({
      mode: 2, width: size, height: size, title, series, legend: {live: false},
      scales: {x: {time: false, range: u => equal(u, 0)}, y: {range: u => equal(u, 1)}},
      axes: [{label: chart.horizontal, labelSize: 20, values: ticks},
             {label: chart.vertical, labelSize: 20, size: axisSize, values: ticks}],
      hooks: {
        draw: [u => labelled && timeLabels(u, ...labelled), u => recordAxes(u, el)],
        // The first ranges were taken before the axes had their sizes: once more, with the
        // plot box known.
        ready: [u => u.batch(() => { u.setScale("x", {min: null, max: null}); u.setScale("y", {min: null, max: null}); })],
      },
    }, data, el), chart.id);
    el.dataset.references = String(referenceCount);
    // The directions, for the browser test: "east", "north", "up".
    el.dataset.horizontal = chart.horizontal.split(":")[0];
    el.dataset.vertical = chart.vertical.split(":")[0];
  }

  // The full names behind V1, V2, ...: one table above the charts, in the curves' colours.
  if (shortNames) {
    const table = document.createElement("table");
    table.className = "legend";
    table.id = "variant-legend";
    table.innerHTML = "<thead><tr><th></th><th>variant</th><th>runs</th></tr></thead><tbody>" +
      groups.map((group, g) => `<tr><td><span class="swatch" style="background:${palette[g % palette.length]}">` +
        `</span> V${g + 1}</td><td></td><td>${group.runs}</td></tr>`).join("") + "</tbody>";
    // The names go in as text, never as markup.
    table.querySelectorAll("tbody tr").forEach((tr, g) => { tr.children[1].textContent = groups[g].name; });
    const first = document.querySelector("section.charts");
    if (first) first.parentNode.insertBefore(table, first);
  }

  // The CDF of a headline metric over each variant's runs: the share of all its runs (failed
  // ones included, so a variant with failures never reaches 1) whose value is at most x.
  function cdfChart(el, cdf) {
    const series = [{}], data = [null], empty = [];
    let lo = Infinity, hi = -Infinity;
    cdf.variants.forEach((v, k) => {
      // The variant's colour and name as on the other charts (a variant none of whose runs
      // left a log has no group there).
      const found = groups.findIndex(group => group.name === v.variant), g = found < 0 ? k : found;
      const name = found < 0 ? v.variant : groupName(g);
      if (!v.x.length) return empty.push(`${name} (0 of ${v.runs} runs)`);
      // The staircase: up at each value, across to the next.
      const xs = [v.x[0]], ps = [0];
      v.x.forEach((x, i) => { xs.push(x, v.x[i + 1] ?? x); ps.push(v.p[i], v.p[i]); });
      lo = Math.min(lo, v.x[0]);
      hi = Math.max(hi, v.x[v.x.length - 1]);
      data.push([xs, ps]);
      series.push({label: `${name} (${v.runs} runs)`, stroke: palette[g % palette.length], width: 1.5,
                   paths: polyline, points: {show: false}, facets: [{scale: "x", auto: true}, {scale: "y", auto: true}]});
    });
    const span = minimumSpan[cdf.unit] ?? 1e-6;
    el.dataset.curves = String(data.length - 1);
    exportable(el, new uPlot({
      mode: 2, width: el.clientWidth, height: 240, title: `${cdf.name} [${cdf.unit}]`.replace(" []", ""), series,
      legend: {live: false},
      scales: {x: {time: false, range: () => spanned(lo, hi, span)}, y: {range: () => [0, 1]}},
      axes: [{label: `${cdf.name} ${cdf.unit ? `[${cdf.unit}]` : ""}`, labelSize: 20, values: ticks},
             {label: "share of runs", labelSize: 20, size: axisSize, values: ticks}],
      hooks: {draw: [u => recordAxes(u, el)]},
    }, data, el), `cdf_${cdf.name}`);
    // A variant without a single value (every run failed) has no curve: it is named instead.
    el.dataset.empty = String(empty.length);
    if (empty.length) {
      const note = el.appendChild(document.createElement("p"));
      note.className = "hint";
      note.textContent = `no value: ${empty.join(", ")}`;
    }
  }

  function cdfSection() {
    if (!report.cdfs || !report.cdfs.length) return 0;
    const section = document.createElement("section");
    section.className = "charts";
    section.id = "section-cdf";
    section.innerHTML = "<h2>Distributions over the seeds (CDF)</h2><p class=\"hint\">Each variant's share of " +
      "all its runs whose value is at most x, from its completed runs: a variant with failed runs " +
      "stops below 1.</p><div class=\"grid\"></div>";
    const first = document.querySelector("section.charts");
    first ? first.parentNode.insertBefore(section, first) : document.body.appendChild(section);
    const grid = section.querySelector(".grid");
    for (const cdf of report.cdfs) {
      const el = document.createElement("div");
      el.className = "chart cdf";
      el.id = `chart-cdf_${cdf.name}`;
      grid.appendChild(el);
      cdfChart(el, cdf);
    }
    return report.cdfs.length;
  }

  // Every run with its outcome and headline metrics, a page at a time (10^5 runs stay usable),
  // filtered by variant, outcome and mission and sorted by any column; each links to its folder's files
  // and, where the compare wrote one, to the run's own report.
  function runsTable() {
    const runs = report.runs;
    if (!runs || !runs.rows.length) return;
    const pageSize = 100, fixed = 8;  // variant, seed, outcome, end, folder, own report, message, mission
    const mission = runs.rows.some(r => r[7] !== null);
    const section = document.createElement("section");
    section.id = "runs";
    section.dataset.rows = String(runs.rows.length);
    section.innerHTML = "<h2>Runs</h2><p class=\"controls\"><label>variant <select class=\"variant\"></select></label> " +
      "<label>outcome <select class=\"outcome\"></select></label> " +
      (mission ? "<label>mission <select class=\"mission\"></select></label> " : "") +
      "<button class=\"previous\">&lt;</button> " +
      "<span class=\"shown\"></span> <button class=\"next\">&gt;</button> <span class=\"hint\">click a heading to sort</span></p>" +
      "<table class=\"runs\"><thead><tr></tr></thead><tbody></tbody></table>";
    const metrics = document.getElementById("metrics");
    metrics.parentNode.insertBefore(section, metrics.nextSibling);
    const option = (select, value, text) => { const o = document.createElement("option"); o.value = value; o.textContent = text; select.appendChild(o); };
    const variantSelect = section.querySelector(".variant"), outcomeSelect = section.querySelector(".outcome");
    option(variantSelect, "", "all");
    runs.variants.forEach((name, v) => option(variantSelect, String(v), name));
    option(outcomeSelect, "", "all");
    for (const o of [...new Set(runs.rows.map(r => r[2]))]) option(outcomeSelect, o, o.replace("_", " "));
    const missionSelect = section.querySelector(".mission");
    if (missionSelect) [["", "all"], ["true", "completed"], ["false", "not completed"]].forEach(([v, t]) => option(missionSelect, v, t));
    // Columns: [heading, value of a row for sorting, cell text].
    // A cell: a number, null (no value), "never", or "Infinity" / "-Infinity" (JSON has none).
    const shown = v => v === null ? "-" : typeof v === "number" ? number(v) : v.replace("Infinity", "inf");
    const sortKey = v => typeof v === "number" ? v : v === "-Infinity" ? -Infinity : Infinity;
    const columns = [["variant", r => r[0], r => runs.variants[r[0]]], ["seed", r => r[1], r => String(r[1])],
                     ["outcome", r => r[2], r => r[2].replace("_", " ")],
                     ["ended [s]", r => sortKey(r[3]), r => shown(r[3])]];
    if (mission) columns.push(["mission", r => r[7] === null ? -1 : +r[7], r => r[7] === null ? "-" : r[7] ? "completed" : "not completed"]);
    runs.metrics.forEach((m, i) => columns.push([`${m.name}${m.unit ? ` [${m.unit}]` : ""}`,
      r => sortKey(r[fixed + i]), r => shown(r[fixed + i])]));
    columns.push(["message", r => r[6], r => r[6]]);
    const head = section.querySelector("thead tr");
    let sortBy = -1, descending = false, start = 0;
    columns.forEach(([title], c) => {
      const th = document.createElement("th");
      th.textContent = title;
      th.addEventListener("click", () => { descending = sortBy === c && !descending; sortBy = c; start = 0; draw(); });
      head.appendChild(th);
    });
    head.appendChild(document.createElement("th")).textContent = "files";
    const body = section.querySelector("tbody");
    function draw() {
      const v = variantSelect.value, o = outcomeSelect.value, m = missionSelect ? missionSelect.value : "";
      let rows = runs.rows.filter(r => (v === "" || r[0] === +v) && (o === "" || r[2] === o) &&
                                       (m === "" || String(r[7]) === m));
      if (sortBy >= 0) {
        const key = columns[sortBy][1];
        rows = rows.map(r => [key(r), r]).sort((a, b) => (a[0] < b[0] ? -1 : a[0] > b[0] ? 1 : 0) * (descending ? -1 : 1)).map(x => x[1]);
      }
      start = Math.min(start, Math.max(0, rows.length - 1 - (rows.length - 1) % pageSize));
      body.replaceChildren(...rows.slice(start, start + pageSize).map(r => {
        const tr = document.createElement("tr");
        if (r[2] !== "completed") tr.className = "bad";
        for (const [, , text] of columns) tr.appendChild(document.createElement("td")).textContent = text(r);
        const files = tr.appendChild(document.createElement("td"));
        const link = (name, text) => {
          const a = files.appendChild(document.createElement("a"));
          a.href = `${r[4].split("/").map(encodeURIComponent).join("/")}/${name}`;
          a.textContent = text;
          files.append(" ");
        };
        if (r[4]) {
          if (r[5]) link("report.html", "report");
          link("metrics.json", "metrics");
          const log = r[fixed + runs.metrics.length];
          if (log) link(log, "log");
        }
        return tr;
      }));
      section.querySelector(".shown").textContent = rows.length
          ? `${start + 1}-${Math.min(start + pageSize, rows.length)} of ${rows.length}` : "none";
      section.dataset.shown = String(Math.min(pageSize, rows.length - start));
    }
    section.querySelector(".previous").addEventListener("click", () => { start = Math.max(0, start - pageSize); draw(); });
    section.querySelector(".next").addEventListener("click", () => { start += pageSize; draw(); });
    variantSelect.addEventListener("change", () => { start = 0; draw(); });
    outcomeSelect.addEventListener("change", () => { start = 0; draw(); });
    if (missionSelect) missionSelect.addEventListener("change", () => { start = 0; draw(); });
    draw();
  }

  let rendered = 0;
  for (const chart of report.charts) {
    const el = document.getElementById(`chart-${chart.id}`);
    (chart.xy ? xyChart : timeChart)(el, chart);
    rendered++;
  }
  rendered += cdfSection();
  runsTable();
  document.body.dataset.chartsRendered = String(rendered);
})();
