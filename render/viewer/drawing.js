/* multinav viewer, the drawing: the arena on one canvas, in batches of one path per colour group,
 * so 1000 robots stay smooth; the view (fit, zoom, pan) that maps arena metres to the screen; the
 * trails, kept in an off-screen canvas. The marks are functions of `p` = {ctx, view, model, state}.
 * createDrawing's draw() renders the state as it is and then calls onDrawn(). */
'use strict';
/* exported createDrawing */
/* global sampleInto */

// Trail dash patterns [px] of the plot's line styles: solid, dashed, dotted.
const TRAIL_DASHES = [[], [7, 5], [2, 4]];
// Contacts flash from 1 s before to 1 s after their time, as in the frames.
const CONTACT_WINDOW_S = 1;

/** A pale tint of a #rrggbb colour (towards white), for trails. */
function tint(hex, towardsWhite) {
  const channel = (k) => {
    const v = parseInt(hex.slice(1 + 2 * k, 3 + 2 * k), 16);
    return Math.round(v + (255 - v) * towardsWhite);
  };
  return `rgb(${channel(0)},${channel(1)},${channel(2)})`;
}

function niceStep(minStep) {
  const p = 10 ** Math.floor(Math.log10(minStep));
  for (const m of [1, 2, 5, 10]) if (m * p >= minStep) return m * p;
  return 10 * p;
}

/** The view: which part of the arena the canvas shows (state.view), in CSS pixels, and what is
 * where on it. */
function createView(canvas, ctx, model, state) {
  const { robots } = model;
  let cssWidth = 1;
  let cssHeight = 1;

  function resize() {
    const rect = canvas.getBoundingClientRect();
    cssWidth = Math.max(1, rect.width);
    cssHeight = Math.max(1, rect.height);
    const dpr = window.devicePixelRatio || 1;
    canvas.width = Math.round(cssWidth * dpr);
    canvas.height = Math.round(cssHeight * dpr);
    ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
  }

  /** Resizes to the canvas's box and keeps the arena's centre where it was on screen. */
  function resizeKeepingCentre() {
    const before = { w: cssWidth, h: cssHeight };
    resize();
    state.view.ox += (cssWidth - before.w) / 2;
    state.view.oy += (cssHeight - before.h) / 2;
  }

  function fit() {
    const [w, h] = model.data.arena;
    const margin = 16;
    const v = state.view;
    v.scale = Math.max(1e-6, Math.min((cssWidth - 2 * margin) / w, (cssHeight - 2 * margin) / h));
    v.ox = (cssWidth - w * v.scale) / 2;
    v.oy = (cssHeight + h * v.scale) / 2;
  }

  const sx = (x) => state.view.ox + x * state.view.scale;
  const sy = (y) => state.view.oy - y * state.view.scale;

  function zoomAt(px, py, factor) {
    const v = state.view;
    const wx = (px - v.ox) / v.scale;
    const wy = (v.oy - py) / v.scale;
    v.scale = Math.min(Math.max(v.scale * factor, 0.05), 5000);
    v.ox = px - wx * v.scale;
    v.oy = py + wy * v.scale;
  }

  // Each robot at its own radius (robots of a mixed fleet differ in size).
  const robotRadiusPx = (r) => Math.max(3, r.model.radius_m * state.view.scale);
  // For what all robots share (one stroke width, one font): the largest robot.
  const largestRadius_m = robots.reduce((m, r) => Math.max(m, r.model.radius_m), 0);
  const largestRadiusPx = () => Math.max(3, largestRadius_m * state.view.scale);

  /** Pans so robot `index` is on screen (at the current time), if it is not. */
  function ensureVisible(index) {
    const r = robots[index];
    sampleInto(r, state.t);
    const margin = 30;
    const x = sx(r.px);
    const y = sy(r.py);
    if (x >= margin && x <= cssWidth - margin && y >= margin && y <= cssHeight - margin) return;
    state.view.ox += cssWidth / 2 - x;
    state.view.oy += cssHeight / 2 - y;
  }

  /** The index of the robot drawn nearest CSS pixel (px, py), within its disk or 8 px; -1: none. */
  function robotAt(px, py) {
    let best = -1;
    let bestDistance = Infinity;
    for (const r of robots) {
      const d = Math.hypot(sx(r.px) - px, sy(r.py) - py);
      if (d <= Math.max(robotRadiusPx(r), 8) && d <= bestDistance) {
        bestDistance = d;
        best = r.index;
      }
    }
    return best;
  }

  return {
    resize, resizeKeepingCentre, fit, zoomAt, sx, sy, robotRadiusPx, largestRadiusPx, ensureVisible, robotAt,
    width: () => cssWidth,
    height: () => cssHeight,
  };
}

/** Trails are the costly part with many robots (thousands of path points, dashed), so they are
 * drawn up to the last whole second into an off-screen canvas, kept while time moves forward and
 * the view stays; only the rest, since that second, is drawn anew every frame. */
function createTrails(canvas, view, model, state) {
  const { robots, groups } = model;
  const { sx, sy } = view;
  const cache = {
    canvas: document.createElement('canvas'),
    key: '',
    upTo: -1,
    baked: new Int32Array(robots.length), // per robot: the last path sample drawn into the cache
  };
  const trailWidth = 1.6;
  const colours = robots.map((r) => tint(r.colour, 0.45));

  function bake(t) {
    const dpr = window.devicePixelRatio || 1;
    const key = [state.view.scale, state.view.ox, state.view.oy, canvas.width, canvas.height, dpr].join();
    const c = cache.canvas.getContext('2d');
    if (cache.key !== key || t < cache.upTo) {
      cache.canvas.width = canvas.width;
      cache.canvas.height = canvas.height;
      c.setTransform(dpr, 0, 0, dpr, 0, 0);
      cache.baked.fill(0);
      cache.key = key;
      cache.upTo = 0;
    }
    if (t < cache.upTo + 1) return;
    cache.upTo = Math.floor(t);
    c.lineWidth = trailWidth;
    c.lineJoin = 'round';
    c.lineCap = 'round';
    groups.forEach((members, g) => {
      c.setLineDash(TRAIL_DASHES[Math.floor(g / model.tables.palette.length)]);
      c.strokeStyle = colours[members[0].index];
      c.beginPath();
      for (const r of members) {
        let k = cache.baked[r.index];
        if (k + 1 >= r.t.length || r.t[k + 1] > cache.upTo) continue;
        c.moveTo(sx(r.x[k]), sy(r.y[k]));
        for (; k + 1 < r.t.length && r.t[k + 1] <= cache.upTo; k += 1) c.lineTo(sx(r.x[k + 1]), sy(r.y[k + 1]));
        cache.baked[r.index] = k;
      }
      c.stroke();
    });
  }

  function draw(p) {
    const { ctx } = p;
    bake(state.t);
    ctx.drawImage(cache.canvas, 0, 0, view.width(), view.height());
    ctx.lineWidth = trailWidth;
    ctx.lineCap = 'round';
    ctx.lineJoin = 'round';
    batched(p, (g, r) => {
      ctx.strokeStyle = colours[r.index];
      ctx.stroke();
    }, (r) => {
      let k = cache.baked[r.index];
      ctx.moveTo(sx(r.x[k]), sy(r.y[k]));
      for (; k + 1 < r.t.length && r.t[k + 1] <= state.t; k += 1) ctx.lineTo(sx(r.x[k + 1]), sy(r.y[k + 1]));
      ctx.lineTo(sx(r.px), sy(r.py));
    });
    ctx.lineCap = 'butt';
  }

  return { draw };
}

// ---------------------------------------------------------------------------------------
// Marks.

/** Strokes or fills one path per colour group; `add(r)` adds robot r's part of the path. */
function batched(p, style, add) {
  p.model.groups.forEach((members, g) => {
    if (!members) return;
    p.ctx.beginPath();
    for (const r of members) add(r);
    style(g, members[0]);
  });
}

/** A `style` for batched(): strokes in the group's colour. */
const strokeInColour = (p) => (g, r) => {
  p.ctx.strokeStyle = r.colour;
  p.ctx.stroke();
};

/** Adds a circle of `radius` CSS pixels around robot r (as a separate subpath). */
function addCircle(p, r, radius) {
  const { sx, sy } = p.view;
  p.ctx.moveTo(sx(r.px) + radius, sy(r.py));
  p.ctx.arc(sx(r.px), sy(r.py), radius, 0, 2 * Math.PI);
}

function drawGrid(p) {
  const { ctx, view, state, model } = p;
  const { sx, sy } = view;
  const [w, h] = model.data.arena;
  const step = state.view.scale >= 6 ? 1 : niceStep(6 / state.view.scale);
  ctx.beginPath();
  for (let x = 0; x <= w + model.eps; x += step) {
    ctx.moveTo(sx(x), sy(0));
    ctx.lineTo(sx(x), sy(h));
  }
  for (let y = 0; y <= h + model.eps; y += step) {
    ctx.moveTo(sx(0), sy(y));
    ctx.lineTo(sx(w), sy(y));
  }
  ctx.strokeStyle = '#ebebeb';
  ctx.lineWidth = 1;
  ctx.stroke();
  ctx.strokeStyle = '#777';
  ctx.lineWidth = 2.5;
  ctx.strokeRect(sx(0), sy(h), w * state.view.scale, h * state.view.scale);
}

function drawGoals(p) {
  const { sx, sy } = p.view;
  const half = Math.max(2.5, 0.25 * p.state.view.scale);
  p.ctx.lineWidth = 1.5;
  batched(p, strokeInColour(p), (r) => {
    const [gx, gy] = r.info.goal;
    p.ctx.rect(sx(gx) - half, sy(gy) - half, 2 * half, 2 * half);
  });
}

function drawRings(p) {
  const rr = p.model.data.d_min_m * p.state.view.scale;
  p.ctx.lineWidth = 1;
  p.ctx.globalAlpha = 0.3;
  batched(p, strokeInColour(p), (r) => addCircle(p, r, rr));
  p.ctx.globalAlpha = 1;
}

/** Arrows from each robot to its critical robot, shifted sideways so a conflict (two robots
 * critical to each other) shows as two parallel arrows. */
function drawCriticalArrows(p, inForce) {
  const { ctx, view, model } = p;
  const { sx, sy } = view;
  const heads = [];
  ctx.lineWidth = 1.8;
  batched(p, strokeInColour(p), (r) => {
    const d = inForce[r.index];
    if (!d || d.critical === null) return;
    const other = model.robots[model.indexById.get(d.critical)];
    if (other === r) return;
    const ax = sx(r.px);
    const ay = sy(r.py);
    const bx = sx(other.px);
    const by = sy(other.py);
    const len = Math.hypot(bx - ax, by - ay);
    const from = view.robotRadiusPx(r);
    const to = view.robotRadiusPx(other);
    if (len < from + to + 6) return;
    const ux = (bx - ax) / len;
    const uy = (by - ay) / len;
    const off = 2.5;
    const qx = bx - uy * off - ux * (to + 3);
    const qy = by + ux * off - uy * (to + 3);
    ctx.moveTo(ax - uy * off + ux * from, ay + ux * off + uy * from);
    ctx.lineTo(qx, qy);
    heads.push([r.colour, qx, qy, ux, uy]);
  });
  const ah = 8;
  const aw = 4;
  for (const [colour, qx, qy, ux, uy] of heads) {
    ctx.beginPath();
    ctx.moveTo(qx + ux * 2, qy + uy * 2);
    ctx.lineTo(qx - ux * ah - uy * aw, qy - uy * ah + ux * aw);
    ctx.lineTo(qx - ux * ah + uy * aw, qy - uy * ah - ux * aw);
    ctx.closePath();
    ctx.fillStyle = colour;
    ctx.fill();
  }
}

/** Solid black ring: role zero (keeps its plan); dashed: partial (yields); none: free. */
function drawRoles(p, inForce) {
  const { ctx, model } = p;
  const { role } = model.tables;
  ctx.lineWidth = 2;
  ctx.strokeStyle = '#000';
  for (const [code, dash] of [[role.zero, []], [role.partial, [4, 3]]]) {
    ctx.beginPath();
    for (const r of model.robots) {
      const d = inForce[r.index];
      if (d && d.role === code) addCircle(p, r, p.view.robotRadiusPx(r) + 3);
    }
    ctx.setLineDash(dash);
    ctx.stroke();
  }
  ctx.setLineDash([]);
}

function drawRobots(p) {
  const { ctx, view, model, state } = p;
  const { sx, sy } = view;
  batched(p, (g, r) => {
    ctx.fillStyle = r.colour;
    ctx.fill();
  }, (r) => addCircle(p, r, view.robotRadiusPx(r)));
  const largest = view.largestRadiusPx();
  if (largest >= 4) {
    // Heading: a white radius (screen y points down, arena y up).
    ctx.beginPath();
    for (const r of model.robots) {
      const a = (r.ph * Math.PI) / 180;
      const rp = view.robotRadiusPx(r);
      ctx.moveTo(sx(r.px), sy(r.py));
      ctx.lineTo(sx(r.px) + Math.cos(a) * rp * 0.92, sy(r.py) - Math.sin(a) * rp * 0.92);
    }
    ctx.strokeStyle = '#fff';
    ctx.lineWidth = Math.max(1.2, 0.22 * largest);
    ctx.stroke();
  }
  if (state.ids && largest >= 3) {
    ctx.fillStyle = '#222';
    ctx.font = `${Math.round(Math.min(14, Math.max(9, largest)))}px system-ui, sans-serif`;
    ctx.textBaseline = 'bottom';
    for (const r of model.robots) {
      const rp = view.robotRadiusPx(r);
      ctx.fillText(String(r.id), sx(r.px) + rp * 0.8 + 2, sy(r.py) - rp * 0.8);
    }
  }
}

/** A ring `gap` CSS pixels outside robot r's disk. */
function ringAround(p, r, gap, colour, width) {
  const { ctx, view } = p;
  ctx.beginPath();
  ctx.arc(view.sx(r.px), view.sy(r.py), view.robotRadiusPx(r) + gap, 0, 2 * Math.PI);
  ctx.strokeStyle = colour;
  ctx.lineWidth = width;
  ctx.stroke();
}

function drawCross(p, x, y, a, colour) {
  const { ctx } = p;
  const { sx, sy } = p.view;
  ctx.beginPath();
  ctx.moveTo(sx(x) - a, sy(y) - a);
  ctx.lineTo(sx(x) + a, sy(y) + a);
  ctx.moveTo(sx(x) - a, sy(y) + a);
  ctx.lineTo(sx(x) + a, sy(y) - a);
  ctx.strokeStyle = colour;
  ctx.lineWidth = 2.5;
  ctx.stroke();
}

function drawContacts(p) {
  const { ctx, model, state } = p;
  const red = model.tables.contact;
  for (const c of model.contacts) {
    const age = Math.abs(c.t - state.t);
    if (age > CONTACT_WINDOW_S) continue;
    ctx.globalAlpha = 1 - 0.8 * (age / CONTACT_WINDOW_S);
    for (const id of c.b === null ? [c.a] : [c.a, c.b]) {
      ringAround(p, model.robots[model.indexById.get(id)], 7, red, 2.5);
    }
    drawCross(p, c.x, c.y, 6, red);
  }
  ctx.globalAlpha = 1;
}

/** From its last progress on, a robot stuck at the end wears a thick purple ring, and a dashed
 * purple line joins it to each robot it is behind, which wears a thin one. */
function drawStuck(p) {
  const { ctx, view, model, state } = p;
  const colour = model.tables.stuck;
  const robotOf = (id) => model.robots[model.indexById.get(id)];
  const gap = 13;
  const blockers = new Set();
  ctx.strokeStyle = colour;
  ctx.lineWidth = 1.5;
  ctx.setLineDash([4, 3]);
  ctx.beginPath();
  for (const s of model.stuck) {
    if (state.t < s.since - model.eps) continue;
    const r = robotOf(s.id);
    for (const id of s.behind) {
      const b = robotOf(id);
      blockers.add(b);
      const ax = view.sx(r.px);
      const ay = view.sy(r.py);
      const bx = view.sx(b.px);
      const by = view.sy(b.py);
      const len = Math.hypot(bx - ax, by - ay);
      const from = view.robotRadiusPx(r) + gap;
      const to = view.robotRadiusPx(b) + gap;
      if (len <= from + to) continue;
      const ux = (bx - ax) / len;
      const uy = (by - ay) / len;
      ctx.moveTo(ax + ux * from, ay + uy * from);
      ctx.lineTo(bx - ux * to, by - uy * to);
    }
  }
  ctx.stroke();
  ctx.setLineDash([]);
  for (const b of blockers) ringAround(p, b, gap, colour, 1.5);
  for (const s of model.stuck) {
    if (state.t >= s.since - model.eps) ringAround(p, robotOf(s.id), gap, colour, 3);
  }
}

function drawHighlight(p) {
  const { ctx, view, model, state } = p;
  const h = state.highlight;
  if (!h) return;
  const red = model.tables.contact;
  const a = model.robots[model.indexById.get(h.a)];
  const b = h.b === null ? null : model.robots[model.indexById.get(h.b)];
  if (b) {
    ctx.beginPath();
    ctx.moveTo(view.sx(a.px), view.sy(a.py));
    ctx.lineTo(view.sx(b.px), view.sy(b.py));
    ctx.setLineDash([3, 3]);
    ctx.strokeStyle = red;
    ctx.lineWidth = 1.5;
    ctx.stroke();
    ctx.setLineDash([]);
    ringAround(p, b, 11, red, 3);
  }
  ringAround(p, a, 11, red, 3);
}

/** The selected robot's whole path, faint, so where it is going shows too. */
function drawSelection(p) {
  const { ctx, state } = p;
  const { sx, sy } = p.view;
  if (state.selected < 0) return;
  const r = p.model.robots[state.selected];
  ctx.beginPath();
  ctx.moveTo(sx(r.x[0]), sy(r.y[0]));
  for (let k = 1; k < r.t.length; k += 1) ctx.lineTo(sx(r.x[k]), sy(r.y[k]));
  ctx.globalAlpha = 0.35;
  ctx.strokeStyle = r.colour;
  ctx.lineWidth = 1.2;
  ctx.setLineDash([2, 3]);
  ctx.stroke();
  ctx.setLineDash([]);
  ctx.globalAlpha = 1;
}

/** The selected robot's ring, drawn over the other robots (a white halo keeps it visible). */
function drawSelectionRing(p) {
  if (p.state.selected < 0) return;
  const r = p.model.robots[p.state.selected];
  ringAround(p, r, 7, '#fff', 6);
  ringAround(p, r, 7, '#ffb000', 3.5);
}

function createDrawing(canvas, model, state, onDrawn) {
  const ctx = canvas.getContext('2d', { alpha: false });
  const view = createView(canvas, ctx, model, state);
  const trails = createTrails(canvas, view, model, state);
  const p = { ctx, view, model, state };
  const stats = { draws: 0, drawMs: 0 };

  function draw() {
    const started = performance.now();
    for (const r of model.robots) sampleInto(r, state.t);
    const inForce = model.decisionsInForce(model.intervalAt(state.t));
    ctx.fillStyle = '#fff';
    ctx.fillRect(0, 0, view.width(), view.height());
    drawGrid(p);
    drawGoals(p);
    if (state.trails) trails.draw(p);
    if (state.rings) drawRings(p);
    drawSelection(p);
    drawCriticalArrows(p, inForce);
    drawRoles(p, inForce);
    drawRobots(p);
    drawSelectionRing(p);
    drawStuck(p);
    drawContacts(p);
    drawHighlight(p);
    stats.draws += 1;
    stats.drawMs += performance.now() - started;
    onDrawn();
  }

  let drawPending = false;
  function requestDraw() {
    if (drawPending) return;
    drawPending = true;
    requestAnimationFrame(() => {
      drawPending = false;
      draw();
    });
  }

  return {
    stats,
    resize: view.resize,
    resizeKeepingCentre: view.resizeKeepingCentre,
    fit: view.fit,
    zoomAt: view.zoomAt,
    ensureVisible: view.ensureVisible,
    robotAt: view.robotAt,
    draw,
    requestDraw,
    toScreen: (x, y) => [view.sx(x), view.sy(y)],
  };
}
