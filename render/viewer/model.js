/* multinav viewer, the model: the page's data (#report-data: JSON of format "multinav-viewer-data/1",
 * see render/viewer/viewer.cpp, zlib-compressed and base64-encoded) and its tables (#viewer-tables:
 * the palette and the role codes it shares with the path plot and the Python module), prepared
 * once: robots with their decoded paths, decisions by robot and by interval, contacts. */
'use strict';
/* exported readData, readTables, buildModel, sampleInto */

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

/** The shared tables (render/palette.hpp, coordination/report_format.hpp), with `role`: the code
 * of each role name (role.partial is the code of a yield). */
function readTables() {
  const tables = JSON.parse(document.getElementById('viewer-tables').textContent);
  return { ...tables, role: Object.fromEntries(tables.roles.map((name, code) => [name, code])) };
}

/** Robot r's path: whole numbers of 10^-decimals units, each sample relative to the one before,
 * flattened as t, x, y, heading. */
function decodePath(path, units) {
  const n = path.length / 4;
  const columns = [new Float64Array(n), new Float64Array(n), new Float64Array(n), new Float64Array(n)];
  const sum = [0, 0, 0, 0];
  for (let k = 0; k < n; k += 1) {
    for (let c = 0; c < 4; c += 1) {
      sum[c] += path[4 * k + c];
      columns[c][k] = sum[c] * units[c];
    }
  }
  const [t, x, y, h] = columns;
  return { t, x, y, h };
}

function buildRobots(data, tables) {
  const colours = tables.palette.length;
  const [timeUnit, metreUnit, degreeUnit] = data.path_decimals.map((d) => 10 ** -d);
  const units = [timeUnit, metreUnit, metreUnit, degreeUnit];
  return data.robots.map((r, index) => ({
    id: r.id,
    index,
    info: r,
    ...decodePath(r.path, units),
    // Its own body and limits (radius_m, v_max, a_min, a_max, b_max): the fleet's model with the
    // robot's own fields over it (the data, like the report, lists only those that differ).
    model: { ...data.model, ...r.model },
    // From the palette's end on, colours repeat with dashed, then dotted trails, as in the plot.
    colour: tables.palette[index % colours],
    group: (index % colours) + colours * (Math.floor(index / colours) % tables.line_styles),
    // Position at the current time, filled by sampleInto.
    px: 0, py: 0, ph: 0, last: 0,
  }));
}

/** Decisions (one array per field in the data) as rows, by robot id and by interval. */
function buildDecisions(data, robots) {
  const columns = data.decisions;
  const byRobot = new Map(robots.map((r) => [r.id, []]));
  const byInterval = new Map();
  columns.robot.forEach((robot, i) => {
    const d = {
      interval: columns.interval[i], round: columns.round[i], robot, critical: columns.critical[i],
      distance: columns.distance_m[i], angle: columns.angle_deg[i], deviation: columns.deviation_deg[i],
      accel: columns.accel[i], role: columns.role[i],
    };
    byRobot.get(d.robot).push(d);
    if (!byInterval.has(d.interval)) byInterval.set(d.interval, []);
    byInterval.get(d.interval).push(d);
  });
  return { byRobot, byInterval };
}

/** A contact or the closest approach: [t, a, b, x, y] in the data. */
const eventOf = (c) => ({ t: c[0], a: c[1], b: c[2], x: c[3], y: c[4] });

function buildModel(data, tables) {
  const eps = 1e-9;
  const robots = buildRobots(data, tables);
  const indexById = new Map(robots.map((r) => [r.id, r.index]));
  // Robots by colour and dash, so each drawing step is one path per group.
  const groups = new Array(tables.palette.length * tables.line_styles);
  for (const r of robots) (groups[r.group] ||= []).push(r);
  const decisions = buildDecisions(data, robots);

  // The decision in force per robot index for an interval: its last round wins (re-picks), as in
  // the frames. Built when first needed and kept.
  const inForceCache = new Map();
  function decisionsInForce(interval) {
    let table = inForceCache.get(interval);
    if (table) return table;
    table = new Array(robots.length).fill(null);
    for (const d of decisions.byInterval.get(interval) || []) {
      const i = indexById.get(d.robot);
      if (!table[i] || d.round >= table[i].round) table[i] = d;
    }
    inForceCache.set(interval, table);
    return table;
  }

  const dt = data.dt_s;
  return {
    data,
    tables,
    eps,
    robots,
    indexById,
    groups,
    decisionsByRobot: decisions.byRobot,
    decisionsInForce,
    contacts: data.contacts.map(eventOf),
    // Robots stuck at the end (report's `stuck`), in the report's order.
    stuck: data.stuck.map(([id, x, y, since, behind]) => ({ id, x, y, since, behind })),
    closest: data.closest_approach ? eventOf(data.closest_approach) : null,
    endTime: Math.max(data.end_time_s, 0),
    dt,
    /** The interval k holding time t: t in [k dt, (k+1) dt). */
    intervalAt: (t) => Math.max(0, Math.floor(t / dt + eps)),
  };
}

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
