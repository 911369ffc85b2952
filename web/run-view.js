// A run as the pages show it: its columns in degrees, the mechanism's frame
// at a sample, the run's tension scale, a caption, and the plots of its
// columns. The full page (main.js) and the embed page (embed.js) both draw
// from here, so one link looks the same in either.

import { toDegrees } from './format.js';
import { phasePlot, timePlot } from './plots.js';

/** The columns of `sim`'s last run, angles in degrees, with the errors the phase portraits plot. */
export function readColumns(sim) {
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

/** The sample of `cols` at time `tSecs`, or null before a run. */
export function sampleIndex(cols, tSecs) {
  if (!cols || cols.t.length === 0) return null;
  const h = cols.t.length > 1 ? cols.t[1] - cols.t[0] : 1;
  return Math.min(cols.t.length - 1, Math.max(0, Math.round(tSecs / h)));
}

/**
 * The run's largest cable tension (N), rounded up to a multiple of 10: the
 * tension colour scale, fixed for all the run's frames so that a colour
 * means the same tension from the first frame to the last.
 */
export function runTensionScale(sim, cols) {
  let lo = 0;
  let hi = 0;
  for (const t of cols.tau) {
    if (t < lo) lo = t;
    if (t > hi) hi = t;
  }
  let top = 20;
  for (const tau of [lo, 0, hi]) {
    const p = sim.tensionProfile(tau, 48);
    for (const v of p.pull) top = Math.max(top, v);
    for (const v of p.ret) top = Math.max(top, v);
  }
  return Math.ceil(top / 10) * 10;
}

/** What `Mechanism.draw` takes for sample `i` of the run. */
export function mechanismFrame(sim, cols, i, tensionMaxN) {
  const num = (key) => Number(sim.get(key));
  const tau = cols.tau[i];
  return {
    phiDeg: num('phi_deg'),
    thetaSDeg: cols.theta[i],
    thetaMDeg: cols.thetaM[i],
    refDeg: cols.ref[i],
    tauNm: tau,
    tauMaxNm: num('tau_max_nm'),
    loadKg: num('load_kg'),
    armM: num('arm_m'),
    tension: sim.tensionProfile(tau, 48),
    tensionMaxN,
    tSecs: cols.t[i],
  };
}

/** Shows on the Play button whether the animation plays. */
export function showPlaying(button, on) {
  button.textContent = on ? 'Pause' : 'Play';
  button.setAttribute('aria-pressed', String(on));
}

/** One line on what runs: plant, bend, controller, experiment. */
export function captionOf(sim) {
  const model = sim.get('model').replace('_', ' ');
  const exp = sim.get('exp');
  const ctrl = sim.get('ctrl');
  const what = exp === 'step' ? `a ${sim.get('ref_deg')}° step` : exp === 'sine' ? `a ${sim.get('freq_hz')} Hz sine` : exp === 'ident' ? 'an identification run' : 'a sweep';
  const assumed = sim.get('phi_ref_src') === 'true' ? 'the controller knows it' : `the controller assumes ${sim.get('phi_ref_deg')}°`;
  return `${model} plant, φ = ${sim.get('phi_deg')}° (${assumed}), ${ctrl}, ${what}.`;
}

/**
 * The plots of a run's columns, by name (the embed page's `plot` key):
 * `title`; `make(host, markerIndex, options)` builds it in `host` (the phase
 * portraits mark the sample `markerIndex()`); `data(cols)` is its data;
 * `time` says whether its x is t (a time plot, with a cursor).
 */
export const RUN_PLOTS = {
  theta: {
    title: 'θ against the reference',
    time: true,
    make: (host, _markerIndex, options) =>
      timePlot(
        host,
        'angle (deg)',
        [
          { label: 'θd', color: '--ref', dash: [6, 4], digits: 2, unit: '°' },
          { label: 'θs', color: '--theta', width: 2, digits: 2, unit: '°' },
          { label: 'θm', color: '--motor-line', presentDash: [7, 4], digits: 2, unit: '°' },
        ],
        options,
      ),
    data: (c) => [c.t, c.ref, c.theta, c.thetaM],
  },
  velocity: {
    title: 'Velocity: observer (15) against backward difference',
    time: true,
    make: (host, _markerIndex, options) =>
      timePlot(
        host,
        'velocity (deg/s)',
        [
          // The thin noisy backward difference is drawn last, over the observer.
          { label: 'x̂2 observer', color: '--accent', width: 1.8, digits: 1, unit: '°/s' },
          { label: 'θ̇s true', color: '--ref', dash: [8, 4], digits: 1, unit: '°/s' },
          { label: 'backward difference', color: '--bd', width: 1, presentDash: [3, 2], digits: 1, unit: '°/s' },
        ],
        options,
      ),
    data: (c) => [c.t, c.velHat, c.omega, c.velBd],
  },
  torque: {
    title: 'Torque τa and current i',
    time: true,
    make: (host, _markerIndex, options) =>
      timePlot(
        host,
        'τa (N·m)',
        [
          { label: 'τa', color: '--torque', digits: 3, unit: ' N·m' },
          { label: 'i', color: '--current', scale: 'right', presentDash: [6, 3], digits: 3, unit: ' A' },
        ],
        { rightLabel: 'i (A)', ...options },
      ),
    data: (c) => [c.t, c.tau, c.current],
  },
  phase: {
    title: 'Tracking error phase portrait (Fig. 3)',
    time: false,
    make: (host, markerIndex, options) => phasePlot(host, 'e = θs − θd (deg)', 'ė (deg/s)', '--theta', markerIndex, options),
    data: (c) => [null, [c.err, c.errDot]],
  },
  observer: {
    title: 'Observer error phase portrait (Fig. 4)',
    time: false,
    make: (host, markerIndex, options) =>
      phasePlot(host, 'e1 = θs − x̂1 (deg)', 'e2 = θ̇s − x̂2 (deg/s)', '--accent', markerIndex, options),
    data: (c) => [null, [c.obsE1, c.obsE2]],
  },
};
