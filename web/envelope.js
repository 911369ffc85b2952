// A live plot's data, thinned to what its pixels can show: the samples are
// cut into `buckets` equal spans of x, and each span keeps, for every
// series, its smallest and its largest value (in the order they came), at
// the span's first and last x. Drawn, that is the same picture as every
// sample at one bucket a pixel, for a fraction of the drawing: the rig
// panel redraws a growing run four times a second on the cores the
// hardware loop needs.

/**
 * @param {ArrayLike<number>} xs ascending
 * @param {ArrayLike<number | null>[]} series each as long as `xs`; nulls
 *   are gaps and are kept out of the extremes
 * @param {number} buckets how many spans (the plot's width in pixels)
 * @returns {[number[], ...(number | null)[][]]} uPlot's `[xs, ...ys]`; the
 *   samples themselves when there are no more than two a span
 */
export function envelope(xs, series, buckets) {
  const n = xs.length;
  const out = [[], ...series.map(() => [])];
  if (n <= 2 * buckets || n < 2) {
    out[0] = Array.from(xs);
    series.forEach((s, k) => (out[k + 1] = Array.from(s)));
    return out;
  }
  const x0 = xs[0];
  const span = (xs[n - 1] - x0) / buckets;
  let i = 0;
  while (i < n) {
    const b = Math.min(buckets - 1, Math.floor((xs[i] - x0) / span));
    let j = i;
    while (j + 1 < n && Math.min(buckets - 1, Math.floor((xs[j + 1] - x0) / span)) === b) j += 1;
    if (j === i) {
      out[0].push(xs[i]);
      series.forEach((s, k) => out[k + 1].push(s[i]));
    } else {
      out[0].push(xs[i], xs[j]);
      series.forEach((s, k) => {
        let lo = null;
        let hi = null;
        for (let m = i; m <= j; m++) {
          const v = s[m];
          if (v === null || Number.isNaN(v)) continue;
          if (lo === null || v < s[lo]) lo = m;
          if (hi === null || v > s[hi]) hi = m;
        }
        if (lo === null) out[k + 1].push(null, null);
        else if (lo <= hi) out[k + 1].push(s[lo], s[hi]);
        else out[k + 1].push(s[hi], s[lo]);
      });
    }
    i = j + 1;
  }
  return out;
}
