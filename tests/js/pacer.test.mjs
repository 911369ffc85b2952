// The hardware loop's timer (web/pacer.js), on a simulated clock: a call at
// the first reading at or after its time, never before, from a timer set a
// margin early and the rest waited out. The pacing rule itself (periods on a
// grid, skips, the watchdog) is bowden_rig's Pacing, tested in Rust.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { MARGIN_MS, Timer } from '../../web/pacer.js';

/**
 * A discrete-event clock. Timers fire at their (whole-ms, as setTimeout
 * truncates) delay plus `lateness(k)` for the k-th timer; every read of the
 * clock advances it by 1 µs, as reading a real one takes time; a deferred
 * task runs 10 µs later.
 */
function world({ lateness = () => 0.05 } = {}) {
  let t = 1000;
  let timers = 0;
  const queue = [];
  const at = (when, f) => {
    const entry = { when, f };
    queue.push(entry);
    queue.sort((a, b) => a.when - b.when);
    return entry;
  };
  const delays = [];
  return {
    delays,
    now: () => (t += 0.001),
    setTimer: (f, ms) => {
      delays.push(ms);
      return at(t + Math.trunc(ms) + lateness(timers++), f);
    },
    clearTimer: (entry) => {
      const i = queue.indexOf(entry);
      if (i >= 0) queue.splice(i, 1);
    },
    defer: (f) => at(t + 0.01, f),
    /** Runs every event. */
    run() {
      while (queue.length) {
        const { when, f } = queue.shift();
        t = Math.max(t, when);
        f();
      }
    },
    get t() {
      return t;
    },
  };
}

const timerIn = (w) => new Timer({ now: w.now, setTimer: w.setTimer, clearTimer: w.clearTimer, defer: w.defer });

test('a call comes at the first reading at or after its time, from a timer set a margin early', () => {
  const w = world();
  const timer = timerIn(w);
  const calls = [];
  let target = w.t + 5;
  const again = (t) => {
    calls.push({ t, target });
    if (calls.length < 200) {
      target += 5;
      timer.at(target, again);
    }
  };
  timer.at(target, again);
  w.run();
  assert.equal(calls.length, 200);
  for (const { t, target: at } of calls) assert.ok(t >= at && t - at < 0.005, `called at ${t} for ${at}`);
  // Each timer was asked for whole milliseconds that end a margin early.
  for (const d of w.delays) assert.ok(Number.isInteger(d) && d >= 0, `${d}`);
  const share = timer.waitedMs / (calls.length * 5);
  assert.ok(share > 0.8 / 5 && share < 1.0 / 5, `waited ${share * 5} ms a period, margin ${MARGIN_MS}`);
});

test('a timer that fires late is not waited for: the call comes at once, late', () => {
  const w = world({ lateness: () => 3 });
  const timer = timerIn(w);
  let called = null;
  const target = w.t + 5;
  timer.at(target, (t) => {
    called = t;
  });
  w.run();
  assert.ok(called > target + 1.5, `${called - target}`);
  assert.equal(timer.waitedMs, 0);
});

test('a new time replaces the pending one, and stop cancels it', () => {
  const w = world();
  const timer = timerIn(w);
  const calls = [];
  timer.at(w.t + 5, () => calls.push('first'));
  timer.at(w.t + 7, () => calls.push('second'));
  w.run();
  assert.deepEqual(calls, ['second']);
  timer.at(w.t + 5, () => calls.push('stopped'));
  timer.stop();
  w.run();
  assert.deepEqual(calls, ['second']);
});

test("a call that throws reaches the caller, and its length is measured", () => {
  const w = world();
  const timer = timerIn(w);
  timer.at(w.t + 5, () => {
    for (let i = 0; i < 100; i++) w.now();
    throw new Error('boom');
  });
  assert.throws(() => w.run(), /boom/);
  assert.ok(timer.maxCallMs >= 0.1, `${timer.maxCallMs}`);
  timer.resetStats();
  assert.deepEqual([timer.calls, timer.waitedMs, timer.maxCallMs], [0, 0, 0]);
});
