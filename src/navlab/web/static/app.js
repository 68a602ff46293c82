// The playground's page: draw a map, run navlab's planners on it through the API,
// animate the search, compare planners, drive the simulated robot.
import { Grid, Painter, moves, parseFootprint } from "./grid.js";

const $ = (id) => document.getElementById(id);
const state = {
  grid: new Grid(40, 25),
  painter: new Painter($("grid")),
  layers: {},
  lastResult: null,
  lastCompare: null,
  anim: null,
  drive: null,
  lastDrive: null,
  truth: null,
  planners: [],
  dials: [],
  busy: false,
};
window.navlab = state;  // for the curious, and for the end-to-end tests

// ------------------------------------------------------------------ API
async function api(path, body) {
  const opts = body === undefined ? {} : {
    method: "POST", headers: { "content-type": "application/json" }, body: JSON.stringify(body),
  };
  const resp = await fetch(path, opts);
  const data = await resp.json().catch(() => ({}));
  if (!resp.ok) {
    const d = data.detail;
    const msg = Array.isArray(d) ? d.map(e => `${(e.loc || []).slice(1).join(".") || "request"}: ${e.msg}`).join("; ") : (d || resp.statusText);
    throw new Error(msg);
  }
  return data;
}

function say(text, error = false) {
  const m = $("message");
  m.textContent = text;
  m.className = error ? "error" : "";
}

function options() {
  const o = {
    connectivity: Number($("connectivity").value),
    diagonal_cost: Number($("diagonal-cost").value),
    corner_cutting: $("corner-cutting").checked,
  };
  if ($("heuristic").value) o.heuristic = $("heuristic").value;
  const w = Number($("weight").value);
  if (w > 1) o.weight = w;
  return o;
}

function problem() {
  return { grid: state.grid.rows(), start: state.grid.start, goal: state.grid.goal, ...options() };
}

// ------------------------------------------------------------------ (x, y, theta)
// hybrid-astar and lattice (family "pose") take headings, a footprint, the kinematics
// and a turning radius; the pose bar shows when one is chosen (to run or to compare).
const isPose = (name) => (state.planners.find(p => p.name === name) || {}).family === "pose";
const comparedPose = () => [...document.querySelectorAll("#compare-list input:checked")].some(i => isPose(i.value));
const poseShown = () => !$("pose").hidden;

function updatePoseBar() {
  $("pose").hidden = !(isPose($("algorithm").value) || comparedPose());
  $("goal-heading").disabled = $("goal-any").checked;
  state.dials.forEach(d => d());
  redraw();
}

const headingOf = (id) => { const v = $(id).value.trim(); return v === "" ? null : Number(v); };

// The request's pose fields (degrees counter-clockwise as drawn; cells).
function poseFields() {
  const o = { kinematics: $("kinematics").value, footprint: $("footprint").value.trim() || "disc:0" };
  const sh = headingOf("start-heading");
  if (sh !== null) o.start_heading_deg = sh;
  o.goal_heading_deg = $("goal-any").checked ? null : headingOf("goal-heading");
  const r = $("turn-radius").value.trim();
  if (r !== "") o.min_turn_radius = Number(r);
  return o;
}

// What the painter draws of an (x, y, theta) result (null for a grid planner's).
function poseLayer(r) {
  if (!r || !r.options || !("start_pose" in r.options)) return null;
  return { poses: r.poses || [], directions: r.directions || [], cusps: r.cusps || [],
    shape: r.footprint_shape, outlines: r.outline_indices || [],
    start: r.options.start_pose, goal: r.options.goal_pose };
}

// Before a plan: the start's and goal's footprints and headings as the inputs say.
function posePreview() {
  const g = state.grid, [sx, sy] = g.start, [gx, gy] = g.goal;
  const rad = (d) => d * Math.PI / 180;
  const sh = headingOf("start-heading");
  const gh = $("goal-any").checked ? null : headingOf("goal-heading");
  const facing = (gx === sx && gy === sy) ? 0 : Math.atan2(-(gy - sy), gx - sx);
  return { shape: parseFootprint($("footprint").value), start: [sx, sy, sh === null ? facing : rad(sh)],
    goal: [gx, gy, gh === null ? null : rad(gh)] };
}

// A small dial: click or drag to point a heading (5-degree steps), drawn from its input.
function dial(canvasId, inputId) {
  const c = $(canvasId), input = $(inputId), ctx = c.getContext("2d");
  const paint = () => {
    const w = c.width, r = w / 2 - 2, off = input.disabled;
    ctx.clearRect(0, 0, w, w);
    ctx.globalAlpha = off ? 0.35 : 1;
    ctx.strokeStyle = "#888"; ctx.lineWidth = 1;
    ctx.beginPath(); ctx.arc(w / 2, w / 2, r, 0, 2 * Math.PI); ctx.stroke();
    const d = Number(input.value || 0) * Math.PI / 180;
    ctx.strokeStyle = inputId === "start-heading" ? "#1a9e3a" : "#e41a1c"; ctx.lineWidth = 2.5;
    ctx.beginPath(); ctx.moveTo(w / 2, w / 2); ctx.lineTo(w / 2 + r * Math.cos(d), w / 2 - r * Math.sin(d)); ctx.stroke();
    ctx.globalAlpha = 1;
  };
  let down = false;
  const set = (ev) => {
    if (input.disabled) return;
    const b = c.getBoundingClientRect();
    const dx = ev.clientX - (b.left + b.width / 2), dy = ev.clientY - (b.top + b.height / 2);
    if (dx === 0 && dy === 0) return;
    const deg = Math.round(Math.atan2(-dy || 0, dx) * 180 / Math.PI / 5) * 5;  // (-180, 180]
    input.value = String(deg === -180 ? 180 : deg);
    input.dispatchEvent(new Event("input", { bubbles: true }));
  };
  c.addEventListener("pointerdown", ev => { down = true; c.setPointerCapture(ev.pointerId); set(ev); });
  c.addEventListener("pointermove", ev => { if (down) set(ev); });
  c.addEventListener("pointerup", () => { down = false; });
  input.addEventListener("input", paint);
  return paint;
}

// A changed pose input makes the shown pose plan stale: back to the preview.
function poseInputChanged() {
  if (state.layers.poses) { stopAnimation(); state.layers = {}; }
  state.dials.forEach(d => d());
  redraw();
}

// ------------------------------------------------------------------ drawing
function redraw() {
  let layers = state.layers;
  if (poseShown() && !layers.poses && !state.drive && isPose($("algorithm").value)) layers = { ...layers, posePreview: posePreview() };
  state.painter.draw(state.grid, layers);
}

function setGrid(grid) {
  stopAnimation();
  state.grid = grid;
  state.layers = {};
  state.painter.fit(grid);
  $("new-w").value = grid.width;
  $("new-h").value = grid.height;
  redraw();
}

let dragging = null;
function onDown(ev) {
  ev.preventDefault();
  if (state.busy && !state.drive) return;
  const [x, y] = state.painter.cellAt(ev);
  const g = state.grid;
  if (!g.inside(x, y)) return;
  const tool = document.querySelector("input[name=tool]:checked").value;
  if (x === g.start[0] && y === g.start[1]) dragging = "start";
  else if (x === g.goal[0] && y === g.goal[1]) dragging = "goal";
  else if (tool === "start" || tool === "goal") dragging = tool;
  else dragging = ev.button === 2 || tool === "erase" ? "erase" : "wall";
  apply(x, y);
}
function onMove(ev) {
  if (!dragging) return;
  const [x, y] = state.painter.cellAt(ev);
  apply(x, y);
}
function apply(x, y) {
  const g = state.grid;
  if (!g.inside(x, y)) return;
  let changed = false;
  if (dragging === "start" || dragging === "goal") {
    if (!g.blocked(x, y)) { g[dragging] = [x, y]; changed = true; }
  } else {
    changed = g.set(x, y, dragging === "wall" ? 1 : 0);
    if (changed && state.drive) state.drive.pending.push({ cell: [x, y], blocked: dragging === "wall" });
  }
  if (changed) {
    if (!state.drive) { stopAnimation(); state.layers = {}; }
    redraw();
  }
}
function onUp() { dragging = null; }

// ------------------------------------------------------------------ results
const fmt = (v, d = 3) => (v === null || v === undefined ? "-" : (typeof v === "number" ? Number(v.toFixed(d)).toString() : String(v)));

function showResults(results) {
  const tbody = $("results").querySelector("tbody");
  tbody.innerHTML = "";
  const best = Math.min(...results.filter(r => r.found).map(r => r.cost));
  for (const r of results) {
    const tr = document.createElement("tr");
    tr.dataset.algorithm = r.algorithm;
    if (r.found && Math.abs(r.cost - best) < 1e-9) tr.className = "best";
    const cells = [["algorithm", r.algorithm], ["status", r.status], ["cost", fmt(r.cost, 4)],
      ["length", fmt(r.length, 4)], ["steps", r.steps], ["expanded", r.expanded],
      ["frontier", r.max_frontier], ["time", fmt(r.time_ms, 2)]];
    for (const [cls, v] of cells) {
      const td = document.createElement("td");
      td.className = cls;
      td.textContent = v;
      if (cls === "cost" && r.cost !== null) td.dataset.value = String(r.cost);
      tr.appendChild(td);
    }
    tbody.appendChild(tr);
  }
}

// ------------------------------------------------------------------ run one
async function run() {
  stopDrive();
  stopAnimation();
  const algorithm = $("algorithm").value;
  const body = { ...problem(), algorithm, record: true };
  const radius = Number($("radius").value);
  if (isPose(algorithm)) Object.assign(body, poseFields());  // the footprint is the shape
  else if (radius > 0 || $("objective").value !== "shortest") {
    body.radius = radius;
    body.resolution = Number($("resolution").value);
    body.objective = $("objective").value;
  }
  say("planning ...");
  let r;
  try { r = await api("/api/plan", body); } catch (e) { say(e.message, true); return; }
  state.lastResult = r;
  state.lastCompare = null;
  $("panels").innerHTML = "";
  showResults([r]);
  const cusps = r.found && r.poses ? `, ${r.cusps.length} cusp${r.cusps.length === 1 ? "" : "s"}` : "";
  say(`${r.algorithm}: ${r.status.replace("_", " ")}` + (r.found ? `, cost ${fmt(r.cost, 4)}` : "") + cusps +
      (r.reason ? ` (${r.reason})` : "") + (r.notes && r.notes.length ? ` - ${r.notes.join("; ")}` : ""));
  animate(r);
}

// ------------------------------------------------------------------ animation
function animate(r) {
  const g = state.grid;
  const order = r.expansion_order || [];
  const family = (state.planners.find(p => p.name === r.algorithm) || {}).family;
  const withOpen = family === "graph";
  const conn = Number($("connectivity").value), cut = $("corner-cutting").checked;
  const closed = new Map(), open = new Set();
  const a = { k: 0, paused: false, timer: null, order, closed, open };
  state.anim = a;
  state.layers = { cspace: r.cspace, closed, open: withOpen ? open : null, closedTotal: order.length };
  const poses = poseLayer(r);
  const finish = () => {
    while (a.k < order.length) stepOnce();
    if (poses) state.layers.poses = poses; else state.layers.path = r.path;
    show();
  };
  const stepOnce = () => {
    const [x, y] = order[a.k];
    const key = y * g.width + x;
    closed.set(key, a.k);
    open.delete(key);
    if (withOpen) for (const [nx, ny] of moves(g, x, y, conn, cut)) { const n = ny * g.width + nx; if (!closed.has(n)) open.add(n); }
    a.k++;
  };
  const show = () => {
    $("progress").textContent = (order.length || !r.expanded ? `expanded ${a.k} / ${order.length}` : `${r.expanded} expanded (no replay for ${r.algorithm})`) + (withOpen ? `, open ${open.size}` : "") +
      (a.k >= order.length ? (r.found ? " - path shown" : " - no path") : "");
    redraw();
  };
  const tick = () => {
    if (a.paused) return;
    const per = Math.max(1, Math.round(Number($("speed").value) * order.length / 3000));
    for (let i = 0; i < per && a.k < order.length; i++) stepOnce();
    if (a.k >= order.length) { finish(); a.timer = null; return; }
    show();
    a.timer = setTimeout(tick, 16);
  };
  a.step = () => { a.paused = true; $("pause").textContent = "Play"; if (a.k < order.length) { stepOnce(); show(); } if (a.k >= order.length) finish(); };
  a.finish = () => { a.paused = true; finish(); };
  a.toggle = () => { a.paused = !a.paused; $("pause").textContent = a.paused ? "Play" : "Pause"; if (!a.paused) tick(); };
  $("pause").textContent = "Pause";
  if (!order.length) { finish(); return; }
  tick();
}

function stopAnimation() {
  if (state.anim && state.anim.timer) clearTimeout(state.anim.timer);
  state.anim = null;
}

// ------------------------------------------------------------------ compare
async function compare() {
  stopDrive();
  stopAnimation();
  const chosen = [...document.querySelectorAll("#compare-list input:checked")].map(i => i.value);
  say("comparing ...");
  let d;
  const body = { ...problem(), algorithms: chosen, record: true };
  if (chosen.some(isPose)) Object.assign(body, poseFields());  // the grid planners ignore them
  try { d = await api("/api/compare", body); } catch (e) { say(e.message, true); return; }
  state.lastCompare = d;
  state.lastResult = null;
  showResults(d.results);
  const panels = $("panels");
  panels.innerHTML = "";
  const g = state.grid;
  for (const r of d.results) {
    const div = document.createElement("div");
    div.className = "panel";
    div.dataset.algorithm = r.algorithm;
    const c = document.createElement("canvas");
    const p = new Painter(c, 220, 160);
    p.fit(g);
    const closed = new Map();
    (r.expansion_order || []).forEach(([x, y], i) => closed.set(y * g.width + x, i));
    const poses = poseLayer(r);
    p.draw(g, { closed, closedTotal: closed.size, path: poses ? null : r.path, poses });
    div.appendChild(c);
    const cap = document.createElement("div");
    cap.textContent = `${r.algorithm}: ${r.found ? "cost " + fmt(r.cost, 3) : r.status}, ${r.expanded} expanded`;
    div.appendChild(cap);
    panels.appendChild(div);
  }
  state.layers = {};
  redraw();
  say(`${d.results.length} planners compared`);
}

// ------------------------------------------------------------------ the robot
async function startDrive() {
  stopAnimation();
  stopDrive();
  const g = state.grid;
  // cells of the loaded world's truth that its map lacks: obstacles the robot must find
  const hidden = [];
  if (state.truth) state.truth.forEach((row, y) => { for (let x = 0; x < row.length && x < g.width; x++) if (row[x] === "#" && !g.blocked(x, y)) hidden.push([x, y]); });
  const body = {
    grid: g.rows(), start: g.start, goal: g.goal, hidden,
    resolution: Number($("resolution").value) || 0.1, controller: $("controller").value,
    planner: $("drive-planner").value, seed: 0,
  };
  const r = Number($("radius").value);
  if (r > 0) body.radius = r;
  let s;
  try { s = await api("/api/simulate", body); } catch (e) { say(e.message, true); return; }
  state.drive = { id: s.session, pending: [], timer: null, radius: s.radius_cells, trail: [], known: new Map(), plan: null, done: false, last: s };
  state.layers = { truth: state.truth };
  showFrame(s);
  $("drive-status").textContent = `driving: ${s.controller} + ${s.planner}, radius ${fmt(s.radius, 3)} m`;
  const loop = async () => {
    const d = state.drive;
    if (!d) return;
    const changes = d.pending.splice(0);
    let r;
    try { r = await api(`/api/simulate/${d.id}/step`, { steps: 3, changes }); } catch (e) { say(e.message, true); stopDrive(); return; }
    if (state.drive !== d) return;
    showFrame(r);
    if (r.done) {
      $("drive-status").textContent = `${r.reason} after ${fmt(r.time_s, 1)} s, ${fmt(r.path_length_m, 2)} m, ${r.replans} re-plans, ${r.collisions} collisions`;
      d.done = true;
      state.lastDrive = { ...r, trail: d.trail };
      state.drive = null;
      return;
    }
    d.timer = setTimeout(loop, 30);
  };
  loop();
}

function showFrame(s) {
  const d = state.drive;
  if (!d) return;
  for (const f of s.frames) d.trail.push([f.x, f.y]);
  for (const [x, y, b] of s.known_changes || []) d.known.set(y * state.grid.width + x, b);
  if ("plan" in s) d.plan = s.plan;
  const f = s.frames[s.frames.length - 1];
  state.layers.robot = f ? { x: f.x, y: f.y, theta: f.theta, radius: d.radius } : state.layers.robot;
  state.layers.plan = d.plan;
  state.layers.trail = d.trail;
  state.layers.known = d.known;
  state.layers.scan = s.scan || null;
  d.last = s;
  if (f) $("progress").textContent = `t = ${fmt(f.t, 1)} s, v = ${fmt(f.v, 2)} m/s`;
  for (const e of s.events || []) if (e.kind !== "replan") say(`t = ${fmt(e.t, 1)} s: ${e.kind}${e.note ? ": " + e.note : ""}`, e.kind === "collision");
  redraw();
}

function stopDrive() {
  const d = state.drive;
  if (!d) return;
  if (d.timer) clearTimeout(d.timer);
  state.drive = null;
  fetch(`/api/simulate/${d.id}`, { method: "DELETE" }).catch(() => {});
  $("drive-status").textContent = "stopped";
}

// ------------------------------------------------------------------ maps
async function loadMap(name) {
  if (!name) { state.truth = null; setGrid(new Grid(Number($("new-w").value), Number($("new-h").value))); return; }
  let m;
  try { m = await api(`/api/maps/${encodeURIComponent(name)}`); } catch (e) { say(e.message, true); return; }
  const g = Grid.fromRows(m.grid);
  if (m.start) g.start = m.start;
  if (m.goal) g.goal = m.goal;
  setGrid(g);
  state.truth = m.truth || null;
  if (state.truth) { state.layers.truth = state.truth; redraw(); }
  if (m.resolution) $("resolution").value = m.resolution;
  if (m.radius) $("radius").value = m.radius;
  if (m.model) {
    $("diagonal-cost").value = m.model.diagonal_cost;
    $("corner-cutting").checked = m.model.corner_cutting;
  }
  say(m.title);
}

async function upload(file) {
  const form = new FormData();
  form.append("file", file);
  const resp = await fetch("/api/upload", { method: "POST", body: form });
  const data = await resp.json().catch(() => ({}));
  if (!resp.ok) { say((data.detail || []).map?.(e => e.msg).join("; ") || resp.statusText, true); return; }
  const g = Grid.fromRows(data.grid);
  const firstFree = () => { for (let i = 0; i < g.cells.length; i++) if (!g.cells[i]) return [i % g.width, Math.floor(i / g.width)]; return [0, 0]; };
  const lastFree = () => { for (let i = g.cells.length - 1; i >= 0; i--) if (!g.cells[i]) return [i % g.width, Math.floor(i / g.width)]; return [0, 0]; };
  g.start = data.start || firstFree();
  g.goal = data.goal || lastFree();
  setGrid(g);
  say(`${data.name}: ${data.width}x${data.height}`);
}

// ------------------------------------------------------------------ start-up
async function init() {
  const canvas = $("grid");
  canvas.addEventListener("mousedown", onDown);
  canvas.addEventListener("mousemove", onMove);
  window.addEventListener("mouseup", onUp);
  canvas.addEventListener("contextmenu", e => e.preventDefault());
  $("run").addEventListener("click", run);
  $("compare").addEventListener("click", compare);
  $("pause").addEventListener("click", () => state.anim && state.anim.toggle());
  $("step").addEventListener("click", () => state.anim && state.anim.step());
  $("finish").addEventListener("click", () => state.anim && state.anim.finish());
  $("new-map").addEventListener("click", () => { $("map-select").value = ""; loadMap(""); });
  $("clear").addEventListener("click", () => { state.grid.cells.fill(0); state.layers = {}; redraw(); });
  $("map-select").addEventListener("change", e => loadMap(e.target.value));
  $("upload").addEventListener("change", e => { state.truth = null; if (e.target.files[0]) upload(e.target.files[0]); });
  $("drive-start").addEventListener("click", startDrive);
  $("drive-stop").addEventListener("click", stopDrive);
  state.dials = [dial("start-dial", "start-heading"), dial("goal-dial", "goal-heading")];
  for (const id of ["start-heading", "goal-heading", "goal-any", "footprint", "kinematics", "turn-radius"]) $(id).addEventListener("input", poseInputChanged);
  $("goal-any").addEventListener("change", updatePoseBar);
  $("algorithm").addEventListener("change", updatePoseBar);
  $("compare-list").addEventListener("change", updatePoseBar);
  setGrid(state.grid);
  try {
    state.planners = await api("/api/planners");
    const sel = $("algorithm"), list = $("compare-list");
    for (const p of state.planners) {
      const o = document.createElement("option");
      o.value = o.textContent = p.name;
      if (p.name === "astar") o.selected = true;
      sel.appendChild(o);
      const l = document.createElement("label");
      l.innerHTML = `<input type="checkbox" value="${p.name}"${["bfs", "dijkstra", "greedy", "astar", "jps", "theta-star"].includes(p.name) ? " checked" : ""}> ${p.name}`;
      list.appendChild(l);
    }
    const dp = $("drive-planner");
    dp.innerHTML = "";
    for (const name of [...state.planners.map(p => p.name), "none"]) {
      const o = document.createElement("option");
      o.value = o.textContent = name;
      if (name === "astar") o.selected = true;
      dp.appendChild(o);
    }
    const ctrls = await api("/api/controllers");
    const cs = $("controller");
    cs.innerHTML = "";
    for (const c of ctrls) {
      const o = document.createElement("option");
      o.value = o.textContent = c.name;
      o.title = c.summary;
      cs.appendChild(o);
    }
    const maps = await api("/api/maps");
    for (const m of maps) {
      const o = document.createElement("option");
      o.value = m.name;
      o.textContent = `${m.name} (${m.width}x${m.height})`;
      $("map-select").appendChild(o);
    }
    updatePoseBar();
    document.body.dataset.ready = "1";
    say("ready");
  } catch (e) { say(e.message, true); }
}

init();
