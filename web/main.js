// The page: the core in wasm, controls generated from its parameter table,
// plots, the animated mechanism, and the URL as the state. JS moves numbers
// from the core to the DOM; it computes none of them.

import init, { figure, paperTable1, params, Sim, table1 } from '../pkg/bowden_wasm.js';
import { buildControls } from './controls.js';
import { formatMetric, toDegrees } from './format.js';
import { Mechanism } from './mechanism.js';
import { fillTable, showGainCheck, showMetrics, showTable1, METRIC_ROWS } from './panels.js';
import { figurePlot, phasePlot, timePlot } from './plots.js';
import { fragmentOf, urlFor } from './url.js';
import { setupRigPanel } from './rig-panel.js';

const $ = (id) => document.getElementById(id);
const status = $('status');

/** Timings for the benchmark script: re-simulation + redraw, and frames. */
const perf = { resim: [], frames: [] };
window.__bowdenPerf = perf;

let sim;
let cols = null;
let plots;
let mechanism;
let refreshControls;
let playing = false;
let speed = 0.25;
let simTime = 0;
let lastFrame = null;
let pendingRun = false;

function showError(message) {
  status.textContent = message;
  status.classList.add('error');
}

function num(key) {
  return Number(sim.get(key));
}

function readColumns() {
  const c = (name) => sim.column(name);
  const t = c('t_s');
  const theta = toDegrees(c('theta_s_rad'));
  const ref = toDegrees(c('ref_rad'));
  const omega = toDegrees(c('omega_s_rad_s'));
  const velHat = toDegrees(c('vel_hat_rad_s'));
  const thetaHat = toDegrees(c('theta_hat_rad'));
  const refVel = new Float64Array(t.length);
  for (let i = 1; i < t.length; i++) refVel[i] = (ref[i] - ref[i - 1]) / (t[i] - t[i - 1]);
  const err = theta.map((v, i) => v - ref[i]);
  const errDot = omega.map((v, i) => v - refVel[i]);
  return {
    t,
    theta,
    thetaM: toDegrees(c('theta_m_rad')),
    ref,
    omega,
    velHat,
    velBd: toDegrees(c('vel_bd_rad_s')),
    tau: c('tau_nm'),
    current: c('current_a'),
    err,
    errDot,
    obsE1: theta.map((v, i) => v - thetaHat[i]),
    obsE2: omega.map((v, i) => v - velHat[i]),
  };
}

function currentIndex() {
  if (!cols || cols.t.length === 0) return null;
  const h = cols.t.length > 1 ? cols.t[1] - cols.t[0] : 1;
  return Math.min(cols.t.length - 1, Math.max(0, Math.round(simTime / h)));
}

function makePlots() {
  return {
    theta: timePlot($('plot-theta'), 'angle (deg)', [
      { label: 'θd', color: '--ref', dash: [6, 4], digits: 2, unit: '°' },
      { label: 'θs', color: '--theta', width: 2, digits: 2, unit: '°' },
      { label: 'θm', color: '--motor-line', digits: 2, unit: '°' },
    ]),
    velocity: timePlot($('plot-velocity'), 'velocity (deg/s)', [
      { label: 'backward difference', color: '--bd', width: 1, digits: 1, unit: '°/s' },
      { label: 'x̂2 observer', color: '--accent', width: 1.8, digits: 1, unit: '°/s' },
      { label: 'θ̇s true', color: '--ref', dash: [4, 3], digits: 1, unit: '°/s' },
    ]),
    torque: timePlot(
      $('plot-torque'),
      'τa (N·m)',
      [
        { label: 'τa', color: '--torque', digits: 3, unit: ' N·m' },
        { label: 'i', color: '--current', scale: 'right', digits: 3, unit: ' A' },
      ],
      { rightLabel: 'i (A)' },
    ),
    phase: phasePlot($('plot-phase'), 'e = θs − θd (deg)', 'ė (deg/s)', '--theta', currentIndex),
    observer: phasePlot($('plot-observer'), 'e1 = θs − x̂1 (deg)', 'e2 = θ̇s − x̂2 (deg/s)', '--accent', currentIndex),
    fig2: figurePlot($('plot-fig2'), 'φ (deg)', '|w| (rad/s²)', [
      { label: 'μ = 0.05', color: '--series-1' },
      { label: 'μ = 0.1', color: '--series-2' },
      { label: 'μ = 0.15', color: '--series-3' },
      { label: 'μ = 0.2', color: '--series-4' },
    ]),
    fig6: figurePlot(
      $('plot-fig6'),
      'f (Hz)',
      'θs/θm (%)',
      [0, 90, 180, 360].map((phi, i) => ({ label: `φ = ${phi}°`, color: `--series-${i + 1}`, points: true, digits: 1, unit: ' %' })),
      { logX: true },
    ),
  };
}

function updatePlots() {
  const c = cols;
  plots.theta.setData([c.t, c.ref, c.theta, c.thetaM]);
  plots.velocity.setData([c.t, c.velBd, c.velHat, c.omega]);
  plots.torque.setData([c.t, c.tau, c.current]);
  plots.phase.setData([null, [c.err, c.errDot]]);
  plots.observer.setData([null, [c.obsE1, c.obsE2]]);
  $('plot-theta').dataset.points = String(c.t.length);
}

function updateFig2() {
  const fig = figure('fig2', sim.link());
  plots.fig2.setData(fig.columns.map((col) => col.values));
}

function updateCaption() {
  const model = sim.get('model').replace('_', ' ');
  const exp = sim.get('exp');
  const ctrl = sim.get('ctrl');
  const what = exp === 'step' ? `a ${sim.get('ref_deg')}° step` : exp === 'sine' ? `a ${sim.get('freq_hz')} Hz sine` : 'a sweep';
  $('mech-caption').textContent = `${model} plant, φ = ${sim.get('phi_deg')}° (the controller assumes ${sim.get('phi_ref_deg')}°), ${ctrl}, ${what}.`;
}

/** Re-simulates and redraws everything that depends on the scenario. */
function simulate() {
  const start = performance.now();
  sim.run();
  cols = readColumns();
  updatePlots();
  showMetrics($('metrics'), sim.metrics());
  showGainCheck($('gain-check'), $('gain-summary'), sim.gainCheck());
  $('digest').textContent = sim.digest();
  updateFig2();
  updateCaption();
  markFig6();
  scheduleUrlUpdate();
  const dur = cols.t.at(-1) ?? 0;
  if (simTime > dur) simTime = 0;
  $('scrub').max = String(Math.max(1, cols.t.length - 1));
  drawFrame();
  perf.resim.push(performance.now() - start);
  if (perf.resim.length > 1000) perf.resim.shift();
  status.textContent = `Simulated ${cols.t.length} control samples (${dur.toFixed(2)} s) in ${(performance.now() - start).toFixed(1)} ms.`;
  status.classList.remove('error');
}

// Chrome refuses more than about 100 history updates in 10 s, and a dragged
// slider re-simulates at every step: the URL follows at most 4 times a
// second, and always ends on the last state.
let urlTimer = null;
function scheduleUrlUpdate() {
  if (urlTimer !== null) return;
  urlTimer = setTimeout(() => {
    urlTimer = null;
    const hash = `#${sim.link()}`;
    if (location.hash !== hash) history.replaceState(null, '', hash);
  }, 250);
}

function onChange(key, text) {
  try {
    sim.set(key, text);
  } catch (err) {
    return err?.message ?? String(err);
  }
  simulate();
  return null;
}

let drawingFrame = false;

/** Hovering a time plot moves the animation to that instant (when paused). */
function followCursor(u) {
  if (drawingFrame || playing || !cols || u.cursor.idx == null) return;
  simTime = cols.t[u.cursor.idx] ?? simTime;
  drawFrame();
}

function drawFrame() {
  drawingFrame = true;
  try {
    drawFrameNow();
  } finally {
    drawingFrame = false;
  }
}

function drawFrameNow() {
  const i = currentIndex();
  if (i === null) return;
  const tau = cols.tau[i];
  mechanism.draw({
    phiDeg: num('phi_deg'),
    thetaSDeg: cols.theta[i],
    thetaMDeg: cols.thetaM[i],
    refDeg: cols.ref[i],
    tauNm: tau,
    tauMaxNm: num('tau_max_nm'),
    loadKg: num('load_kg'),
    armM: num('arm_m'),
    tension: sim.tensionProfile(tau, 48),
    tSecs: cols.t[i],
  });
  $('scrub').value = String(i);
  $('time-readout').textContent = `t = ${cols.t[i].toFixed(3)} s`;
  const x = plots.theta.valToPos(cols.t[i], 'x');
  if (Number.isFinite(x)) plots.theta.setCursor({ left: x, top: 10 });
  plots.phase.redraw(false, false);
  plots.observer.redraw(false, false);
}

function tick(now) {
  if (lastFrame !== null && playing && cols) {
    const start = performance.now();
    const dur = cols.t.at(-1) ?? 0;
    simTime += ((now - lastFrame) / 1000) * speed;
    if (simTime > dur) simTime = 0;
    drawFrame();
    perf.frames.push(performance.now() - start);
    if (perf.frames.length > 2000) perf.frames.shift();
  }
  lastFrame = now;
  requestAnimationFrame(tick);
}

function setPlaying(on) {
  playing = on;
  $('play').textContent = on ? 'Pause' : 'Play';
  $('play').setAttribute('aria-pressed', String(on));
}

function download(name, text, type) {
  const url = URL.createObjectURL(new Blob([text], { type }));
  const a = document.createElement('a');
  a.href = url;
  a.download = name;
  document.body.append(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(url), 1000);
}

function showLinkErrors(errors) {
  const banner = $('link-error');
  if (errors.length === 0) {
    banner.hidden = true;
    banner.replaceChildren();
    return;
  }
  // Built with text nodes only: the link's text never becomes HTML.
  const title = document.createElement('strong');
  title.textContent = `This link has ${errors.length === 1 ? 'a problem' : `${errors.length} problems`}; the rest of it was loaded, and defaults stand in:`;
  const list = document.createElement('ul');
  for (const e of errors) {
    const li = document.createElement('li');
    li.textContent = e;
    list.append(li);
  }
  banner.replaceChildren(title, list);
  banner.hidden = false;
}

function loadFromUrl() {
  const errors = Array.from(sim.loadLink(fragmentOf(location)));
  showLinkErrors(errors);
  refreshControls?.();
}

function compare() {
  const link = sim.link();
  const runs = ['twisting', 'pid', 'adaptive'].map((ctrl) => {
    const s = new Sim();
    s.loadLink(link);
    s.set('ctrl', ctrl);
    s.run();
    const out = { ctrl, t: s.column('t_s'), theta: toDegrees(s.column('theta_s_rad')), metrics: s.metrics(), digest: s.digest() };
    s.free();
    return out;
  });
  const panel = $('compare-panel');
  panel.hidden = false;
  if (!plots.compare) {
    plots.compare = timePlot($('plot-compare'), 'θs (deg)', [
      { label: 'θd', color: '--ref', dash: [6, 4] },
      { label: 'twisting', color: '--series-1', width: 2 },
      { label: 'PID', color: '--series-2', width: 2 },
      { label: 'adaptive (stand-in)', color: '--series-3', width: 2 },
    ]);
  }
  plots.compare.setData([runs[0].t, cols.ref, ...runs.map((r) => r.theta)]);
  const rows = METRIC_ROWS.filter(([key]) => runs.some((r) => r.metrics[key] !== null)).map(([key, name]) => [
    name,
    ...runs.map((r) => formatMetric(key, r.metrics[key])),
  ]);
  rows.push(['digest', ...runs.map((r) => r.digest)]);
  fillTable($('compare-table'), ['', 'twisting', 'PID', 'adaptive (stand-in)'], rows);
  panel.dataset.runs = String(runs.length);
  panel.scrollIntoView({ behavior: 'smooth', block: 'start' });
}

function reproduceTable1() {
  const panel = $('table1-panel');
  status.textContent = 'Running the 12 cells of Table I…';
  const start = performance.now();
  const result = table1(sim.link());
  showTable1($('table1-table'), $('table1-trends'), result, paperTable1());
  panel.hidden = false;
  status.textContent = `Table I: 12 runs in ${(performance.now() - start).toFixed(0)} ms.`;
  panel.scrollIntoView({ behavior: 'smooth', block: 'start' });
}

let fig6Link = null;

function computeFig6() {
  const note = $('fig6-status');
  note.textContent = 'Computing 48 sine runs…';
  // Let the note paint before the work.
  setTimeout(() => {
    const start = performance.now();
    fig6Link = sim.link();
    const fig = figure('fig6', fig6Link);
    plots.fig6.setData(fig.columns.map((c) => c.values));
    note.textContent = `Computed in ${(performance.now() - start).toFixed(0)} ms for these settings.`;
  }, 20);
}

/** Says when the Fig. 6 curves were computed for other settings. */
function markFig6() {
  if (fig6Link !== null && fig6Link !== sim.link()) {
    $('fig6-status').textContent = 'Computed for earlier settings; compute again to update.';
  }
}

function wire() {
  $('play').addEventListener('click', () => setPlaying(!playing));
  $('speed').addEventListener('change', (e) => {
    speed = Number(e.target.value);
  });
  $('scrub').addEventListener('input', (e) => {
    if (!cols) return;
    setPlaying(false);
    simTime = cols.t[Number(e.target.value)] ?? 0;
    drawFrame();
  });
  $('copy-link').addEventListener('click', async () => {
    const url = urlFor(location.href, sim.link());
    const share = $('share');
    share.hidden = false;
    $('share-url').value = url;
    $('share-url').select();
    try {
      await navigator.clipboard.writeText(url);
      $('share-status').textContent = 'Copied.';
    } catch {
      $('share-status').textContent = 'Select the text and copy it.';
    }
  });
  $('export-csv').addEventListener('click', () => download('bowden-run.csv', sim.csv(), 'text/csv'));
  $('export-json').addEventListener('click', () => download('bowden-run.json', sim.json(), 'application/json'));
  $('open-about').addEventListener('click', () => $('about').showModal());
  $('close-about').addEventListener('click', () => $('about').close());
  $('compare').addEventListener('click', compare);
  $('reproduce').addEventListener('click', reproduceTable1);
  $('compute-fig6').addEventListener('click', computeFig6);
  $('reset').addEventListener('click', () => {
    sim.loadLink('');
    showLinkErrors([]);
    refreshControls();
    simulate();
  });
  for (const button of document.querySelectorAll('[data-close]')) {
    button.addEventListener('click', () => {
      $(button.dataset.close).hidden = true;
    });
  }
  window.addEventListener('hashchange', () => {
    if (fragmentOf(location) === sim.link()) return;
    loadFromUrl();
    simulate();
  });
}

async function main() {
  await init();
  sim = new Sim();
  const table = params();
  mechanism = new Mechanism($('mechanism'));
  plots = makePlots();
  plots.theta.hooks.setCursor = [...(plots.theta.hooks.setCursor ?? []), followCursor];
  refreshControls = buildControls($('controls'), table, { onChange, getValue: (key) => sim.get(key) });
  loadFromUrl();
  wire();
  simulate();
  performance.mark('bowden-first-plot');
  requestAnimationFrame(tick);
  setupRigPanel({ getLink: () => sim.link(), download });
  document.body.dataset.ready = 'true';
  // The amplitude response costs a few hundred ms: once, after the first paint.
  setTimeout(computeFig6, 300);
}

main().catch((err) => {
  showError(`The simulation could not start: ${err?.message ?? err}`);
  console.error(err);
});
