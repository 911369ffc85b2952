// The rig's settings in the page, made from the rig table (rigParams()) and
// the adapter list (rigAdapters()) of bowden_rig: labels, units, ranges,
// defaults, notes, protocols and serial settings all come from Rust;
// nothing is restated here. Each row goes into the element of the panel
// whose data-rig-group is the row's group.

import { rigAdapters, rigParams } from '../pkg/bowden_wasm.js';

function el(tag, attrs = {}, text) {
  const node = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) node.setAttribute(k, v);
  if (text !== undefined) node.textContent = text;
  return node;
}

function input(spec, id) {
  const kind = spec.kind;
  if (kind.type === 'number') {
    return el('input', { type: 'number', id, min: String(kind.min), max: String(kind.max), step: String(kind.step), value: String(kind.default), title: spec.doc });
  }
  if (kind.type === 'choice') {
    const select = el('select', { id, title: spec.doc });
    for (const o of kind.options) select.append(el('option', { value: o.name }, o.label));
    select.value = kind.default;
    return select;
  }
  return el('input', { type: 'checkbox', id, title: spec.doc });
}

/**
 * The chosen adapter's setup notes (bowden_rig's ADAPTERS) into `host`: a
 * paragraph each, text in backticks as code.
 */
function showSetupHelp(host, adapter) {
  if (!host) return;
  host.replaceChildren(el('strong', {}, `${adapter.label}.`));
  host.dataset.adapter = adapter.name;
  for (const text of adapter.setup_help) {
    const p = el('p');
    text.split('`').forEach((part, i) => p.append(i % 2 ? el('code', {}, part) : part));
    host.append(p);
  }
}

/**
 * Builds the rig's settings into `panel`. Returns `values()`, the settings
 * that matter now as `{key: text}` for `Rig.withOptions`, and `adapter()`,
 * the chosen adapter's entry (its protocol, serial settings and USB ids).
 */
export function buildRigSettings(panel) {
  const adapters = rigAdapters();
  const rows = [];
  const fields = new Map();
  const protocol = el('output', { id: 'rig-protocol', class: 'hint', 'aria-live': 'polite' });
  for (const spec of rigParams()) {
    const host = panel.querySelector(`[data-rig-group="${spec.group}"]`);
    if (!host) continue;
    const id = `rig-param-${spec.key}`;
    const row = el('span', { class: 'rig-field', 'data-key': spec.key });
    const field = input(spec, id);
    const label = el('label', { for: id, title: spec.doc }, spec.unit ? `${spec.label} (${spec.unit})` : spec.label);
    if (spec.kind.type === 'switch') row.append(field, ' ', label);
    else row.append(label, ' ', field);
    // The adapter decides the protocol: shown beside it, never chosen apart.
    if (spec.key === 'adapter') row.append(' ', protocol);
    host.append(row);
    rows.push({ spec, row });
    fields.set(spec.key, field);
  }
  const value = (key) => {
    const f = fields.get(key);
    return f.type === 'checkbox' ? String(f.checked) : f.value;
  };
  const adapter = () => adapters.find((a) => a.name === value('adapter'));
  const refresh = () => {
    // A row shows, and is sent, only where it has an effect (matters_when).
    for (const { spec, row } of rows) row.hidden = spec.matters_when != null && value(spec.matters_when[0]) !== spec.matters_when[1];
    const a = adapter();
    protocol.dataset.protocol = a.protocol;
    protocol.textContent = a.serial
      ? `protocol ${a.protocol}, ${a.serial.baudRate} baud, ${a.serial.dataBits} data bits, ${a.serial.stopBits} stop bit${a.serial.stopBits === 1 ? '' : 's'}`
      : `protocol ${a.protocol}, over USB (WebUSB), not a serial port`;
    showSetupHelp(panel.querySelector('#rig-adapter-help'), a);
  };
  for (const f of fields.values()) f.addEventListener('change', refresh);
  refresh();
  return {
    values: () => Object.fromEntries(rows.filter(({ row }) => !row.hidden).map(({ spec }) => [spec.key, value(spec.key)])),
    adapter,
  };
}
