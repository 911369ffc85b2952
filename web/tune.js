// The tune panel: `bowden tune` with its runs in the page's workers. The
// core's TuneSession (on this thread: it only proposes gains and keeps
// score) hands out each step's runs as links; the workers run them in
// chunks; the session is told their metrics in order and moves on. The
// result is the JSON text the CLI prints for the same link and flags,
// byte for byte. Cancel ends the workers and drops the session.

import { TuneSession } from '../pkg/bowden_wasm.js';
import { Cancelled } from './compute-pool.js';
import { fillTable } from './panels.js';
import { formatMetric } from './format.js';

const $ = (id) => document.getElementById(id);

/** The flags of the form, as `bowden tune` takes them. */
function readForm() {
  const generations = Number($('tune-generations').value);
  if (!Number.isInteger(generations) || generations < 0 || generations > 200) {
    throw new Error(`Generations: ${$('tune-generations').value || 'empty'} is not a whole number; allowed: 0 to 200`);
  }
  return {
    phi: $('tune-phi').value.trim(),
    mu: $('tune-mu').value.trim(),
    objective: $('tune-objective').value,
    over: $('tune-over').value,
    seed: $('tune-seed').value.trim(),
    units: $('tune-units').value,
    generations,
  };
}

/** The shell command that computes the same tune; the ranges quoted, as typed. */
export function tuneCommand(link, f) {
  const parts = ['bowden tune', `--link '${link}'`, `--phi '${f.phi}'`];
  if (f.mu) parts.push(`--mu '${f.mu}'`);
  parts.push(`--objective ${f.objective}`, `--over ${f.over}`, `--seed ${f.seed}`, `--units ${f.units}`, `--generations ${f.generations}`, '--format json');
  return parts.join(' ');
}

/** `links` in about `n` chunks, in order. */
function chunks(links, n) {
  const size = Math.max(1, Math.ceil(links.length / n));
  const out = [];
  for (let i = 0; i < links.length; i += size) out.push(links.slice(i, i + size));
  return out;
}

/**
 * Wires the panel. `pool` is the page's ComputePool, `getLink()` the current
 * link and `open(link)` loads a link into the page.
 */
export function setupTune({ pool, getLink, open }) {
  const panel = $('tune-panel');
  const status = $('tune-status');
  const start = $('tune-start');
  const cancel = $('tune-cancel');
  const bar = $('tune-progress');
  let run = 0;
  let session = null;
  let result = null;

  const drop = () => {
    session?.free();
    session = null;
  };
  const finishUi = (text, failed = false) => {
    status.textContent = text;
    status.classList.toggle('error', failed);
    start.disabled = false;
    cancel.hidden = true;
    bar.hidden = true;
  };

  $('tune').addEventListener('click', () => {
    panel.hidden = false;
    panel.scrollIntoView({ behavior: 'smooth', block: 'start' });
  });
  cancel.addEventListener('click', () => {
    run += 1;
    pool.cancel('tune');
    drop();
    delete panel.dataset.running;
    finishUi('Tune cancelled; nothing was changed.');
  });
  $('tune-open').addEventListener('click', () => {
    if (result) open(result.link);
  });

  start.addEventListener('click', async () => {
    const mine = ++run;
    const alive = () => mine === run;
    const link = getLink();
    const t0 = performance.now();
    let form;
    drop();
    try {
      form = readForm();
      session = new TuneSession(link, form.phi, form.mu, form.objective, form.over, form.seed, form.units, form.generations);
    } catch (err) {
      finishUi(String(err?.message ?? err), true);
      return;
    }
    $('tune-result').hidden = true;
    delete panel.dataset.result;
    panel.dataset.running = 'true';
    start.disabled = true;
    cancel.hidden = false;
    bar.hidden = false;
    status.classList.remove('error');
    try {
      while (!session.isDone()) {
        const p = session.progress();
        bar.max = p.steps;
        bar.value = p.step;
        const what = p.step === 0 ? 'the current gains' : p.step === p.steps - 1 ? 'the held-out check' : `generation ${p.step - 1} of ${p.steps - 3}`;
        const best = p.best === null || p.best === undefined ? '' : `; best score ${p.best.toFixed(3)} of the current gains'`;
        status.textContent = `Step ${p.step + 1} of ${p.steps}: ${what}, ${p.runs} runs so far${best}…`;
        const links = session.pending();
        const jobs = chunks(links, pool.size * 2).map((part) => ({ kind: 'tune-runs', links: part }));
        const parts = await pool.run('tune', jobs);
        if (!alive()) return;
        session.tell(parts.flat());
      }
      const text = session.json();
      const seconds = (performance.now() - t0) / 1000;
      result = JSON.parse(text);
      show(result, text, tuneCommand(link, form));
      panel.dataset.result = text;
      panel.dataset.seconds = seconds.toFixed(2);
      const worse = result.per_phi.filter((p) => !p.never_worse).map((p) => `φ = ${p.phi_deg}°, μ = ${p.mu}${p.held_out_bend ? ' (a held-out bend)' : ''}`);
      if (worse.length) {
        finishUi(`Tuned in ${seconds.toFixed(1)} s, but worse than the current gains on the held-out seeds at ${worse.join(', ')}: try another seed, more generations or a narrower range.`, true);
      } else {
        finishUi(`Tuned in ${seconds.toFixed(1)} s, ${result.runs} runs in ${pool.size} workers.`);
      }
    } catch (err) {
      if (!alive()) return;
      finishUi(err instanceof Cancelled ? 'Tune cancelled; nothing was changed.' : String(err?.message ?? err), !(err instanceof Cancelled));
    } finally {
      if (alive()) {
        drop();
        delete panel.dataset.running;
      }
    }
  });
}

/** Fills the result: the tuned values, then each grid point and held-out bend before and after. */
function show(r, text, command) {
  $('tune-result').hidden = false;
  $('tune-json').textContent = text;
  $('tune-command').textContent = command;
  const n = (v) => (v === null || v === undefined ? '—' : formatMetric('', v));
  // The table's order (the JSON's keys are sorted).
  const keys = ['l1', 'l2', 'alpha', 'eps', 'k1', 'k2', 'k3', 'k4'].filter((k) => k in r.params);
  fillTable($('tune-params'), ['parameter', `tuned (${r.gain_units})`], keys.map((k) => [k, n(r.params[k])]));
  $('tune-summary').textContent = `λ0 = ${r.lambda0.ctrl.toPrecision(4)} (14) and ${r.lambda0.obs.toPrecision(4)} (19), the largest disturbance bound over the range, at φ = ${Number(r.lambda0.phi_deg.toPrecision(4))}°, μ = ${Number(r.lambda0.mu.toPrecision(4))}; the gain check ${r.gain_check_ok ? 'holds' : 'fails'} at every point. Score (${r.objective}, ${r.over} over the grid points; the current gains score 1): ${r.train_score.toFixed(3)} on the training seeds by their worst (what the search minimised), ${r.train_mean_score.toFixed(3)} by their mean; ${r.held_out_score.toFixed(3)} on ${r.held_out_seeds.length} held-out seeds (means)${r.held_out_bends_score === null ? '' : `, ${r.held_out_bends_score.toFixed(3)} at the held-out bends between the grid points`}. ${r.candidates} candidates run, ${r.rejected} rejected unrun.`;
  const arrow = (a, b) => `${n(a)} → ${n(b)}`;
  fillTable(
    $('tune-points'),
    ['φ (deg)', 'μ', 'ITAE (deg·s)', 'Joule (mA²·s)', 'overshoot (deg)', 'rise (s)', 'training (worst, mean)', 'held out', 'no worse'],
    r.per_phi.map((p) => [
      String(p.phi_deg),
      String(p.mu),
      arrow(p.before.itae_deg_s, p.after.itae_deg_s),
      arrow(p.before.joule_ma2s, p.after.joule_ma2s),
      arrow(p.before.overshoot_deg, p.after.overshoot_deg),
      arrow(p.before.rise_time_s, p.after.rise_time_s),
      p.held_out_bend ? 'held-out bend' : `${p.train_score.toFixed(3)}, ${p.train_mean.toFixed(3)}`,
      p.score.toFixed(3),
      p.never_worse ? 'yes' : 'no',
    ]),
  );
}
