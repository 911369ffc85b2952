// The result panels: metrics, gain check, the three-controller comparison
// and Table I beside the paper. Numbers come from the core; this file lays
// them out.

import { formatMetric } from './format.js';

/** The metrics the page shows, in Table I's order, with their names. */
export const METRIC_ROWS = [
  ['sse_deg', 'Steady-state error'],
  ['overshoot_deg', 'Overshoot'],
  ['rise_time_s', 'Rise time 10–90 %'],
  ['itae_deg_s', 'ITAE (20)'],
  ['joule_ma2s', 'Joule loss (21)'],
  ['sigma_obs_deg_s', 'σ observer (22)'],
  ['sigma_bd_deg_s', 'σ backward diff. (22)'],
  ['mae_deg', 'Mean |error| (sine)'],
  ['max_delay_s', 'Max delay (sine)'],
];

/**
 * The nodes of `text`, a reason as the CLI prints it (Markdown), with its
 * `code spans` set as code and the rest as plain text.
 */
function withCode(text) {
  return text.split('`').map((part, i) => (i % 2 ? el('code', {}, part) : document.createTextNode(part)));
}

function el(tag, attrs = {}, text) {
  const node = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) node.setAttribute(k, v);
  if (text !== undefined) node.textContent = text;
  return node;
}

/** Fills the metrics list; each value keeps its exact number in `data-value`. */
export function showMetrics(host, metrics) {
  host.replaceChildren();
  for (const [key, name] of METRIC_ROWS) {
    const value = metrics[key];
    if (value === null || value === undefined) continue;
    const row = el('div');
    const dd = el('dd', { 'data-metric': key, 'data-value': String(value) }, formatMetric(key, value));
    row.append(el('dt', {}, name), dd);
    host.append(row);
  }
}

/** Fills the gain-check list and its one-line summary. */
export function showGainCheck(list, summary, check) {
  list.replaceChildren();
  for (const c of check.conditions) {
    const li = el('li', { class: c.holds ? 'holds' : 'fails' });
    li.append(el('span', { class: 'mark', 'aria-hidden': 'true' }, c.holds ? '✓' : '✗'));
    li.append(el('span', { class: 'eq' }, `${c.equation} ${c.inequality}`));
    li.append(el('span', { class: 'detail' }, c.detail));
    list.append(li);
  }
  const failure = check.conditions.find((c) => !c.holds);
  const source = check.lambda0_derived ? 'derived from the disturbance bound (Fig. 2)' : 'given';
  summary.textContent = `λ0 = ${formatMetric('', check.lambda0)} (${source}). ${
    failure ? `Fails: ${failure.equation} ${failure.inequality}, ${failure.detail.replace(/ fails$/, '')}.` : 'Every condition holds.'
  }`;
}

/** A table: `head` is a list of header texts, `rows` lists of cell texts. */
export function fillTable(table, head, rows) {
  table.replaceChildren();
  const thead = el('thead');
  const tr = el('tr');
  for (const h of head) tr.append(el('th', { scope: 'col' }, h));
  thead.append(tr);
  const tbody = el('tbody');
  for (const row of rows) {
    const r = el('tr');
    row.forEach((cell, i) => {
      const c = el(i === 0 ? 'th' : 'td', i === 0 ? { scope: 'row' } : {});
      if (typeof cell === 'object' && cell !== null) {
        c.append(el('strong', {}, cell.sim), document.createTextNode(` (${cell.paper})`));
      } else {
        c.textContent = cell;
      }
      r.append(c);
    });
    tbody.append(r);
  }
  table.append(thead, tbody);
}

const PHIS = [0, 90, 180, 360];
const TABLE1_METRICS = [
  ['sse_deg', 'sse (deg)'],
  ['overshoot_deg', 'overshoot (deg)'],
  ['rise_time_s', 'rise (s)'],
  ['itae_deg_s', 'ITAE (deg·s)'],
  ['joule_ma2s', 'Joule (mA²·s)'],
];

/**
 * Table I: 12 rows (controller × φ), simulated beside the paper's values.
 * Each row keeps its controller and φ in `data-ctrl` and `data-phi-deg`,
 * each cell its metric and exact simulated number in `data-metric` and
 * `data-value`, and each trend its verdict in `data-holds`.
 */
export function showTable1(table, trendsList, result, paper) {
  const controllers = ['twisting', 'pid', 'adaptive'];
  const rows = [];
  const cells = [];
  controllers.forEach((ctrl, ci) => {
    PHIS.forEach((phi, pi) => {
      const cell = result.cells.find((c) => c.ctrl === ctrl && c.phi_deg === phi);
      const row = [`${ctrl}, φ = ${phi}°`];
      for (const [key] of TABLE1_METRICS) {
        const sim = cell?.metrics[key];
        row.push({ sim: formatMetric('', sim), paper: String(paper[ci][key][pi]) });
      }
      rows.push(row);
      cells.push({ ctrl, phi, metrics: cell?.metrics ?? {} });
    });
  });
  fillTable(table, ['Controller, bend', ...TABLE1_METRICS.map(([, h]) => h)], rows);
  table.querySelectorAll('tbody tr').forEach((tr, i) => {
    const { ctrl, phi, metrics } = cells[i];
    Object.assign(tr.dataset, { ctrl, phiDeg: String(phi) });
    tr.querySelectorAll('td').forEach((td, j) => {
      const key = TABLE1_METRICS[j][0];
      Object.assign(td.dataset, { metric: key, value: String(metrics[key] ?? '') });
    });
  });
  trendsList.replaceChildren();
  for (const t of result.trends) {
    const li = el('li', { class: t.holds ? 'holds' : 'fails', 'data-holds': String(t.holds), 'data-key': t.key });
    const whyId = `trend-why-${t.key}`;
    // A ✗ is a link to its reason, written under the trend.
    const mark = t.holds
      ? el('span', { class: 'mark', 'aria-hidden': 'true' }, '✓')
      : el('a', { class: 'mark', href: `#${whyId}`, title: 'Why it does not hold' }, '✗');
    li.append(mark);
    const claim = el('span', { class: 'claim' });
    claim.append(el('strong', {}, `${t.holds ? 'Holds' : 'Does not hold'}: `), document.createTextNode(t.claim));
    li.append(claim);
    li.append(el('span', { class: 'detail' }, t.detail));
    if (!t.holds) {
      const why = el('p', { class: 'reason', id: whyId, tabindex: '-1' });
      why.append(el('strong', {}, 'Why: '), ...withCode(t.reason || 'no argument is known: the model does not show it at these settings.'));
      // The report's section on this trend, with its numbers at the defaults
      // (docs/REPRODUCTION.md gives every trend that anchor).
      why.append(' ', el('a', { class: 'report-link', href: `docs/REPRODUCTION.html#trend-${t.key}` }, 'In the reproduction report'));
      li.append(why);
      // The address's fragment is the experiment link: following the anchor
      // would replace it, so the link moves the focus instead.
      mark.addEventListener('click', (event) => {
        event.preventDefault();
        why.scrollIntoView({ block: 'nearest' });
        why.focus({ preventScroll: true });
      });
    }
    trendsList.append(li);
  }
}
