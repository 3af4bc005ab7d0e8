/* multinav viewer, the tables: the header's summary, the clock, the selected robot's panel (its
 * facts and its decision table) and the list of contacts and the closest approach. The DOM holds
 * only these and the controls; `actions` are the page's seek(t), pause() and select(index). */
'use strict';
/* exported createTables, setText */

const fmt = (v, digits) => (v === null || v === undefined ? '–' : v.toFixed(digits));

function setText(parent, tag, text, className) {
  const node = document.createElement(tag);
  node.textContent = text;
  if (className) node.className = className;
  parent.appendChild(node);
  return node;
}

/** What robot `index` does in interval k, in words. */
function describeNow(model, index, k) {
  const { roles, role_meanings: meanings } = model.tables;
  const d = model.decisionsInForce(k)[index];
  if (!d) return `interval ${k}: no decision recorded (no critical robot: heading for its goal, or parked)`;
  const towards = d.critical === null ? 'no critical robot' : `critical robot ${d.critical}`;
  return `interval ${k}, round ${d.round}: ${roles[d.role]}: ${meanings[d.role]}; ${towards}`;
}

/** A stuck robot (model.stuck) in words; undefined: not stuck. */
function describeStuck(s) {
  if (!s) return 'no (still getting closer)';
  const behind = s.behind.length ? `behind ${s.behind.join(', ')}` : 'behind no robot';
  return `since ${s.since.toFixed(1)} s, ${behind}, at (${s.x.toFixed(2)}, ${s.y.toFixed(2)})`;
}

/** Robot r's facts: reached, travel time against its straight-line time, violations, yields, and
 * its model (radius and limits). */
function factsTable(model, r, own) {
  const info = r.info;
  const yields = own.filter((d) => d.role === model.tables.role.partial).length;
  const facts = document.createElement('table');
  facts.className = 'facts';
  const travel = info.travel_time_s;
  const straight = info.straight_line_time_s;
  const extra = travel !== null && straight !== null && straight > 0
    ? ` (${(travel / straight).toFixed(2)} ×, +${(travel - straight).toFixed(1)} s)` : '';
  const rows = [
    ['reached its goal', info.reached ? 'yes' : 'NO'],
    ...(info.reached ? [] : [['stuck at the end', describeStuck(model.stuck.find((s) => s.id === r.id))]]),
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
  // Its body and limits, one row per model field; where they are its own, the fleet's beside.
  for (const { name, unit, doc } of model.tables.model_fields) {
    const own = r.model[name];
    const fleet = model.data.model[name];
    const tr = facts.insertRow();
    tr.dataset.field = name;
    tr.title = doc;
    tr.insertCell().textContent = name;
    tr.insertCell().textContent = `${own} ${unit}${own === fleet ? '' : ` (its own; fleet ${fleet} ${unit})`}`;
  }
  return facts;
}

/** A robot's decisions, one row each; a click on a row seeks to its interval. */
function decisionTable(model, own, seek) {
  const { roles, role_meanings: meanings } = model.tables;
  const table = document.createElement('table');
  table.id = 'decision-table';
  const head = table.createTHead().insertRow();
  const headers = [['k', 'interval: t in [k ΔT, (k+1) ΔT)'], ['rd', 'decision round (0: the strategy)'],
    ['crit', 'its critical robot'], ['dist', 'distance to it [m]'],
    ['angle', 'angle from the goal line to it [°]'], ['dev', 'deviation taken [°]'],
    ['accel', 'acceleration taken [m/s²]'],
    ['role', roles.map((name, code) => `${name} (${meanings[code]})`).join(', ')]];
  for (const [name, meaning] of headers) setText(head, 'th', name).title = meaning;
  const body = table.createTBody();
  for (const d of own) {
    const tr = body.insertRow();
    tr.dataset.interval = String(d.interval);
    tr.className = roles[d.role];
    const cells = [String(d.interval), String(d.round), d.critical === null ? '–' : String(d.critical),
      fmt(d.distance, 2), fmt(d.angle, 1), fmt(d.deviation, 1), fmt(d.accel, 3), roles[d.role]];
    for (const text of cells) tr.insertCell().textContent = text;
    tr.addEventListener('click', () => seek(d.interval * model.dt));
  }
  return table;
}

function describePair(a, b) {
  return b === null ? `robot ${a} – wall` : `robots ${a} – ${b}`;
}

/** The list of the closest approach and the contacts; a click goes there and rings the pair. */
function buildEvents(model, state, actions) {
  const { data, contacts, closest } = model;
  const list = document.getElementById('events');
  const add = (text, event) => {
    const item = document.createElement('li');
    const button = setText(item, 'button', text);
    button.type = 'button';
    button.addEventListener('click', () => {
      for (const other of list.querySelectorAll('button')) other.classList.remove('active');
      button.classList.add('active');
      actions.pause();
      state.highlight = event;
      actions.seek(event.t);
      actions.select(model.indexById.get(event.a));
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

/** The list of the robots stuck at the end; a click goes to its last progress and selects it. */
function buildStuck(model, state, actions) {
  const list = document.getElementById('stuck');
  for (const s of model.stuck) {
    const item = document.createElement('li');
    const button = setText(item, 'button', `robot ${s.id}: ${describeStuck(s)}`);
    button.type = 'button';
    button.addEventListener('click', () => {
      actions.pause();
      state.highlight = null;
      actions.seek(s.since);
      actions.select(model.indexById.get(s.id));
    });
    list.appendChild(item);
  }
  if (model.stuck.length === 0) setText(list, 'li', 'none', 'hint');
}

function buildHeader(model) {
  const { data, robots, contacts, dt } = model;
  const strategy = data.strategy ? `strategy ${data.strategy}` : '';
  document.getElementById('title').textContent = `multinav · ${data.scene} · ${data.planner} · ${strategy}`
    + `${data.preset ? ` · ${data.preset}` : ''}`;
  document.title = `multinav · ${data.scene}`;
  const summary = document.getElementById('summary');
  const robotContacts = contacts.filter((c) => c.b !== null).length;
  const parts = [
    [`${robots.length} robots`],
    [data.collision_free ? 'collision-free' : `NOT collision-free (${robotContacts} robot-robot contacts)`,
      !data.collision_free],
    [`${contacts.length - robotContacts} wall contacts`, contacts.length > robotContacts],
    [data.all_reached ? 'all reached'
      : `NOT all reached${model.stuck.length ? ` (${model.stuck.length} stuck)` : ''}`, !data.all_reached],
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

/** The legend's role entries (data-role="name"): the role's name and meaning. */
function fillRoleLegend(model) {
  const { roles, role_meanings: meanings } = model.tables;
  for (const node of document.querySelectorAll('#legend [data-role]')) {
    const code = model.tables.role[node.dataset.role];
    node.appendChild(document.createTextNode(`${roles[code]}: ${meanings[code]}`));
  }
}

/** The parts that follow the state: the clock and the selected robot's panel. */
function createTables(model, state, actions) {
  const el = (id) => document.getElementById(id);

  let clockInterval = -1;
  function updateClock() {
    const k = model.intervalAt(state.t);
    const clock = el('clock');
    clock.textContent = `t = ${state.t.toFixed(2)} s   k = ${k}`;
    clock.dataset.t = String(state.t);
    const slider = el('slider');
    if (Number(slider.value) !== state.t) slider.value = String(state.t);
    if (k !== clockInterval) {
      clockInterval = k;
      const now = el('robot-now');
      if (now && state.selected >= 0) now.textContent = describeNow(model, state.selected, k);
      for (const row of document.querySelectorAll('#decision-table tbody tr')) {
        row.classList.toggle('now', Number(row.dataset.interval) === k);
      }
    }
  }

  function showRobotPanel() {
    const panel = el('robot-panel');
    panel.replaceChildren();
    clockInterval = -1;
    if (state.selected < 0) {
      setText(panel, 'p', 'Click a robot, or pick one above.', 'hint');
      return;
    }
    const r = model.robots[state.selected];
    const heading = setText(panel, 'h2', '');
    const swatch = setText(heading, 'span', '', 'swatch');
    swatch.style.background = r.colour;
    heading.appendChild(document.createTextNode(`Robot ${r.id}`));
    const own = model.decisionsByRobot.get(r.id);
    panel.appendChild(factsTable(model, r, own));
    setText(panel, 'p', describeNow(model, state.selected, model.intervalAt(state.t))).id = 'robot-now';
    setText(panel, 'h2', 'Decisions (click a row to go to its interval)');
    panel.appendChild(decisionTable(model, own, actions.seek));
  }

  return {
    updateClock,
    showRobotPanel,
    buildEvents: () => buildEvents(model, state, actions),
    buildStuck: () => buildStuck(model, state, actions),
    buildHeader: () => {
      buildHeader(model);
      fillRoleLegend(model);
    },
  };
}
