// The address follows the run: at most once every `ms` while a slider is
// dragged, ending on the last state; and at once when the page asks.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { addressFollower } from '../../web/url.js';

function fakeAddress() {
  const writes = [];
  globalThis.location = { hash: '' };
  globalThis.history = {
    replaceState: (_state, _title, hash) => {
      writes.push(hash);
      globalThis.location.hash = hash;
    },
  };
  return writes;
}

test('the address follows a burst of runs once, with the last link', (t) => {
  t.mock.timers.enable({ apis: ['setTimeout'] });
  const writes = fakeAddress();
  let link = 'v=2&phi_deg=10';
  const follow = addressFollower(() => link, 250);
  follow();
  link = 'v=2&phi_deg=20';
  follow();
  link = 'v=2&phi_deg=30';
  follow();
  assert.deepEqual(writes, []);
  t.mock.timers.tick(249);
  assert.deepEqual(writes, []);
  t.mock.timers.tick(1);
  assert.deepEqual(writes, ['#v=2&phi_deg=30']);
  // The same link again writes nothing: no history entry is spent on it.
  follow();
  t.mock.timers.tick(250);
  assert.deepEqual(writes, ['#v=2&phi_deg=30']);
});

test('now() writes at once and drops the pending update', (t) => {
  t.mock.timers.enable({ apis: ['setTimeout'] });
  const writes = fakeAddress();
  let link = 'v=2';
  const follow = addressFollower(() => link, 250);
  follow();
  follow.now();
  assert.deepEqual(writes, ['#v=2']);
  t.mock.timers.tick(250);
  assert.deepEqual(writes, ['#v=2']);
  // Following goes on as before after it.
  link = 'v=2&ctrl=pid';
  follow();
  t.mock.timers.tick(250);
  assert.deepEqual(writes, ['#v=2', '#v=2&ctrl=pid']);
});
