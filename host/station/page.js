// The station's page: one WebSocket (same host, the URL's token) brings the board's hello, then
// every 50 ms the state, link health, new sample rows and board texts; the page sends
// {"type": "start"} (controlling page only, after a confirmation), {"type": "select_controller",
// "index": N} (controlling page, before start), {"type": "configure_telemetry", "every_ticks": N}
// (controlling page, a free-running board) and {"type": "stop"}.
// window.station exposes what the page holds, for the browser test.
"use strict";
(() => {
  const $ = id => document.getElementById(id);
  const token = new URLSearchParams(location.search).get("token") || "";
  const S = window.station = {hello: null, control: false, status: null, points: {}, texts: [], stopSent: false};
  let ws = null, channels = [], picked = new Map(), paused = false, rows = [];
  const maxRows = 200000;

  const text = (el, value) => { el.textContent = value; };
  const fixed = (v, n) => (v === null || v === undefined || v < 0) ? "-" : Number(v).toFixed(n);

  function sendStop() {
    S.stopSent = true;
    $("stop").classList.add("sent");
    if (ws && ws.readyState === WebSocket.OPEN) ws.send(JSON.stringify({type: "stop"}));
  }
  $("stop").addEventListener("click", sendStop);
  document.addEventListener("keydown", e => {
    if (e.key === " " || e.key === "Escape") {
      // A space typed into the channel filter is text; on anything else (a checkbox just clicked,
      // a select) it is the stop.
      if (e.key === " " && e.target && e.target.tagName === "INPUT" && e.target.type === "text") return;
      e.preventDefault();
      sendStop();
    }
  });
  $("start").addEventListener("click", () => {
    if (!S.control) return;
    if (!window.confirm("Arm and start the flight? The motors will spin.")) return;
    ws.send(JSON.stringify({type: "start"}));
  });
  $("controller").addEventListener("change", () => {
    if (!S.control) return;
    ws.send(JSON.stringify({type: "select_controller", index: Number($("controller").value)}));
  });
  $("every").addEventListener("change", () => {
    if (!S.control) return;
    ws.send(JSON.stringify({type: "configure_telemetry", every_ticks: Number($("every").value)}));
  });
  $("pause").addEventListener("click", () => {
    paused = !paused;
    text($("pause"), paused ? "Resume" : "Pause");
    if (!paused) redraw();
  });
  $("window").addEventListener("change", redraw);
  $("filter").addEventListener("input", () => {
    const f = $("filter").value.toLowerCase();
    for (const l of $("channels").children) l.hidden = !l.dataset.name.toLowerCase().includes(f);
  });

  function row(table, name, value) {
    const tr = document.createElement("tr");
    const th = document.createElement("th"), td = document.createElement("td");
    text(th, name); text(td, value);
    tr.append(th, td); table.append(tr);
  }

  function onHello(h) {
    S.hello = h;
    channels = h.channels;
    S.free = h.link !== "lockstep";  // a board that flies on its own: its telemetry, its link's health
    text($("scenario"), S.free ? `${h.scenario} - over the ${h.link}` : `${h.scenario} - rate ${h.rate}x`);
    const b = $("board");
    b.replaceChildren();
    row(b, "board", h.board); row(b, "image", h.image_id); row(b, "flight rate", `${h.flight_rate_hz} Hz`);
    if (S.free) row(b, "link", `${h.link} (${fixed(h.link_bytes_per_s / 1000, 1)} KB/s)`);
    else row(b, "duration", `${h.duration_s} s`);
    row(b, "signals", String(h.signals.length));
    for (const r of document.querySelectorAll(".free")) r.hidden = !S.free;
    const every = $("every");
    every.replaceChildren();
    for (const n of [1, 2, 3, 4, 6, 12, 24, 60]) {
      const o = document.createElement("option");
      o.value = String(n);
      text(o, `every ${n} ticks (${fixed(h.flight_rate_hz / n, 1)} Hz)`);
      every.append(o);
    }
    const p = $("plugins");
    p.replaceChildren();
    for (const pl of h.plugins) row(p, pl.slot, pl.id);
    const sel = $("controller");
    sel.replaceChildren();
    for (const pl of h.plugins.filter(pl => pl.role === "controller" || pl.role === "recovery_controller")) {
      const o = document.createElement("option");
      o.value = String(pl.index);
      text(o, `${pl.slot}: ${pl.id}`);
      sel.append(o);
    }
    const c = $("channels");
    c.replaceChildren();
    channels.forEach((ch, i) => {
      if (i === 0) return;  // time is the x axis
      if (S.free && ch.name.startsWith("truth.")) return;  // a board on its own knows no truth
      const label = document.createElement("label");
      label.dataset.name = ch.name;
      const box = document.createElement("input");
      box.type = "checkbox";
      box.dataset.channel = ch.name;
      box.addEventListener("change", () => box.checked ? addPlot(i) : removePlot(i));
      label.append(box, ` ${ch.name}${ch.unit ? " [" + ch.unit + "]" : ""}`);
      c.append(label);
    });
    setControl(h.control);
  }

  function setControl(control) {
    S.control = control;
    $("readonly").hidden = control;
  }

  function addPlot(i) {
    $("noplots").hidden = true;
    const div = document.createElement("div");
    div.className = "plot";
    div.dataset.channel = channels[i].name;
    $("plots").append(div);
    const width = Math.max(300, $("plots").clientWidth - 10);
    const plot = new uPlot({
      width, height: 180, title: channels[i].name,
      scales: {x: {time: false}},
      series: [{label: "t [s]"}, {label: `${channels[i].name}${channels[i].unit ? " [" + channels[i].unit + "]" : ""}`, stroke: "#1565c0", width: 1.5}],
      axes: [{label: "simulated time [s]"}, {}],
    }, [[], []], div);
    picked.set(i, {div, plot});
    S.points[channels[i].name] = 0;
    redraw();
  }

  function removePlot(i) {
    const p = picked.get(i);
    if (!p) return;
    p.plot.destroy(); p.div.remove();
    picked.delete(i);
    $("noplots").hidden = picked.size > 0;
  }

  function redraw() {
    if (paused || !rows.length) return;
    const window_s = Number($("window").value);
    const end = rows[rows.length - 1][0];
    let first = rows.length - 1;
    while (first > 0 && rows[first - 1][0] >= end - window_s) first--;
    const view = rows.slice(first);
    const xs = view.map(r => r[0]);
    for (const [i, p] of picked) {
      p.plot.setData([xs, view.map(r => r[i])]);
      p.div.dataset.points = String(xs.length);
      p.div.dataset.last = String(xs[xs.length - 1]);  // the newest time drawn
    }
  }

  function onStatus(s) {
    S.status = s;
    text($("state"), s.held ? `${s.state} (held: press start)` : s.state);
    text($("mode"), s.mode);
    text($("time"), `${fixed(s.time_s, 2)} s`);
    text($("tick"), String(s.tick));
    text($("stopstate"), !s.stop_requested ? "not sent"
      : `${s.stop_acknowledged ? "acknowledged" : "sent, waiting for ack"} (${s.stop_source}, before tick ${s.stop_sent_before_tick}, sent ${s.stop_sends}x)`);
    const l = s.link;
    text($("fps"), fixed(l.frames_per_s, 0)); text($("bps"), fixed(l.bytes_per_s, 0));
    text($("rejected"), String(l.rejected)); text($("invalid"), String(l.invalid));
    text($("dropped"), String(l.points_dropped));
    text($("rtt"), l.ack_round_trip_ms < 0 ? "-" : `${fixed(l.ack_round_trip_ms, 2)} ms`);
    text($("since"), l.since_last_frame_s < 0 ? "-" : `${fixed(l.since_last_frame_s, 2)} s`);
    $("start").disabled = !S.control || s.started || s.stop_requested || s.ended;
    const sel = $("controller");
    sel.disabled = !S.control || s.started || s.stop_requested || s.ended || sel.options.length < 2;
    if (s.active_controller !== null && document.activeElement !== sel) sel.value = String(s.active_controller);
    const lost = S.free && s.link_state !== "alive" && !s.ended;
    $("lost").hidden = !lost;
    if (S.free) {
      const t = s.telemetry;
      text($("linkstate"), `${s.link_state} (lost after ${fixed(s.lost_after_s, 2)} s without a frame; lost ${s.link_losses}x, reconnected ${s.reconnects}x)`);
      text($("telemetry"), `every ${t.every_ticks} ticks, frames up to ${t.frame_bytes} B; ${t.missed} missed`);
      const every = $("every");
      every.disabled = !S.control || s.ended;
      if (document.activeElement !== every) {
        if (![...every.options].some(o => o.value === String(t.every_ticks))) {
          const o = document.createElement("option");
          o.value = String(t.every_ticks); text(o, `every ${t.every_ticks} ticks`); every.append(o);
        }
        every.value = String(t.every_ticks);
      }
    }
    const badge = $("connection");
    badge.className = "badge " + (lost ? "bad" : s.held ? "held" : "ok");
    text(badge, s.ended ? "flight over" : lost ? "link lost" : s.held ? "waiting for start" : "live");
    if (s.ended) { $("ended").hidden = false; text($("ended"), `Flight over: ${s.end_summary}`); }
  }

  function onTexts(texts) {
    for (const t of texts) {
      S.texts.push(t);
      const div = document.createElement("div");
      div.className = t.level;
      text(div, `[${fixed(t.time_s, 2)} s] ${t.level}: ${t.who}: ${t.text}`);
      $("messages").append(div);
    }
    while ($("messages").childElementCount > 500) $("messages").firstChild.remove();
  }

  function onUpdate(u) {
    onStatus(u.status);
    onTexts(u.texts);
    if (u.rows.length) {
      for (const r of u.rows) rows.push(r);
      if (rows.length > maxRows) rows.splice(0, rows.length - maxRows);
      for (const i of picked.keys()) S.points[channels[i].name] += u.rows.length;
      redraw();
    }
  }

  function connect() {
    ws = new WebSocket(`ws://${location.host}/ws?token=${encodeURIComponent(token)}`);
    ws.onmessage = e => {
      let m;
      try { m = JSON.parse(e.data); } catch { return; }
      if (m.type === "hello") onHello(m);
      else if (m.type === "update") onUpdate(m);
      else if (m.type === "role") setControl(m.control);
      else if (m.type === "error") onTexts([{level: "error", who: "station", text: m.text, time_s: S.status ? S.status.time_s : 0}]);
    };
    ws.onclose = () => {
      const badge = $("connection");
      badge.className = "badge bad";
      text(badge, S.status && S.status.ended ? "flight over, station closed" : "station disconnected");
      $("start").disabled = true;
    };
  }
  connect();
})();
