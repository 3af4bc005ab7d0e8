/* multinav viewer, the state and the URL: everything the page shows follows from the state (the
 * drawing and the panel are redrawn when it changes), and the URL hash holds the moment and the
 * selection, so the address bar is always a link to what is on screen. */
'use strict';
/* exported createState, createUrlHash */

function createState(model) {
  return {
    t: 0,
    playing: false,
    speed: 1,
    selected: -1, // robot index
    highlight: null, // {a, b, x, y, t}: a contact or the closest approach, clicked in the list
    trails: true,
    rings: false,
    ids: model.robots.length <= 200,
    view: { scale: 1, ox: 0, oy: 0 }, // screen = (ox + x scale, oy - y scale), CSS pixels
  };
}

/** The URL hash: #t=24.5&robot=7 opens at that time with that robot (by id) selected. */
function createUrlHash(model, state) {
  function read() {
    const params = new URLSearchParams(window.location.hash.slice(1));
    if (params.has('t')) {
      const t = Number(params.get('t'));
      if (Number.isFinite(t)) state.t = Math.min(Math.max(t, 0), model.endTime);
    }
    if (params.has('robot')) {
      const index = model.indexById.get(Number(params.get('robot')));
      state.selected = index === undefined ? -1 : index;
    }
  }

  // Written a moment after the state settles (not while playing): history updates are not free.
  let timer = 0;
  function write() {
    if (state.playing) return;
    clearTimeout(timer);
    timer = setTimeout(() => {
      const parts = [`t=${Number(state.t.toFixed(3))}`];
      if (state.selected >= 0) parts.push(`robot=${model.robots[state.selected].id}`);
      const hash = `#${parts.join('&')}`;
      if (window.location.hash !== hash) window.history.replaceState(null, '', hash);
    }, 150);
  }

  return { read, write };
}
