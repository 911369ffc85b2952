// The page: the core in wasm, controls generated from its parameter table,
// plots, the animated mechanism, and the URL as the state. JS moves numbers
// from the core to the DOM; it computes none of them.

import init, { checkBudget, fig2Marker, fig6Points, figure, lessonLink, lessons, paperTable1, params, presets, Sim } from '../pkg/bowden_wasm.js';
import { Cancelled, ComputePool, computeWorkers, poolSize } from './compute-pool.js';
import { OnScreen } from './on-screen.js';
import { setupCalibration } from './calibration.js';
import { buildControls } from './controls.js';
import { formatMetric, toDegrees } from './format.js';
import { Mechanism } from './mechanism.js';
import { fillTable, showGainCheck, showMetrics, showTable1, METRIC_ROWS } from './panels.js';
import { figurePlot, timePlot } from './plots.js';
import { captionOf, mechanismFrame, readColumns, RUN_PLOTS, runTensionScale, sampleIndex, showPlaying } from './run-view.js';
import { setupEmbedDialog } from './embed-dialog.js';
import { addressFollower, fragmentOf, urlFor } from './url.js';
import { setupRigPanel } from './rig-panel.js';
import { LessonPanel, parseLessonFragment, setupPresets } from './lessons.js';
import { Presentation } from './present.js';
import { registerOffline } from './offline.js';
import { setupIdentify } from './identify.js';
import { setupTune } from './tune.js';

const $ = (id) => document.getElementById(id);
const status = $('status');

/** Timings for the benchmark script: re-simulation + redraw, and frames. */
const perf = { resim: [], frames: [] };
window.__bowdenPerf = perf;

let sim;
let pool;
let cols = null;
let plots;
let onScreen;
let mechanism;
let refreshControls;
let playing = false;
let speed = 0.25;
let simTime = 0;
let lastFrame = null;
let pendingRun = false;
let lessonPanel = null;
let presentation = null;

function showError(message) {
  status.textContent = message;
  status.classList.add('error');
}

function currentIndex() {
  return sampleIndex(cols, simTime);
}

// Dash styles that tell four overlapping series apart without colour.
const SERIES_DASHES = [undefined, [8, 4], [2, 3], [10, 3, 2, 3]];

/** Each plot's maker, so that the page can build them a task at a time. */
const PLOT_MAKERS = {
  ...Object.fromEntries(Object.entries(RUN_PLOTS).map(([name, p]) => [name, () => p.make($(`plot-${name}`), currentIndex)])),
  fig2: () => figurePlot(
    $('plot-fig2'),
    'φ (deg)',
    '|w| (rad/s²)',
    [
      { label: 'μ = 0.05', color: '--series-1', dash: SERIES_DASHES[0] },
      { label: 'μ = 0.1', color: '--series-2', dash: SERIES_DASHES[1] },
      { label: 'μ = 0.15', color: '--series-3', dash: SERIES_DASHES[2] },
      { label: 'μ = 0.2', color: '--series-4', dash: SERIES_DASHES[3] },
    ],
    { marker: () => fig2Mark },
  ),
  fig6: () => figurePlot(
    $('plot-fig6'),
    'f (Hz)',
    'θs/θm (%)',
    [0, 90, 180, 360].map((phi, i) => ({ label: `φ = ${phi}°`, color: `--series-${i + 1}`, dash: SERIES_DASHES[i], points: true, digits: 1, unit: ' %' })),
    { logX: true },
  ),
};

/**
 * Lets the browser run other tasks (input, paint) before going on. Not a
 * timer: the browser throttles timers in a page it considers hidden (to one
 * a second, or less), and the set-up yields more than ten times.
 */
const yieldTask = () =>
  globalThis.scheduler?.yield
    ? globalThis.scheduler.yield()
    : new Promise((resolve) => {
        const channel = new MessageChannel();
        channel.port1.onmessage = () => resolve();
        channel.port2.postMessage(null);
      });

/**
 * Resolves after the next frame is painted (a task queued from its
 * requestAnimationFrame), or in 100 ms if no frame comes. A hidden tab
 * paints no frames and stretches its timers to a second, so there it is
 * the next task.
 */
const nextFrame = () =>
  document.visibilityState === 'hidden'
    ? yieldTask()
    : new Promise((resolve) => {
        requestAnimationFrame(() => setTimeout(resolve, 0));
        setTimeout(resolve, 100);
      });

/** Hovering θ moves the animation (followCursor): hooked once per θ plot. */
function hookCursor() {
  const hooks = (plots.theta.hooks.setCursor ??= []);
  if (!hooks.includes(followCursor)) hooks.push(followCursor);
}

/** Gives plot `name` its data, drawn now if it is on screen, else when it is. */
function setPlotData(name, data) {
  if (!plots[name]) {
    // Not built yet (the page's first run comes before its plots): the
    // plot is built with it.
    firstData[name] = data;
    return;
  }
  latestData[name] = data;
  onScreen.when(plots[name].root, 'data', () => plots[name].setData(data));
}

// The data each built plot was last given, drawn or still waiting to come
// on screen: what a rebuild (the presentation mode) builds it with.
const latestData = {};

/** Redraws plot `name` (its marker moved), now or when it comes on screen. */
function redrawPlot(name) {
  if (!plots[name]) return;
  onScreen.when(plots[name].root, 'redraw', () => plots[name].redraw(false, false));
}

// The first run's data of the plots not yet built.
const firstData = {};

function updatePlots() {
  const c = cols;
  for (const [name, p] of Object.entries(RUN_PLOTS)) setPlotData(name, p.data(c));
  $('plot-theta').dataset.points = String(c.t.length);
}

// Where this run sits in Fig. 2: its φ and |w| at its own μ.
let fig2Mark = null;

function updateFig2() {
  const link = sim.link();
  const fig = figure('fig2', link);
  const [x, y] = fig2Marker(link);
  fig2Mark = { x, y, label: `φ = ${sim.get('phi_deg')}°, μ = ${sim.get('mu')}` };
  $('plot-fig2').dataset.marker = `${x},${y}`;
  setPlotData('fig2', fig.columns.map((col) => col.values));
}

/**
 * Builds every plot again (the presentation mode changes their type and
 * line sizes, which uPlot takes when a plot is built) with its data.
 */
function rebuildPlots() {
  for (const [name, make] of Object.entries(PLOT_MAKERS)) {
    const old = plots[name];
    // Not built yet: it will be, at the new scale.
    if (!old) continue;
    // The newest data it was given, not the last it drew: an off-screen
    // plot may have a newer run waiting, which forget() drops.
    const data = latestData[name] ?? old.data;
    onScreen.forget(old.root);
    old.destroy();
    plots[name] = make();
    onScreen.watch(plots[name].root);
    if (data && data.length && data[0] !== undefined) setPlotData(name, data);
  }
  if (plots.theta) hookCursor();
  if (plots.compare) {
    const data = plots.compare.data;
    plots.compare.destroy();
    plots.compare = null;
    // Whatever the Compare: one still building its table has its plot
    // already, and no link yet.
    makeComparePlot().setData(data);
  }
}

function updateCaption() {
  $('mech-caption').textContent = captionOf(sim);
}

// The tension colour scale of the run: fixed for all its frames, so a
// colour means the same tension from the first frame to the last.
let tensionScaleN = 20;

/** Re-simulates and redraws everything that depends on the scenario. */
function simulate() {
  const start = performance.now();
  sim.run();
  cols = readColumns(sim);
  tensionScaleN = runTensionScale(sim, cols);
  $('mechanism').dataset.tensionMaxN = String(tensionScaleN);
  updatePlots();
  showMetrics($('metrics'), sim.metrics());
  showGainCheck($('gain-check'), $('gain-summary'), sim.gainCheck());
  $('digest').textContent = sim.digest();
  updateFig2();
  updateCaption();
  markFig6();
  markStale();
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

// The URL follows at most 4 times a second (url.js says why).
// The address follows the run; while a lesson's step is what runs, it is
// the lesson's link.
const followAddress = addressFollower(() => {
  const link = sim.link();
  return lessonPanel?.fragmentFor(link) ?? link;
});
// A link with problems stays in the address bar, as the user typed or
// received it, until the user edits something: then the page's own link
// replaces it.
let keepLinkUntilEdit = false;

function scheduleUrlUpdate() {
  if (!keepLinkUntilEdit) followAddress();
}

function onChange(key, text) {
  keepLinkUntilEdit = false;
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
  mechanism.draw(mechanismFrame(sim, cols, i, tensionScaleN));
  $('scrub').value = String(i);
  $('time-readout').textContent = `t = ${cols.t[i].toFixed(3)} s`;
  if (!plots.theta) return;
  onScreen.when(plots.theta.root, 'cursor', () => {
    // Run later, when the plot scrolls in: moving the cursor must not move
    // the animation back (followCursor).
    const was = drawingFrame;
    drawingFrame = true;
    try {
      const x = plots.theta.valToPos(cols.t[currentIndex()], 'x');
      if (Number.isFinite(x)) plots.theta.setCursor({ left: x, top: 10 });
    } finally {
      drawingFrame = was;
    }
  });
  redrawPlot('phase');
  redrawPlot('observer');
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
  showPlaying($('play'), on);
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
  const dismiss = document.createElement('button');
  dismiss.type = 'button';
  dismiss.className = 'secondary dismiss';
  dismiss.textContent = 'Dismiss';
  dismiss.setAttribute('aria-label', 'Dismiss the link problems');
  dismiss.addEventListener('click', () => {
    banner.hidden = true;
  });
  const note = document.createElement('p');
  note.className = 'hint';
  note.textContent = 'The address bar keeps the link as it came until you change a setting.';
  banner.replaceChildren(title, list, note, dismiss);
  banner.hidden = false;
}

function loadFromUrl() {
  const fragment = fragmentOf(location);
  const lesson = parseLessonFragment(fragment);
  if (lesson && lessonPanel) {
    try {
      // The panel loads the step's link (through loadLesson) and runs it.
      lessonPanel.open(lesson.id, lesson.step);
      showLinkErrors([]);
      keepLinkUntilEdit = false;
      return false;
    } catch (err) {
      showLinkErrors([err?.message ?? String(err)]);
      keepLinkUntilEdit = true;
      sim.loadLink('');
      refreshControls?.();
      return true;
    }
  }
  const errors = Array.from(sim.loadLink(fragment));
  showLinkErrors(errors);
  keepLinkUntilEdit = errors.length > 0;
  refreshControls?.();
  return true;
}

/** Makes `link` (a lesson step's) the page's scenario and runs it. */
function loadLesson(link) {
  sim.loadLink(link);
  refreshControls?.();
  simulate();
}

/** Opens a preset: its link, then the card that shows it. */
/**
 * Opens `fragment` (a link or a lesson's) as a new history entry, at once.
 * Not through `location.hash`: its hashchange comes a task later, and the
 * address follower, due from an edit just before, could put the old link
 * back first and lose the new one.
 */
function openFragment(fragment) {
  history.pushState(null, '', `#${fragment}`);
  if (loadFromUrl()) simulate();
}

function openPreset(preset) {
  openFragment(preset.link);
  const target = $(preset.focus);
  target?.closest('.card')?.scrollIntoView({ behavior: 'smooth', block: 'start' });
  if (preset.focus === 'plot-fig6') setTimeout(computeFig6, 0);
}

/** The compute pool's running batches show here, with one Cancel. */
function showWork(text) {
  $('work-status').textContent = text;
  $('cancel-work').hidden = false;
}

/** Ends what showWork showed: with `err`'s message if it failed. */
function endWork(text = '') {
  $('work-status').textContent = text;
  $('cancel-work').hidden = !pool.busy('compare') && !pool.busy('table1');
}

/** The message of a failed batch, or null if it was cancelled. */
function failure(err) {
  return err instanceof Cancelled ? null : String(err?.message ?? err);
}

/** The Compare plot, built on first use. */
function makeComparePlot() {
  if (!plots.compare) {
    plots.compare = timePlot($('plot-compare'), 'θs (deg)', [
      { label: 'θd', color: '--ref', dash: [6, 4] },
      { label: 'twisting', color: '--series-1', width: 2 },
      { label: 'PID', color: '--series-2', width: 2, dash: SERIES_DASHES[1] },
      { label: 'adaptive (stand-in)', color: '--series-3', width: 2, dash: SERIES_DASHES[2] },
    ]);
  }
  return plots.compare;
}

async function compare() {
  const link = sim.link();
  const ctrls = ['twisting', 'pid', 'adaptive'];
  let runs;
  try {
    checkBudget('run', link);
    showWork('Comparing: 0 of 3 runs…');
    runs = await pool.run('compare', ctrls.map((ctrl) => ({ kind: 'compare-run', link, ctrl })), (done, n) => showWork(`Comparing: ${done} of ${n} runs…`));
  } catch (err) {
    endWork(failure(err) ?? 'Compare cancelled.');
    return;
  }
  endWork('');
  // The reference of the run compared, whatever an edit meanwhile changes.
  const ref = cols.ref;
  const panel = $('compare-panel');
  panel.hidden = false;
  // The panel's layout, its plot (built on first use) and its table, a
  // task each: together they can hold the main thread past 50 ms.
  await yieldTask();
  makeComparePlot().setData([runs[0].t, ref, ...runs.map((r) => toDegrees(r.theta))]);
  await yieldTask();
  const rows = METRIC_ROWS.filter(([key]) => runs.some((r) => r.metrics[key] !== null)).map(([key, name]) => [
    name,
    ...runs.map((r) => formatMetric(key, r.metrics[key])),
  ]);
  rows.push(['digest', ...runs.map((r) => r.digest)]);
  fillTable($('compare-table'), ['', 'twisting', 'PID', 'adaptive (stand-in)'], rows);
  panel.dataset.runs = String(runs.length);
  compareLink = link;
  markStale();
  panel.scrollIntoView({ behavior: 'smooth', block: 'start' });
}

async function reproduceTable1() {
  const link = sim.link();
  const start = performance.now();
  let result;
  try {
    checkBudget('table1', link);
    const jobs = [];
    for (const ctrl of ['twisting', 'pid', 'adaptive']) {
      for (const phi of [0, 90, 180, 360]) jobs.push({ kind: 'table1-cell', link, ctrl, phi });
    }
    showWork('Table I: 0 of 12 cells…');
    const cells = await pool.run('table1', jobs, (done, n) => showWork(`Table I: ${done} of ${n} cells…`));
    showWork('Table I: checking the trends…');
    [result] = await pool.run('table1', [{ kind: 'table1-assemble', link, cells }]);
  } catch (err) {
    endWork(failure(err) ?? 'Table I cancelled.');
    return;
  }
  endWork(`Table I: 12 runs in ${(performance.now() - start).toFixed(0)} ms, off the main thread.`);
  table1Link = link;
  markStale();
  const panel = $('table1-panel');
  showTable1($('table1-table'), $('table1-trends'), result, paperTable1());
  panel.hidden = false;
  panel.scrollIntoView({ behavior: 'smooth', block: 'start' });
}

let fig6Link = null;
// The links the comparison and Table I were computed for.
let compareLink = null;
let table1Link = null;

/** Says so on Compare and Table I when they are for earlier settings. */
function markStale() {
  const link = sim.link();
  $('compare-stale').hidden = compareLink === null || compareLink === link;
  $('table1-stale').hidden = table1Link === null || table1Link === link;
}

async function computeFig6() {
  const note = $('fig6-status');
  const cancel = $('cancel-fig6');
  const link = sim.link();
  const start = performance.now();
  const [freqs, phis] = fig6Points();
  let ratios;
  try {
    checkBudget('fig6', link);
    const jobs = phis.flatMap((phi) => freqs.map((freq) => ({ kind: 'ratio', link, phi, freq })));
    note.textContent = `Computing: 0 of ${jobs.length} sine runs…`;
    cancel.hidden = false;
    ratios = await pool.run('fig6', jobs, (done, n) => {
      note.textContent = `Computing: ${done} of ${n} sine runs…`;
    });
  } catch (err) {
    cancel.hidden = true;
    note.textContent = failure(err) ?? 'Cancelled; the curves shown are the earlier ones.';
    return;
  }
  cancel.hidden = true;
  fig6Link = link;
  setPlotData('fig6', [freqs, ...phis.map((_, i) => ratios.slice(i * freqs.length, (i + 1) * freqs.length))]);
  note.textContent = `Computed in ${(performance.now() - start).toFixed(0)} ms for these settings, off the main thread.`;
  markFig6();
}

/** Says when the Fig. 6 curves were computed for other settings. */
function markFig6() {
  if (fig6Link !== null && fig6Link !== sim.link()) {
    $('fig6-status').textContent = 'Computed for earlier settings; compute again to update.';
  }
}

function wire() {
  $('skip-to-params').addEventListener('click', () => {
    $('controls').querySelector('input, select, button')?.focus();
  });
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
  // Each export is named by its run's digest; the CSV's first line and the
  // JSON's `link` say which settings made it.
  $('export-csv').addEventListener('click', () => download(`bowden-${sim.digest()}.csv`, sim.csv(), 'text/csv'));
  $('export-json').addEventListener('click', () => download(`bowden-${sim.digest()}.json`, sim.json(), 'application/json'));
  $('open-about').addEventListener('click', () => $('about').showModal());
  $('close-about').addEventListener('click', () => $('about').close());
  $('compare').addEventListener('click', compare);
  $('reproduce').addEventListener('click', reproduceTable1);
  $('table1-again').addEventListener('click', reproduceTable1);
  $('compare-again').addEventListener('click', compare);
  $('compute-fig6').addEventListener('click', computeFig6);
  $('cancel-fig6').addEventListener('click', () => pool.cancel('fig6'));
  $('cancel-work').addEventListener('click', () => {
    pool.cancel('compare');
    pool.cancel('table1');
  });
  $('reset').addEventListener('click', () => {
    keepLinkUntilEdit = false;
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
  window.addEventListener('hashchange', followHash);
}

/**
 * Opens the address's run when it is not the page's own (the page writes
 * its link there as the run changes). Whether a run was loaded.
 */
function followHash() {
  const fragment = fragmentOf(location);
  if (fragment === sim.link()) return false;
  if (lessonPanel?.active && fragment === lessonPanel.fragmentFor(sim.link())) return false;
  const loaded = loadFromUrl();
  if (loaded) simulate();
  return loaded;
}

/**
 * The core, compiled once for the page and its workers: each worker is
 * handed the module rather than fetching and compiling 700 KB of wasm
 * itself. Streaming compiles as the bytes arrive; a server that does not
 * say application/wasm gets the bytes compiled whole.
 */
async function compileCore() {
  const url = new URL('../pkg/bowden_wasm_bg.wasm', import.meta.url);
  try {
    return await WebAssembly.compileStreaming(fetch(url));
  } catch (err) {
    if (!(err instanceof TypeError)) throw err;
    const response = await fetch(url);
    if (!response.ok) throw new Error(`${url.pathname}: HTTP ${response.status}`);
    return WebAssembly.compile(await response.arrayBuffer());
  }
}

async function main() {
  const core = await compileCore();
  await init({ module_or_path: core });
  pool = new ComputePool(poolSize(), computeWorkers(core));
  sim = new Sim();
  const table = params();
  mechanism = new Mechanism($('mechanism'));
  plots = {};
  onScreen = new OnScreen();
  window.addEventListener('beforeprint', () => onScreen.flush());
  refreshControls = buildControls($('controls'), table, { onChange, getValue: (key) => sim.get(key) });
  // Each step of the set-up a task of its own, for the same reason: together
  // the steps below held the main thread for over 50 ms on a cold load.
  await yieldTask();
  lessonPanel = new LessonPanel({
    list: lessons(),
    pool,
    stepLink: lessonLink,
    load: loadLesson,
    go: openFragment,
  });
  setupPresets(presets(), openPreset);
  presentation = new Presentation({ rebuild: rebuildPlots, mechanism });
  await yieldTask();
  const hashAtLoad = location.hash;
  let loaded = loadFromUrl();
  await yieldTask();
  if (loaded) simulate();
  // The plots after the first run, each built with its data, a plot a
  // frame: its first draw is then part of its building. Drawing the first
  // run into plots already built was one task of several draws, and plots
  // built within one frame made that frame's rendering long (the
  // compositor takes every new canvas at once): each over 50 ms.
  for (const [name, make] of Object.entries(PLOT_MAKERS)) {
    await nextFrame();
    plots[name] = make();
    onScreen.watch(plots[name].root);
    if (firstData[name]) plots[name].setData(firstData[name]);
    delete firstData[name];
    // For the benchmark script: the first plot (θ) is on the page, with
    // the run.
    if (name === 'theta') performance.mark('bowden-first-plot');
  }
  hookCursor();
  // An address that changed while the plots were built (Back, a link typed
  // in) is not yet followed (wire() is below): its run, not the old one.
  if (location.hash !== hashAtLoad && followHash()) loaded = true;
  // The first run's frame placed no cursor: θ was not built yet.
  if (cols) drawFrame();
  // A page that says it is ready shows its run's link already, not a
  // quarter of a second later.
  if (loaded && !keepLinkUntilEdit) followAddress.now();
  await yieldTask();
  wire();
  requestAnimationFrame(tick);
  await yieldTask();
  const identify = setupIdentify({ pool, open: openFragment });
  const rigPanel = setupRigPanel({ core, getLink: () => sim.link(), download, identify: identify.addStored });
  await yieldTask();
  setupEmbedDialog({ getLink: () => sim.link() });
  setupCalibration({ pool, getLink: () => sim.link(), get: (key) => sim.get(key), open: openFragment });
  await yieldTask();
  setupTune({ pool, getLink: () => sim.link(), open: openFragment });
  document.body.dataset.ready = 'true';
  // After the page is up: the worker then caches this build for offline use.
  registerOffline();
  // The amplitude response: in the workers, once, after the first paint;
  // then, when the page is idle, the rig's worker, so that a Connect finds
  // it ready.
  setTimeout(() => computeFig6().finally(() => whenIdle(() => rigPanel.warm())), 300);
}

/** Runs `job` when the main thread is idle, at the latest in a second. */
function whenIdle(job) {
  if (typeof requestIdleCallback === 'function') requestIdleCallback(job, { timeout: 1000 });
  else setTimeout(job, 200);
}

main().catch((err) => {
  showError(`The simulation could not start: ${err?.message ?? err}`);
  console.error(err);
});
