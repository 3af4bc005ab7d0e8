/* multinav viewer, the timeline: seeking, stepping one interval, playing at a speed. It changes
 * only the state's time and play flags and tells the page through `on`: moved() after a seek,
 * frame() for each frame while playing, playingChanged() and speedChanged(). */
'use strict';
/* exported createTimeline */

function createTimeline(model, state, on) {
  const speeds = [0.25, 0.5, 1, 2, 4, 8, 16, 32, 64];
  const { dt, endTime, eps } = model;

  function seek(t) {
    state.t = Math.min(Math.max(t, 0), endTime);
    on.moved();
  }

  function pause() {
    if (!state.playing) return;
    state.playing = false;
    on.playingChanged();
  }

  function stepInterval(direction) {
    const k = direction > 0 ? Math.floor(state.t / dt + eps) + 1 : Math.ceil(state.t / dt - eps) - 1;
    pause();
    seek(k * dt);
  }

  let lastFrame = 0;
  function tick(now) {
    if (!state.playing) return;
    const elapsed = Math.min(0.25, (now - lastFrame) / 1000);
    lastFrame = now;
    state.t = Math.min(endTime, state.t + elapsed * state.speed);
    on.frame();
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
    on.playingChanged();
    lastFrame = performance.now();
    requestAnimationFrame(tick);
  }

  function togglePlay() {
    if (state.playing) pause(); else play();
  }

  function changeSpeed(direction) {
    const i = speeds.indexOf(state.speed) + direction;
    state.speed = speeds[Math.min(Math.max(i, 0), speeds.length - 1)];
    on.speedChanged();
  }

  return { speeds, seek, stepInterval, play, pause, togglePlay, changeSpeed };
}
