// check_free_running.mjs URL BRIDGE_PID OUT_DIR: the station's page for a board that flies on its
// own (gnclab station --connect to gnclab firmware bridge) in Debian's headless chromium: the
// hello names the link; no truth channel is offered; a channel picked is plotted from the
// telemetry; the page's telemetry rate reaches the board (its frames come that much less
// often); the bridge frozen (SIGSTOP)
// shows "link lost" after the stated frame periods, and thawed, the link is alive again;
// the space key sends the emergency stop and the board acknowledges it. Screenshots:
// OUT_DIR/free_running.png (flying) and OUT_DIR/link_lost.png.
import path from "node:path";
import {launchBrowser} from "../../third_party/browser/launch.mjs";

const [url, bridgePid, out] = process.argv.slice(2);
const fail = text => { console.log(`FAIL: ${text}`); process.exit(1); };
const browser = await launchBrowser();
const errors = [];
try {
  const page = await browser.newPage();
  await page.setViewport({width: 1400, height: 1000});
  page.on("console", m => { if (m.type() === "error") errors.push(m.text()); });
  page.on("pageerror", e => errors.push(String(e)));
  await page.goto(url, {waitUntil: "load"});
  const wait = (what, fn, ...args) => page.waitForFunction(fn, {timeout: 60000, polling: 50}, ...args)
    .catch(() => fail(`timed out waiting for ${what}`));
  await wait("the hello", () => window.station.hello !== null);
  const hello = await page.evaluate(() => window.station.hello);
  if (!hello.link.startsWith("tcp ")) fail(`the hello's link: ${hello.link}`);
  if (await page.$eval("#every", e => e.closest("tr").hidden)) fail("no telemetry rate control");
  if (await page.$('input[data-channel="truth.z"]')) fail("truth offered for a board that has none");
  console.log(`hello: ${hello.board} over the ${hello.link}, ${hello.plugins.length} plugins; no truth channels offered`);

  await page.click('input[data-channel="reference.z"]');
  await page.click('input[data-channel="motor1.thrust_N"]');
  await page.evaluate(() => window.scrollTo(0, 0));
  await wait("the flight", () => window.station.status && window.station.status.mode === "flying");
  await wait("points on the reference.z plot", () => window.station.points["reference.z"] > 40);
  const every0 = await page.evaluate(() => window.station.status.telemetry.every_ticks);
  const pointsPerS = async () => {
    const a = await page.evaluate(() => window.station.points["reference.z"]);
    await new Promise(r => setTimeout(r, 2000));
    return ((await page.evaluate(() => window.station.points["reference.z"])) - a) / 2;
  };
  const before = await pointsPerS();

  // The page's telemetry rate: every 12 ticks, a quarter as many frames as every 3.
  await page.select("#every", String(4 * every0));
  await wait("the board's new rate", n => window.station.status.telemetry.every_ticks === n, 4 * every0);
  await new Promise(r => setTimeout(r, 300));
  const after = await pointsPerS();
  console.log(`telemetry every ${every0} -> ${4 * every0} ticks: ${before.toFixed(1)} -> ${after.toFixed(1)} points/s`);
  if (!(after > 0) || Math.abs(before / after - 4) > 0.8) fail("the board's telemetry did not slow down fourfold");
  await page.screenshot({path: path.join(out, "free_running.png")});

  process.kill(Number(bridgePid), "SIGSTOP");  // the board's link goes silent
  await wait("link lost on the page", () => window.station.status.link_state === "lost" &&
    !document.getElementById("lost").hidden && document.getElementById("connection").textContent === "link lost");
  await page.screenshot({path: path.join(out, "link_lost.png")});
  const lostAfter = await page.evaluate(() => window.station.status.lost_after_s);
  process.kill(Number(bridgePid), "SIGCONT");
  await wait("the link back", () => window.station.status.link_state === "alive" &&
    document.getElementById("lost").hidden);
  console.log(`link lost after ${lostAfter.toFixed(2)} s without a frame (shown), alive again when the board spoke`);

  // With the channel's checkbox focused (just clicked), as a person's page would have it.
  await page.focus('input[data-channel="reference.z"]');
  await page.keyboard.press(" ");
  await wait("the stop acknowledged", () => window.station.status.stop_acknowledged);
  const s = await page.evaluate(() => window.station.status);
  console.log(`space: emergency stop sent ${s.stop_sends}x, acknowledged; board ${s.state}; link lost ${s.link_losses}x, ` +
              `${s.telemetry.missed} telemetry frames missed`);
  if (errors.length) fail(`console errors: ${errors.join("; ")}`);
} finally {
  await browser.close();
}
