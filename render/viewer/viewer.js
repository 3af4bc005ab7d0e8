/* multinav viewer, the entry point: reads the page's data and tables (model.js), makes the state
 * (state.js), the timeline (timeline.js), the drawing (drawing.js) and the tables (tables.js), and
 * wires them to the controls, the mouse, the keyboard and the URL. The wiring functions take
 * `app` = {model, state, timeline, drawing, select}. */
'use strict';
/* global readData, readTables, buildModel, createState, createUrlHash, createTimeline, createDrawing,
   createTables, setText */

function fitAndDraw(app) {
  app.drawing.fit();
  app.drawing.requestDraw();
}

function buildControls(app) {
  const { model, state, timeline, drawing } = app;
  const el = (id) => document.getElementById(id);
  const slider = el('slider');
  slider.max = String(model.endTime);
  slider.addEventListener('input', () => timeline.seek(Number(slider.value)));
  const speed = el('speed');
  for (const s of timeline.speeds) setText(speed, 'option', `${s}×`).value = String(s);
  speed.value = '1';
  speed.addEventListener('change', () => { state.speed = Number(speed.value); });
  el('play').addEventListener('click', timeline.togglePlay);
  el('step-back').addEventListener('click', () => timeline.stepInterval(-1));
  el('step-fwd').addEventListener('click', () => timeline.stepInterval(1));
  el('fit').addEventListener('click', () => fitAndDraw(app));
  const toggle = (id, key) => {
    const box = el(id);
    box.checked = state[key];
    box.addEventListener('change', () => { state[key] = box.checked; drawing.requestDraw(); });
  };
  toggle('show-trails', 'trails');
  toggle('show-rings', 'rings');
  toggle('show-ids', 'ids');
  const robotSelect = el('robot-select');
  setText(robotSelect, 'option', '(none)').value = '-1';
  for (const r of model.robots) {
    setText(robotSelect, 'option', `robot ${r.id}${r.info.reached ? '' : ' (not reached)'}`).value = String(r.index);
  }
  robotSelect.addEventListener('change', () => app.select(Number(robotSelect.value)));
}

/** Click to select, drag to pan, wheel to zoom. */
function listenToPointer(app, canvas) {
  const { state, drawing } = app;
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
      drawing.requestDraw();
    }
  });
  canvas.addEventListener('pointerup', (e) => {
    canvas.style.cursor = '';
    if (drag && !drag.moved) {
      const rect = canvas.getBoundingClientRect();
      const hit = drawing.robotAt(e.clientX - rect.left, e.clientY - rect.top);
      if (hit >= 0) app.select(hit);
      else if (state.highlight) {
        state.highlight = null;
        drawing.requestDraw();
      }
    }
    drag = null;
  });
  canvas.addEventListener('wheel', (e) => {
    e.preventDefault();
    const rect = canvas.getBoundingClientRect();
    drawing.zoomAt(e.clientX - rect.left, e.clientY - rect.top, Math.exp(-e.deltaY * 0.0015));
    drawing.requestDraw();
  }, { passive: false });
}

function listenToKeys(app) {
  const { state, timeline } = app;
  document.addEventListener('keydown', (e) => {
    if (e.target instanceof HTMLSelectElement || e.ctrlKey || e.metaKey || e.altKey) return;
    const actions = {
      ' ': timeline.togglePlay,
      ArrowRight: () => (e.shiftKey ? timeline.seek(state.t + 0.1) : timeline.stepInterval(1)),
      ArrowLeft: () => (e.shiftKey ? timeline.seek(state.t - 0.1) : timeline.stepInterval(-1)),
      ArrowUp: () => timeline.changeSpeed(1),
      ArrowDown: () => timeline.changeSpeed(-1),
      Home: () => { timeline.pause(); timeline.seek(0); },
      End: () => { timeline.pause(); timeline.seek(app.model.endTime); },
      0: () => fitAndDraw(app),
    };
    const action = actions[e.key];
    if (!action) return;
    e.preventDefault();
    action();
  });
}

function viewer(data) {
  const tables = readTables();
  const model = buildModel(data, tables);
  const canvas = document.getElementById('arena');
  const el = (id) => document.getElementById(id);
  document.documentElement.style.setProperty('--contact', tables.contact);
  document.documentElement.style.setProperty('--stuck', tables.stuck);

  const state = createState(model);
  const hash = createUrlHash(model, state);
  const panel = createTables(model, state, { seek: (t) => timeline.seek(t), pause: () => timeline.pause(), select });
  const drawing = createDrawing(canvas, model, state, panel.updateClock);
  const timeline = createTimeline(model, state, {
    moved() {
      panel.updateClock(); // now, not at the next frame: the clock is what scripts and tests read
      hash.write();
      drawing.requestDraw();
    },
    frame: drawing.draw,
    playingChanged() {
      el('play').textContent = state.playing ? 'Pause' : 'Play';
      hash.write();
    },
    speedChanged() {
      el('speed').value = String(state.speed);
    },
  });

  function select(index, { scroll = true } = {}) {
    state.selected = index;
    if (index >= 0) drawing.ensureVisible(index);
    el('robot-select').value = String(index);
    panel.showRobotPanel();
    if (scroll && index >= 0) {
      const now = document.querySelector('#decision-table tr.now');
      if (now) now.scrollIntoView({ block: 'nearest' });
    }
    hash.write();
    drawing.requestDraw();
  }

  const app = { model, state, timeline, drawing, select };
  panel.buildHeader();
  buildControls(app);
  panel.buildEvents();
  panel.buildStuck();
  listenToPointer(app, canvas);
  listenToKeys(app);
  window.addEventListener('resize', () => {
    drawing.resizeKeepingCentre();
    drawing.requestDraw();
  });
  window.addEventListener('hashchange', () => {
    hash.read();
    select(state.selected);
  });
  drawing.resize();
  drawing.fit();
  hash.read();
  select(state.selected);
  drawing.draw();

  // For scripts and tests: the state, where a point of the arena is drawn, draw statistics and the
  // palette the page draws with.
  window.multinavViewer = {
    state,
    stats: drawing.stats,
    robotCount: model.robots.length,
    palette: tables.palette,
    toScreen: drawing.toScreen,
    play: timeline.play,
    pause: timeline.pause,
    seek: timeline.seek,
    select: (id) => select(model.indexById.get(id) ?? -1),
  };
}

readData().then(viewer).catch((error) => {
  document.getElementById('summary').textContent = `This page's data could not be read: ${error}`;
  throw error;
});
