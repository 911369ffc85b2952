// The embed page: one link's run, animated, with one plot, Play, φ and the
// controller, for a frame in another site (embed.html#v=3&…). It reads the
// link as the full page does and shows the same numbers; it has no rig
// panel and no code that reaches Web Serial or WebUSB, and its server
// denies both (Permissions-Policy serial=(), usb=()).

import init, { params, Sim } from '../pkg/bowden_wasm.js';
import { control } from './controls.js';
import { fullPageUrl, plotFromQuery } from './embed-link.js';
import { Mechanism } from './mechanism.js';
import { showMetrics } from './panels.js';
import { captionOf, mechanismFrame, readColumns, RUN_PLOTS, runTensionScale, sampleIndex, showPlaying } from './run-view.js';
import { addressFollower, fragmentOf } from './url.js';

const $ = (id) => document.getElementById(id);

/** The parameters the embed lets a reader change, in this order. */
const EMBED_KEYS = ['phi_deg', 'ctrl'];

let sim;
let mechanism;
let plot;
let plotSpec;
let cols = null;
let tensionMaxN = 20;
let simTime = 0;
let playing = false;
let lastFrame = null;
const refreshers = [];
// The link's problems, shown until an edit, and a bad `plot`'s, shown while
// the address asks for it.
let linkErrors = [];
let plotError = null;
// A bad link stays in the address as it came until the reader edits, as on
// the full page; then the page's own link replaces it.
let keepLinkUntilEdit = false;
const followAddress = addressFollower(() => sim.link());

/** Speed of the animation against the run's own time: the full page's default. */
const SPEED = 0.25;

function showProblems() {
  const problems = plotError ? [...linkErrors, plotError] : linkErrors;
  const note = $('link-error');
  note.hidden = problems.length === 0;
  note.textContent = problems.length === 0 ? '' : `Defaults stand in: ${problems.join('; ')}`;
}

function loadFromUrl() {
  linkErrors = Array.from(sim.loadLink(fragmentOf(location)));
  keepLinkUntilEdit = linkErrors.length > 0;
  showProblems();
  refreshers.forEach((r) => r());
}

function simulate() {
  sim.run();
  cols = readColumns(sim);
  tensionMaxN = runTensionScale(sim, cols);
  $('mechanism').dataset.tensionMaxN = String(tensionMaxN);
  plot.setData(plotSpec.data(cols));
  showMetrics($('metrics'), sim.metrics());
  $('digest').textContent = sim.digest();
  $('mech-caption').textContent = captionOf(sim);
  $('mech-caption').title = $('mech-caption').textContent;
  const link = sim.link();
  $('open-full').href = fullPageUrl(location.href, link);
  if (!keepLinkUntilEdit) followAddress();
  if (simTime > (cols.t.at(-1) ?? 0)) simTime = 0;
  drawFrame();
  $('status').textContent = `Simulated ${cols.t.length} control samples.`;
}

function onChange(key, text) {
  keepLinkUntilEdit = false;
  linkErrors = [];
  showProblems();
  try {
    sim.set(key, text);
  } catch (err) {
    return err?.message ?? String(err);
  }
  simulate();
  return null;
}

function drawFrame() {
  const i = sampleIndex(cols, simTime);
  if (i === null) return;
  mechanism.draw(mechanismFrame(sim, cols, i, tensionMaxN));
  if (plotSpec.time) {
    const x = plot.valToPos(cols.t[i], 'x');
    if (Number.isFinite(x)) plot.setCursor({ left: x, top: 10 });
  } else {
    plot.redraw(false, false);
  }
}

function setPlaying(on) {
  playing = on;
  showPlaying($('play'), on);
}

function animate(now) {
  if (playing && lastFrame !== null && cols) {
    simTime += ((now - lastFrame) / 1000) * SPEED;
    if (simTime > (cols.t.at(-1) ?? 0)) simTime = 0;
    drawFrame();
  }
  lastFrame = now;
  requestAnimationFrame(animate);
}

async function main() {
  await init();
  sim = new Sim();
  const table = params();
  mechanism = new Mechanism($('mechanism'));
  const asked = plotFromQuery(location.search, Object.keys(RUN_PLOTS));
  plotError = asked.error;
  plotSpec = RUN_PLOTS[asked.plot];
  $('plot-title').textContent = plotSpec.title;
  document.body.dataset.plot = asked.plot;
  plot = plotSpec.make($('plot'), () => sampleIndex(cols, simTime), { fill: true });
  for (const key of EMBED_KEYS) {
    const spec = table.find((p) => p.key === key);
    $('embed-params').append(control(spec, onChange, (k) => sim.get(k), refreshers));
  }
  loadFromUrl();
  simulate();
  $('play').addEventListener('click', () => setPlaying(!playing));
  window.addEventListener('hashchange', () => {
    if (fragmentOf(location) === sim.link()) return;
    loadFromUrl();
    simulate();
  });
  // It plays at once, as a figure in a slide should, unless the reader
  // asks for less motion; Pause stops it.
  setPlaying(!matchMedia('(prefers-reduced-motion: reduce)').matches);
  requestAnimationFrame(animate);
  document.body.dataset.ready = 'true';
}

main().catch((err) => {
  const note = $('link-error');
  note.hidden = false;
  note.textContent = `The simulation could not start: ${err?.message ?? err}`;
  console.error(err);
});
