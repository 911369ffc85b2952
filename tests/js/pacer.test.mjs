// The hardware loop's schedule, on a simulated clock: periods on a grid that
// does not drift, never shorter than h, late starts moving the grid once,
// stalls skipping periods rather than bursting them.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { Pacer, REGRID_MS, WORST } from '../../web/pacer.js';

const H = 5;

/**
 * A discrete-event clock. Timers fire at their (whole-ms, as setTimeout
 * truncates) delay plus `lateness(k)` for the k-th timer; every read of the
 * clock advances it by 1 µs, as reading a real one takes time; a deferred
 * task runs 10 µs later.
 */
function world({ lateness = () => 0.05, work = () => 0.05 } = {}) {
  let t = 1000;
  let timers = 0;
  const queue = [];
  const at = (when, f) => {
    const entry = { when, f };
    queue.push(entry);
    queue.sort((a, b) => a.when - b.when);
    return entry;
  };
  const starts = [];
  const w = {
    starts,
    now: () => (t += 0.001),
    setTimer: (f, ms) => at(t + Math.trunc(ms) + lateness(timers++), f),
    clearTimer: (entry) => {
      const i = queue.indexOf(entry);
      if (i >= 0) queue.splice(i, 1);
    },
    defer: (f) => at(t + 0.01, f),
    /** Runs events until `count` steps have started. */
    run(pacer, count) {
      while (starts.length < count && queue.length) {
        const { when, f } = queue.shift();
        t = Math.max(t, when);
        f();
      }
      pacer.stop();
    },
    step: () => {
      starts.push(t);
      t += work(starts.length - 1);
    },
  };
  return w;
}

function pacerIn(w, extra = {}) {
  return new Pacer({ periodMs: H, step: w.step, now: w.now, setTimer: w.setTimer, clearTimer: w.clearTimer, defer: w.defer, ...extra });
}

const periods = (starts) => starts.slice(1).map((s, i) => s - starts[i]);

test('with timers on time, every period is h and the grid does not drift', () => {
  const w = world();
  const p = pacerIn(w);
  p.start();
  w.run(p, 2001);
  for (const d of periods(w.starts)) assert.ok(Math.abs(d - H) < 0.01, `period ${d}`);
  // The 2000th period starts 2000·h after the first, to the microsecond.
  assert.ok(Math.abs(w.starts[2000] - w.starts[0] - 2000 * H) < 0.005);
  const s = p.stats();
  assert.equal(s.n, 2000);
  assert.equal(s.p99Ms, 0.05);
  assert.ok(s.maxPeriodMs < H + 0.01);
  assert.equal(s.regridded, 0);
  assert.equal(s.skipped, 0);
});

test('the timer is set early and the rest waited out: about 0.9 ms of each period', () => {
  const w = world({ lateness: () => 0 });
  const p = pacerIn(w);
  p.start();
  w.run(p, 401);
  const share = p.stats().spinShare;
  // 5 ms less the 0.05 ms of work and the 10 µs hop, truncated to 4 ms.
  assert.ok(share > 0.8 / H && share < 1.0 / H, `waited ${share * H} ms a period`);
});

test('a late start makes one long period; the next is a full h, not a short one', () => {
  // The 100th timer fires 3 ms late: past its period's start by about 2 ms.
  const w = world({ lateness: (k) => (k === 100 ? 3 : 0.05) });
  const p = pacerIn(w);
  p.start();
  w.run(p, 300);
  const d = periods(w.starts);
  const long = d.findIndex((x) => x > H + REGRID_MS);
  assert.ok(long > 0, 'one period is long');
  assert.ok(d[long] > H + 1.5 && d[long] < H + 2.5, `${d[long]}`);
  for (const x of d) assert.ok(x > H - 0.01, `no period shorter than h: ${x}`);
  assert.equal(d.filter((x) => Math.abs(x - H) > REGRID_MS).length, 1);
  assert.equal(p.stats().regridded, 1);
  assert.equal(p.stats().skipped, 0);
});

test('each step is given the time its period started, never less than h − REGRID_MS after the last', () => {
  // Timers late by up to 2 ms, some of them past the regrid threshold.
  const w = world({ lateness: (k) => [0.05, 0.2, 2, 0.1, 0.24][k % 5] });
  const given = [];
  const p = pacerIn(w, {
    step: (startMs) => {
      given.push(startMs);
      w.step();
    },
  });
  p.start();
  w.run(p, 500);
  assert.deepEqual(given, w.starts);
  for (const d of periods(given)) assert.ok(d >= H - REGRID_MS, `${d}`);
});

test('a stall longer than a period skips the missed periods instead of bursting them', () => {
  // Step 50 takes 12 ms (a collection, a busy core).
  const w = world({ work: (k) => (k === 50 ? 12 : 0.05) });
  const p = pacerIn(w);
  p.start();
  w.run(p, 120);
  const d = periods(w.starts);
  for (const x of d) assert.ok(x > H - 0.01, `no period shorter than h: ${x}`);
  const s = p.stats();
  // The stalled step had its own period; of the two it overran, the one
  // wholly missed is skipped and the other starts as soon as the step ends.
  assert.equal(s.skipped, 1);
  assert.ok(s.maxPeriodMs > 12 && s.maxPeriodMs < 12.2, `${s.maxPeriodMs}`);
  assert.ok(s.maxStepMs >= 12);
  // After the stall the loop is back on a 5 ms grid.
  for (const x of d.slice(55)) assert.ok(Math.abs(x - H) < 0.01, `${x}`);
});

test('the longest periods are kept, longest first, with when each ended', () => {
  // Timers 40, 80, …, 280 fire 1, 2, …, 7 ms late.
  const lateness = (k) => (k > 0 && k % 40 === 0 && k <= 280 ? k / 40 : 0.05);
  const w = world({ lateness });
  const p = pacerIn(w);
  const t0 = w.now();
  p.start();
  w.run(p, 400);
  const { worst, maxPeriodMs } = p.stats();
  assert.equal(worst.length, WORST);
  assert.equal(worst[0].ms, maxPeriodMs);
  for (let i = 1; i < WORST; i++) assert.ok(worst[i - 1].ms > worst[i].ms, `${worst[i - 1].ms} then ${worst[i].ms}`);
  // The seven late timers make the seven long periods; the five longest are
  // the five latest (7 ms late, less the margin of about 0.9 ms the timer was
  // set early by), each ending where the step after it started.
  for (const [i, { ms, atMs }] of worst.entries()) {
    const late = 7 - i;
    assert.ok(Math.abs(ms - (H + late - 0.95)) < 0.1, `worst ${i}: ${ms} ms`);
    assert.ok(w.starts.some((s) => Math.abs(s - t0 - atMs) < 0.01), `worst ${i} ended at ${atMs} ms, not at a step`);
  }
  assert.ok(worst[0].atMs > worst[1].atMs, 'the latest timer came last');
  p.resetStats();
  assert.deepEqual(p.stats().worst, []);
});

test('only the periods it is told to measure are counted', () => {
  const w = world();
  let running = false;
  const p = pacerIn(w, { measuring: () => running });
  p.start();
  w.run(p, 50);
  assert.equal(p.stats().n, 0);
  assert.equal(p.stats().p99Ms, null);
  running = true;
  p.start();
  w.run(p, 100);
  assert.equal(p.stats().n, 49);
});

test('a step that throws stops the loop and the error reaches the caller', () => {
  const w = world();
  let calls = 0;
  const p = pacerIn(w, {
    step: () => {
      calls += 1;
      if (calls === 3) throw new Error('boom');
    },
  });
  p.start();
  assert.throws(() => w.run(p, 10), /boom/);
  assert.equal(p.running, false);
  assert.equal(calls, 3);
});

test('a period that is not a positive number is refused with what was wrong', () => {
  assert.throws(() => new Pacer({ periodMs: 0, step() {} }), /positive number of ms, not 0/);
  assert.throws(() => new Pacer({ periodMs: Number.NaN, step() {} }), /not NaN/);
});
