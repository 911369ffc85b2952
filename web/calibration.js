// The calibration panel: `bowden calibrate` in the page's workers. The
// search's start points are shared among the workers in chunks, the
// descents run side by side, and one worker finishes; the result is the
// JSON text the CLI prints for the same link and options, byte for byte.

import { calibrationPlan, calibrationStarts } from '../pkg/bowden_wasm.js';
import { Cancelled } from './compute-pool.js';
import { formatMetric } from './format.js';

const $ = (id) => document.getElementById(id);

function el(tag, attrs = {}, text) {
  const node = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) node.setAttribute(k, v);
  if (text !== undefined) node.textContent = text;
  return node;
}

/** The shell-quoted CLI command that computes the same calibration. */
export function cliCommand(link, fit, samples, descents, trendRows = false) {
  const parts = ['bowden calibrate'];
  if (trendRows) parts.push('--trend-rows');
  parts.push(`--link '${link}'`);
  if (fit) parts.push(`--fit ${fit}`);
  parts.push(`--samples ${samples}`, `--descents ${descents}`, '--format json');
  return parts.join(' ');
}

/**
 * Wires the panel. `pool` is the page's ComputePool, `getLink()` the current
 * link, `get(key)` a current value, and `open(link)` loads a link into the
 * page.
 */
export function setupCalibration({ pool, getLink, get, open }) {
  const panel = $('calibrate-panel');
  const status = $('calibrate-status');
  const start = $('calibrate-start');
  const cancel = $('calibrate-cancel');
  const keysHost = $('calibrate-keys');
  let run = 0;
  let result = null;

  // One checkbox per parameter of the default fit, all fitted by default.
  const defaults = calibrationPlan('', '', 0, 1, false).fit;
  for (const b of defaults) {
    const id = `calibrate-key-${b.key}`;
    const box = el('input', { type: 'checkbox', id, value: b.key });
    box.checked = true;
    const label = el('label', { for: id });
    label.append(box, ` ${b.key} `, el('span', { class: 'hint' }, `${b.lo}–${b.hi}`));
    keysHost.append(label);
  }

  const chosen = () => {
    const boxes = [...keysHost.querySelectorAll('input')];
    const on = boxes.filter((b) => b.checked).map((b) => b.value);
    // Every key checked is the default fit: the CLI's default too.
    return on.length === boxes.length ? '' : on.join(',');
  };
  const number = (id, min, max) => {
    const v = Number($(id).value);
    if (!Number.isInteger(v) || v < min || v > max) {
      throw new Error(`${$(id).labels[0].textContent.trim()}: ${$(id).value || 'empty'} is not a whole number; allowed: ${min} to ${max}`);
    }
    return v;
  };
  const finishUi = (text, failed = false) => {
    status.textContent = text;
    status.classList.toggle('error', failed);
    start.disabled = false;
    cancel.hidden = true;
  };

  $('calibrate').addEventListener('click', () => {
    panel.hidden = false;
    panel.scrollIntoView({ behavior: 'smooth', block: 'start' });
  });
  cancel.addEventListener('click', () => {
    run += 1;
    pool.cancel('calibrate');
    finishUi('Calibration cancelled; nothing was changed.');
  });
  $('calibrate-open').addEventListener('click', () => {
    if (result) open(result.link);
  });

  start.addEventListener('click', async () => {
    const mine = ++run;
    const link = getLink();
    const startTime = performance.now();
    let fit;
    let samples;
    let descents;
    let trendRows;
    let plan;
    try {
      fit = chosen();
      if (keysHost.querySelectorAll('input:checked').length === 0) {
        throw new Error('Nothing to fit; allowed: one or more of the parameters above');
      }
      samples = number('calibrate-samples', 0, 100000);
      descents = number('calibrate-descents', 1, 16);
      trendRows = $('calibrate-trend-rows').checked;
      // The budget and the keys are checked before any work.
      plan = calibrationPlan(link, fit, samples, descents, trendRows);
    } catch (err) {
      finishUi(String(err?.message ?? err), true);
      return;
    }
    $('calibrate-result').hidden = true;
    start.disabled = true;
    cancel.hidden = false;
    status.classList.remove('error');
    const common = { link, fit, samples, descents, trendRows };
    const alive = () => mine === run;
    try {
      // The search: chunks of start points, several per worker so that
      // progress shows and the last chunks even out.
      const chunk = Math.max(1, Math.ceil(plan.points / (pool.size * 8)));
      const jobs = [];
      for (let from = 0; from < plan.points; from += chunk) {
        jobs.push({ kind: 'calib-search', ...common, from, to: Math.min(plan.points, from + chunk) });
      }
      status.textContent = `Searching: 0 of ${plan.points} start points…`;
      const parts = await pool.run('calibrate', jobs, (done, n) => {
        if (alive()) status.textContent = `Searching: ${Math.min(plan.points, done * chunk)} of ${plan.points} start points…`;
      });
      if (!alive()) return;
      const costs = new Float64Array(plan.points);
      let at = 0;
      for (const part of parts) {
        costs.set(part, at);
        at += part.length;
      }
      const starts = Array.from(calibrationStarts(fit, samples, descents, costs));
      status.textContent = `Descending from ${starts.length} start ${starts.length === 1 ? 'point' : 'points'} (Levenberg–Marquardt)…`;
      const fits = await pool.run(
        'calibrate',
        starts.map((k) => ({ kind: 'calib-descend', ...common, k })),
        (done, n) => {
          if (alive()) status.textContent = `Descending: ${done} of ${n} done…`;
        },
      );
      if (!alive()) return;
      status.textContent = 'Checking the fit: the observations and Table I’s trends…';
      const [text] = await pool.run('calibrate', [{ kind: 'calib-finish', ...common, fits }]);
      if (!alive()) return;
      result = JSON.parse(text);
      show(result, text, { link, fit, samples, descents, trendRows, get });
      finishUi(`Calibrated in ${((performance.now() - startTime) / 1000).toFixed(1)} s, off the main thread.`);
    } catch (err) {
      if (!alive()) return;
      finishUi(err instanceof Cancelled ? 'Calibration cancelled; nothing was changed.' : String(err?.message ?? err), !(err instanceof Cancelled));
    }
  });
}

/** Fills the result: the fitted values beside the current ones, the cost, the residuals and the trends. */
function show(c, text, { link, fit, samples, descents, trendRows, get }) {
  const host = $('calibrate-result');
  host.hidden = false;
  $('calibrate-json').textContent = text;
  $('calibrate-digest').textContent = c.digest;
  $('calibrate-command').textContent = cliCommand(link, fit, samples, descents, trendRows);
  $('calibrate-cost').textContent = `Training cost ½Σr² = ${formatMetric('', c.cost)} at the fitted values, rounded to 4 digits (${formatMetric('', c.solver_cost)} before rounding, ${formatMetric('', c.start_cost)} at the best start point); ${c.evaluations} runs of the objective in the descent.`;

  const params = $('calibrate-params');
  params.replaceChildren();
  const head = el('tr');
  for (const h of ['parameter', 'fitted', 'now']) head.append(el('th', { scope: 'col' }, h));
  params.append(el('thead'), el('tbody'));
  params.tHead.append(head);
  for (const [key, value] of Object.entries(c.params)) {
    const tr = el('tr', { 'data-key': key });
    const note = c.at_bound.includes(key) ? ' (at a bound)' : '';
    tr.append(el('th', { scope: 'row' }, key), el('td', { 'data-value': String(value) }, `${formatMetric('', value)}${note}`), el('td', {}, formatMetric('', Number(get(key)))));
    params.tBodies[0].append(tr);
  }

  const rows = $('calibrate-rows');
  rows.replaceChildren();
  const rhead = el('tr');
  for (const h of ['', 'paper', 'simulated', 'residual']) rhead.append(el('th', { scope: 'col' }, h));
  rows.append(el('thead'), el('tbody'));
  rows.tHead.append(rhead);
  for (const [title, group] of [
    ['Training: fitted', c.training],
    ['Held out: predicted, never fitted', c.held_out],
  ]) {
    const tr = el('tr', { class: 'group' });
    tr.append(el('th', { scope: 'rowgroup', colspan: '4' }, title));
    rows.tBodies[0].append(tr);
    for (const o of group) {
      const r = el('tr');
      r.append(el('th', { scope: 'row' }, o.what), el('td', {}, formatMetric('', o.paper)), el('td', {}, o.sim === null ? '—' : formatMetric('', o.sim)), el('td', {}, o.residual === null ? '—' : formatMetric('', o.residual)));
      rows.tBodies[0].append(r);
    }
  }

  const holds = c.trends.filter((t) => t.holds).length;
  $('calibrate-trends').textContent = `At the fitted values ${holds} of the paper's ${c.trends.length} trends hold (Table I's list says which, and why a ✗ does not).`;
}
