// The parameter controls, generated from the core's parameter table: labels,
// units, ranges, defaults and notes all come from it; nothing is restated.

import { fromSlider, SLIDER_STEPS, toSlider } from './controls-math.js';

/** Groups the page shows, in order, and whether each starts open. */
const GROUPS = [
  ['experiment', 'Experiment', true],
  ['plant', 'Plant', true],
  ['assumptions', "Controller's assumptions (11)", true],
  ['controller', 'Controller', true],
  ['observer', 'Observer', true],
  ['adaptive', 'Adaptive stand-in', false],
  ['plant model', 'Plant model details', false],
  ['sampling', 'Sampling and limits', false],
  ['gain check', 'Gain check', false],
];

function el(tag, attrs = {}, text) {
  const node = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) node.setAttribute(k, v);
  if (text !== undefined) node.textContent = text;
  return node;
}

function unitSuffix(spec) {
  return spec.unit ? ` (${spec.unit})` : '';
}

/**
 * Builds every control into `host`. `onChange(key, text)` is called on each
 * edit and must return an error message or null; `getValue(key)` returns a
 * key's current text. Returns `refresh()`, which re-reads every value.
 */
export function buildControls(host, table, { onChange, getValue }) {
  const refreshers = [];
  // Progressive disclosure: a row shows when its parameter matters for the
  // choices made now (the table's `matters_when`), or when the user asks
  // for all of them. A change of a choice re-decides.
  let showAll = false;
  const rows = new Map();
  const matters = (spec) => spec.matters_when.every(([key, values]) => values.includes(getValue(key)));
  const disclose = () => {
    let hidden = 0;
    for (const [spec, row] of rows) {
      const shown = showAll || matters(spec);
      row.hidden = !shown;
      if (!shown) hidden += 1;
    }
    for (const group of host.querySelectorAll('details.group')) {
      group.hidden = ![...group.querySelectorAll('.param')].some((r) => !r.hidden);
    }
    toggle.checked = showAll;
    toggleNote.textContent = hidden === 0 ? '' : ` (${hidden} that do not matter now are hidden)`;
  };
  const toggleRow = el('p', { class: 'disclose' });
  const toggleLabel = el('label');
  const toggle = el('input', { type: 'checkbox', id: 'show-all-params' });
  const toggleNote = el('span', { class: 'hint', id: 'show-all-note' });
  toggleLabel.append(toggle, ' All parameters');
  toggleRow.append(toggleLabel, toggleNote);
  host.append(toggleRow);
  toggle.addEventListener('change', () => {
    showAll = toggle.checked;
    disclose();
  });
  const changed = (key, text) => {
    const message = onChange(key, text);
    disclose();
    return message;
  };
  for (const [group, title, open] of GROUPS) {
    const specs = table.filter((p) => p.group === group);
    if (specs.length === 0) continue;
    const details = el('details', { class: 'group', 'data-group': group });
    if (open) details.open = true;
    details.append(el('summary', {}, title));
    for (const spec of specs) {
      const row = control(spec, changed, getValue, refreshers);
      rows.set(spec, row);
      details.append(row);
    }
    host.append(details);
  }
  const leftover = table.filter((p) => !GROUPS.some(([g]) => g === p.group));
  for (const spec of leftover) {
    const row = control(spec, changed, getValue, refreshers);
    rows.set(spec, row);
    host.append(row);
  }
  disclose();
  return () => {
    refreshers.forEach((r) => r());
    disclose();
  };
}

/**
 * One parameter's row: its label, its slider and number field (or its menu)
 * and its note and error. `onChange` and `getValue` as for buildControls;
 * the row's refresh is pushed onto `refreshers`.
 */
export function control(spec, onChange, getValue, refreshers) {
  const id = `param-${spec.key}`;
  const row = el('div', { class: 'param', 'data-key': spec.key });
  const label = el('label', { for: id, title: spec.doc });
  label.append(el('span', { class: 'param-label' }, spec.label), el('span', { class: 'param-unit' }, unitSuffix(spec)));
  const note = el('p', { class: 'param-note', id: `${id}-note` });
  note.textContent = spec.equation ? `${spec.equation} · ${spec.doc}` : spec.doc;
  const error = el('p', { class: 'param-error', id: `${id}-error`, role: 'alert' });
  error.hidden = true;
  const describedBy = `${id}-note ${id}-error`;
  row.append(label);

  const report = (message) => {
    error.hidden = !message;
    error.textContent = message ?? '';
  };

  if (spec.kind.type === 'choice') {
    const select = el('select', { id, 'aria-describedby': describedBy, title: spec.doc });
    for (const option of spec.kind.options) select.append(el('option', { value: option }, option));
    select.addEventListener('change', () => report(onChange(spec.key, select.value)));
    refreshers.push(() => {
      select.value = getValue(spec.key);
      report(null);
    });
    row.append(select);
  } else {
    const kind = spec.kind;
    const wrap = el('div', { class: 'param-inputs' });
    const slider = el('input', {
      type: 'range',
      min: '0',
      max: String(SLIDER_STEPS),
      step: '1',
      'aria-label': `${spec.label}${unitSuffix(spec)} slider`,
      'aria-describedby': describedBy,
      title: spec.doc,
    });
    const number = el('input', {
      type: 'number',
      id,
      min: String(kind.min),
      max: String(kind.max),
      step: 'any',
      inputmode: 'decimal',
      'aria-describedby': describedBy,
      title: spec.doc,
    });
    slider.addEventListener('input', () => {
      const value = fromSlider(kind, Number(slider.value));
      number.value = String(value);
      report(onChange(spec.key, String(value)));
    });
    number.addEventListener('change', () => {
      const entered = number.value;
      const message = onChange(spec.key, entered);
      if (message) {
        // Refused: the field says so, and shows again the value that runs.
        const kept = getValue(spec.key);
        report(`${message}; kept ${kept}`);
        number.value = kept;
        number.setAttribute('aria-invalid', 'true');
        number.classList.remove('reverted');
        // Restart the flash on a second refusal in a row.
        void number.offsetWidth;
        number.classList.add('reverted');
        return;
      }
      report(null);
      number.removeAttribute('aria-invalid');
      number.classList.remove('reverted');
      slider.value = String(toSlider(kind, Number(getValue(spec.key))));
    });
    refreshers.push(() => {
      const text = getValue(spec.key);
      number.value = text;
      slider.value = String(toSlider(kind, Number(text)));
      report(null);
    });
    wrap.append(slider, number);
    row.append(wrap);
  }
  row.append(note, error);
  return row;
}
