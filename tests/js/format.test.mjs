// Unit tests of the page's pure formatting helpers.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { formatMetric, formatSignificant, toDegrees } from '../../web/format.js';

test('radians convert to degrees element by element', () => {
  const deg = toDegrees(new Float64Array([0, Math.PI / 2, -Math.PI]));
  assert.deepEqual(Array.from(deg), [0, 90, -180]);
});

test('metrics show four significant digits and their unit', () => {
  assert.equal(formatMetric('itae_deg_s', 0.8862795347337913), '0.8863 deg·s');
  assert.equal(formatMetric('overshoot_deg', 15.882112662965717), '15.88 deg');
  assert.equal(formatMetric('rise_time_s', 0.10747621154893162), '0.1075 s');
});

test('a missing or non-finite metric reads as a dash, never NaN', () => {
  assert.equal(formatMetric('rise_time_s', undefined), '—');
  assert.equal(formatMetric('rise_time_s', null), '—');
  assert.equal(formatMetric('sse_deg', Number.NaN), '—');
});

test('tiny and huge numbers switch to exponent form', () => {
  assert.equal(formatSignificant(3.6556442296153735e-7, 3), '3.66e-7');
  assert.equal(formatSignificant(-2.5e9, 2), '-2.5e+9');
  assert.equal(formatSignificant(25824320.5, 4), '25824321');
  assert.equal(formatSignificant(0, 4), '0');
});
