// The rig panel's live plot data: thinned to two points a pixel, keeping
// every extreme.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { envelope } from '../../web/envelope.js';

const range = (n, f) => Array.from({ length: n }, (_, i) => f(i));

test('few samples are drawn as they are', () => {
  const xs = [0, 1, 2, 3];
  const [x, y] = envelope(xs, [[4, 3, 2, 1]], 2);
  assert.deepEqual(x, xs);
  assert.deepEqual(y, [4, 3, 2, 1]);
});

test('many samples become at most two a bucket, each bucket keeping its extremes in order', () => {
  // 12,000 samples of a 200 Hz run, a sine of 7 periods, onto 600 pixels.
  const n = 12000;
  const xs = range(n, (i) => i * 0.005);
  const ys = range(n, (i) => Math.sin((2 * Math.PI * 7 * i) / n));
  const [x, y] = envelope(xs, [ys], 600);
  assert.ok(x.length <= 1200, `${x.length} points`);
  assert.equal(x.length, y.length);
  for (let i = 1; i < x.length; i++) assert.ok(x[i] >= x[i - 1], 'x stays ascending');
  assert.equal(Math.max(...y), Math.max(...ys));
  assert.equal(Math.min(...y), Math.min(...ys));
  assert.equal(x[0], xs[0]);
  assert.equal(x.at(-1), xs.at(-1));
  // A bucket on a rising stretch keeps its first (low) then its last (high).
  const k = x.indexOf(xs[20]);
  assert.ok(k >= 0 && y[k] < y[k + 1]);
});

test('a spike one sample wide survives the thinning', () => {
  const n = 10000;
  const xs = range(n, (i) => i);
  const ys = range(n, (i) => (i === 4321 ? 90 : 0));
  const [, y] = envelope(xs, [ys], 100);
  assert.equal(Math.max(...y), 90);
});

test('each series keeps its own extremes, and gaps stay gaps', () => {
  const n = 1000;
  const xs = range(n, (i) => i);
  const a = range(n, (i) => i);
  const b = range(n, (i) => (i < 500 ? null : -i));
  const [x, ya, yb] = envelope(xs, [a, b], 10);
  assert.equal(ya.length, x.length);
  assert.equal(Math.max(...ya), 999);
  assert.equal(yb[0], null, 'the first half of b is a gap');
  assert.equal(Math.min(...yb.filter((v) => v !== null)), -999);
});
