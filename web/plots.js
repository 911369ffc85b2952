// The page's plots, with uPlot. The time plots share one cursor; the phase
// portraits mark the sample under it.

import uPlot from '../vendor/uplot/uPlot.esm.js';

const SYNC_KEY = 'bowden-time';

export function cssVar(name) {
  return getComputedStyle(document.documentElement).getPropertyValue(name).trim();
}

// A filled plot is a small one (the embed page's): smaller axes, so that
// its curves keep most of the height.
const COMPACT_AXIS = { size: 38, gap: 3, labelSize: 16, labelGap: 0, font: '11px system-ui, sans-serif', labelFont: '600 11px system-ui, sans-serif' };

// The type scale of the plots: 1 at a desk, larger in presentation mode.
// Plots read it when they are built; the page rebuilds them to change it.
let typeScale = 1;

/** Sets the plots' type scale (ticks are 12 px × k); rebuild to apply. */
export function setPlotTypeScale(k) {
  typeScale = k;
}

/** The tick font size in CSS px. */
export function tickPx() {
  return Math.round(12 * typeScale);
}

/**
 * A series' dash pattern, scaled with the type: `dash` always, or
 * `presentDash` in presentation mode only (where two series overlap and
 * the lines are thick enough for a pattern to read).
 */
function seriesDash(s) {
  const dash = s.dash ?? (typeScale > 1 ? s.presentDash : undefined);
  return dash?.map((d) => d * typeScale);
}

function axis(label, extra = {}, compact = false) {
  const px = tickPx();
  return {
    label,
    font: `${px}px system-ui, sans-serif`,
    labelFont: `600 ${px}px system-ui, sans-serif`,
    size: Math.round(50 * typeScale),
    labelSize: Math.round(24 * typeScale),
    gap: 5,
    stroke: cssVar('--fg-muted'),
    grid: { stroke: cssVar('--grid'), width: 1 },
    ticks: { stroke: cssVar('--grid'), width: 1, size: compact ? 4 : 10 },
    ...(compact ? COMPACT_AXIS : {}),
    ...extra,
  };
}

const fmt = (digits, unit = '') => (u, v) => (v == null ? '—' : `${v.toFixed(digits)}${unit}`);

function size(host, square = false, fill = false) {
  if (fill) {
    // The host's box, less the legend under the plot (none before uPlot
    // has built it).
    const legend = host.querySelector('.u-legend')?.offsetHeight ?? 0;
    return { width: Math.max(160, host.clientWidth), height: Math.max(60, host.clientHeight - legend) };
  }
  const width = Math.max(280, host.clientWidth);
  const tall = typeScale > 1 ? 1.35 : 1;
  return { width, height: Math.round((square ? Math.min(300, Math.round(width * 0.8)) : 220) * tall) };
}

function resizeWith(plot, host, square, fill = false) {
  const observer = new ResizeObserver(() => plot.setSize(size(host, square, fill)));
  observer.observe(host);
  // A filled plot gives its legend the room it takes: a new width or new
  // values can wrap it onto more lines, or fewer.
  const legend = plot.root.querySelector('.u-legend');
  if (fill && legend) observer.observe(legend);
}

/**
 * A time plot: x is t (s), `series` are `{label, color, dash?, presentDash?, scale?, digits, unit}`.
 * `fill`: the plot and its legend take the host's height (a host whose size
 * the layout sets), instead of a fixed one.
 */
export function timePlot(host, yLabel, series, { rightLabel, fill = false } = {}) {
  const axes = [axis('t (s)', {}, fill), axis(yLabel, {}, fill)];
  const scales = { x: { time: false } };
  if (rightLabel) {
    axes.push(axis(rightLabel, { side: 1, scale: 'right', grid: { show: false } }, fill));
    scales.right = {};
  }
  const opts = {
    ...size(host, false, fill),
    scales,
    axes,
    cursor: { sync: { key: SYNC_KEY, setSeries: false }, points: { size: 6 } },
    legend: { live: true },
    series: [
      { label: 't', value: fmt(3, ' s') },
      ...series.map((s) => ({
        label: s.label,
        stroke: cssVar(s.color),
        width: (s.width ?? 1.6) * typeScale,
        dash: seriesDash(s),
        scale: s.scale ?? 'y',
        value: fmt(s.digits ?? 2, s.unit ?? ''),
        points: { show: false },
      })),
    ],
  };
  const empty = [[], ...series.map(() => [])];
  const plot = new uPlot(opts, empty, host);
  host.dataset.tickPx = String(tickPx());
  resizeWith(plot, host, false, fill);
  return plot;
}

/**
 * A phase portrait (uPlot facet mode): the curve (x, y) and a marker on the
 * sample `markerIndex()`. `fill` as for timePlot.
 */
export function phasePlot(host, xLabel, yLabel, color, markerIndex, { fill = false } = {}) {
  const opts = {
    ...size(host, true, fill),
    mode: 2,
    scales: { x: { time: false, auto: true }, y: { auto: true } },
    axes: [axis(xLabel, {}, fill), axis(yLabel, {}, fill)],
    legend: { show: false },
    cursor: { show: false },
    series: [
      {},
      {
        label: yLabel,
        stroke: cssVar(color),
        width: 1.4 * typeScale,
        facets: [
          { scale: 'x', auto: true },
          { scale: 'y', auto: true },
        ],
        paths: uPlot.paths.linear(),
        points: { show: false },
      },
    ],
    hooks: {
      draw: [
        (u) => {
          const i = markerIndex();
          const data = u.data[1];
          if (!data || i == null || i < 0 || i >= data[0].length) return;
          const x = u.valToPos(data[0][i], 'x', true);
          const y = u.valToPos(data[1][i], 'y', true);
          dot(u.ctx, x, y, 5 * typeScale, cssVar('--accent'));
        },
      ],
    },
  };
  const plot = new uPlot(opts, [null, [[], []]], host);
  host.dataset.tickPx = String(tickPx());
  resizeWith(plot, host, true, fill);
  return plot;
}

/** A filled dot with a ring, `r` CSS px, at canvas position (x, y). */
function dot(ctx, x, y, r, fill) {
  ctx.save();
  ctx.fillStyle = fill;
  ctx.strokeStyle = cssVar('--card');
  ctx.lineWidth = 2 * devicePixelRatio;
  ctx.beginPath();
  ctx.arc(x, y, r * devicePixelRatio, 0, 2 * Math.PI);
  ctx.fill();
  ctx.stroke();
  ctx.restore();
}

/**
 * A plot of figure columns: x is `xName`, one series per other column.
 * `marker()`, if given, returns `{x, y, label}` to mark with a labelled dot
 * (Fig. 2: where the current run sits), or null.
 */
export function figurePlot(host, xLabel, yLabel, series, { logX = false, marker = null } = {}) {
  const opts = {
    ...size(host),
    scales: { x: { time: false, distr: logX ? 3 : 1 } },
    axes: [axis(xLabel), axis(yLabel)],
    cursor: { points: { size: 6 } },
    series: [
      { label: xLabel, value: fmt(2) },
      ...series.map((s) => ({
        label: s.label,
        stroke: cssVar(s.color),
        width: (s.width ?? 1.6) * typeScale,
        dash: seriesDash(s),
        value: fmt(s.digits ?? 3, s.unit ?? ''),
        points: { show: s.points ?? false, size: 5 },
      })),
    ],
    hooks: {
      draw: [
        (u) => {
          const m = marker?.();
          if (!m || !Number.isFinite(m.x) || !Number.isFinite(m.y)) return;
          const x = u.valToPos(m.x, 'x', true);
          const y = u.valToPos(m.y, 'y', true);
          dot(u.ctx, x, y, 6 * typeScale, cssVar('--fg'));
          // The label on a card-coloured box, on whichever side of the dot
          // it fits inside the plotting area.
          const ctx = u.ctx;
          const dpr = devicePixelRatio;
          ctx.save();
          ctx.font = `600 ${tickPx() * dpr}px system-ui, sans-serif`;
          const w = ctx.measureText(m.label).width;
          const h = tickPx() * 1.3 * dpr;
          const pad = 4 * dpr;
          let left = x + 10 * dpr;
          if (left + w + pad > u.bbox.left + u.bbox.width) left = x - 10 * dpr - w;
          left = Math.max(u.bbox.left + pad, left);
          const top = Math.max(u.bbox.top, y - 8 * dpr - h);
          ctx.fillStyle = cssVar('--card');
          ctx.globalAlpha = 0.85;
          ctx.fillRect(left - pad, top, w + 2 * pad, h);
          ctx.globalAlpha = 1;
          ctx.fillStyle = cssVar('--fg');
          ctx.textBaseline = 'middle';
          ctx.fillText(m.label, left, top + h / 2);
          ctx.restore();
        },
      ],
    },
  };
  const plot = new uPlot(opts, [[], ...series.map(() => [])], host);
  host.dataset.tickPx = String(tickPx());
  resizeWith(plot, host, false);
  return plot;
}
