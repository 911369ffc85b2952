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

function axis(label, extra = {}, compact = false) {
  return {
    label,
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
  return { width, height: square ? Math.min(300, Math.round(width * 0.8)) : 220 };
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
 * A time plot: x is t (s), `series` are `{label, color, dash?, scale?, digits, unit}`.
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
        width: s.width ?? 1.6,
        dash: s.dash,
        scale: s.scale ?? 'y',
        value: fmt(s.digits ?? 2, s.unit ?? ''),
        points: { show: false },
      })),
    ],
  };
  const empty = [[], ...series.map(() => [])];
  const plot = new uPlot(opts, empty, host);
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
        width: 1.4,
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
          const ctx = u.ctx;
          ctx.save();
          ctx.fillStyle = cssVar('--accent');
          ctx.strokeStyle = cssVar('--card');
          ctx.lineWidth = 2;
          ctx.beginPath();
          ctx.arc(x, y, 5 * devicePixelRatio, 0, 2 * Math.PI);
          ctx.fill();
          ctx.stroke();
          ctx.restore();
        },
      ],
    },
  };
  const plot = new uPlot(opts, [null, [[], []]], host);
  resizeWith(plot, host, true, fill);
  return plot;
}

/** A plot of figure columns: x is `xName`, one series per other column. */
export function figurePlot(host, xLabel, yLabel, series, { logX = false } = {}) {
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
        width: s.width ?? 1.6,
        dash: s.dash,
        value: fmt(s.digits ?? 3, s.unit ?? ''),
        points: { show: s.points ?? false, size: 5 },
      })),
    ],
  };
  const plot = new uPlot(opts, [[], ...series.map(() => [])], host);
  resizeWith(plot, host, false);
  return plot;
}
