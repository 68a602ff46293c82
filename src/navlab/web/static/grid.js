// The map as the page holds it, and its drawing on a canvas.
// Cells are (x, y) = (column, row), 0-based from the top-left, as everywhere in navlab.

export const COLORS = {
  free: "#f7f7f7", wall: "#262626", truth: "#b03a2e", closed: "#6baed6",
  closedLate: "#08519c", open: "#fdae6b", path: "#ff6a00", start: "#1a9e3a",
  goal: "#e41a1c", inflated: "#f2b8b8", grid: "#e2e2e2", robot: "#1f77b4",
  scan: "#17becf", plan: "#ff7f0e", known: "#8e44ad", trail: "#1f77b4",
  footprint: "#2f4a6b", reverse: "#8e3ab0", cusp: "#ffffff",
};

// A footprint's text (disc:R, rect:LENGTH,WIDTH[,X_OFFSET], polygon:X1,Y1;X2,Y2;...) as
// {kind, radius, vertices} in the robot's frame (cells, x forward, y left), as
// navlab.geometry.footprint.Footprint reads it; null when it does not read. Only for
// the preview before a plan: a plan's answer gives the server's own (footprint_shape).
export function parseFootprint(text) {
  const m = /^\s*(disc|rect|polygon)\s*:(.*)$/i.exec(text || "");
  if (!m) return null;
  const kind = m[1].toLowerCase(), body = m[2];
  const nums = (t) => { const v = t.split(",").map(Number); return v.every(Number.isFinite) && t.trim() !== "" ? v : null; };
  if (kind === "disc") { const v = nums(body); return v && v.length === 1 && v[0] >= 0 ? { kind, radius: v[0], vertices: [] } : null; }
  if (kind === "rect") {
    const v = nums(body);
    if (!v || (v.length !== 2 && v.length !== 3) || !(v[0] > 0 && v[1] > 0)) return null;
    const [l, w, off = 0] = v, a = l / 2, b = w / 2;
    return { kind, radius: 0, vertices: [[off + a, -b], [off + a, b], [off - a, b], [off - a, -b]] };
  }
  const corners = body.split(";").filter(c => c.trim()).map(nums);
  if (corners.length < 3 || corners.some(c => !c || c.length !== 2)) return null;
  return { kind, radius: 0, vertices: corners };
}

export class Grid {
  constructor(width, height) {
    this.width = width;
    this.height = height;
    this.cells = new Uint8Array(width * height);  // 1 = blocked
    this.start = [0, 0];
    this.goal = [width - 1, height - 1];
  }

  static fromRows(rows) {
    const g = new Grid(rows[0].length, rows.length);
    rows.forEach((r, y) => { for (let x = 0; x < r.length; x++) g.cells[y * g.width + x] = r[x] === "#" ? 1 : 0; });
    return g;
  }

  rows() {
    const out = [];
    for (let y = 0; y < this.height; y++) {
      let s = "";
      for (let x = 0; x < this.width; x++) s += this.cells[y * this.width + x] ? "#" : ".";
      out.push(s);
    }
    return out;
  }

  inside(x, y) { return x >= 0 && y >= 0 && x < this.width && y < this.height; }
  blocked(x, y) { return !this.inside(x, y) || this.cells[y * this.width + x] === 1; }
  set(x, y, v) {
    if (!this.inside(x, y)) return false;
    if ((x === this.start[0] && y === this.start[1]) || (x === this.goal[0] && y === this.goal[1])) return false;
    const i = y * this.width + x;
    if (this.cells[i] === v) return false;
    this.cells[i] = v;
    return true;
  }
}

// The open set as a graph search builds it: every move the model allows from an
// expanded cell puts its neighbour on the frontier (exact for BFS, DFS, Dijkstra,
// greedy and A*, which generate every neighbour of the cell they expand).
export function moves(grid, x, y, connectivity, cornerCutting) {
  const out = [];
  const dirs = [[1, 0], [-1, 0], [0, 1], [0, -1]];
  for (const [dx, dy] of dirs) if (!grid.blocked(x + dx, y + dy)) out.push([x + dx, y + dy]);
  if (connectivity === 8) {
    for (const [dx, dy] of [[1, 1], [1, -1], [-1, 1], [-1, -1]]) {
      if (grid.blocked(x + dx, y + dy)) continue;
      const a = grid.blocked(x + dx, y), b = grid.blocked(x, y + dy);
      if (!cornerCutting && (a || b)) continue;
      if (cornerCutting && a && b) continue;
      out.push([x + dx, y + dy]);
    }
  }
  return out;
}

export class Painter {
  constructor(canvas, maxW = 820, maxH = 560) {
    this.canvas = canvas;
    this.ctx = canvas.getContext("2d");
    this.maxW = maxW;
    this.maxH = maxH;
    this.size = 10;
  }

  fit(grid) {
    this.size = Math.max(2, Math.floor(Math.min(this.maxW / grid.width, this.maxH / grid.height)));
    this.canvas.width = grid.width * this.size;
    this.canvas.height = grid.height * this.size;
  }

  cellAt(event) {
    const r = this.canvas.getBoundingClientRect();
    const sx = this.canvas.width / r.width, sy = this.canvas.height / r.height;
    return [Math.floor((event.clientX - r.left) * sx / this.size),
            Math.floor((event.clientY - r.top) * sy / this.size)];
  }

  // layers: {cspace, closed (Map cell -> rank), open (Set), path, truth, robot, plan, scan,
  //          known (Map cell -> 1/0: what the robot's map learned), trail,
  //          poses: an (x, y, theta) result, see drawPoses; posePreview: {shape, start, goal}}
  draw(grid, layers = {}) {
    this.drawn = { outlines: 0, forward: 0, reverse: 0, cusps: 0, arrows: 0 };
    const { ctx, size } = this;
    ctx.fillStyle = COLORS.free;
    ctx.fillRect(0, 0, this.canvas.width, this.canvas.height);
    const fill = (x, y, c) => { ctx.fillStyle = c; ctx.fillRect(x * size, y * size, size, size); };
    if (layers.cspace) {
      layers.cspace.forEach((row, y) => { for (let x = 0; x < row.length; x++) if (row[x] === "+") fill(x, y, COLORS.inflated); });
    }
    if (layers.closed) {
      const n = Math.max(1, layers.closedTotal || layers.closed.size);
      for (const [key, rank] of layers.closed) {
        const x = key % grid.width, y = (key - x) / grid.width;
        fill(x, y, mix(COLORS.closed, COLORS.closedLate, rank / n));
      }
    }
    if (layers.open) for (const key of layers.open) { const x = key % grid.width; fill(x, (key - x) / grid.width, COLORS.open); }
    for (let y = 0; y < grid.height; y++) for (let x = 0; x < grid.width; x++) if (grid.cells[y * grid.width + x]) fill(x, y, COLORS.wall);
    if (layers.truth) {
      layers.truth.forEach((row, y) => { for (let x = 0; x < row.length; x++) if (row[x] === "#" && !grid.cells[y * grid.width + x]) fill(x, y, COLORS.truth); });
    }
    if (layers.known) {
      for (const [key, b] of layers.known) {
        if (!b) continue;
        const x = key % grid.width, y = (key - x) / grid.width;
        ctx.globalAlpha = 0.55; fill(x, y, COLORS.known); ctx.globalAlpha = 1;
      }
    }
    if (size >= 8) {
      ctx.strokeStyle = COLORS.grid; ctx.lineWidth = 1; ctx.beginPath();
      for (let x = 0; x <= grid.width; x++) { ctx.moveTo(x * size + 0.5, 0); ctx.lineTo(x * size + 0.5, grid.height * size); }
      for (let y = 0; y <= grid.height; y++) { ctx.moveTo(0, y * size + 0.5); ctx.lineTo(grid.width * size, y * size + 0.5); }
      ctx.stroke();
    }
    if (layers.plan) this.polyline(layers.plan, COLORS.plan, Math.max(1.5, size / 5), [size / 2, size / 3]);
    if (layers.path) this.polyline(layers.path, COLORS.path, Math.max(2, size / 3));
    if (layers.trail) this.polyline(layers.trail, COLORS.trail, Math.max(1, size / 6));
    if (layers.scan) {
      ctx.fillStyle = COLORS.scan;
      for (const [x, y] of layers.scan) ctx.fillRect((x + 0.5) * size - 1.5, (y + 0.5) * size - 1.5, 3, 3);
    }
    const poses = layers.poses || layers.posePreview;
    if (poses) this.drawPoses(poses);
    this.marker(grid.start, COLORS.start);
    this.marker(grid.goal, COLORS.goal);
    if (poses) this.headings(poses);
    if (layers.robot) {
      const { x, y, theta, radius } = layers.robot;
      ctx.fillStyle = COLORS.robot; ctx.globalAlpha = 0.6;
      ctx.beginPath(); ctx.arc((x + 0.5) * size, (y + 0.5) * size, radius * size, 0, 2 * Math.PI); ctx.fill();
      ctx.globalAlpha = 1; ctx.strokeStyle = "black"; ctx.lineWidth = 2; ctx.beginPath();
      ctx.moveTo((x + 0.5) * size, (y + 0.5) * size);
      ctx.lineTo((x + 0.5 + radius * Math.cos(theta)) * size, (y + 0.5 + radius * Math.sin(theta)) * size);
      ctx.stroke();
    }
  }

  polyline(points, color, width, dash = []) {
    if (!points || points.length < 2) return;
    const { ctx, size } = this;
    ctx.strokeStyle = color; ctx.lineWidth = width; ctx.lineJoin = "round"; ctx.setLineDash(dash);
    ctx.beginPath();
    points.forEach(([x, y], i) => { const px = (x + 0.5) * size, py = (y + 0.5) * size; if (i) ctx.lineTo(px, py); else ctx.moveTo(px, py); });
    ctx.stroke(); ctx.setLineDash([]);
  }

  // An (x, y, theta) result: {poses [[x, y, theta]], directions [+1/-1], cusps [i],
  // shape {kind, radius, vertices} (robot frame, cells), outlines [i], start, goal}.
  // Outlines faint at `outlines`, the start's green and the goal's red; the parts driven
  // forward solid in the path colour, those in reverse dashed purple; a white diamond
  // at each cusp. Without poses (nothing found, or a preview), the start's and goal's
  // footprints. Theta is counter-clockwise as drawn: the row axis points down.
  drawPoses(r) {
    const { ctx, size } = this;
    const poses = r.poses || [];
    const n = poses.length;
    const shape = r.shape && !(r.shape.kind === "disc" && !(r.shape.radius > 0)) ? r.shape : null;
    const ends = n ? [[poses[0], "start"], [poses[n - 1], "goal"]] : [[r.start, "start"], [r.goal, "goal"]];
    if (shape) {
      for (const i of r.outlines || []) {
        if (i === 0 || i === n - 1 || !poses[i]) continue;
        this.outline(shape, poses[i], COLORS.footprint, 0.07, 0.45, 1);
      }
      for (const [p, role] of ends) if (p && p[2] !== null && p[2] !== undefined) this.outline(shape, p, role === "start" ? COLORS.start : COLORS.goal, 0.22, 0.95, 1.6);
    }
    if (n > 1) {
      const dirs = r.directions && r.directions.length === n ? r.directions : poses.map(() => 1);
      const cusps = (r.cusps || []).filter(c => c > 0 && c < n - 1);
      const cuts = [0, ...cusps, n - 1];
      const w = Math.max(2, size / 3);
      for (let k = 0; k + 1 < cuts.length; k++) {
        const a = cuts[k], b = cuts[k + 1];
        if (b <= a) continue;
        const forward = dirs[b] >= 0;
        this.polyline(poses.slice(a, b + 1), forward ? COLORS.path : COLORS.reverse, w, forward ? [] : [Math.max(4, size * 0.6), Math.max(3, size * 0.4)]);
        this.drawn[forward ? "forward" : "reverse"]++;
      }
      for (const c of cusps) {
        const px = (poses[c][0] + 0.5) * size, py = (poses[c][1] + 0.5) * size, d = Math.max(4, size * 0.45);
        ctx.fillStyle = COLORS.cusp; ctx.strokeStyle = "black"; ctx.lineWidth = 1;
        ctx.beginPath(); ctx.moveTo(px, py - d); ctx.lineTo(px + d, py); ctx.lineTo(px, py + d); ctx.lineTo(px - d, py); ctx.closePath();
        ctx.fill(); ctx.stroke();
        this.drawn.cusps++;
      }
    }
  }

  // The footprint at pose (x, y, theta), filled with `alpha` and edged with `edgeAlpha`.
  outline(shape, [x, y, th], color, alpha, edgeAlpha, width) {
    const { ctx, size } = this;
    const px = (x + 0.5) * size, py = (y + 0.5) * size;
    ctx.beginPath();
    if (shape.kind === "disc") ctx.arc(px, py, shape.radius * size, 0, 2 * Math.PI);
    else {
      const c = Math.cos(th), s = Math.sin(th);
      shape.vertices.forEach(([vx, vy], i) => {
        const qx = px + (c * vx - s * vy) * size, qy = py - (s * vx + c * vy) * size;
        if (i) ctx.lineTo(qx, qy); else ctx.moveTo(qx, qy);
      });
      ctx.closePath();
    }
    ctx.fillStyle = color; ctx.globalAlpha = alpha; ctx.fill();
    ctx.strokeStyle = color; ctx.globalAlpha = edgeAlpha; ctx.lineWidth = width; ctx.stroke();
    ctx.globalAlpha = 1;
    this.drawn.outlines++;
  }

  // Heading arrows at the start (green) and the goal (red), past the footprint's nose.
  headings(r) {
    const { ctx, size } = this;
    const poses = r.poses || [];
    const n = poses.length;
    const shape = r.shape;
    const nose = !shape ? 0 : shape.kind === "disc" ? shape.radius : Math.max(0, ...shape.vertices.map(v => v[0]));
    const len = (nose + 1.5) * size;
    const ends = n ? [[poses[0], COLORS.start], [poses[n - 1], COLORS.goal]] : [[r.start, COLORS.start], [r.goal, COLORS.goal]];
    for (const [p, color] of ends) {
      if (!p || p[2] === null || p[2] === undefined) continue;
      const x0 = (p[0] + 0.5) * size, y0 = (p[1] + 0.5) * size;
      const dx = Math.cos(p[2]), dy = -Math.sin(p[2]);
      const x1 = x0 + dx * len, y1 = y0 + dy * len, h = Math.max(6, size * 0.7);
      ctx.strokeStyle = color; ctx.fillStyle = color; ctx.lineWidth = Math.max(2, size / 5);
      ctx.beginPath(); ctx.moveTo(x0, y0); ctx.lineTo(x1 - dx * h * 0.8, y1 - dy * h * 0.8); ctx.stroke();
      ctx.beginPath(); ctx.moveTo(x1, y1);
      ctx.lineTo(x1 - dx * h - dy * h * 0.5, y1 - dy * h + dx * h * 0.5);
      ctx.lineTo(x1 - dx * h + dy * h * 0.5, y1 - dy * h - dx * h * 0.5);
      ctx.closePath(); ctx.fill();
      this.drawn.arrows++;
    }
  }

  marker([x, y], color) {
    const { ctx, size } = this;
    ctx.fillStyle = color; ctx.strokeStyle = "black"; ctx.lineWidth = 1;
    ctx.beginPath(); ctx.arc((x + 0.5) * size, (y + 0.5) * size, Math.max(3, size * 0.42), 0, 2 * Math.PI);
    ctx.fill(); ctx.stroke();
  }
}

function mix(a, b, t) {
  const pa = [1, 3, 5].map(i => parseInt(a.slice(i, i + 2), 16));
  const pb = [1, 3, 5].map(i => parseInt(b.slice(i, i + 2), 16));
  return "rgb(" + pa.map((v, i) => Math.round(v + (pb[i] - v) * t)).join(",") + ")";
}
