// The hardware panel's live plot: the recording as it comes in (θd and θ
// measured) with the simulated run of the same settings drawn over it. The
// simulation starts where the rig's arm did, at the recording's first
// measured angle (bowden_core::sim::run_from), so a run re-armed away from
// zero is compared with its own twin, not with a run from 0.

import { Sim } from '../pkg/bowden_wasm.js';
import { envelope } from './envelope.js';
import { toDegrees } from './format.js';
import { timePlot } from './plots.js';

const DEG = 180 / Math.PI;

/**
 * The plot in `el`. `begin(link)` starts a recording of `columns` for the
 * scenario `link`; `add(cols)` appends rows (column → array); `show(cols)`
 * replaces them with a whole recording; `draw()` redraws now and
 * `queueDraw()` at most 4 times a second. `overlay` is false for a jog,
 * which follows the user's targets, not the scenario's experiment.
 */
export function livePlot(el, columns) {
  const plot = timePlot(el, 'angle (deg)', [
    { label: 'θd', color: '--ref', dash: [6, 4] },
    { label: 'θ measured (rig)', color: '--theta', width: 2 },
    { label: 'θs simulated, same settings', color: '--accent', dash: [3, 3] },
  ]);
  let link = null;
  let overlay = true;
  let live = null;
  let plotted = null;
  let simTheta = null;
  let simH = 0;
  let drawQueued = false;
  let running = false;

  /** The simulated twin, from the recording's first measured angle. */
  function simulate(theta0Rad) {
    simTheta = null;
    simH = 0;
    if (!overlay || link === null) return;
    const sim = new Sim();
    try {
      sim.loadLink(link);
      sim.runFrom(theta0Rad);
      simTheta = toDegrees(sim.column('theta_s_rad'));
      const t = sim.column('t_s');
      simH = t.length > 1 ? t[1] - t[0] : 0;
    } finally {
      sim.free();
    }
  }

  function begin(runLink, { jog = false } = {}) {
    link = runLink;
    overlay = !jog;
    live = Object.fromEntries(columns.map((c) => [c, []]));
    plotted = { t: [], ref: [], theta: [], sim: [] };
    simTheta = null;
    el.dataset.sim0 = '';
  }

  function add(cols) {
    if (!live) begin(link);
    const first = live.t_s.length === 0 && cols.theta_rad.length > 0;
    for (const c of columns) for (const v of cols[c]) live[c].push(v);
    if (first) {
      simulate(live.theta_rad[0]);
      el.dataset.sim0 = simTheta ? String(simTheta[0]) : '';
    }
  }

  function draw() {
    if (!live) return;
    for (let i = plotted.t.length; i < live.t_s.length; i++) {
      plotted.t.push(live.t_s[i]);
      plotted.ref.push(live.ref_rad[i] * DEG);
      plotted.theta.push(live.theta_rad[i] * DEG);
      // The simulated run at the recording's own times: a period that
      // started late moved the rig's grid, so sample i is not always at i·h.
      const j = simH > 0 ? Math.round(live.t_s[i] / simH) : -1;
      plotted.sim.push(simTheta && j >= 0 && j < simTheta.length ? simTheta[j] : null);
    }
    const series = [plotted.ref, plotted.theta, plotted.sim];
    // While the loop runs, two points a pixel: the same picture, for a
    // fraction of the drawing on the cores the loop shares.
    plot.setData(running ? envelope(plotted.t, series, Math.max(100, Math.round(plot.width))) : [plotted.t, ...series]);
    el.dataset.points = String(plotted.t.length);
  }

  function queueDraw() {
    if (drawQueued) return;
    drawQueued = true;
    setTimeout(() => {
      drawQueued = false;
      draw();
    }, 250);
  }

  return {
    begin,
    add,
    draw,
    queueDraw,
    /** A whole recording, shown at once. */
    show(runLink, cols, options = {}) {
      begin(runLink, options);
      add(cols);
      draw();
    },
    set running(on) {
      running = on;
    },
  };
}
