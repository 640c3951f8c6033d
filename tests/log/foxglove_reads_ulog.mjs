// An independent reader of gnclab's log.ulg: Foxglove's @foxglove/ulog (npm), which shares no
// code with host/log. For each run folder given, it opens log.ulg and checks, against the
// per-topic CSV files `gnclab log export --csv -o RUN/csv` wrote from gnclab's own reader:
//   - the header (version 1) and the info gnclab writes (sys_name, ver_sw, scenario, seed);
//   - every topic (one per subscription) and every field, with the same record count;
//   - every value equal: doubles exactly, float32 as the float the CSV's shortest form names,
//     integers and the uint64 timestamps exactly (NaN: an empty CSV field);
//   - the timestamps: non-decreasing per topic, each llround(t_s * 1e6), and each sensor and
//     each flight-tick topic at exact instants k / rate (every N-th with log_decimation = N),
//     k = 0, 1, ..., to 1 us;
//   - the logged messages: their level an ASCII digit, as the spec and PX4 write it.
// For the first run, the log cut at a spread of bytes after its definitions (past the first
// subscription's 3-byte header: a cut within it cannot be told from one in the definitions)
// still opens in it, each topic a prefix of the whole log's, and in `gnclab log info` (exit 0,
// a warning).
// Usage: node foxglove_reads_ulog.mjs NODE_MODULES_PARENT GNCLAB RUN_DIR...
import { spawnSync } from "node:child_process";
import fs from "node:fs";
import { createRequire } from "node:module";
import os from "node:os";
import path from "node:path";

const [modulesParent, gnclab, ...runs] = process.argv.slice(2);
const require = createRequire(path.join(path.resolve(modulesParent), "package.json"));
const { ULog } = require("@foxglove/ulog");
const { FileReader } = require("@foxglove/ulog/node");

let failures = 0;
function fail(what) {
  console.log(`FAIL: ${what}`);
  failures++;
}

async function open(file) {
  const reader = new FileReader(file);
  const ulog = new ULog(reader);
  await ulog.open();
  const records = new Map();  // msgId -> parsed values, in timestamp order (per topic: file order)
  const logs = [];
  for await (const m of ulog.readMessages()) {
    if (m.type === "D".charCodeAt(0)) {
      if (!records.has(m.msgId)) records.set(m.msgId, []);
      records.get(m.msgId).push(m.value);
    } else if (m.type === "L".charCodeAt(0)) {
      logs.push(m);
    }
  }
  await reader.close();
  return { ulog, records, logs };
}

function readCsv(file) {
  const lines = fs.readFileSync(file, "utf8").split("\n").filter((l) => l.length > 0);
  return { columns: lines[0].split(","), rows: lines.slice(1).map((l) => l.split(",")) };
}

function equal(type, fromFoxglove, csvText) {
  if (type === "uint64_t" || type === "int64_t") return fromFoxglove === BigInt(csvText);
  if (csvText === "") return Number.isNaN(fromFoxglove);
  const number = csvText === "inf" ? Infinity : csvText === "-inf" ? -Infinity : Number(csvText);
  if (type === "float") return Math.fround(number) === fromFoxglove;
  if (type === "bool") return fromFoxglove === (number !== 0);
  return number === fromFoxglove;
}

// The rate each topic's clock ticks at, from the run's info entries.
const clockOf = {
  imu: "sim/imu_hz", magnetometer: "sim/mag_hz", barometer: "sim/baro_hz", ultrasonic: "sim/range_hz",
  optical_flow: "sim/flow_hz", truth: "sim/flight_rate_hz", estimate: "sim/flight_rate_hz",
  reference: "sim/flight_rate_hz", command: "sim/flight_rate_hz", motors: "sim/flight_rate_hz",
  wind: "sim/flight_rate_hz",
};

async function checkRun(run) {
  const file = path.join(run, "log.ulg");
  const { ulog, records, logs } = await open(file);
  const info = ulog.header.information;
  if (ulog.header.version !== 1) fail(`${file}: ULog version ${ulog.header.version}`);
  if (info.get("sys_name") !== "gnclab") fail(`${file}: sys_name '${info.get("sys_name")}'`);
  for (const key of ["ver_sw", "scenario/name", "scenario/hash", "seed"])
    if (!info.has(key)) fail(`${file}: no info '${key}'`);
  const decimation = Number(info.get("log/decimation"));
  const counts = ulog.dataMessageCounts();
  let values = 0;
  for (const [msgId, sub] of ulog.subscriptions) {
    const where = `${file}: topic '${sub.name}'`;
    const got = records.get(msgId) ?? [];
    if ((counts.get(msgId) ?? 0) !== got.length) fail(`${where}: counted ${counts.get(msgId)}, read ${got.length}`);
    const csvFile = path.join(run, "csv", `log_${sub.name}_${sub.multiId}.csv`);
    if (!fs.existsSync(csvFile)) { fail(`${where}: no ${csvFile}`); continue; }
    const csv = readCsv(csvFile);
    if (csv.rows.length !== got.length) fail(`${where}: ${got.length} records, the CSV export ${csv.rows.length}`);
    const fields = sub.fields.filter((f) => !f.name.startsWith("_"));
    if (fields.map((f) => f.name).join(",") !== csv.columns.join(","))
      fail(`${where}: fields ${fields.map((f) => f.name)} vs the CSV's ${csv.columns}`);
    const rate = clockOf[sub.name] ? Number(info.get(clockOf[sub.name])) : 0;
    for (let k = 0; k < Math.min(got.length, csv.rows.length); ++k) {
      const r = got[k];
      fields.forEach((f, i) => {
        if (!equal(f.type, r[f.name], csv.rows[k][i]))
          fail(`${where} record ${k} field ${f.name}: ${r[f.name]} vs the CSV's ${csv.rows[k][i]}`);
        ++values;
      });
      if (BigInt(Math.round(r.t_s * 1e6)) !== r.timestamp) fail(`${where} record ${k}: timestamp ${r.timestamp}, t_s ${r.t_s}`);
      if (k > 0 && r.timestamp < got[k - 1].timestamp) fail(`${where} record ${k}: timestamp decreases`);
      if (rate > 0) {
        const exact_s = (k * decimation) / rate;
        if (Math.abs(r.t_s - exact_s) > 1e-9 || Math.abs(Number(r.timestamp) - exact_s * 1e6) > 1)
          fail(`${where} record ${k}: at ${r.t_s} s (${r.timestamp} us), not ${exact_s} s`);
      }
    }
  }
  for (const l of logs)
    if (l.logLevel < "0".charCodeAt(0) || l.logLevel > "7".charCodeAt(0)) fail(`${file}: log level byte ${l.logLevel}`);
  console.log(`${file}: ${ulog.subscriptions.size} topics, ${values} values, ${logs.length} messages: as gnclab reads them`);
  return { records, subscriptions: ulog.subscriptions };
}

// Where the data section starts: the first subscription ('A') after the header's 16 bytes.
function dataStart(bytes) {
  let at = 16;
  while (bytes[at + 2] !== "A".charCodeAt(0)) at += 3 + bytes[at] + 256 * bytes[at + 1];
  return at;
}

async function checkCuts(run, whole) {
  const bytes = fs.readFileSync(path.join(run, "log.ulg"));
  const folder = fs.mkdtempSync(path.join(os.tmpdir(), "gnclab-ulog-cut-"));
  const start = dataStart(bytes);
  // Each cut inside a message: one that lands on a message's first byte (the log's length
  // decides where a fixed offset falls) moves one byte on.
  const boundaries = new Set();
  for (let at = 16; at < bytes.length; at += 3 + bytes[at] + 256 * bytes[at + 1]) boundaries.add(at);
  const cuts = [start + 3, start + 4, start + 1000, Math.floor(bytes.length / 3) + 1, Math.floor(bytes.length / 2) + 3,
                bytes.length - 1].map(cut => boundaries.has(cut) ? cut + 1 : cut);
  for (const cut of cuts) {
    const file = path.join(folder, `cut_${cut}.ulg`);
    fs.writeFileSync(file, bytes.subarray(0, cut));
    const { records, ulog } = await open(file);
    for (const [msgId, got] of records) {
      const full = whole.records.get(msgId);
      if (ulog.subscriptions.get(msgId).name !== whole.subscriptions.get(msgId).name) fail(`cut at ${cut}: msg_id ${msgId} renamed`);
      if (got.length > full.length) fail(`cut at ${cut}: more records than the whole log`);
      for (let k = 0; k < got.length; ++k)
        if (got[k].timestamp !== full[k].timestamp || got[k].t_s !== full[k].t_s) { fail(`cut at ${cut}: record ${k} differs`); break; }
    }
    const info = spawnSync(gnclab, ["log", "info", file], { encoding: "utf8" });
    if (info.status !== 0 || !/ends inside a message/.test(info.stderr))
      fail(`gnclab log info on the log cut at ${cut}: exit ${info.status}, stderr ${info.stderr}`);
  }
  fs.rmSync(folder, { recursive: true });
  console.log(`${run}/log.ulg cut at ${cuts.length} places after its definitions: opens in both readers`);
}

let first = null;
for (const run of runs) {
  const whole = await checkRun(run);
  if (!first) first = [run, whole];
}
if (first) await checkCuts(...first);
if (runs.length === 0) fail("no run folders given");
console.log(failures ? `${failures} check(s) failed` : `${runs.length} logs read by @foxglove/ulog as by gnclab`);
process.exit(failures ? 1 : 0);
