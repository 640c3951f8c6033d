// check_station.mjs URL OUT_DIR: the station's page in Debian's headless chromium through
// puppeteer-core (third_party/browser, shared with the report's browser test), as a person
// uses it: the page without the token or from another origin is refused (403); the hello shows
// the board's plugins; a channel picked is plotted live; the start button (after its
// confirmation) flies; a second tab is read-only; the escape key sends the emergency stop and
// the board acknowledges it; pause freezes the plot. Saves OUT_DIR/station.png during the flight.
import http from "node:http";
import path from "node:path";
import {launchBrowser} from "../../third_party/browser/launch.mjs";

const [url, out] = process.argv.slice(2);
const fail = text => { console.log(`FAIL: ${text}`); process.exit(1); };
const u = new URL(url);
const token = u.searchParams.get("token");

// A raw request: node's http lets the test set Origin and Upgrade as another site's page would.
function request(target, headers) {
  return new Promise((resolve, reject) => {
    const r = http.request({host: u.hostname, port: u.port, path: target, headers});
    r.on("response", res => {
      let body = "";
      res.on("data", d => body += d);
      res.on("end", () => resolve({status: res.statusCode, body}));
    });
    r.on("upgrade", res => { res.socket.destroy(); resolve({status: res.statusCode, body: ""}); });
    r.on("error", reject);
    r.end();
  });
}
const upgrade = {Connection: "Upgrade", Upgrade: "websocket", "Sec-WebSocket-Version": "13",
                 "Sec-WebSocket-Key": "dGhlIHNhbXBsZSBub25jZQ=="};
const refusals = [
  ["the page without a token", "/", {}],
  ["the page with a wrong token", "/?token=" + "0".repeat(32), {}],
  ["the page from another origin", `/?token=${token}`, {Origin: "http://evil.example"}],
  ["the WebSocket with a wrong token", "/ws?token=" + "0".repeat(32), {...upgrade, Origin: u.origin}],
  ["the WebSocket from another origin", `/ws?token=${token}`, {...upgrade, Origin: "http://evil.example"}],
];
for (const [what, target, headers] of refusals) {
  const r = await request(target, headers);
  if (r.status !== 403) fail(`${what}: HTTP ${r.status}, expected 403`);
  console.log(`${what}: 403 ${r.body.trim()}`);
}

const browser = await launchBrowser();
const console_errors = [];
try {
  const page = await browser.newPage();
  await page.setViewport({width: 1400, height: 1000});
  page.on("console", m => { if (m.type() === "error") console_errors.push(m.text()); });
  page.on("pageerror", e => console_errors.push(String(e)));
  let confirmations = 0;
  page.on("dialog", d => { confirmations++; d.accept(); });
  const response = await page.goto(url, {waitUntil: "load"});
  if (response.status() !== 200) fail(`the page: HTTP ${response.status()}`);
  const wait = (what, fn, ...args) => page.waitForFunction(fn, {timeout: 120000, polling: 50}, ...args)
    .catch(() => fail(`timed out waiting for ${what}`));

  await wait("the board's hello", () => window.station.hello !== null);
  const hello = await page.evaluate(() => window.station.hello);
  const shown = await page.$$eval("#plugins tr", rows => rows.map(r => [r.cells[0].textContent, r.cells[1].textContent]));
  if (shown.length !== hello.plugins.length || shown.length < 3) fail(`plugins shown: ${JSON.stringify(shown)}`);
  for (const p of hello.plugins)
    if (!shown.some(([slot, id]) => slot === p.slot && id === p.id)) fail(`plugin ${p.slot} ${p.id} not shown`);
  console.log(`hello: ${hello.board}, image ${hello.image_id}, plugins ${shown.map(([s, i]) => `${s}=${i}`).join(", ")}, ${hello.channels.length} channels`);
  if (!(await page.evaluate(() => window.station.control))) fail("the first page does not control");

  await page.click('input[data-channel="truth.z"]');
  await wait("points on the truth.z plot", () => window.station.points["truth.z"] > 20 &&
    Number(document.querySelector('.plot[data-channel="truth.z"]').dataset.points) > 20);

  await wait("the flight held, waiting for start", () => window.station.status && window.station.status.held);
  const watcher = await browser.newPage();
  await watcher.goto(url, {waitUntil: "load"});
  await watcher.waitForFunction(() => window.station.hello !== null, {timeout: 60000});
  const readOnly = await watcher.evaluate(() => !document.getElementById("readonly").hidden &&
    document.getElementById("start").disabled && !window.station.control);
  if (!readOnly) fail("the second tab is not read-only");
  console.log("second tab: read-only banner, start disabled");
  await watcher.close();

  await page.click("#start");
  if (confirmations !== 1) fail(`start asked ${confirmations} confirmations, expected 1`);
  await wait("flying", () => window.station.status.mode === "flying");
  const t0 = await page.evaluate(() => window.station.status.time_s);
  // Climbing (z down): two simulated seconds of flight, at rate 2 one of wall time.
  await wait("the climb", t => window.station.status.time_s > t + 4, t0);
  const z = await page.evaluate(() => window.station.status && window.station.hello &&
    document.querySelector('.plot[data-channel="truth.z"]').dataset.points);
  await page.screenshot({path: path.join(out, "station.png")});
  console.log(`flying since t = ${t0.toFixed(2)} s; truth.z plot holds ${z} points; screenshot station.png`);

  // Pause freezes the plot while points keep arriving; resume draws them.
  const drawn = () => page.evaluate(() => Number(document.querySelector('.plot[data-channel="truth.z"]').dataset.last));
  const received = () => page.evaluate(() => window.station.points["truth.z"]);
  await page.click("#pause");
  const frozen = await drawn(), before = await received();
  await wait("points while paused", n => window.station.points["truth.z"] > n + 50, before);
  if ((await drawn()) !== frozen) fail("the plot moved while paused");
  await page.click("#pause");
  await wait("the plot drawn again", t => Number(document.querySelector('.plot[data-channel="truth.z"]').dataset.last) > t, frozen);
  console.log(`pause: the plot held at t = ${frozen.toFixed(3)} s while ${(await received()) - before} points arrived; resumed`);

  await page.keyboard.press("Escape");
  await wait("the stop acknowledged", () => window.station.status.stop_acknowledged);
  const s = await page.evaluate(() => window.station.status);
  console.log(`emergency stop: before tick ${s.stop_sent_before_tick}, sent ${s.stop_sends}x, acknowledged; link ` +
              `${s.link.frames} frames, ${s.link.rejected} rejected, ${s.link.points_dropped} plot points dropped`);
  await wait("the flight's end", () => window.station.status.ended);
  if (console_errors.length) fail(`console errors: ${console_errors.join("; ")}`);
} finally {
  await browser.close();
}
