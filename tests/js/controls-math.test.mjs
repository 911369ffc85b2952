// Sliders reach every value of their range, small ones included.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { fromSlider, isWide, SLIDER_STEPS, toSlider } from '../../web/controls-math.js';

const phi = { min: 0, max: 720, step: 1 };
const k4 = { min: 0, max: 1000000, step: 10 };

test('a narrow range maps linearly and snaps to its step', () => {
  assert.equal(isWide(phi), false);
  assert.equal(fromSlider(phi, 500), 360);
  assert.equal(toSlider(phi, 360), 500);
  assert.equal(fromSlider(phi, SLIDER_STEPS), 720);
  assert.equal(fromSlider({ min: 0, max: 1, step: 0.1 }, 300), 0.3);
});

test('a wide range maps cubically so that the paper value is reachable', () => {
  assert.equal(isWide(k4), true);
  const pos = toSlider(k4, 3400);
  const back = fromSlider(k4, pos);
  assert.ok(Math.abs(back - 3400) / 3400 < 0.05, `${back}`);
  assert.equal(fromSlider(k4, 0), 0);
  assert.equal(fromSlider(k4, SLIDER_STEPS), 1000000);
});

test('positions outside the slider are clamped into the range', () => {
  assert.equal(fromSlider(phi, -5), 0);
  assert.equal(fromSlider(phi, 5000), 720);
  assert.equal(toSlider(phi, 9999), SLIDER_STEPS);
});
