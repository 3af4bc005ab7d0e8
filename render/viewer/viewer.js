/* multinav viewer: draws a run report (inlined by `multinav view` as #report-data: JSON of format
 * "multinav-viewer-data/1", see render/viewer/viewer.cpp, zlib-compressed and base64-encoded) on a
 * canvas and explains its decisions.
 * Everything is drawn on one canvas, in batches of one path per colour, so 1000 robots stay
 * smooth; the DOM holds only the side panel and the controls. */
'use strict';

/** The page's data: #report-data inflated (DecompressionStream, no network) and parsed. */
async function readData() {
  const node = document.getElementById('report-data');
  const text = node.textContent.trim();
  if (node.dataset.encoding !== 'deflate-base64') return JSON.parse(text);
  const binary = atob(text);
  const bytes = new Uint8Array(binary.length);
  for (let i = 0; i < binary.length; i += 1) bytes[i] = binary.charCodeAt(i);
  const stream = new Blob([bytes]).stream().pipeThrough(new DecompressionStream('deflate'));
  return JSON.parse(await new Response(stream).text());
}

function viewer(data) {
  // The path plot's colours (render/plot_common.cpp robot_colour: Okabe-Ito without yellow); from
  // the 8th robot on they repeat with dashed, then dotted trails, as in the plot.
  const PALETTE = ['#0072b2', '#e69f00', '#009e73', '#cc79a7', '#56b4e9', '#d55e00', '#000000'];
  const DASHES = [[], [7, 5], [2, 4]];
  const ROLES = ['free', 'zero', 'partial'];
  const SPEEDS = [0.25, 0.5, 1, 2, 4, 8, 16, 32, 64];
  const CONTACT_RED = '#dc0000';
  // Contacts flash from 1 s before to 1 s after their time, as in the frames.
  const CONTACT_WINDOW_S = 1;
  const EPS = 1e-9;

  const canvas = document.getElementById('arena');
  const ctx = canvas.getContext('2d', { alpha: false });
  const el = (id) => document.getElementById(id);

  // ---------------------------------------------------------------------------------------
  // Data, prepared once.

  function colourOf(index) {
    return PALETTE[index % PALETTE.length];
  }

  /** A pale tint of a #rrggbb colour (towards white), for trails. */
  function tint(hex, towardsWhite) {
    const channel = (k) => {
      const v = parseInt(hex.slice(1 + 2 * k, 3 + 2 * k), 16);
      return Math.round(v + (255 - v) * towardsWhite);
    };
    return `rgb(${channel(0)},${channel(1)},${channel(2)})`;
  }

  // Paths come as whole numbers of 10^-decimals units, each sample relative to the one before.
  const [timeUnit, metreUnit, degreeUnit] = data.path_decimals.map((d) => 10 ** -d);
  const robots = data.robots.map((r, index) => {
    const n = r.path.length / 4;
    const t = new Float64Array(n);
    const x = new Float64Array(n);
    const y = new Float64Array(n);
    const h = new Float64Array(n);
    const sum = [0, 0, 0, 0];
    for (let k = 0; k < n; k += 1) {
      for (let c = 0; c < 4; c += 1) sum[c] += r.path[4 * k + c];
      t[k] = sum[0] * timeUnit;
      x[k] = sum[1] * metreUnit;
      y[k] = sum[2] * metreUnit;
      h[k] = sum[3] * degreeUnit;
    }
    return {
      id: r.id, index, info: r, t, x, y, h,
      colour: colourOf(index),
      group: (index % PALETTE.length) + PALETTE.length * (Math.floor(index / PALETTE.length) % 3),
      // Position at the current time, filled by updatePositions.
      px: 0, py: 0, ph: 0, last: 0,
    };
  });
  const indexById = new Map(robots.map((r) => [r.id, r.index]));
  // Robots by colour and dash, so each drawing step is one path per group.
  const groups = new Array(PALETTE.length * DASHES.length);
  for (const r of robots) (groups[r.group] ||= []).push(r);

  // Decisions come as one array per field; role 0 free, 1 zero, 2 partial.
  const columns = data.decisions;
  const decisions = columns.robot.map((robot, i) => ({
    interval: columns.interval[i], round: columns.round[i], robot, critical: columns.critical[i],
    distance: columns.distance_m[i], angle: columns.angle_deg[i], deviation: columns.deviation_deg[i],
    accel: columns.accel[i], role: columns.role[i],
  }));
  const decisionsByRobot = new Map(robots.map((r) => [r.id, []]));
  const decisionsByInterval = new Map();
  for (const d of decisions) {
    decisionsByRobot.get(d.robot).push(d);
    if (!decisionsByInterval.has(d.interval)) decisionsByInterval.set(d.interval, []);
    decisionsByInterval.get(d.interval).push(d);
  }
  // The decision in force per robot index for an interval: its last round wins (re-picks), as in
  // the frames. Built when first needed and kept.
  const inForceCache = new Map();
  function decisionsInForce(interval) {
    let table = inForceCache.get(interval);
    if (table) return table;
    table = new Array(robots.length).fill(null);
    for (const d of decisionsByInterval.get(interval) || []) {
      const i = indexById.get(d.robot);
      if (!table[i] || d.round >= table[i].round) table[i] = d;
    }
    inForceCache.set(interval, table);
    return table;
  }

  const contacts = data.contacts.map((c) => ({ t: c[0], a: c[1], b: c[2], x: c[3], y: c[4] }));
  const closest = data.closest_approach
    ? {
      t: data.closest_approach[0], a: data.closest_approach[1], b: data.closest_approach[2],
      x: data.closest_approach[3], y: data.closest_approach[4],
    }
    : null;
  const endTime = Math.max(data.end_time_s, 0);
  const dt = data.dt_s;

  // ---------------------------------------------------------------------------------------
  // State. Everything the page shows follows from it; draw() is called when it changes.

  const state = {
    t: 0,
    playing: false,
    speed: 1,
    selected: -1, // robot index
    highlight: null, // {a, b, x, y, t}: a contact or the closest approach, clicked in the list
    trails: true,
    rings: false,
    ids: robots.length <= 200,
    view: { scale: 1, ox: 0, oy: 0 }, // screen = (ox + x scale, oy - y scale), CSS pixels
  };
  const stats = { draws: 0, drawMs: 0 };

  const intervalAt = (t) => Math.max(0, Math.floor(t / dt + EPS));

  /** Linear interpolation of robot r at time t (headings the short way round), cached cursor. */
  function sampleInto(r, t) {
    const n = r.t.length;
    if (t <= r.t[0] || n === 1) {
      r.px = r.x[0]; r.py = r.y[0]; r.ph = r.h[0]; r.last = 0;
      return;
    }
    if (t >= r.t[n - 1]) {
      r.px = r.x[n - 1]; r.py = r.y[n - 1]; r.ph = r.h[n - 1]; r.last = n - 1;
      return;
    }
    let k = r.last;
    if (!(r.t[k] <= t && t < r.t[k + 1])) {
      // Binary search for the segment [t_k, t_k+1) holding t.
      let lo = 0;
      let hi = n - 1;
      while (hi - lo > 1) {
        const mid = (lo + hi) >> 1;
        if (r.t[mid] <= t) lo = mid; else hi = mid;
      }
      k = lo;
    }
    r.last = k;
    const f = (t - r.t[k]) / (r.t[k + 1] - r.t[k]);
    r.px = r.x[k] + f * (r.x[k + 1] - r.x[k]);
    r.py = r.y[k] + f * (r.y[k + 1] - r.y[k]);
    let dh = (r.h[k + 1] - r.h[k]) % 360;
    if (dh > 180) dh -= 360; else if (dh < -180) dh += 360;
    r.ph = r.h[k] + f * dh;
  }

  function updatePositions() {
    for (const r of robots) sampleInto(r, state.t);
  }

  // ---------------------------------------------------------------------------------------
  // View: fit, zoom, pan.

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

  function fit() {
    const [w, h] = data.arena;
    const margin = 16;
    const v = state.view;
    v.scale = Math.max(1e-6, Math.min((cssWidth - 2 * margin) / w, (cssHeight - 2 * margin) / h));
    v.ox = (cssWidth - w * v.scale) / 2;
    v.oy = (cssHeight + h * v.scale) / 2;
  }

  const sx = (x) => state.view.ox + x * state.view.scale;
  const sy = (y) => state.view.oy - y * state.view.scale;
  const worldX = (px) => (px - state.view.ox) / state.view.scale;
  const worldY = (py) => (state.view.oy - py) / state.view.scale;

  function zoomAt(px, py, factor) {
    const v = state.view;
    const wx = worldX(px);
    const wy = worldY(py);
    v.scale = Math.min(Math.max(v.scale * factor, 0.05), 5000);
    v.ox = px - wx * v.scale;
    v.oy = py + wy * v.scale;
  }

  // ---------------------------------------------------------------------------------------
  // Drawing.

  function niceStep(minStep) {
    const p = 10 ** Math.floor(Math.log10(minStep));
    for (const m of [1, 2, 5, 10]) if (m * p >= minStep) return m * p;
    return 10 * p;
  }

  function drawGrid() {
    const [w, h] = data.arena;
    const step = state.view.scale >= 6 ? 1 : niceStep(6 / state.view.scale);
    ctx.beginPath();
    for (let x = 0; x <= w + EPS; x += step) {
      ctx.moveTo(sx(x), sy(0));
      ctx.lineTo(sx(x), sy(h));
    }
    for (let y = 0; y <= h + EPS; y += step) {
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

  /** Strokes or fills one path per colour group; `add(r)` adds robot r's part of the path. */
  function batched(style, add) {
    groups.forEach((members, g) => {
      if (!members) return;
      ctx.beginPath();
      for (const r of members) add(r);
      style(g, members[0]);
    });
  }

  // Trails are the costly part with many robots (thousands of path points, dashed), so they are
  // drawn up to the last whole second into an off-screen canvas, kept while time moves forward and
  // the view stays; only the rest, since that second, is drawn anew every frame.
  const trailCache = {
    canvas: document.createElement('canvas'),
    key: '',
    upTo: -1,
    baked: new Int32Array(robots.length), // per robot: the last path sample drawn into the cache
  };
  const trailWidth = 1.6;
  const trailColours = robots.map((r) => tint(r.colour, 0.45));

  function bakeTrails(t) {
    const cache = trailCache;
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
      c.setLineDash(DASHES[Math.floor(g / PALETTE.length)]);
      c.strokeStyle = trailColours[members[0].index];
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

  function drawTrails() {
    bakeTrails(state.t);
    ctx.drawImage(trailCache.canvas, 0, 0, cssWidth, cssHeight);
    ctx.lineWidth = trailWidth;
    ctx.lineCap = 'round';
    ctx.lineJoin = 'round';
    batched((g, r) => {
      ctx.strokeStyle = trailColours[r.index];
      ctx.stroke();
    }, (r) => {
      let k = trailCache.baked[r.index];
      ctx.moveTo(sx(r.x[k]), sy(r.y[k]));
      for (; k + 1 < r.t.length && r.t[k + 1] <= state.t; k += 1) ctx.lineTo(sx(r.x[k + 1]), sy(r.y[k + 1]));
      ctx.lineTo(sx(r.px), sy(r.py));
    });
    ctx.lineCap = 'butt';
  }

  function drawGoals() {
    const half = Math.max(2.5, 0.25 * state.view.scale);
    ctx.lineWidth = 1.5;
    batched((g, r) => {
      ctx.strokeStyle = r.colour;
      ctx.stroke();
    }, (r) => {
      const [gx, gy] = r.info.goal;
      ctx.rect(sx(gx) - half, sy(gy) - half, 2 * half, 2 * half);
    });
  }

  function robotRadiusPx() {
    return Math.max(3, data.radius_m * state.view.scale);
  }

  function drawRings() {
    const rr = data.d_min_m * state.view.scale;
    ctx.lineWidth = 1;
    ctx.globalAlpha = 0.3;
    batched((g, r) => {
      ctx.strokeStyle = r.colour;
      ctx.stroke();
    }, (r) => {
      ctx.moveTo(sx(r.px) + rr, sy(r.py));
      ctx.arc(sx(r.px), sy(r.py), rr, 0, 2 * Math.PI);
    });
    ctx.globalAlpha = 1;
  }

  /** Arrows from each robot to its critical robot, shifted sideways so a conflict (two robots
   * critical to each other) shows as two parallel arrows. */
  function drawCriticalArrows(inForce) {
    const rp = robotRadiusPx();
    const heads = [];
    ctx.lineWidth = 1.8;
    batched((g, r) => {
      ctx.strokeStyle = r.colour;
      ctx.stroke();
    }, (r) => {
      const d = inForce[r.index];
      if (!d || d.critical === null) return;
      const other = robots[indexById.get(d.critical)];
      if (other === r) return;
      const ax = sx(r.px);
      const ay = sy(r.py);
      const bx = sx(other.px);
      const by = sy(other.py);
      const len = Math.hypot(bx - ax, by - ay);
      if (len < 2 * rp + 6) return;
      const ux = (bx - ax) / len;
      const uy = (by - ay) / len;
      const off = 2.5;
      const px = ax - uy * off + ux * rp;
      const py = ay + ux * off + uy * rp;
      const qx = bx - uy * off - ux * (rp + 3);
      const qy = by + ux * off - uy * (rp + 3);
      ctx.moveTo(px, py);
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
  function drawRoles(inForce) {
    const rr = robotRadiusPx() + 3;
    ctx.lineWidth = 2;
    ctx.strokeStyle = '#000';
    for (const [role, dash] of [[1, []], [2, [4, 3]]]) {
      ctx.beginPath();
      for (const r of robots) {
        const d = inForce[r.index];
        if (!d || d.role !== role) continue;
        ctx.moveTo(sx(r.px) + rr, sy(r.py));
        ctx.arc(sx(r.px), sy(r.py), rr, 0, 2 * Math.PI);
      }
      ctx.setLineDash(dash);
      ctx.stroke();
    }
    ctx.setLineDash([]);
  }

  function drawRobots() {
    const rp = robotRadiusPx();
    batched((g, r) => {
      ctx.fillStyle = r.colour;
      ctx.fill();
    }, (r) => {
      ctx.moveTo(sx(r.px) + rp, sy(r.py));
      ctx.arc(sx(r.px), sy(r.py), rp, 0, 2 * Math.PI);
    });
    if (rp >= 4) {
      // Heading: a white radius (screen y points down, arena y up).
      ctx.beginPath();
      for (const r of robots) {
        const a = (r.ph * Math.PI) / 180;
        ctx.moveTo(sx(r.px), sy(r.py));
        ctx.lineTo(sx(r.px) + Math.cos(a) * rp * 0.92, sy(r.py) - Math.sin(a) * rp * 0.92);
      }
      ctx.strokeStyle = '#fff';
      ctx.lineWidth = Math.max(1.2, 0.22 * rp);
      ctx.stroke();
    }
    if (state.ids && rp >= 3) {
      ctx.fillStyle = '#222';
      ctx.font = `${Math.round(Math.min(14, Math.max(9, rp)))}px system-ui, sans-serif`;
      ctx.textBaseline = 'bottom';
      for (const r of robots) ctx.fillText(String(r.id), sx(r.px) + rp * 0.8 + 2, sy(r.py) - rp * 0.8);
    }
  }

  function ringAround(r, radius, colour, width) {
    ctx.beginPath();
    ctx.arc(sx(r.px), sy(r.py), radius, 0, 2 * Math.PI);
    ctx.strokeStyle = colour;
    ctx.lineWidth = width;
    ctx.stroke();
  }

  function drawCross(x, y, a, colour) {
    ctx.beginPath();
    ctx.moveTo(sx(x) - a, sy(y) - a);
    ctx.lineTo(sx(x) + a, sy(y) + a);
    ctx.moveTo(sx(x) - a, sy(y) + a);
    ctx.lineTo(sx(x) + a, sy(y) - a);
    ctx.strokeStyle = colour;
    ctx.lineWidth = 2.5;
    ctx.stroke();
  }

  function drawContacts() {
    const rp = robotRadiusPx();
    for (const c of contacts) {
      const age = Math.abs(c.t - state.t);
      if (age > CONTACT_WINDOW_S) continue;
      ctx.globalAlpha = 1 - 0.8 * (age / CONTACT_WINDOW_S);
      ringAround(robots[indexById.get(c.a)], rp + 7, CONTACT_RED, 2.5);
      if (c.b !== null) ringAround(robots[indexById.get(c.b)], rp + 7, CONTACT_RED, 2.5);
      drawCross(c.x, c.y, 6, CONTACT_RED);
    }
    ctx.globalAlpha = 1;
  }

  function drawHighlight() {
    const h = state.highlight;
    if (!h) return;
    const rp = robotRadiusPx();
    const a = robots[indexById.get(h.a)];
    const b = h.b === null ? null : robots[indexById.get(h.b)];
    if (b) {
      ctx.beginPath();
      ctx.moveTo(sx(a.px), sy(a.py));
      ctx.lineTo(sx(b.px), sy(b.py));
      ctx.setLineDash([3, 3]);
      ctx.strokeStyle = CONTACT_RED;
      ctx.lineWidth = 1.5;
      ctx.stroke();
      ctx.setLineDash([]);
      ringAround(b, rp + 11, CONTACT_RED, 3);
    }
    ringAround(a, rp + 11, CONTACT_RED, 3);
  }

  function drawSelection() {
    if (state.selected < 0) return;
    const r = robots[state.selected];
    // Its whole path, faint, so where it is going shows too.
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
  function drawSelectionRing() {
    if (state.selected < 0) return;
    const r = robots[state.selected];
    ringAround(r, robotRadiusPx() + 7, '#fff', 6);
    ringAround(r, robotRadiusPx() + 7, '#ffb000', 3.5);
  }

  function draw() {
    const started = performance.now();
    updatePositions();
    const inForce = decisionsInForce(intervalAt(state.t));
    ctx.fillStyle = '#fff';
    ctx.fillRect(0, 0, cssWidth, cssHeight);
    drawGrid();
    drawGoals();
    if (state.trails) drawTrails();
    if (state.rings) drawRings();
    drawSelection();
    drawCriticalArrows(inForce);
    drawRoles(inForce);
    drawRobots();
    drawSelectionRing();
    drawContacts();
    drawHighlight();
    stats.draws += 1;
    stats.drawMs += performance.now() - started;
    updateClock();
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

  // ---------------------------------------------------------------------------------------
  // Side panel, clock, events.

  const fmt = (v, digits) => (v === null || v === undefined ? '–' : v.toFixed(digits));

  let clockInterval = -1;
  function updateClock() {
    const k = intervalAt(state.t);
    const clock = el('clock');
    clock.textContent = `t = ${state.t.toFixed(2)} s   k = ${k}`;
    clock.dataset.t = String(state.t);
    const slider = el('slider');
    if (Number(slider.value) !== state.t) slider.value = String(state.t);
    if (k !== clockInterval) {
      clockInterval = k;
      const now = el('robot-now');
      if (now && state.selected >= 0) now.textContent = describeNow(state.selected, k);
      for (const row of document.querySelectorAll('#decision-table tbody tr')) {
        row.classList.toggle('now', Number(row.dataset.interval) === k);
      }
    }
  }

  function setText(parent, tag, text, className) {
    const node = document.createElement(tag);
    node.textContent = text;
    if (className) node.className = className;
    parent.appendChild(node);
    return node;
  }

  /** What the selected robot does in interval k, in words. */
  function describeNow(index, k) {
    const d = decisionsInForce(k)[index];
    if (!d) return `interval ${k}: no decision recorded (no critical robot: heading for its goal, or parked)`;
    const towards = d.critical === null ? 'no critical robot' : `critical robot ${d.critical}`;
    const role = ['free: not in a conflict', 'zero: keeps its plan', 'partial: yields'][d.role];
    return `interval ${k}, round ${d.round}: ${role}; ${towards}`;
  }

  function showRobotPanel() {
    const panel = el('robot-panel');
    panel.replaceChildren();
    clockInterval = -1;
    if (state.selected < 0) {
      setText(panel, 'p', 'Click a robot, or pick one above.', 'hint');
      return;
    }
    const r = robots[state.selected];
    const info = r.info;
    const heading = setText(panel, 'h2', '');
    const swatch = setText(heading, 'span', '', 'swatch');
    swatch.style.background = r.colour;
    heading.appendChild(document.createTextNode(`Robot ${r.id}`));

    const own = decisionsByRobot.get(r.id);
    const yields = own.filter((d) => d.role === 2).length;
    const facts = document.createElement('table');
    facts.className = 'facts';
    const travel = info.travel_time_s;
    const straight = info.straight_line_time_s;
    const extra = travel !== null && straight !== null && straight > 0
      ? ` (${(travel / straight).toFixed(2)} ×, +${(travel - straight).toFixed(1)} s)` : '';
    const rows = [
      ['reached its goal', info.reached ? 'yes' : 'NO'],
      ['travel time', `${fmt(travel, 2)} s${extra}`],
      ['straight-line time', `${fmt(straight, 2)} s`],
      ['violations', info.violations === null ? '–' : String(info.violations)],
      ['decisions / yielded', `${own.length} / ${yields}`],
    ];
    for (const [name, value] of rows) {
      const tr = facts.insertRow();
      tr.insertCell().textContent = name;
      tr.insertCell().textContent = value;
    }
    panel.appendChild(facts);
    setText(panel, 'p', describeNow(state.selected, intervalAt(state.t))).id = 'robot-now';

    const table = document.createElement('table');
    table.id = 'decision-table';
    const head = table.createTHead().insertRow();
    const headers = [['k', 'interval: t in [k ΔT, (k+1) ΔT)'], ['rd', 'decision round (0: the strategy)'],
      ['crit', 'its critical robot'], ['dist', 'distance to it [m]'],
      ['angle', 'angle from the goal line to it [°]'], ['dev', 'deviation taken [°]'],
      ['accel', 'acceleration taken [m/s²]'], ['role', 'free, zero (keeps its plan), partial (yields)']];
    for (const [name, meaning] of headers) setText(head, 'th', name).title = meaning;
    const body = table.createTBody();
    for (const d of own) {
      const tr = body.insertRow();
      tr.dataset.interval = String(d.interval);
      tr.className = ROLES[d.role];
      const cells = [String(d.interval), String(d.round), d.critical === null ? '–' : String(d.critical),
        fmt(d.distance, 2), fmt(d.angle, 1), fmt(d.deviation, 1), fmt(d.accel, 3), ROLES[d.role]];
      for (const text of cells) tr.insertCell().textContent = text;
      tr.addEventListener('click', () => seek(d.interval * dt));
    }
    setText(panel, 'h2', 'Decisions (click a row to go to its interval)');
    panel.appendChild(table);
  }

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

  function select(index, { scroll = true } = {}) {
    state.selected = index;
    if (index >= 0) ensureVisible(index);
    el('robot-select').value = String(index);
    showRobotPanel();
    if (scroll && index >= 0) {
      const now = document.querySelector('#decision-table tr.now');
      if (now) now.scrollIntoView({ block: 'nearest' });
    }
    writeHash();
    requestDraw();
  }

  function describePair(a, b) {
    return b === null ? `robot ${a} – wall` : `robots ${a} – ${b}`;
  }

  function buildEvents() {
    const list = el('events');
    const add = (text, event) => {
      const item = document.createElement('li');
      const button = setText(item, 'button', text);
      button.type = 'button';
      button.addEventListener('click', () => {
        for (const other of list.querySelectorAll('button')) other.classList.remove('active');
        button.classList.add('active');
        pause();
        state.highlight = event;
        seek(event.t);
        select(indexById.get(event.a));
      });
      list.appendChild(item);
    };
    if (closest) {
      add(`closest approach ${fmt(data.min_clearance_m, 3)} m: ${describePair(closest.a, closest.b)}`
        + ` at t = ${closest.t.toFixed(2)} s`, closest);
    }
    for (const c of contacts) add(`contact at t = ${c.t.toFixed(2)} s: ${describePair(c.a, c.b)}`, c);
    if (!closest && contacts.length === 0) setText(list, 'li', 'none', 'hint');
  }

  function buildHeader() {
    const strategy = data.strategy ? `strategy ${data.strategy}` : '';
    el('title').textContent = `multinav · ${data.scene} · ${data.planner} · ${strategy}`
      + `${data.preset ? ` · ${data.preset}` : ''}`;
    document.title = `multinav · ${data.scene}`;
    const summary = el('summary');
    const robotContacts = contacts.filter((c) => c.b !== null).length;
    const parts = [
      [`${robots.length} robots`],
      [data.collision_free ? 'collision-free' : `NOT collision-free (${robotContacts} robot-robot contacts)`,
        !data.collision_free],
      [`${contacts.length - robotContacts} wall contacts`, contacts.length > robotContacts],
      [data.all_reached ? 'all reached' : 'NOT all reached', !data.all_reached],
      [`T = ${fmt(data.total_travel_time_s, 1)} s`],
      [data.min_clearance_m === null ? `no two robots within ${data.d_min_m} m`
        : `min clearance ${fmt(data.min_clearance_m, 3)} m`],
      [`ΔT = ${dt} s`],
    ];
    parts.forEach(([text, bad], i) => {
      if (i > 0) summary.appendChild(document.createTextNode(' · '));
      setText(summary, 'span', text, bad ? 'bad' : '');
    });
  }

  function buildControls() {
    const slider = el('slider');
    slider.max = String(endTime);
    slider.addEventListener('input', () => seek(Number(slider.value)));
    const speed = el('speed');
    for (const s of SPEEDS) {
      const option = setText(speed, 'option', `${s}×`);
      option.value = String(s);
    }
    speed.value = '1';
    speed.addEventListener('change', () => { state.speed = Number(speed.value); });
    el('play').addEventListener('click', togglePlay);
    el('step-back').addEventListener('click', () => stepInterval(-1));
    el('step-fwd').addEventListener('click', () => stepInterval(1));
    el('fit').addEventListener('click', () => { fit(); requestDraw(); });
    const toggle = (id, key) => {
      const box = el(id);
      box.checked = state[key];
      box.addEventListener('change', () => { state[key] = box.checked; requestDraw(); });
    };
    toggle('show-trails', 'trails');
    toggle('show-rings', 'rings');
    toggle('show-ids', 'ids');
    const robotSelect = el('robot-select');
    setText(robotSelect, 'option', '(none)').value = '-1';
    for (const r of robots) {
      const option = setText(robotSelect, 'option', `robot ${r.id}${r.info.reached ? '' : ' (not reached)'}`);
      option.value = String(r.index);
    }
    robotSelect.addEventListener('change', () => select(Number(robotSelect.value)));
  }

  // ---------------------------------------------------------------------------------------
  // Time.

  function seek(t) {
    state.t = Math.min(Math.max(t, 0), endTime);
    updateClock(); // now, not at the next frame: the clock is what scripts and tests read
    writeHash();
    requestDraw();
  }

  function stepInterval(direction) {
    const k = direction > 0 ? Math.floor(state.t / dt + EPS) + 1 : Math.ceil(state.t / dt - EPS) - 1;
    pause();
    seek(k * dt);
  }

  let lastFrame = 0;
  function tick(now) {
    if (!state.playing) return;
    const elapsed = Math.min(0.25, (now - lastFrame) / 1000);
    lastFrame = now;
    state.t = Math.min(endTime, state.t + elapsed * state.speed);
    draw();
    if (state.t >= endTime) {
      pause();
      return;
    }
    requestAnimationFrame(tick);
  }

  function play() {
    if (state.playing) return;
    if (state.t >= endTime) state.t = 0;
    state.playing = true;
    el('play').textContent = 'Pause';
    lastFrame = performance.now();
    requestAnimationFrame(tick);
  }

  function pause() {
    if (!state.playing) return;
    state.playing = false;
    el('play').textContent = 'Play';
    writeHash();
  }

  function togglePlay() {
    if (state.playing) pause(); else play();
  }

  function changeSpeed(direction) {
    const i = SPEEDS.indexOf(state.speed) + direction;
    state.speed = SPEEDS[Math.min(Math.max(i, 0), SPEEDS.length - 1)];
    el('speed').value = String(state.speed);
  }

  // ---------------------------------------------------------------------------------------
  // The URL hash: #t=24.5&robot=7 opens at that time with that robot selected.

  function readHash() {
    const params = new URLSearchParams(window.location.hash.slice(1));
    if (params.has('t')) {
      const t = Number(params.get('t'));
      if (Number.isFinite(t)) state.t = Math.min(Math.max(t, 0), endTime);
    }
    if (params.has('robot')) {
      const index = indexById.get(Number(params.get('robot')));
      state.selected = index === undefined ? -1 : index;
    }
  }

  let hashTimer = 0;
  function writeHash() {
    if (state.playing) return;
    clearTimeout(hashTimer);
    hashTimer = setTimeout(() => {
      const parts = [`t=${Number(state.t.toFixed(3))}`];
      if (state.selected >= 0) parts.push(`robot=${robots[state.selected].id}`);
      const hash = `#${parts.join('&')}`;
      if (window.location.hash !== hash) window.history.replaceState(null, '', hash);
    }, 150);
  }

  // ---------------------------------------------------------------------------------------
  // Input: click to select, drag to pan, wheel to zoom, keyboard.

  function robotAt(px, py) {
    const reach = Math.max(robotRadiusPx(), 8);
    let best = -1;
    let bestDistance = reach;
    for (const r of robots) {
      const d = Math.hypot(sx(r.px) - px, sy(r.py) - py);
      if (d <= bestDistance) {
        bestDistance = d;
        best = r.index;
      }
    }
    return best;
  }

  let drag = null;
  canvas.addEventListener('pointerdown', (e) => {
    drag = { x: e.clientX, y: e.clientY, ox: state.view.ox, oy: state.view.oy, moved: false };
    canvas.setPointerCapture(e.pointerId);
    canvas.focus();
  });
  canvas.addEventListener('pointermove', (e) => {
    if (!drag) return;
    const dx = e.clientX - drag.x;
    const dy = e.clientY - drag.y;
    if (Math.abs(dx) + Math.abs(dy) > 3) drag.moved = true;
    if (drag.moved) {
      state.view.ox = drag.ox + dx;
      state.view.oy = drag.oy + dy;
      canvas.style.cursor = 'grabbing';
      requestDraw();
    }
  });
  canvas.addEventListener('pointerup', (e) => {
    canvas.style.cursor = '';
    if (drag && !drag.moved) {
      const rect = canvas.getBoundingClientRect();
      const hit = robotAt(e.clientX - rect.left, e.clientY - rect.top);
      if (hit >= 0) select(hit);
      else if (state.highlight) {
        state.highlight = null;
        requestDraw();
      }
    }
    drag = null;
  });
  canvas.addEventListener('wheel', (e) => {
    e.preventDefault();
    const rect = canvas.getBoundingClientRect();
    zoomAt(e.clientX - rect.left, e.clientY - rect.top, Math.exp(-e.deltaY * 0.0015));
    requestDraw();
  }, { passive: false });

  document.addEventListener('keydown', (e) => {
    if (e.target instanceof HTMLSelectElement || e.ctrlKey || e.metaKey || e.altKey) return;
    const actions = {
      ' ': togglePlay,
      ArrowRight: () => (e.shiftKey ? seek(state.t + 0.1) : stepInterval(1)),
      ArrowLeft: () => (e.shiftKey ? seek(state.t - 0.1) : stepInterval(-1)),
      ArrowUp: () => changeSpeed(1),
      ArrowDown: () => changeSpeed(-1),
      Home: () => { pause(); seek(0); },
      End: () => { pause(); seek(endTime); },
      0: () => { fit(); requestDraw(); },
    };
    const action = actions[e.key];
    if (!action) return;
    e.preventDefault();
    action();
  });

  window.addEventListener('resize', () => {
    const before = { w: cssWidth, h: cssHeight };
    resize();
    state.view.ox += (cssWidth - before.w) / 2;
    state.view.oy += (cssHeight - before.h) / 2;
    requestDraw();
  });
  window.addEventListener('hashchange', () => {
    readHash();
    select(state.selected);
  });

  // ---------------------------------------------------------------------------------------
  // Start.

  buildHeader();
  buildControls();
  buildEvents();
  resize();
  fit();
  readHash();
  select(state.selected);
  draw();

  // For scripts and tests: the state, where a point of the arena is drawn, and draw statistics.
  window.multinavViewer = {
    state,
    stats,
    robotCount: robots.length,
    toScreen: (x, y) => [sx(x), sy(y)],
    play,
    pause,
    seek,
    select: (id) => select(indexById.get(id) ?? -1),
  };
}

readData().then(viewer).catch((error) => {
  document.getElementById('summary').textContent = `This page's data could not be read: ${error}`;
  throw error;
});
