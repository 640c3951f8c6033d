// check_report.mjs: opens gnclab reports in Debian's headless chromium through puppeteer-core
// (third_party/browser, from the npm registry; it downloads no browser) and checks what a
// person would see. Every page: each chart drawn with data (page.js marks <body
// data-charts-rendered="N">), no tick label wider than its axis leaves room for, no chart
// squeezed below its quantity's minimum span, nothing on the console, a CSV export of every
// chart holding every value it draws and PNG / CSV links. Then, per kind of page:
//
//   node check_report.mjs run REPORT.html LOG.csv METRICS.json   one run: a row per metric; the
//       x-y view north up, east right, equal aspect, its time marks where the log puts the
//       vehicle, and the demo's right turn (north, then east) drawn up, then right
//   node check_report.mjs monte-carlo REPORT.html RUNS.csv        a compare over seeds: per-seed
//       traces and percentile bands on the time charts, a CDF per headline metric with a curve
//       per variant that tops out at the variant's completed share (a variant without a value
//       named instead), the runs table (every run of runs.csv, filtered by outcome and by
//       mission) whose links open files that exist, and one run's own report that draws too
//   node check_report.mjs long-names REPORT.html NAME...          V1, V2 on the charts, each full
//       name once in the legend table
//   node check_report.mjs references REPORT.html                  each variant's own reference
//       where it differs (x), one shared where not (y)
//   node check_report.mjs modes REPORT.html LOG.csv                a run that recovered, then shut
//       down: the mode chart, and the log's recovery and shutdown windows shaded on the charts
//   node check_report.mjs faults REPORT.html LOG.csv SCENARIO.toml   a run with [[fault]]s: each
//       fault's window, start_s to end_s as the scenario gives them, shaded red on the time charts
//   node check_report.mjs sigma REPORT.html LOG.csv                 a run with the Kalman filters:
//       the estimation errors' +-3 sigma band is 3 sqrt(var) of the variance signals in the log
//   node check_report.mjs overlay REPORT.html NAME...              gnclab report of several run
//       folders: each a group on the charts (its truth in the legend), a metrics column and a
//       runs-table row each, whose links open files that exist
//
// Several checks may follow one another on one command line (one browser start); with
// --screenshot FILE.png after a REPORT.html, that page is also saved as a picture to look at.
import fs from "node:fs";
import path from "node:path";
import {fileURLToPath, pathToFileURL} from "node:url";
import {launchBrowser} from "../../third_party/browser/launch.mjs";


const problems = [];
const problem = (page, text) => problems.push(`${path.basename(path.dirname(page))}/${path.basename(page)}: ${text}`);

// A CSV file as objects (the fields gnclab writes: no newlines inside quotes).
function readCsv(file) {
  const split = line => {
    const out = [];
    let field = "", quoted = false;
    for (let i = 0; i < line.length; i++) {
      const c = line[i];
      if (quoted) {
        if (c === '"' && line[i + 1] === '"') { field += '"'; i++; } else if (c === '"') quoted = false; else field += c;
      } else if (c === '"') quoted = true;
      else if (c === ",") { out.push(field); field = ""; } else field += c;
    }
    out.push(field);
    return out;
  };
  const [head, ...rows] = fs.readFileSync(file, "utf8").split("\n").filter(l => l);
  const names = split(head);
  return rows.map(r => Object.fromEntries(split(r).map((v, i) => [names[i], v])));
}

const browser = await launchBrowser();

// Opens a report and waits until page.js has drawn every chart (or failed).
async function open(file) {
  const page = await browser.newPage();
  await page.setViewport({width: 1400, height: 1000});
  const messages = [];
  page.on("console", m => { if (m.type() === "error" || m.type() === "warn") messages.push(m.text()); });
  page.on("pageerror", e => messages.push(String(e)));
  await page.goto(pathToFileURL(path.resolve(file)).href, {waitUntil: "load", timeout: 300000});
  await page.waitForFunction(() => document.body.dataset.chartsRendered || document.body.dataset.error, {timeout: 120000});
  const state = await page.evaluate(() => ({
    rendered: +document.body.dataset.chartsRendered, error: document.body.dataset.error,
    charts: document.querySelectorAll("div.chart").length,
  }));
  if (state.error) problem(file, `page.js failed: ${state.error}`);
  if (state.rendered !== state.charts) problem(file, `${state.rendered} of ${state.charts} charts drawn`);
  for (const m of messages) problem(file, `console: ${m}`);
  await checkCharts(page, file);
  return page;
}

// What page.js recorded on each chart element (uPlot draws on a canvas, the DOM has no labels),
// with what its CSV export holds: the values (non-empty cells but a time chart's t column; the
// points of an x-y view or CDF) and the names of its download links.
const charts = page => page.evaluate(() => Object.fromEntries(
  [...document.querySelectorAll("div.chart")].map(el => {
    const [head, ...rows] = el.exportCsv ? el.exportCsv().trim().split("\n") : [];
    const pointsCsv = head === "series,x,y";
    const values = rows.reduce((n, r) => n + (pointsCsv ? 1 : r.split(",").slice(1).filter(v => v !== "").length), 0);
    const links = [...el.querySelectorAll(".export a")].map(a => a.download).join(" ");
    return [el.id.slice(6), {...el.dataset, csvValues: String(values), links}];
  })));

// A chart's PNG export: a PNG picture as wide and high as its canvas.
async function checkPng(page, file, name) {
  const png = await page.evaluate(id => {
    const el = document.getElementById(`chart-${id}`), canvas = el.querySelector("canvas");
    return {url: el.exportPng(), width: canvas.width, height: canvas.height};
  }, name);
  const bytes = Buffer.from(png.url.replace(/^data:image\/png;base64,/, ""), "base64");
  if (!png.url.startsWith("data:image/png;base64,") || bytes.toString("latin1", 1, 4) !== "PNG" ||
      bytes.readUInt32BE(16) !== png.width || bytes.readUInt32BE(20) !== png.height)
    problem(file, `${name}: its PNG export is not a ${png.width} x ${png.height} PNG`);
}

async function checkCharts(page, file) {
  const all = await charts(page);
  if (!Object.keys(all).length) problem(file, "no charts");
  for (const [name, c] of Object.entries(all)) {
    if (!(+c.points > 0)) problem(file, `${name}: no data drawn`);
    for (const axis of ["axis0", "axis1"]) {
      if (!(`${axis}Size` in c)) { problem(file, `${name}: ${axis} not recorded`); continue; }
      // Half a pixel of anti-aliasing is not clipping.
      const vertical = c[`${axis}Grows`] === "up" || c[`${axis}Grows`] === "down";
      if (vertical && +c[`${axis}LabelWidth`] > +c[`${axis}LabelRoom`] + 0.5)
        problem(file, `${name}: ${axis}'s widest tick label is ${c[`${axis}LabelWidth`]} px, its room ${c[`${axis}LabelRoom`]} px: clipped`);
    }
    // Its exports: the CSV holds every value drawn (a time chart: a row per x, a column per
    // curve; the x-y view and the CDFs: a row per point), the links name the chart's files.
    if (c.csvValues !== c.points) problem(file, `${name}: its CSV holds ${c.csvValues} values, the chart draws ${c.points}`);
    if (c.links !== `${name}.png ${name}.csv`) problem(file, `${name}: export links ${c.links}`);
    // A flat or zero series still spans its quantity's minimum (no 1e-12 noise blown up).
    if (c.minimumSpan && c.axis1Min !== undefined && +c.axis1Max - +c.axis1Min < +c.minimumSpan * (1 - 1e-9))
      problem(file, `${name}: its y axis spans ${+c.axis1Max - +c.axis1Min}, less than the minimum ${c.minimumSpan}`);
  }
  return all;
}

// A trajectory projection, a metre as long across as up: seen from above with z down (x-y:
// north up, east right), from the east (x-z: north right, height up), from the south (y-z:
// east right, height up).
const projections = {trajectory_xy: ["east", "north"], trajectory_xz: ["north", "up"], trajectory_yz: ["east", "up"]};
function checkXy(file, xy, name = "trajectory_xy") {
  if (!xy) return problem(file, `no ${name} chart`);
  const [across, up] = projections[name];
  if (xy.horizontal !== across || xy.vertical !== up || xy.axis0Grows !== "right" || xy.axis1Grows !== "up")
    problem(file, `${name}: horizontal ${xy.horizontal} growing ${xy.axis0Grows}, vertical ${xy.vertical} growing ${xy.axis1Grows}`);
  const east = (xy.axis0Max - xy.axis0Min) / xy.plotWidth, north = (xy.axis1Max - xy.axis1Min) / xy.plotHeight;
  if (Math.abs(east / north - 1) > 0.01)  // 1 %: a few pixels over the plot
    problem(file, `${name}: ${east.toFixed(5)} m/px across, ${north.toFixed(5)} m/px up: not equal aspect`);
  return {east, north};
}

// Each time mark of a projection where the log's truth was at that time, mapped by the drawn
// scales; returns the marks with the log's position.
function checkMarks(file, name, chart, scale, truth, across, up) {
  const marks = JSON.parse(chart.timeMarks || "[]");
  if (marks.length < 4) problem(file, `${name}: only ${marks.length} time marks`);
  return marks.map(([t, px, py]) => {
    const row = truth.reduce((a, b) => Math.abs(b.t - t) < Math.abs(a.t - t) ? b : a);
    const ex = (row[across] - chart.axis0Min) / scale.east, ey = (chart.axis1Max - row[up]) / scale.north;
    // Marks sit on the decimated truth (up to one display bin away): 3 px.
    if (Math.abs(ex - px) > 3 || Math.abs(ey - py) > 3)
      problem(file, `${name}: the ${t} s mark is at (${px}, ${py}) px, the log puts it at (${ex.toFixed(1)}, ${ey.toFixed(1)})`);
    return {...row, px, py};
  });
}

async function checkRun(file, log, metricsFile) {
  const page = await open(file);
  const rows = await page.evaluate(() => [...document.querySelectorAll("tr[data-metric]")].map(r => r.dataset.metric));
  for (const m of Object.keys(JSON.parse(fs.readFileSync(metricsFile, "utf8")).metrics))
    if (!rows.includes(m)) problem(file, `no table row for metric ${m}`);
  const all = await charts(page);
  if (Object.keys(all).length < 20) problem(file, `only ${Object.keys(all).length} charts`);
  for (const id of ["position_x", "position_y", "position_height", "trajectory_xy", "velocity_vx", "velocity_vy",
                    "velocity_climb", "attitude_roll", "attitude_pitch", "attitude_yaw", "rate_p", "rate_q", "rate_r",
                    "control_thrust", "control_tau_psi", "motor_1", "motor_4", "debug_guidance_waypoint_index",
                    "tracking_x", "tracking_y", "tracking_height", "sensor_accel_z", "sensor_gyro_x", "sensor_mag_x",
                    "sensor_baro", "sensor_range", "sensor_flow_x"])
    if (!all[id]) problem(file, `chart ${id} not drawn`);
  await checkPng(page, file, "position_x");
  await checkPng(page, file, "trajectory_xy");
  const truth = readCsv(log).map(r => ({t: +r.t_s, north: +r.x_m, east: +r.y_m, up: -r.z_m}));
  // The side views: the demo climbs to 1 m, so the height's marks go up the page.
  for (const name of ["trajectory_xz", "trajectory_yz"]) {
    await checkPng(page, file, name);
    const side = checkXy(file, all[name], name);
    if (!side) continue;
    const marks = checkMarks(file, name, all[name], side, truth, ...projections[name]);
    const high = marks.reduce((a, b) => b.up > a.up ? b : a, marks[0]);
    if (marks.length && !(high.up > 0.5 && high.py < marks[0].py - 50))
      problem(file, `${name}: the climb to ${high?.up} m is not drawn up: ${JSON.stringify([marks[0], high])}`);
  }
  const xy = all.trajectory_xy, scale = checkXy(file, xy);
  if (!scale) return page;
  const drawn = checkMarks(file, "trajectory_xy", xy, scale, truth, "east", "north");
  // The demo flies north to (1, 0), then east to (1, 1): up the page, then to the right.
  if (drawn.length) {
    const nearest = (n, e) => drawn.reduce((a, b) => Math.hypot(b.north - n, b.east - e) < Math.hypot(a.north - n, a.east - e) ? b : a);
    const start = drawn[0], corner = nearest(1, 0), end = nearest(1, 1);
    if (!(corner.py < start.py - 50 && end.px > corner.px + 50))
      problem(file, `x-y view: the flight north then east is not drawn up then right: ${JSON.stringify([start, corner, end])}`);
  }
  return page;
}

async function checkMonteCarlo(file, runsCsv) {
  const page = await open(file);
  const all = await charts(page);
  for (const name of ["position_x", "position_height", "attitude_roll"])
    if (!(+all[name]?.traces > 0) || !(+all[name]?.bands > 0))
      problem(file, `${name}: ${all[name]?.traces} per-seed traces, ${all[name]?.bands} percentile bands`);
  for (const name of Object.keys(projections)) checkXy(file, all[name], name);
  const runs = readCsv(runsCsv), variants = [...new Set(runs.map(r => r.variant))];
  // CDFs: every variant, over all its runs; each curve tops out at the share of its runs that
  // completed with a value (runs.csv's column: the metric's name and unit), a variant with none
  // has no curve and is named under the chart.
  const report = await page.evaluate(() => JSON.parse(document.getElementById("report-data").textContent));
  const cdfs = Object.keys(all).filter(n => n.startsWith("cdf_"));
  if (!cdfs.includes("cdf_position_rms_error")) problem(file, `no CDF of position_rms_error among ${cdfs}`);
  else await checkPng(page, file, "cdf_position_rms_error");
  for (const cdf of report.cdfs || []) {
    const column = `${cdf.name}${cdf.unit ? `_${cdf.unit.replace(/ /g, "_")}` : ""}`;
    if (JSON.stringify(cdf.variants.map(v => v.variant)) !== JSON.stringify(variants))
      problem(file, `CDF of ${cdf.name}: variants ${cdf.variants.map(v => v.variant)}, runs.csv ${variants}`);
    for (const v of cdf.variants) {
      const mine = runs.filter(r => r.variant === v.variant);
      const completed = mine.filter(r => r.outcome === "completed" && r[column] !== "never" && r[column] !== "").length;
      const top = v.p.length ? v.p[v.p.length - 1] : 0;
      if (v.runs !== mine.length || Math.abs(top - completed / mine.length) > 1e-12)
        problem(file, `CDF of ${cdf.name}, ${v.variant}: over ${v.runs} runs up to ${top}; runs.csv: ${completed} of ${mine.length}`);
    }
    const chart = all[`cdf_${cdf.name}`], withValues = cdf.variants.filter(v => v.x.length).length;
    if (+chart?.curves !== withValues || +chart?.empty !== cdf.variants.length - withValues)
      problem(file, `CDF ${cdf.name}: ${chart?.curves} curves drawn and ${chart?.empty} named empty, of ${cdf.variants.length} variants`);
  }
  // The runs table: every run, and the outcome filter shows exactly the runs that ended so.
  const table = await page.evaluate(() => ({rows: +document.getElementById("runs")?.dataset.rows,
                                             shown: +document.getElementById("runs")?.dataset.shown}));
  if (table.rows !== runs.length || table.shown !== Math.min(100, runs.length))
    problem(file, `runs table: ${table.rows} rows, ${table.shown} shown; runs.csv has ${runs.length}`);
  for (const outcome of new Set(runs.map(r => r.outcome))) {
    await page.select("#runs select.outcome", outcome);
    const shown = await page.$$eval("#runs tbody tr", rows => rows.map(r => r.children[2].textContent));
    const expected = runs.filter(r => r.outcome === outcome).length;
    if (shown.length !== Math.min(100, expected) || shown.some(o => o !== outcome.replace("_", " ")))
      problem(file, `runs table filtered to ${outcome}: ${shown.length} rows (${[...new Set(shown)]}), runs.csv ${expected}`);
  }
  await page.select("#runs select.outcome", "");
  // The mission filter (the guidance reports one here): the runs whose mission_completed is 1.
  if (!(await page.$("#runs select.mission"))) problem(file, "runs table: no mission filter");
  else for (const [value, flag] of [["true", "1"], ["false", "0"]]) {
    await page.select("#runs select.mission", value);
    const shown = +(await page.$eval("#runs", el => el.dataset.shown));
    const expected = runs.filter(r => r.mission_completed === flag).length;
    if (shown !== Math.min(100, expected)) problem(file, `runs table, mission ${value}: ${shown} rows, runs.csv ${expected}`);
  }
  if (await page.$("#runs select.mission")) await page.select("#runs select.mission", "");
  // Every link opens a file that is there; the runs drawn as traces link their own report.
  const links = await page.$$eval("#runs tbody a", as => as.map(a => a.href));
  const own = links.filter(l => l.endsWith("/report.html"));
  if (!own.length) problem(file, "runs table: no run links its own report");
  for (const link of links)
    if (!fs.existsSync(fileURLToPath(link))) problem(file, `runs table links ${link}, which does not exist`);
  if (own.length) await (await open(fileURLToPath(own[0]))).close();
  return page;
}

async function checkLongNames(file, names) {
  const page = await open(file);
  const legend = await page.$$eval("#variant-legend tbody td", tds => tds.map(td => td.textContent));
  for (const name of names)
    if (legend.filter(t => t === name).length !== 1) problem(file, `the legend table does not name ${name} once`);
  const labels = await page.$$eval(".u-label", ls => ls.map(l => l.textContent));
  if (!labels.includes("V2 truth")) problem(file, "the charts' legends do not use the short labels");
  return page;
}

async function checkReferences(file) {
  const page = await open(file);
  const all = await charts(page);
  if (all.position_x?.references !== "2") problem(file, `position_x: ${all.position_x?.references} references, expected each variant's own (2)`);
  if (all.position_y?.references !== "1") problem(file, `position_y: ${all.position_y?.references} references, expected one shared`);
  return page;
}

// A run whose supervisor recovered, then shut down: the mode chart, and every time chart shades
// the log's recovery (mode 2) and shutdown (mode 3) windows where the log has them.
async function checkModes(file, log) {
  const page = await open(file);
  const all = await charts(page);
  if (!all.mode) problem(file, "no flight mode chart");
  const rows = readCsv(log).map(r => [+r.t_s, +r.mode]), windows = [];
  for (const [t, m] of rows) {
    const last = windows[windows.length - 1];
    if (last && last[0] === m && last.open) last[2] = t;
    else { if (last) last.open = false; if (m >= 2) windows.push(Object.assign([m, t, t], {open: true})); }
  }
  if (windows.map(w => w[0]).join() !== "2,3") problem(file, `the log's windows ${JSON.stringify(windows)}: expected recovery, then shutdown`);
  const x = all.position_x, drawn = JSON.parse(x?.modeWindows || "[]");
  // Drawn from the decimated mode (two points per 1/1000 of the run): within two bins.
  const bin = 2 * rows[rows.length - 1][0] / 1000;
  if (drawn.length !== windows.length || drawn.some((d, i) => d[0] !== windows[i][0] ||
      Math.abs(d[1] - windows[i][1]) > bin || Math.abs(d[2] - windows[i][2]) > bin))
    problem(file, `position_x shades ${JSON.stringify(drawn)}, the log's windows are ${JSON.stringify(windows)}`);
  // The shade is on the canvas (transparent where nothing is drawn): in the middle of each
  // window, most of a column of the plot is orange (recovery) or grey (shutdown); a curve or a
  // grid line crossing it may take a few pixels.
  for (const [m, from, to] of windows) {
    const px = +x.plotLeft + ((from + to) / 2 - +x.axis0Min) / (+x.axis0Max - +x.axis0Min) * +x.plotWidth;
    const tinted = await page.evaluate((px, top, height, m) => {
      const canvas = document.querySelector("#chart-position_x canvas"), r = devicePixelRatio;
      const ctx = canvas.getContext("2d");
      let n = 0, all = 0;
      for (let y = top + 2; y < top + height - 2; y += 4, all++) {
        const [red, green, blue, alpha] = ctx.getImageData(Math.round(px * r), Math.round(y * r), 1, 1).data;
        const orange = red > blue + 100 && green > blue + 50, grey = Math.abs(red - blue) < 10 && Math.abs(red - green) < 10;
        if (alpha > 0 && (m === 2 ? orange : grey)) n++;
      }
      return n / all;
    }, px, +x.plotTop, +x.plotHeight, m);
    if (!(tinted >= 0.8)) problem(file, `position_x: the mode ${m} window at ${from}-${to} s is not shaded (${tinted} of the column)`);
  }
  return page;
}

// How much of a fault's ribbon (the top 10 px of the plot) is red at time t on a chart's canvas.
async function redColumn(page, chart, id, t) {
  const px = +chart.plotLeft + (t - +chart.axis0Min) / (+chart.axis0Max - +chart.axis0Min) * +chart.plotWidth;
  return page.evaluate((id, px, top) => {
    const ctx = document.querySelector(`#chart-${id} canvas`).getContext("2d"), r = devicePixelRatio;
    let n = 0, all = 0;
    for (let y = top + 1; y < top + 9; y += 1, all++) {
      const [red, green, blue, alpha] = ctx.getImageData(Math.round(px * r), Math.round(y * r), 1, 1).data;
      if (alpha > 0 && red > green + 100 && red > blue + 100 && green < 100) n++;
    }
    return n / all;
  }, id, px, +chart.plotTop);
}

// A scenario's [[fault]] windows, [start_s, end_s] (end_s: the run's end when not given).
function scenarioFaults(scenarioFile, runEnd) {
  return fs.readFileSync(scenarioFile, "utf8").split(/^\[\[fault\]\]/m).slice(1).map(block => {
    const body = block.split(/^\[/m)[0], value = key => body.match(new RegExp(`^${key}\\s*=\\s*([-0-9.e+]+)`, "m"))?.[1];
    return [+value("start_s"), value("end_s") === undefined ? runEnd : +value("end_s")];
  });
}

// A run with a scenario fault: every time chart marks the fault's window, from its start_s to
// its end_s in the scenario (within a flight tick: the fault is seen at the tick), with a red
// ribbon along the plot's top (the recovery and shutdown shades keep their colours below it).
async function checkFaults(file, log, scenarioFile) {
  const page = await open(file);
  const all = await charts(page);
  const t = readCsv(log).map(r => +r.t_s), tick = t[1] - t[0];
  const expected = scenarioFaults(scenarioFile, t[t.length - 1]);
  if (!expected.length) problem(file, `${scenarioFile} has no [[fault]]`);
  if (!all.faults) problem(file, "no chart of the active faults");
  for (const id of ["position_x", "attitude_roll", "motor_1"]) {
    const c = all[id], drawn = JSON.parse(c?.faultWindows || "[]");
    if (drawn.length !== expected.length || drawn.some((d, i) => !(d[0] >= expected[i][0] - 1e-9 &&
        d[0] < expected[i][0] + tick + 1e-9 && Math.abs(d[1] - expected[i][1]) <= tick + 1e-9)))
      problem(file, `${id} shades faults ${JSON.stringify(drawn)}, the scenario's are ${JSON.stringify(expected)}`);
  }
  // Red on the canvas inside the window, none just before it.
  const c = all.position_x, recovery = JSON.parse(c?.modeWindows || "[]").find(w => w[0] === 2);
  for (const [from, to] of expected) {
    // Before the recovery's orange and within it (or the shutdown's grey): the ribbon is on top.
    for (const inside of [from + 0.25 * (Math.min(to, recovery ? recovery[1] : to) - from), (from + to) / 2]) {
      const tinted = await redColumn(page, c, "position_x", inside);
      if (!(tinted >= 0.8)) problem(file, `position_x: the fault ${from}-${to} s is marked ${tinted} at ${inside} s`);
    }
    const before = await redColumn(page, c, "position_x", from - 0.5);
    if (before > 0.1) problem(file, `position_x: red ${before} at ${from - 0.5} s, before the fault ${from}-${to} s`);
  }
  return page;
}

// The estimation error's +-3 sigma band: 3 sqrt(var) of the variance the filter logged, in the
// chart's unit, around zero: error_height from altitude_kf's var_z, error_x from lateral_kf's var_x.
async function checkSigma(file, log) {
  const page = await open(file);
  const rows = readCsv(log), head = Object.keys(rows[0]);
  for (const [id, field] of [["error_height", "z"], ["error_x", "x"], ["error_vx", "vx"], ["error_climb", "vz"]]) {
    const column = head.find(h => h.endsWith(`.var_${field}_${field.startsWith("v") ? "m^2/s^2" : "m^2"}`));
    if (!column) { problem(file, `the log has no variance of ${field}: ${head.filter(h => h.includes("var_"))}`); continue; }
    const csv = await page.evaluate(id => document.getElementById(`chart-${id}`).exportCsv(), id);
    const [names, ...lines] = csv.trim().split("\n").map(l => l.split(","));
    const plus = names.indexOf("+3 sigma"), minus = names.indexOf("-3 sigma");
    if (plus < 0 || minus < 0) { problem(file, `${id}: no +-3 sigma columns in ${names}`); continue; }
    const bound = lines.map(l => +l[plus]), variance = rows.map(r => +r[column]);
    // The band's extremes are those of the log's variance (min/max decimation keeps each bin's
    // extremes, and sqrt keeps their order), to the 6 digits the page embeds.
    const close = (a, b) => Math.abs(a - b) <= 2e-5 * Math.max(1e-6, Math.abs(b));
    const wanted = [Math.max(...variance), Math.min(...variance)].map(v => 3 * Math.sqrt(v));
    const got = [Math.max(...bound), Math.min(...bound)];
    if (!got.every((g, i) => close(g, wanted[i])))
      problem(file, `${id}: +3 sigma max/min ${got}, 3 sqrt(${column}) of the log ${wanted}`);
    // Point by point: 3 sqrt of the variance the debug chart draws of the same column, at the
    // same times (the height's sigma is z's, in m; both charts in m or m/s).
    const debugId = `debug_${column.replace(/[^A-Za-z0-9]/g, "_")}`;
    const debugCsv = await page.evaluate(id => document.getElementById(`chart-${id}`)?.exportCsv(), debugId);
    if (!debugCsv) { problem(file, `no chart ${debugId}`); continue; }
    const debugLines = debugCsv.trim().split("\n").slice(1).map(l => l.split(","));
    const mismatch = lines.findIndex((l, j) => l[0] !== debugLines[j]?.[0] ||
        !close(+l[plus], 3 * Math.sqrt(+debugLines[j][1])));
    if (debugLines.length !== lines.length || mismatch >= 0)
      problem(file, `${id}: +3 sigma at row ${mismatch} is ${lines[mismatch]?.[plus]}, 3 sqrt(${debugLines[mismatch]?.[1]}) from ${debugId}`);
    if (lines.some(l => +l[minus] !== -+l[plus])) problem(file, `${id}: the band is not symmetric about zero`);
    const d = (await charts(page))[id];
    if (d?.sigmaBounds !== "1") problem(file, `${id}: ${d?.sigmaBounds} sigma bands drawn`);
  }
  return page;
}

async function checkOverlay(file, names) {
  const page = await open(file);
  const report = await page.evaluate(() => JSON.parse(document.getElementById("report-data").textContent));
  if (JSON.stringify(report.groups.map(g => g.name)) !== JSON.stringify(names) || report.band)
    problem(file, `groups ${report.groups.map(g => g.name)} (band ${report.band}), expected the folders ${names}`);
  // Long names are V1, V2 on the charts, the legend table gives the full ones.
  const legend = Object.fromEntries(await page.$$eval("#variant-legend tbody tr",
      trs => trs.map(tr => [tr.children[1].textContent, tr.children[0].textContent.trim()])));
  const labels = await page.$$eval("#chart-position_x .u-label", ls => ls.map(l => l.textContent));
  for (const name of names)
    if (!labels.includes(`${legend[name] ?? name} truth`)) problem(file, `position_x: no curve of ${name} among ${labels}`);
  const columns = await page.$$eval("#metrics thead th", ths => ths.map(th => th.textContent));
  for (const name of names)
    if (!columns.includes(name)) problem(file, `the metrics table has no column ${name}: ${columns}`);
  const rows = await page.$$eval("#runs tbody tr", trs => trs.length);
  if (rows !== names.length) problem(file, `runs table: ${rows} rows, expected ${names.length}`);
  for (const link of await page.$$eval("#runs tbody a", as => as.map(a => a.href)))
    if (!fs.existsSync(fileURLToPath(link))) problem(file, `runs table links ${link}, which does not exist`);
  return page;
}

const argv = process.argv.slice(2);
const checks = {run: [checkRun, 3], "monte-carlo": [checkMonteCarlo, 2], "long-names": [checkLongNames, -1],
                references: [checkReferences, 1], overlay: [checkOverlay, -1], modes: [checkModes, 2],
                faults: [checkFaults, 3], sigma: [checkSigma, 2]};
try {
  let done = 0;
  while (argv.length) {
    const [check, count] = checks[argv.shift()] || [];
    if (!check) throw new Error(`unknown check; usage: see the head of ${path.basename(fileURLToPath(import.meta.url))}`);
    let args;
    if (count < 0) {  // to the next check's name
      const next = argv.findIndex((a, i) => i > 0 && (a in checks || a === "--screenshot"));
      args = argv.splice(0, next < 0 ? argv.length : next);
    } else args = argv.splice(0, count);
    const page = count < 0 ? await check(args[0], args.slice(1)) : await check(...args);
    if (argv[0] === "--screenshot") {
      argv.shift();
      await page.setViewport({width: 1400, height: 2400});
      await page.screenshot({path: argv.shift()});
    }
    await page.close();
    done++;
  }
  for (const p of problems) console.log(p);
  console.log(`${done} reports checked, ${problems.length} problems`);
} finally {
  await browser.close();
}
process.exit(problems.length ? 1 : 0);
