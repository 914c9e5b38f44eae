// The viewer's page: draws the frames the viewer pushes over /ws on a canvas
// (arena to scale, obstacles, references, vehicles with heading, trail,
// plan and camera pose, formation edges coloured by error, collisions and
// obstacle clearance), fills one table row per node, and reports back what
// it drew (frames, each vehicle's pose updates, any error) every second so
// that a headless browser test can check it through the viewer's /status.
"use strict";

const errors = [];
window.addEventListener("error", (e) => errors.push(String(e.message || e)));
window.addEventListener("unhandledrejection", (e) => errors.push("unhandled rejection: " + String(e.reason)));
const consoleError = console.error.bind(console);
console.error = (...args) => { errors.push(args.map(String).join(" ")); consoleError(...args); };

const canvas = document.getElementById("arena");
const ctx = canvas.getContext("2d");
const rows = document.querySelector("#nodes tbody");
let scene = null;
let frame = null;
let frames = 0;
let paused = false;           // live: the drawing holds; replay: the viewer's player pauses
const updates = {};           // vehicle id -> pose updates drawn
const lastPose = {};
let view = null;              // {cx, cy, scale} world centre (m) and px per m
let socket = null;

// Edge colours by |d - r|: under 1 cm, under 5 cm, beyond.
function edgeColour(err) {
  if (err === undefined) return "#bbb";
  return err < 0.01 ? "#27ae60" : err < 0.05 ? "#f1c40f" : "#e74c3c";
}
// Each vehicle its own hue, the leaders darker.
function hue(id) { return (id * 137.5) % 360; }

function fit() {
  const a = scene.arena;
  const w = a.x1 - a.x0, h = a.y1 - a.y0;
  view = { cx: (a.x0 + a.x1) / 2, cy: (a.y0 + a.y1) / 2, scale: Math.min(canvas.width / w, canvas.height / h) };
}
function toPx(x, y) {
  return [canvas.width / 2 + (x - view.cx) * view.scale, canvas.height / 2 - (y - view.cy) * view.scale];
}
function line(points, colour, width, dash) {
  if (!points || points.length < 2) return;
  ctx.beginPath();
  ctx.setLineDash(dash || []);
  ctx.strokeStyle = colour;
  ctx.lineWidth = width;
  points.forEach((p, k) => { const [u, v] = toPx(p[0], p[1]); if (k) ctx.lineTo(u, v); else ctx.moveTo(u, v); });
  ctx.stroke();
  ctx.setLineDash([]);
}
function grid() {
  const a = scene.arena;
  ctx.strokeStyle = "#eceef3";
  ctx.lineWidth = 1;
  const step = view.scale > 150 ? 0.1 : 0.5;
  for (let x = Math.ceil(a.x0 / step) * step; x <= a.x1; x += step) line([[x, a.y0], [x, a.y1]], "#eceef3", 1);
  for (let y = Math.ceil(a.y0 / step) * step; y <= a.y1; y += step) line([[a.x0, y], [a.x1, y]], "#eceef3", 1);
  ctx.fillStyle = "#999";
  ctx.font = "11px sans-serif";
  const [u, v] = toPx(a.x0, a.y0);
  ctx.fillText("1 m = " + view.scale.toFixed(0) + " px", u + 4, v - 4);
}
function vehicleShape(pose, colour, filled, size) {
  const [u, v] = toPx(pose[0], pose[1]);
  const th = pose[2];
  const s = Math.max(6, size * view.scale);
  ctx.save();
  ctx.translate(u, v);
  ctx.rotate(-th);
  ctx.beginPath();
  ctx.moveTo(s, 0);
  ctx.lineTo(-0.6 * s, 0.55 * s);
  ctx.lineTo(-0.6 * s, -0.55 * s);
  ctx.closePath();
  ctx.lineWidth = 2;
  ctx.strokeStyle = colour;
  if (filled) { ctx.fillStyle = colour; ctx.fill(); } else { ctx.stroke(); }
  ctx.restore();
}

function draw() {
  ctx.clearRect(0, 0, canvas.width, canvas.height);
  if (!scene || !view) return;
  grid();
  for (const o of scene.obstacles) {
    const [u, v] = toPx(o.x, o.y);
    ctx.beginPath();
    ctx.arc(u, v, o.r * view.scale, 0, 2 * Math.PI);
    ctx.fillStyle = "rgba(120,120,130,0.25)";
    ctx.fill();
    ctx.strokeStyle = "#777";
    ctx.lineWidth = 1;
    ctx.stroke();
  }
  for (const r of scene.references) line(r.points, "#999", 1.5, [2, 4]);
  if (!frame) return;
  const byId = {};
  for (const v of frame.vehicles) byId[v.id] = v;
  for (const e of frame.edges) {
    const a = byId[e.from], b = byId[e.to];
    if (!a || !b || !a.truth || !b.truth) continue;
    line([a.truth, b.truth], edgeColour(e.error), 2.5);
  }
  for (const v of frame.vehicles) {
    const c = "hsl(" + hue(v.id) + ",65%,42%)";
    line(v.trail, "hsla(" + hue(v.id) + ",65%,42%,0.35)", 1.5);
    line(v.plan, c, 1.5, [5, 3]);
    if (v.measured) vehicleShape(v.measured, "#e67e22", false, 0.03);
    if (v.truth) {
      vehicleShape(v.truth, c, true, 0.035);
      const [u, w] = toPx(v.truth[0], v.truth[1]);
      ctx.fillStyle = "#222";
      ctx.font = "12px sans-serif";
      ctx.fillText(String(v.id), u + 8, w - 8);
    }
  }
  for (const col of frame.collisions) {
    const a = byId[col.a];
    if (!a || !a.truth) continue;
    const [u, v] = toPx(a.truth[0], a.truth[1]);
    ctx.beginPath();
    ctx.arc(u, v, 18, 0, 2 * Math.PI);
    ctx.strokeStyle = "#c0392b";
    ctx.lineWidth = 3;
    ctx.stroke();
  }
}

function cell(tr, text, bad, cls) {
  const td = document.createElement("td");
  td.textContent = text;
  if (bad) td.classList.add("bad");
  if (cls) td.classList.add(cls);
  tr.appendChild(td);
  return td;
}
function fmt(x, digits) { return x === null || x === undefined ? "–" : Number(x).toFixed(digits); }

function table() {
  rows.textContent = "";
  const roles = {};
  for (const v of scene.vehicles) roles[v.id] = v.role;
  for (const v of frame.vehicles) {
    const tr = document.createElement("tr");
    tr.dataset.vehicle = v.id;
    tr.dataset.updates = updates[v.id] || 0;
    cell(tr, v.id + " " + (roles[v.id] || ""), false, "id");
    const s = v.status;
    if (!s) {
      const wait = cell(tr, "no status yet");
      wait.colSpan = 9;
      wait.style.textAlign = "left";
    } else {
      cell(tr, fmt(s.solve_ms, 2));
      cell(tr, s.iterations);
      cell(tr, s.solver + (s.neutral ? " (neutral)" : ""), s.solver !== "success" && s.solver !== "acceptable");
      const nb = cell(tr, "");
      for (const n of s.neighbours) {
        const chip = document.createElement("span");
        chip.className = "nb " + n.state;
        chip.textContent = n.id + " " + n.state.toUpperCase();
        chip.title = "last plan " + n.age_ms.toFixed(0) + " ms ago";
        nb.appendChild(chip);
      }
      cell(tr, fmt(s.measurement_age_ms, 0), s.measurement_age_ms > 200);
      cell(tr, fmt(s.comm_delay_ms, 3));
      cell(tr, fmt(s.sync_error_us, 0));
      cell(tr, s.fallbacks, s.fallbacks > 0);
      cell(tr, s.missed, s.missed > 0);
    }
    rows.appendChild(tr);
  }
}

function header() {
  document.getElementById("clock").textContent = "t = " + frame.t.toFixed(2) + " s";
  const alerts = document.getElementById("alerts");
  alerts.textContent = "";
  const add = (text) => { const s = document.createElement("span"); s.className = "alert"; s.textContent = text; alerts.appendChild(s); };
  for (const c of frame.collisions) add("collision " + c.a + "–" + c.b + " (" + (100 * c.d).toFixed(1) + " cm)");
  for (const c of frame.clearance) if (c.m < 0) add("vehicle " + c.id + " inside an obstacle");
  if (frame.synced === false) add("viewer not synced to clock_master");
  const sum = document.getElementById("summary");
  const sep = frame.separation ? (100 * frame.separation.m).toFixed(1) + " cm (" + frame.separation.a + "–" + frame.separation.b + ")" : "–";
  const clear = frame.clearance.length ? Math.min(...frame.clearance.map((c) => c.m)) : null;
  let worst = null;
  for (const e of frame.edges) if (e.error !== undefined && (worst === null || e.error > worst)) worst = e.error;
  sum.textContent = "closest pair " + sep + " · safety " + (100 * scene.safety_m).toFixed(1) + " cm" +
    " · obstacle clearance " + (clear === null ? "–" : (100 * clear).toFixed(1) + " cm") +
    " · worst edge error " + (worst === null ? "–" : (100 * worst).toFixed(2) + " cm") +
    " · frames " + frames;
  if (frame.replay) {
    const sl = document.getElementById("slider");
    sl.min = frame.replay.t0; sl.max = frame.replay.t1;
    if (!sl.matches(":active")) sl.value = frame.t;
    document.getElementById("pause").textContent = frame.replay.playing ? "pause" : "play";
  }
}

function onFrame(f) {
  if (f.error) { errors.push("viewer: " + f.error); return; }
  frames++;
  for (const v of f.vehicles) {
    if (!v.truth) continue;
    const key = v.truth.join(",");
    if (lastPose[v.id] !== key) { lastPose[v.id] = key; updates[v.id] = (updates[v.id] || 0) + 1; }
  }
  if (paused && !f.replay) return;  // a paused live view keeps its picture
  frame = f;
  const mode = document.getElementById("mode");
  mode.textContent = f.replay ? "replay" : "live";
  mode.className = "chip " + (f.replay ? "replay" : "live");
  document.getElementById("replay-controls").hidden = !f.replay;
  draw();
  table();
  header();
}

function send(obj) { if (socket && socket.readyState === WebSocket.OPEN) socket.send(JSON.stringify(obj)); }

// A replay can open at a moment and a speed: /?t=12.5&speed=2.
const query = new URLSearchParams(location.search);
function connect() {
  socket = new WebSocket("ws://" + location.host + "/ws");
  socket.onopen = () => {
    if (query.has("speed")) send({ speed: Number(query.get("speed")) });
    if (query.has("t")) send({ seek: Number(query.get("t")) });
  };
  socket.onmessage = (m) => onFrame(JSON.parse(m.data));
  socket.onclose = () => {
    const mode = document.getElementById("mode");
    mode.textContent = "disconnected";
    mode.className = "chip down";
    setTimeout(connect, 1000);
  };
}

function report() {
  send({ report: { frames: frames, updates: updates, errors: errors.slice(-20), error_count: errors.length,
                   rows: rows.children.length, canvas: [canvas.width, canvas.height] } });
}

// Zoom about the cursor, pan by dragging.
canvas.addEventListener("wheel", (e) => {
  e.preventDefault();
  if (!view) return;
  const r = canvas.getBoundingClientRect();
  const u = e.clientX - r.left, v = e.clientY - r.top;
  const x = view.cx + (u - canvas.width / 2) / view.scale, y = view.cy - (v - canvas.height / 2) / view.scale;
  const k = e.deltaY < 0 ? 1.2 : 1 / 1.2;
  view.scale *= k;
  view.cx = x - (u - canvas.width / 2) / view.scale;
  view.cy = y + (v - canvas.height / 2) / view.scale;
  draw();
}, { passive: false });
let drag = null;
canvas.addEventListener("mousedown", (e) => { drag = [e.clientX, e.clientY]; canvas.style.cursor = "grabbing"; });
window.addEventListener("mouseup", () => { drag = null; canvas.style.cursor = "grab"; });
window.addEventListener("mousemove", (e) => {
  if (!drag || !view) return;
  view.cx -= (e.clientX - drag[0]) / view.scale;
  view.cy += (e.clientY - drag[1]) / view.scale;
  drag = [e.clientX, e.clientY];
  draw();
});
document.getElementById("fit").onclick = () => { fit(); draw(); };
document.getElementById("pause").onclick = (e) => {
  if (frame && frame.replay) { send(frame.replay.playing ? { pause: true } : { play: true }); return; }
  paused = !paused;
  e.target.textContent = paused ? "resume" : "pause";
};
document.getElementById("speed").onchange = (e) => send({ speed: Number(e.target.value) });
document.getElementById("slider").oninput = (e) => send({ seek: Number(e.target.value) });

fetch("/scene.json").then((r) => r.json()).then((s) => {
  scene = s;
  document.getElementById("title").textContent = "drhc-fleet · " + s.name;
  document.title = "drhc-fleet · " + s.name;
  fit();
  draw();
  connect();
  setInterval(report, 1000);
});
