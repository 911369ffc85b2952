// The identification panel: `bowden identify` in a worker, on recordings
// the user opens. The core reads the files and fits; this module shows the
// result and overlays the first recording on its re-simulation.

import { identifiable, identifyRecording, Sim } from '../pkg/bowden_wasm.js';
import { Cancelled } from './compute-pool.js';
import { fillTable } from './panels.js';
import { timePlot } from './plots.js';

const $ = (id) => document.getElementById(id);

/** The shell command that identifies the same files (by their names). */
export function identifyCommand(files, keys) {
  const args = files.map((f) => `'${f.name}${f.link ? `#${f.link}` : ''}'`);
  return ['bowden identify', ...args, `--fit ${keys.join(',')}`, '--format json'].join(' ');
}

/**
 * Wires the panel. `pool` is the page's ComputePool and `open(link)` loads
 * a link into the page.
 */
export function setupIdentify({ pool, open }) {
  const panel = $('identify-panel');
  const status = $('identify-status');
  const start = $('identify-start');
  const { fittable, default: chosen } = identifiable();
  let files = [];
  let result = null;
  let plot = null;
  $('identify-keys').replaceChildren(
    ...fittable.map((key) => {
      const label = document.createElement('label');
      const box = document.createElement('input');
      box.type = 'checkbox';
      box.value = key;
      box.checked = chosen.includes(key);
      label.append(box, ` ${key}`);
      return label;
    }),
  );
  const keys = () => [...$('identify-keys').querySelectorAll('input:checked')].map((b) => b.value);

  $('identify').addEventListener('click', () => {
    panel.hidden = false;
    panel.scrollIntoView({ behavior: 'smooth', block: 'start' });
  });

  /**
   * Adds a recording (`text`, a CSV) to the set to identify from, with
   * what is known of it as a link. Returns false, with the reason shown,
   * when the core cannot read it.
   */
  function add(name, text, link) {
    let recorded;
    try {
      recorded = identifyRecording(name, text);
    } catch (err) {
      status.textContent = err?.message ?? String(err);
      status.classList.add('error');
      return false;
    }
    const entry = { name, text, link: link ?? recorded.link ?? '', recorded };
    files.push(entry);
    const li = document.createElement('li');
    const label = document.createElement('label');
    const input = document.createElement('input');
    input.type = 'text';
    input.value = entry.link;
    input.placeholder = 'v=3&exp=ident&dur_s=17&phi_deg=90';
    input.setAttribute('aria-label', `What is known of ${name}: its link`);
    input.addEventListener('change', () => {
      entry.link = input.value.trim();
    });
    const remove = document.createElement('button');
    remove.type = 'button';
    remove.className = 'secondary';
    remove.textContent = 'Remove';
    remove.setAttribute('aria-label', `Remove ${name}`);
    remove.addEventListener('click', () => {
      files = files.filter((f) => f !== entry);
      li.remove();
      start.disabled = files.length === 0;
    });
    label.append(`${name} (${recorded.t.length} rows) `, input);
    li.append(label, ' ', remove);
    $('identify-list').append(li);
    start.disabled = false;
    return true;
  }

  $('identify-files').addEventListener('change', async (e) => {
    files = [];
    $('identify-list').replaceChildren();
    status.textContent = '';
    status.classList.remove('error');
    let read = 0;
    for (const file of e.target.files) if (add(file.name, await file.text())) read += 1;
    if (read > 0 && read === e.target.files.length) status.classList.remove('error');
    start.disabled = files.length === 0;
  });

  start.addEventListener('click', async () => {
    const fit = keys();
    status.classList.remove('error');
    status.textContent = 'Identifying…';
    start.disabled = true;
    const job = { kind: 'identify', files: files.map(({ name, text, link }) => ({ name, text, link })), keys: fit };
    try {
      [result] = await pool.run('identify', [job]);
    } catch (err) {
      if (!(err instanceof Cancelled)) {
        status.textContent = err?.message ?? String(err);
        status.classList.add('error');
      }
      start.disabled = false;
      return;
    }
    start.disabled = false;
    status.textContent = `Identified from ${files.length} recording${files.length === 1 ? '' : 's'}.`;
    show(result, fit);
  });

  $('identify-open').addEventListener('click', () => {
    if (result) open(result.link);
  });

  /**
   * A stored rig recording (its CSV and the link it ran) joins the set,
   * and the panel opens: a recording identified where it was made.
   */
  function addStored(name, text, link) {
    panel.hidden = false;
    status.classList.remove('error');
    if (add(name, text, link)) status.textContent = `${name} added: ${files.length} recording${files.length === 1 ? '' : 's'} to identify from.`;
    panel.scrollIntoView({ behavior: 'smooth', block: 'start' });
  }

  function show(r, fit) {
    $('identify-result').hidden = false;
    panel.dataset.result = JSON.stringify(r);
    const rows = Object.keys(r.params).map((key) => {
      const [lo, hi] = r.ci95[key];
      const note = r.unidentified.includes(key) ? ' (not identified by these recordings)' : '';
      const n = (v) => (v === null ? '—' : Number(v.toPrecision(4)).toString());
      return [key, n(r.params[key]), `${n(lo)} – ${n(hi)}${note}`];
    });
    fillTable($('identify-table'), ['parameter', 'identified (4 digits; the JSON has all)', '95 % interval'], rows);
    $('identify-summary').textContent = `Equation residual ${r.equation_rms_nm.toPrecision(3)} N·m RMS over ${r.rows} samples in motion; the re-simulations differ from the recordings by ${r.residual_rms_deg.toPrecision(3)}° RMS.`;
    $('identify-command').textContent = identifyCommand(files, fit);
    // The first recording against its re-simulation with what was identified.
    const first = files[0].recorded;
    const s = new Sim();
    try {
      s.loadLink(r.link);
      s.run();
      const t = s.column('t_s');
      const theta = s.column('theta_s_rad');
      const resim = new Float64Array(first.t.length);
      const h = t.length > 1 ? t[1] - t[0] : 1;
      for (let i = 0; i < first.t.length; i++) {
        const j = Math.min(theta.length - 1, Math.round(first.t[i] / h));
        resim[i] = (theta[j] * 180) / Math.PI;
      }
      if (!plot) {
        plot = timePlot($('plot-identify'), 'θ (deg)', [
          { label: files[0].name, color: '--theta', width: 2, digits: 2, unit: '°' },
          { label: 're-simulated', color: '--accent', dash: [6, 3], digits: 2, unit: '°' },
        ]);
      }
      plot.setData([first.t, first.thetaDeg, resim]);
    } finally {
      s.free();
    }
  }
  return { addStored };
}
