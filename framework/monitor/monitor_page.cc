// The monitor page: one self-contained HTML document (no external scripts, styles or fonts).
// Plots are drawn on <canvas> elements by the script below. See docs/monitor.md.
#include "framework/monitor/monitor_server.h"

namespace rigflow::monitor {

const char* monitor_page_html() {
  return R"page(<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<title>rigflow monitor</title>
<style>
  body { font: 14px system-ui, sans-serif; margin: 16px; color: #1b1f24; background: #fafafa; }
  h1 { font-size: 18px; margin: 0 0 8px 0; }
  #status { font-size: 13px; color: #555; margin-bottom: 12px; }
  .row { display: flex; flex-wrap: wrap; gap: 16px; align-items: flex-start; }
  .panel { background: #fff; border: 1px solid #ddd; border-radius: 6px; padding: 10px 12px; }
  table { border-collapse: collapse; }
  td, th { padding: 2px 8px; text-align: right; font-variant-numeric: tabular-nums; }
  th { text-align: left; font-weight: 600; }
  .plot { display: block; margin-bottom: 6px; }
  .slider { display: grid; grid-template-columns: 190px 260px 110px; gap: 6px; align-items: center; margin: 4px 0; }
  .slider output { font-variant-numeric: tabular-nums; }
  .note { font-size: 12px; color: #666; }
  .error { color: #b00020; }
</style>
</head>
<body>
<h1 id="title">rigflow monitor</h1>
<div id="status">connecting...</div>
<div class="row">
  <div class="panel"><div id="plots"></div></div>
  <div>
    <div class="panel">
      <strong>Loop statistics</strong>
      <table>
        <tr><th></th><th>p50</th><th>p99</th><th>max</th></tr>
        <tr><th>lateness (&micro;s)</th><td id="lat50"></td><td id="lat99"></td><td id="latmax"></td></tr>
        <tr><th>compute (&micro;s)</th><td id="cmp50"></td><td id="cmp99"></td><td id="cmpmax"></td></tr>
      </table>
      <div id="ticks" class="note"></div>
    </div>
    <div class="panel" style="margin-top:12px"><strong>Supervisors</strong><div id="supervisors" class="note">none in this diagram</div></div>
    <div class="panel" style="margin-top:12px"><strong>Tunable parameters</strong>
      <div id="tunables" class="note">none marked in this diagram</div>
      <div id="message" class="note"></div></div>
  </div>
</div>
<script>
"use strict";
const query = new URLSearchParams(location.search);
const token = query.get("token") || "";
const windowSeconds = 10;
let columns = [], series = [], supervisors = [], tunables = [], hello = null;
let lastStats = null, samplesReceived = 0;
const listeners = [];  // functions(message) waiting for a reply (the self-test)
const $ = (id) => document.getElementById(id);

function format(v) {
  if (!isFinite(v)) return String(v);
  const a = Math.abs(v);
  if (a !== 0 && (a < 1e-3 || a >= 1e5)) return v.toExponential(3);
  return v.toPrecision(4).replace(/\.?0+$/, "");
}

// Round steps of 1, 2 or 5 times a power of ten for an axis spanning [lo, hi].
function ticks(lo, hi, count) {
  const raw = (hi - lo) / Math.max(count, 1);
  const power = Math.pow(10, Math.floor(Math.log10(raw)));
  const step = [1, 2, 5, 10].map((m) => m * power).find((s) => s >= raw) || raw;
  const out = [];
  for (let v = Math.ceil(lo / step) * step; v <= hi + step * 1e-9; v += step) out.push(Math.abs(v) < step * 1e-9 ? 0 : v);
  return out;
}

function buildPage(message) {
  hello = message;
  $("title").textContent = "rigflow monitor: " + (message.title || "");
  columns = message.columns;
  series = columns.map(() => ({ t: [], v: [] }));
  const plots = $("plots");
  plots.innerHTML = "";
  columns.forEach((name, i) => {
    const canvas = document.createElement("canvas");
    canvas.width = 560; canvas.height = 120; canvas.className = "plot"; canvas.id = "plot" + i;
    canvas.dataset.signal = name;
    plots.appendChild(canvas);
  });
  supervisors = message.supervisors;
  if (supervisors.length) {
    $("supervisors").innerHTML = supervisors.map((s, i) =>
      `<div>${s.block}: <strong id="mode${i}">?</strong> <span class="note">(${s.modes.join(", ")})</span></div>`).join("");
  }
  tunables = message.tunables;
  if (tunables.length) {
    const box = $("tunables");
    box.innerHTML = "";
    tunables.forEach((p) => {
      const row = document.createElement("div");
      row.className = "slider";
      const step = (p.max - p.min) / 1000;
      row.innerHTML = `<label for="tune${p.id}">${p.name}</label>
        <input type="range" id="tune${p.id}" min="${p.min}" max="${p.max}" step="${step}" value="${p.value}">
        <output id="value${p.id}">${format(p.value)}</output>`;
      box.appendChild(row);
      const slider = row.querySelector("input");
      slider.addEventListener("input", () => { $("value" + p.id).textContent = format(Number(slider.value)) + " ..."; });
      slider.addEventListener("change", () => requestChange(p.id, Number(slider.value)));
    });
  }
}

function requestChange(id, value, tokenOverride, request) {
  const message = { type: "set", token: tokenOverride === undefined ? token : tokenOverride, id: id, value: value };
  if (request !== undefined) message.request = request;
  socket.send(JSON.stringify(message));
}

function onSamples(message) {
  const t = message.t, rows = message.values;
  for (let k = 0; k < t.length; ++k)
    for (let i = 0; i < columns.length; ++i) { series[i].t.push(t[k]); series[i].v.push(rows[k][i]); }
  samplesReceived += t.length;
  const tEnd = t[t.length - 1];
  for (const s of series) {
    let drop = 0;
    while (drop < s.t.length && s.t[drop] < tEnd - windowSeconds) ++drop;
    if (drop) { s.t.splice(0, drop); s.v.splice(0, drop); }
  }
  supervisors.forEach((s, i) => {
    const index = rows[rows.length - 1][s.column];
    $("mode" + i).textContent = s.modes[Math.round(index)] || String(index);
  });
}

function onStats(m) {
  lastStats = m;
  $("lat50").textContent = format(m.lateness_us.p50); $("lat99").textContent = format(m.lateness_us.p99);
  $("latmax").textContent = format(m.lateness_us.max);
  $("cmp50").textContent = format(m.compute_us.p50); $("cmp99").textContent = format(m.compute_us.p99);
  $("cmpmax").textContent = format(m.compute_us.max);
  $("ticks").textContent = `${m.ticks} ticks, ${m.overruns} overruns` +
    (m.samples_dropped ? `, ${m.samples_dropped} samples dropped` : "");
}

function drawPlot(canvas, s, name) {
  const g = canvas.getContext("2d");
  const W = canvas.width, H = canvas.height, left = 64, right = 8, top = 16, bottom = 20;
  g.fillStyle = "#fff"; g.fillRect(0, 0, W, H);
  g.fillStyle = "#1b1f24"; g.font = "12px system-ui, sans-serif"; g.textAlign = "left";
  g.fillText(name, left, 12);
  if (s.t.length < 2) return;
  const t1 = s.t[s.t.length - 1], t0 = Math.max(s.t[0], t1 - windowSeconds);
  let lo = Infinity, hi = -Infinity;
  for (const v of s.v) { if (v < lo) lo = v; if (v > hi) hi = v; }
  if (hi - lo < 1e-12 * Math.max(1, Math.abs(hi))) { const pad = Math.max(Math.abs(hi) * 0.1, 1e-6); lo -= pad; hi += pad; }
  const margin = (hi - lo) * 0.08; lo -= margin; hi += margin;
  const x = (t) => left + (t - t0) / Math.max(t1 - t0, 1e-9) * (W - left - right);
  const y = (v) => top + (hi - v) / (hi - lo) * (H - top - bottom);
  g.strokeStyle = "#e3e3e3"; g.lineWidth = 1; g.fillStyle = "#555"; g.textAlign = "right";
  for (const v of ticks(lo, hi, 3)) {
    g.beginPath(); g.moveTo(left, y(v)); g.lineTo(W - right, y(v)); g.stroke();
    g.fillText(format(v), left - 4, y(v) + 4);
  }
  g.textAlign = "center";
  for (const t of ticks(t0, t1, 6)) {
    g.beginPath(); g.moveTo(x(t), top); g.lineTo(x(t), H - bottom); g.stroke();
    g.fillText(format(t) + " s", x(t), H - 5);
  }
  g.strokeStyle = "#888"; g.strokeRect(left, top, W - left - right, H - top - bottom);
  g.strokeStyle = "#1f5fbf"; g.lineWidth = 1.5; g.beginPath();
  for (let k = 0; k < s.t.length; ++k) {
    if (s.t[k] < t0) continue;
    const px = x(s.t[k]), py = y(s.v[k]);
    if (k === 0) g.moveTo(px, py); else g.lineTo(px, py);
  }
  g.stroke();
}

function draw() {
  columns.forEach((name, i) => drawPlot($("plot" + i), series[i], name));
  requestAnimationFrame(draw);
}

const socket = new WebSocket("ws://" + location.hostname + ":@WEBSOCKET_PORT@/");
socket.onopen = () => { $("status").textContent = "connected" + (token ? "" : " (no token in the URL: parameters are read-only)"); };
socket.onclose = () => { $("status").textContent = "disconnected (the run has ended?)"; };
socket.onmessage = (event) => {
  const m = JSON.parse(event.data);
  if (m.type === "hello") buildPage(m);
  else if (m.type === "samples") onSamples(m);
  else if (m.type === "stats") onStats(m);
  else if (m.type === "applied") {
    const slider = $("tune" + m.id);
    if (slider) slider.value = m.value;
    const p = tunables.find((q) => q.id === m.id);
    if (p) p.value = m.value;  // exact (a slider's position is rounded to its step)
    $("value" + m.id).textContent = format(m.value);
    $("message").textContent = `${m.name} = ${format(m.value)} from tick ${m.tick}`;
    $("message").className = "note";
  } else if (m.type === "error") {
    $("message").textContent = m.message; $("message").className = "note error";
  }
  for (const listener of listeners.slice()) listener(m);
};
requestAnimationFrame(draw);

// --- self-test (?selftest=1&set=NAME:V,...&watch=SIGNAL,...[&scale=PARAM&by=F][&settle=S]):
// the end-to-end test drives the page as a user would and posts what it saw to /selftest. ---
const sleep = (ms) => new Promise((resolve) => setTimeout(resolve, ms));
function waitFor(predicate, ms) {
  return new Promise((resolve) => {
    const timer = setTimeout(() => { remove(); resolve(null); }, ms);
    const listener = (m) => { if (predicate(m)) { clearTimeout(timer); remove(); resolve(m); } };
    const remove = () => { const i = listeners.indexOf(listener); if (i >= 0) listeners.splice(i, 1); };
    listeners.push(listener);
  });
}
function meanOver(s, from, to) {
  let sum = 0, n = 0;
  for (let k = 0; k < s.t.length; ++k) if (s.t[k] >= from && s.t[k] <= to) { sum += s.v[k]; ++n; }
  return n ? sum / n : NaN;
}
function spreadOver(s, from, to) {  // max - min
  let lo = Infinity, hi = -Infinity;
  for (let k = 0; k < s.t.length; ++k) if (s.t[k] >= from && s.t[k] <= to) { lo = Math.min(lo, s.v[k]); hi = Math.max(hi, s.v[k]); }
  return hi - lo;
}
function inkPixels(canvas) {  // pixels drawn in the plot's line colour
  const data = canvas.getContext("2d").getImageData(0, 0, canvas.width, canvas.height).data;
  let n = 0;
  for (let i = 0; i < data.length; i += 4) if (data[i + 2] > 150 && data[i] < 90) ++n;
  return n;
}
// Moves the sliders of `changes` ([{tunable, value}]) and sends them as one message, which the
// loop applies between the same two ticks; resolves with the "applied" replies (null on timeout).
function applyTogether(changes) {
  const pending = new Set(changes.map((c) => c.tunable.id)), replies = [];
  const done = waitFor((m) => {
    if (m.type === "error") return true;
    if (m.type === "applied" && pending.delete(m.id)) replies.push(m);
    return pending.size === 0;
  }, 3000);
  for (const c of changes) {
    const slider = $("tune" + c.tunable.id);
    slider.value = c.value;
    slider.dispatchEvent(new Event("input"));
  }
  socket.send(JSON.stringify({ type: "set", token: token, changes: changes.map((c) => ({ id: c.tunable.id, value: c.value })) }));
  return done.then((m) => (m && m.type === "applied" ? replies : null));
}
// Means (and spreads, max - min) of the watched signals over the last 0.5 s, as report[prefix + i].
function observe(report, prefix, watched) {
  const tEnd = watched[0].t[watched[0].t.length - 1];
  watched.forEach((s, i) => {
    report[prefix + "mean_" + i] = meanOver(s, tEnd - 0.5, tEnd);
    report[prefix + "spread_" + i] = spreadOver(s, tEnd - 0.5, tEnd);
  });
  report[prefix + "t"] = tEnd;
}
function recordApplied(report, prefix, replies) {
  report[prefix + "applied_count"] = replies ? replies.length : 0;
  report[prefix + "applied_distinct_ticks"] = replies ? new Set(replies.map((m) => m.tick)).size : 0;
  report[prefix + "applied_tick"] = replies && replies.length ? replies[0].tick : -1;
  report[prefix + "applied_t"] = replies && replies.length ? replies[0].t : NaN;
}
async function selftest() {
  const report = { set: query.get("set") || "", watch: query.get("watch") || "", scale: query.get("scale") || "" };
  try {
    if (!hello) await waitFor((m) => m.type === "hello", 5000);
    const byName = (name) => {
      const p = tunables.find((q) => q.name === name);
      if (!p) throw new Error("unknown parameter " + name + " (the diagram marks " + tunables.map((q) => q.name).join(", ") + ")");
      return p;
    };
    const changes = report.set.split(",").filter((x) => x).map((pair) => {
      const at = pair.lastIndexOf(":");
      return { tunable: byName(pair.slice(0, at)), value: Number(pair.slice(at + 1)) };
    });
    const watched = report.watch.split(",").map((name) => {
      const column = columns.indexOf(name);
      if (column < 0) throw new Error("unknown signal " + name + " (streamed: " + columns.join(", ") + ")");
      return series[column];
    });
    if (!changes.length) throw new Error("no set=NAME:VALUE,... given");
    const settleMs = 1000 * Number(query.get("settle") || 3);
    const s = watched[0], column = columns.indexOf(report.watch.split(",")[0]);
    const received0 = samplesReceived, wall0 = performance.now();
    await sleep(1500);
    report.samples_per_second = (samplesReceived - received0) / ((performance.now() - wall0) / 1000);
    report.distinct_values = new Set(s.v).size;
    report.time_span = s.t.length ? s.t[s.t.length - 1] - s.t[0] : 0;
    report.ink_pixels = inkPixels($("plot" + column));
    const wrong = waitFor((m) => m.request === "wrong-token", 3000);
    requestChange(changes[0].tunable.id, changes[0].tunable.value, "not-the-token", "wrong-token");
    const refused = await wrong;
    report.wrong_token_reply = refused ? refused.type : "none";
    report.wrong_token_message = refused ? refused.message : "";
    observe(report, "before_", watched);
    // A new operating point: all its values at once.
    recordApplied(report, "", await applyTogether(changes));
    await sleep(settleMs);
    observe(report, "after_", watched);
    report.message_shown = $("message").textContent;
    if (report.scale) {  // then every element of one parameter (a gain matrix) scaled at once
      const factor = Number(query.get("by"));
      const scaled = tunables.filter((p) => p.name.startsWith(report.scale + "["))
                             .map((p) => ({ tunable: p, value: p.value * factor }));
      if (!scaled.length) throw new Error("no elements of " + report.scale);
      recordApplied(report, "scale_", await applyTogether(scaled));
      await sleep(settleMs);
      observe(report, "scaled_", watched);
    }
    report.lateness_p99_shown = $("lat99").textContent;
    report.ticks_shown = $("ticks").textContent;
  } catch (e) {
    report.error = String(e);
  }
  await fetch("/selftest?token=" + encodeURIComponent(token), { method: "POST", body: JSON.stringify(report) });
  document.title = "selftest done";
}
if (query.has("selftest")) selftest();
</script>
</body>
</html>
)page";
}

}  // namespace rigflow::monitor
