// The page shell: load the wasm core, run the scenario, plot and report.
// JS moves numbers from the core to the DOM; it computes none of them.

import init, { Sim } from '../pkg/bowden_wasm.js';
import uPlot from '../vendor/uplot/uPlot.esm.js';
import { formatMetric, toDegrees } from './format.js';

const status = document.getElementById('status');

function showError(message) {
  status.textContent = message;
  status.classList.add('error');
}

function cssVar(name) {
  return getComputedStyle(document.documentElement).getPropertyValue(name).trim();
}

function plotTheta(sim) {
  const t = sim.column('t_s');
  const ref = toDegrees(sim.column('ref_rad'));
  const theta = toDegrees(sim.column('theta_s_rad'));
  const host = document.getElementById('plot-theta');
  const axis = { stroke: cssVar('--fg-muted'), grid: { stroke: cssVar('--grid') }, ticks: { stroke: cssVar('--grid') } };
  const opts = {
    width: Math.max(320, host.clientWidth),
    height: 360,
    scales: { x: { time: false } },
    axes: [
      { ...axis, label: 't (s)' },
      { ...axis, label: 'angle (deg)' },
    ],
    series: [
      { label: 't (s)', value: (u, v) => (v == null ? '—' : v.toFixed(3)) },
      { label: 'θd reference', stroke: cssVar('--ref'), width: 1.5, dash: [6, 4], value: (u, v) => (v == null ? '—' : `${v.toFixed(2)}°`) },
      { label: 'θs', stroke: cssVar('--theta'), width: 2, value: (u, v) => (v == null ? '—' : `${v.toFixed(2)}°`) },
    ],
  };
  const plot = new uPlot(opts, [t, ref, theta], host);
  host.dataset.points = String(t.length);
  new ResizeObserver(() => plot.setSize({ width: Math.max(320, host.clientWidth), height: 360 })).observe(host);
}

function showMetrics(sim) {
  const metrics = sim.metrics();
  for (const dd of document.querySelectorAll('[data-metric]')) {
    const key = dd.dataset.metric;
    const value = metrics[key];
    dd.textContent = formatMetric(key, value);
    // The exact number, for anyone (or any test) that wants every bit.
    dd.dataset.value = value === undefined ? '' : String(value);
  }
  document.getElementById('digest').textContent = sim.digest();
}

async function main() {
  await init();
  const sim = new Sim();
  plotTheta(sim);
  showMetrics(sim);
  status.textContent = `Simulated ${sim.len} control samples.`;
  document.body.dataset.ready = 'true';
}

main().catch((err) => {
  showError(`The simulation could not start: ${err?.message ?? err}`);
  console.error(err);
});
