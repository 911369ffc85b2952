// The hardware link end to end in headless Chromium, with a fake
// navigator.serial whose port is a VirtualRig compiled to wasm: connect,
// arm, step to 60°; unplug mid-run; garbage on the wire.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { mkdtempSync, readFileSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { ARTIFACTS, BASE_URL, CLI, collectErrors, goto, launchWithFakes } from './browser.mjs';

let browser;

before(async () => {
  browser = await launchWithFakes({ pageScript: 'fake-serial-page.js', workerScript: 'fake-serial-worker.js' });
});

after(async () => {
  await browser?.close();
});

async function open() {
  const page = await browser.context.newPage();
  await page.setViewportSize({ width: 1440, height: 900 });
  const errors = collectErrors(page);
  await goto(page, BASE_URL);
  await page.waitForSelector('body[data-ready="true"]');
  // Collect what the worker wrote to the fake port.
  await page.evaluate(() => {
    window.__written = [];
    new BroadcastChannel('bowden-fake-serial').addEventListener('message', (e) => {
      if (e.data.type === 'written') window.__written.push(e.data);
    });
  });
  return { page, errors };
}

/**
 * The newest stored recording once the page lists it: its times, and the
 * duration and period of its link, in seconds.
 */
async function storedRun(page) {
  await page.waitForFunction(() => document.querySelectorAll('#rig-recordings li').length > 0);
  return page.evaluate(async () => {
    const [{ openStore }, { recordingColumns, Sim }] = await Promise.all([import('./web/recording-store.js'), import('./pkg/bowden_wasm.js')]);
    const store = await openStore();
    const [run] = await store.list();
    const rows = await store.rows(run.id);
    const ncols = recordingColumns().length;
    const sim = new Sim();
    sim.loadLink(run.link);
    const out = {
      t: Array.from({ length: rows.length / ncols }, (_, i) => rows[i * ncols]),
      durS: Number(sim.get('dur_s')),
      hS: Number(sim.get('h_ms')) / 1000,
    };
    sim.free();
    return out;
  });
}

const stateIs = (page, state, timeout = 8000) =>
  page.waitForFunction((s) => document.getElementById('rig-panel').dataset.state === s, state, { timeout });

async function connectAndArm(page) {
  await page.selectOption('#rig-transport', 'serial');
  await page.click('#rig-connect');
  await stateIs(page, 'connected');
  await page.click('#rig-arm');
  await stateIs(page, 'armed');
}

test('connect, arm and step to 60 degrees through Web Serial', async () => {
  const { page, errors } = await open();
  await connectAndArm(page);
  await page.click('#rig-run');
  await stateIs(page, 'running');
  await stateIs(page, 'idle', 10000);
  assert.match(await page.textContent('#rig-status'), /the experiment finished/i);
  const sse = Number(await page.getAttribute('#rig-metrics [data-metric="sse_deg"]', 'data-value'));
  assert.ok(Math.abs(sse) < 2, `steady-state error ${sse}°`);
  const samples = Number(await page.getAttribute('#rig-panel', 'data-samples'));
  const { t, durS, hS } = await storedRun(page);
  assert.equal(t.length, samples, 'the recording holds every sample the page showed');
  // The schedule (bowden_rig's Pacing): the run starts at the start of a period,
  // t = 0, and sample k is stamped with its period's start, k·h + L_k, L_k
  // being how far the grid has moved by then: a late period moves it, and
  // none is cut short (one late by under REGRID_MS keeps the grid, so the
  // next can follow it by only h − REGRID_MS). The run records every period
  // that starts by dur + h/2: on time, dur/h + 1 of them; with the grid moved
  // by L at the last sample, floor((dur + h/2 − L)/h) + 1, the most it can
  // record. The tolerance is one sample, below: the period that found the
  // run over is not recorded, and if it started late it may have been one
  // the grid had before dur + h/2 (only a stall of over a period there would
  // cost a second).
  const onTime = Math.round(durS / hS) + 1;
  const late = t[t.length - 1] - (t.length - 1) * hS;
  const expected = Math.floor((durS + hS / 2 - late) / hS) + 1;
  const what = `${samples} samples; on time ${onTime}, and the schedule implies ${expected} with the grid moved ${(late * 1000).toFixed(2)} ms`;
  assert.equal(t[0], 0, "the first sample is the run's t = 0");
  assert.ok(samples <= onTime && samples <= expected && samples >= expected - 1, what);
  // The first period included, which a start off the grid cut short.
  const REGRID_MS = 1000 * (await page.evaluate(async () => (await import('./pkg/bowden_wasm.js')).Pacing.regridSecs()));
  const shortest = Math.min(...t.slice(1).map((x, i) => x - t[i]));
  assert.ok(shortest >= hS - REGRID_MS / 1000 - 1e-9, `a period of ${(shortest * 1000).toFixed(3)} ms`);
  const written = await page.evaluate(() => window.__written.map((w) => String.fromCharCode(...w.bytes)).join(''));
  assert.ok(written.startsWith('C\rS8\rO\r'), written.slice(0, 40));
  assert.match(written, /t1418A1/, 'torque commands went out');
  assert.ok(written.includes('t14188000000000000000\r'), 'motor off at the end');
  await page.locator('#rig-panel').screenshot({ path: join(ARTIFACTS, 'rig-step.png') });
  assert.deepEqual(errors, []);
  await page.close();
});

test('unplugging mid-run writes motor off, says so, and keeps the recording', async () => {
  const { page } = await open();
  await connectAndArm(page);
  await page.click('#rig-run');
  await stateIs(page, 'running');
  await page.waitForTimeout(600);
  await page.evaluate(() => new BroadcastChannel('bowden-fake-serial').postMessage({ type: 'unplug' }));
  await page.waitForFunction(() => /disconnected/.test(document.getElementById('rig-status').textContent), null, { timeout: 5000 });
  assert.match(await page.textContent('#rig-status'), /Motor off was sent.*recording \(\d+ samples\) is kept/);
  // The session's snapshot: a disconnect, after which it takes no Arm.
  assert.equal(await page.getAttribute('#rig-panel', 'data-stop-kind'), 'disconnect');
  assert.equal(await page.isDisabled('#rig-arm'), true, 'after Unplug, Arm is disabled');
  const after = await page.evaluate(() =>
    window.__written.filter((w) => !w.plugged).map((w) => String.fromCharCode(...w.bytes)).join(''),
  );
  assert.ok(after.includes('t14188000000000000000\r'), `after the unplug the worker wrote: ${JSON.stringify(after)}`);
  const samples = Number(await page.getAttribute('#rig-panel', 'data-samples'));
  assert.ok(samples > 50, `${samples}`);
  // Kept in IndexedDB: it survives a reload.
  await page.waitForTimeout(300);
  await page.reload();
  await page.waitForSelector('body[data-ready="true"]');
  await page.waitForFunction(() => document.querySelectorAll('#rig-recordings li').length > 0);
  const first = await page.textContent('#rig-recordings li');
  const kept = Number(/(\d+) samples/.exec(first)?.[1]);
  assert.ok(kept >= samples - 8 && kept > 50, `${first} (saw ${samples})`);
  // Shown from its stored rows (Recording.fromRows): every sample plotted.
  await page.click('#rig-recordings li button:has-text("Show")');
  await page.waitForFunction((n) => document.getElementById('plot-rig').dataset.points === String(n), kept);
  await page.close();
});

/**
 * Of the writes from the k-th on, one is motor off (0x80) and no torque
 * command follows it. Returns what was written before that motor off.
 */
async function assertMotorOffSince(page, k, what) {
  const after = await page.evaluate((from) => window.__written.slice(from).map((w) => String.fromCharCode(...w.bytes)).join(''), k);
  const off = after.indexOf('t14188000000000000000\r');
  assert.ok(off >= 0, `${what}: after it the worker wrote ${JSON.stringify(after)}`);
  assert.ok(!after.slice(off).includes('t1418A1'), `${what}: no torque command after motor off`);
  return after.slice(0, off);
}

test('STOP and the Escape key each stop a run with motor off', async () => {
  const { page, errors } = await open();
  await connectAndArm(page);
  for (const how of ['Escape', 'STOP']) {
    if (how === 'STOP') {
      await page.click('#rig-arm');
      await stateIs(page, 'armed');
    }
    await page.click('#rig-run');
    await stateIs(page, 'running');
    await page.waitForTimeout(400);
    const k = await page.evaluate(() => window.__written.length);
    if (how === 'Escape') await page.keyboard.press('Escape');
    else await page.click('#rig-stop');
    await stateIs(page, 'idle');
    await assertMotorOffSince(page, k, how);
    assert.match(await page.textContent('#rig-status'), /Stopped: .*request.*Motor off was sent/i, how);
    // A stop the user asked for is not an alarm.
    assert.equal(await page.evaluate(() => document.getElementById('rig-status').classList.contains('alarm')), false, how);
    assert.equal(await page.getAttribute('#rig-panel', 'data-stop-kind'), 'request', how);
  }
  assert.deepEqual(errors, []);
  await page.close();
});

test('Disconnect mid-run writes motor off before the port closes and keeps the recording', async () => {
  const { page, errors } = await open();
  await connectAndArm(page);
  await page.click('#rig-run');
  await stateIs(page, 'running');
  await page.waitForTimeout(600);
  const k = await page.evaluate(() => window.__written.length);
  await page.click('#rig-disconnect');
  await stateIs(page, 'closed');
  await assertMotorOffSince(page, k, 'Disconnect');
  const samples = Number(await page.getAttribute('#rig-panel', 'data-samples'));
  assert.ok(samples > 50, `${samples}`);
  assert.match(await page.textContent('#rig-status'), new RegExp(`Stopped: .*request.*Motor off was sent. ${samples} samples.*The adapter is closed`));
  // The run's metrics, though the session that held them is gone.
  await page.waitForFunction(() => document.querySelector('#rig-metrics dd[data-metric="itae_deg_s"]') !== null);
  await page.waitForFunction(() => document.querySelectorAll('#rig-recordings li').length > 0);
  const first = await page.textContent('#rig-recordings li');
  assert.equal(Number(/(\d+) samples/.exec(first)?.[1]), samples, first);
  assert.deepEqual(errors, []);
  await page.close();
});

test('reloading mid-run turns the motor off and keeps every sample the page had received', async () => {
  const { page } = await open();
  // The page's own log of the writes goes with it: a second tab of the same
  // origin listens across the reload.
  const watcher = await browser.context.newPage();
  await goto(watcher, `${BASE_URL}web/style.css`);
  await watcher.evaluate(() => {
    window.__written = [];
    new BroadcastChannel('bowden-fake-serial').addEventListener('message', (e) => {
      if (e.data.type === 'written') window.__written.push(String.fromCharCode(...e.data.bytes));
    });
  });
  await connectAndArm(page);
  await page.click('#rig-run');
  await stateIs(page, 'running');
  await page.waitForTimeout(800);
  const seen = Number(await page.getAttribute('#rig-panel', 'data-samples'));
  const writtenBefore = await watcher.evaluate(() => window.__written.length);
  await page.reload();
  await page.waitForSelector('body[data-ready="true"]');
  await page.waitForFunction(() => document.querySelectorAll('#rig-recordings li').length > 0);
  const after = await watcher.evaluate((k) => window.__written.slice(k).join(''), writtenBefore);
  assert.ok(after.includes('t14188000000000000000\r'), `while the page reloaded the worker wrote: ${JSON.stringify(after)}`);
  // The newest run is listed first: this one, with at least every sample the
  // page had shown before the reload (it may have received more since).
  const first = await page.textContent('#rig-recordings li');
  const kept = Number(/(\d+) samples/.exec(first)?.[1]);
  assert.ok(seen > 100 && kept >= seen, `kept: ${first}; the page had ${seen} samples`);
  const stashes = await page.evaluate(() => Object.keys(localStorage).filter((k) => k.startsWith('bowden-rig-unsaved-')));
  assert.deepEqual(stashes, [], 'the stash was moved into IndexedDB and cleared');
  // The stored rows are that many, each once, in time order.
  const stored = await page.evaluate(async () => {
    const [{ openStore }, { recordingColumns }] = await Promise.all([import('./web/recording-store.js'), import('./pkg/bowden_wasm.js')]);
    const store = await openStore();
    const [run] = await store.list();
    const rows = await store.rows(run.id);
    const ncols = recordingColumns().length;
    const t = Array.from({ length: rows.length / ncols }, (_, i) => rows[i * ncols]);
    return { samples: run.samples, rows: t.length, increasing: t.every((x, i) => i === 0 || x > t[i - 1]) };
  });
  assert.deepEqual(stored, { samples: kept, rows: kept, increasing: true });
  await watcher.close();
  await page.close();
});

test('a stash left by a closed page is moved into its recording once, and an unreadable one is dropped', async () => {
  const { page } = await open();
  const result = await page.evaluate(async () => {
    const { openStore, STASH_PREFIX } = await import('./web/recording-store.js');
    const store = await openStore();
    const id = await store.begin({ link: 'v=3', transport: 'test' });
    // Rows 0–2 reached IndexedDB; the page went away with rows 3–4 in flight.
    await store.append(id, Float64Array.from([0, 1, 2, 3, 4, 5]), 2);
    const stash = { run: id, batches: [{ from: 0, ncols: 2, rows: [0, 1, 2, 3, 4, 5] }, { from: 3, ncols: 2, rows: [6, 7, 8, null] }] };
    localStorage.setItem(`${STASH_PREFIX}${id}`, JSON.stringify(stash));
    localStorage.setItem(`${STASH_PREFIX}999999`, '{not json');
    const again = await openStore();
    const rows = Array.from(await again.rows(id), (v) => (Number.isNaN(v) ? 'NaN' : v));
    const run = (await again.list()).find((r) => r.id === id);
    const left = Object.keys(localStorage).filter((k) => k.startsWith(STASH_PREFIX));
    // A second load finds nothing more to move.
    const third = await openStore();
    const rowsAfter = (await third.rows(id)).length;
    await third.remove(id);
    return { rows, samples: run.samples, left, rowsAfter };
  });
  assert.deepEqual(result, { rows: [0, 1, 2, 3, 4, 5, 6, 7, 8, 'NaN'], samples: 5, left: [], rowsAfter: 10 });
  await page.close();
});

test('garbage on the wire does not crash the loop, which resynchronises and finishes', async () => {
  const { page, errors } = await open();
  await connectAndArm(page);
  await page.click('#rig-run');
  await stateIs(page, 'running');
  await page.evaluate(() => {
    const ch = new BroadcastChannel('bowden-fake-serial');
    // No BEL (0x07) in it: an SLCAN error reply is a safety stop, not garbage.
    const junk = [0xff, 0x00, 0x41, 0x0d, 0xaa, 0x55, 0x74, 0x31, 0x0d, 0x80, 0xfe, 0x54, 0x39];
    for (let i = 0; i < 20; i++) ch.postMessage({ type: 'garbage', bytes: junk });
  });
  await stateIs(page, 'idle', 10000);
  const text = await page.textContent('#rig-status');
  assert.match(text, /the experiment finished/i);
  const garbage = Number(/(\d+) garbage bytes/.exec(text)?.[1]);
  assert.ok(garbage > 0, text);
  assert.deepEqual(errors, []);
  await page.close();
});

test('an adapter error reply (BEL) while armed stops the motor', async () => {
  const { page } = await open();
  await connectAndArm(page);
  await page.click('#rig-run');
  await stateIs(page, 'running');
  const k = await page.evaluate(() => window.__written.length);
  await page.evaluate(() => new BroadcastChannel('bowden-fake-serial').postMessage({ type: 'garbage', bytes: [0x07] }));
  await stateIs(page, 'idle', 5000);
  assert.match(await page.textContent('#rig-status'), /Stopped: .*error.*Motor off was sent/);
  await assertMotorOffSince(page, k, 'BEL');
  await page.close();
});

test('a velocity limit set in the page stops the motor when the step exceeds it', async () => {
  const { page } = await open();
  await page.click('.rig-setup summary');
  await page.fill('#rig-param-velocity_limit_deg_s', '100');
  await connectAndArm(page);
  const k = await page.evaluate(() => window.__written.length);
  await page.click('#rig-run');
  await stateIs(page, 'idle', 8000);
  const text = await page.textContent('#rig-status');
  assert.match(text, /Stopped: .*velocity.*Motor off was sent/i);
  // A fault, as the session says: an alarm, and arming again is allowed.
  assert.equal(await page.getAttribute('#rig-panel', 'data-stop-kind'), 'fault');
  assert.equal(await page.evaluate(() => document.getElementById('rig-status').classList.contains('alarm')), true);
  assert.equal(await page.isDisabled('#rig-arm'), false);
  const before = await assertMotorOffSince(page, k, 'velocity limit');
  assert.match(before, /t1418A1/, 'the run sent torque before the limit stopped it');
  await page.close();
});

test('a torque limit above the motor is refused with a message that names it', async () => {
  const { page } = await open();
  await page.click('.rig-setup summary');
  await page.fill('#rig-param-torque_limit_nm', '3');
  await page.selectOption('#rig-transport', 'serial');
  await page.click('#rig-connect');
  await page.waitForFunction(() => /Refused/.test(document.getElementById('rig-status').textContent));
  assert.match(await page.textContent('#rig-status'), /`torque_limit_nm`: 3 is out of range; allowed: 0\.01 to 2\.5 N·m/);
  await page.close();
});

test("the rig inputs carry the rig table's ranges and defaults, and the adapter sets the protocol and the serial line", async () => {
  const { page, errors } = await open();
  const { table, adapters, fields } = await page.evaluate(async () => {
    const { rigAdapters, rigParams } = await import('./pkg/bowden_wasm.js');
    const table = rigParams();
    const fields = Object.fromEntries(
      table.map((spec) => {
        const f = document.getElementById(`rig-param-${spec.key}`);
        return [spec.key, f && { tag: f.tagName, type: f.type, min: f.min, max: f.max, value: f.value, checked: f.checked, options: [...(f.options ?? [])].map((o) => o.value) }];
      }),
    );
    return { table, adapters: rigAdapters(), fields };
  });
  assert.ok(table.length >= 10, `${table.length} rows`);
  for (const spec of table) {
    const f = fields[spec.key];
    assert.ok(f, `no input for ${spec.key}`);
    if (spec.kind.type === 'number') {
      assert.deepEqual([f.type, Number(f.min), Number(f.max), Number(f.value)], ['number', spec.kind.min, spec.kind.max, spec.kind.default], spec.key);
    } else if (spec.kind.type === 'choice') {
      assert.deepEqual([f.tag, f.value, f.options], ['SELECT', spec.kind.default, spec.kind.options.map((o) => o.name)], spec.key);
    } else {
      assert.deepEqual([f.type, f.checked], ['checkbox', false], spec.key);
    }
  }
  assert.equal(await page.locator('#rig-adapter').count(), 0, 'no protocol menu apart from the adapter');
  // Each adapter sets its protocol: shown, written on Connect, and its
  // serial line is the one the port is opened with.
  await page.evaluate(() => {
    window.__opened = [];
    new BroadcastChannel('bowden-fake-serial').addEventListener('message', (e) => {
      if (e.data.type === 'opened') window.__opened.push(e.data.options);
    });
  });
  await page.selectOption('#rig-transport', 'serial');
  // The serial adapters here; candleLight (WebUSB) has its own file, gsusb_webusb.test.mjs.
  for (const adapter of adapters.filter((a) => a.link === 'serial').reverse()) {
    await page.selectOption('#rig-param-adapter', adapter.name);
    assert.equal(await page.getAttribute('#rig-protocol', 'data-protocol'), adapter.protocol);
    const k = await page.evaluate(() => window.__written.length);
    await page.click('#rig-connect');
    await stateIs(page, 'connected');
    await page.waitForFunction((n) => window.__written.length > n && window.__opened.length > 0, k);
    const first = await page.evaluate((n) => window.__written[n].bytes, k);
    const opened = await page.evaluate(() => window.__opened.pop());
    assert.deepEqual(opened, adapter.serial, adapter.name);
    if (adapter.protocol === 'slcan') assert.equal(String.fromCharCode(...first), 'C\rS8\rO\r');
    else assert.deepEqual(first.slice(0, 3), [0xaa, 0x55, 0x12], `${adapter.name}: the USB-CAN-A settings packet`);
    await page.click('#rig-disconnect');
    await stateIs(page, 'closed');
  }
  // A row that does not matter is hidden, and shown when it does.
  assert.equal(await page.isVisible('#rig-param-secondary_encoder_id'), false);
  await page.click('.rig-setup summary');
  await page.selectOption('#rig-param-feedback', 'secondary');
  assert.equal(await page.isVisible('#rig-param-secondary_encoder_id'), true);
  assert.deepEqual(errors, []);
  await page.close();
});

test("at a period longer than the watchdog, the worker wakes at the watchdog's deadline: motor off 15 ms after the unanswered request", async () => {
  const page = await browser.context.newPage();
  const errors = collectErrors(page);
  // h = 30 ms: twice the 15 ms watchdog, and under the virtual motor's own
  // 50 ms input timeout by as much again.
  await goto(page, `${BASE_URL}#v=3&h_ms=30&dur_s=3`);
  await page.waitForSelector('body[data-ready="true"]');
  await page.evaluate(() => {
    window.__written = [];
    new BroadcastChannel('bowden-fake-serial').addEventListener('message', (e) => {
      if (e.data.type === 'written') window.__written.push(e.data);
    });
  });
  // Armed, the session reads state 2 (0x9C) every period and awaits it.
  await connectAndArm(page);
  await page.waitForTimeout(300);
  const k = await page.evaluate(() => window.__written.length);
  await page.evaluate(() => new BroadcastChannel('bowden-fake-serial').postMessage({ type: 'drop', count: 1000 }));
  await stateIs(page, 'idle', 5000);
  assert.match(await page.textContent('#rig-status'), /Stopped: watchdog: a request went 15 ms/);
  const { gap, what } = await page.evaluate((from) => {
    const w = window.__written.slice(from).map((x) => ({ text: String.fromCharCode(...x.bytes), at: x.at }));
    const off = w.findIndex((x) => x.text.includes('t14188000000000000000'));
    const torque = w.slice(0, off).findLastIndex((x) => x.text.includes('t14189C'));
    return { gap: off > 0 && torque >= 0 ? w[off].at - w[torque].at : null, what: JSON.stringify(w.slice(Math.max(0, torque - 1), off + 1)) };
  }, k);
  // The next period would have come 30 ms after the request; the watchdog's
  // own wake-up comes at 15.
  assert.ok(gap !== null && gap >= 14 && gap < 25, `motor off ${gap} ms after the last request: ${what}`);
  assert.deepEqual(errors, []);
  await page.close();
});

test('STOP stays enabled while connected; the raw CAN console shows the frames in words, pauses and exports; the period histogram counts the run', async () => {
  const { page, errors } = await open();
  assert.equal(await page.isDisabled('#rig-stop'), true, 'nothing to stop before Connect');
  assert.match(await page.textContent('#rig-stop'), /STOP\s*Esc/);
  await page.click('#rig-console summary');
  await connectAndArm(page);
  assert.equal(await page.isDisabled('#rig-stop'), false, 'STOP is there once connected');
  await page.click('#rig-run');
  await stateIs(page, 'running');
  await stateIs(page, 'idle', 10000);
  // The console holds the last 200 frames, newest first, each in hex and in words.
  await page.waitForFunction(() => Number(document.getElementById('rig-console').dataset.frames) === 200);
  const rows = await page.$$eval('#rig-console-rows tr', (trs) => trs.map((tr) => [...tr.cells].map((c) => c.textContent)));
  assert.equal(rows.length, 200);
  const torque = rows.find((r) => r[1] === '→ bus' && r[2].startsWith('141#A1'));
  assert.ok(torque, 'a torque command was sent');
  assert.match(torque[3], /^motor 1 ← torque iqControl -?\d+ \(-?[\d.]+ A, -?[\d.]+ N·m at the output\)$/);
  const off = rows.find((r) => r[2] === '141#8000000000000000');
  assert.equal(off[3], 'motor 1 ← motor off');
  assert.ok(rows.some((r) => r[1] === '← bus' && /^motor 1 → (torque reply|state 1|state 2)/.test(r[3])), 'replies are read');
  // Paused, it holds still while frames keep coming.
  await page.check('#rig-console-pause');
  const frozen = await page.textContent('#rig-console-rows');
  await page.click('#rig-arm');
  await page.waitForTimeout(400);
  assert.equal(await page.textContent('#rig-console-rows'), frozen);
  const [download] = await Promise.all([page.waitForEvent('download'), page.click('#rig-console-export')]);
  assert.equal(download.suggestedFilename(), 'bowden-can-frames.csv');
  const csv = readFileSync(await download.path(), 'utf8').trim().split('\n');
  assert.equal(csv[0], 'seq,t_s,dir,frame,meaning');
  assert.equal(csv.length, 201);
  // The histogram counts every period of the run, and says how many deadlines it missed.
  const periods = Number(await page.getAttribute('#rig-histogram', 'data-periods'));
  assert.ok(periods >= 500, `${periods} periods`);
  assert.match(await page.textContent('#rig-missed'), new RegExp(`^${periods} periods, \\d+ missed deadlines?, p99 [\\d.]+ ms late$`));
  await page.locator('#rig-panel').screenshot({ path: join(ARTIFACTS, 'rig-console.png') });
  assert.deepEqual(errors, []);
  await page.close();
});

/** The newest stored run's rows as columns (name → array), and its record. */
async function storedColumns(page) {
  await page.waitForFunction(() => document.querySelectorAll('#rig-recordings li').length > 0);
  return page.evaluate(async () => {
    const [{ openStore }, { recordingColumns }] = await Promise.all([import('./web/recording-store.js'), import('./pkg/bowden_wasm.js')]);
    const store = await openStore();
    const [run] = await store.list();
    const rows = await store.rows(run.id);
    const names = recordingColumns();
    const n = rows.length / names.length;
    const cols = Object.fromEntries(names.map((c, j) => [c, Array.from({ length: n }, (_, i) => rows[i * names.length + j])]));
    return { cols, run };
  });
}

const DEG = 180 / Math.PI;

/** Waits until the jog readout's target is `deg` (degrees made from radians: within 1e-9). */
const targetIs = (page, deg) =>
  page.waitForFunction((d) => Math.abs(Number(document.getElementById('rig-jog-readout').dataset.target) - d) < 1e-9, deg);

test('jog: the slider and the step buttons move the arm to targets inside the limits, and STOP ends it with motor off', async () => {
  const { page, errors } = await open();
  await connectAndArm(page);
  assert.equal(await page.isDisabled('#rig-jog-target'), true, 'no target before jogging');
  await page.click('#rig-jog-start');
  await page.waitForFunction(() => document.getElementById('rig-jog').dataset.jogging === 'true');
  assert.equal(await page.getAttribute('#rig-panel', 'data-state'), 'running');
  // The range is the soft limits (±180° by default) less the 10° margin,
  // and the slider steps by the table's jog step.
  const range = await page.evaluate(() => ['min', 'max', 'step'].map((k) => Number(document.getElementById('rig-jog-target')[k])));
  [-170, 170, 10].forEach((want, i) => assert.ok(Math.abs(range[i] - want) < 1e-9, `min, max, step: ${range}`));
  assert.equal(await page.textContent('#rig-jog-up'), '+10°');
  // The slider: a target of 30°.
  await page.locator('#rig-jog-target').fill('30');
  await targetIs(page, 30);
  await page.waitForTimeout(1500);
  // Two steps up: 50°.
  await page.click('#rig-jog-up');
  await page.click('#rig-jog-up');
  await targetIs(page, 50);
  await page.waitForTimeout(1500);
  // Far beyond the limit: the session brings it to 170°.
  await page.evaluate(() => {
    const s = document.getElementById('rig-jog-target');
    s.max = '1000';
    s.value = '1000';
    s.dispatchEvent(new Event('input'));
  });
  await targetIs(page, 170);
  const max = Number(await page.evaluate(() => document.getElementById('rig-jog-target').max));
  assert.ok(Math.abs(max - 170) < 1e-9, `the range comes back from the session: max ${max}`);
  await page.waitForTimeout(300);
  const k = await page.evaluate(() => window.__written.length);
  await page.click('#rig-stop');
  await stateIs(page, 'idle');
  await assertMotorOffSince(page, k, 'STOP while jogging');
  assert.equal(await page.getAttribute('#rig-panel', 'data-stop-kind'), 'request');
  // A jog has no Table I metrics.
  await page.waitForSelector('#rig-metrics dd[data-metric="jog"]');
  assert.equal(await page.$('#rig-metrics dd[data-metric="itae_deg_s"]'), null);

  const { cols, run } = await storedColumns(page);
  assert.equal(run.jog, true);
  const ref = cols.ref_rad.map((r) => r * DEG);
  const theta = cols.theta_rad.map((r) => r * DEG);
  // The reference ramps at 60 deg/s (in time: a late period moves it
  // further), never a step.
  const speed = Math.max(...ref.slice(1).map((r, i) => Math.abs(r - ref[i]) / (cols.t_s[i + 1] - cols.t_s[i])));
  assert.ok(speed <= 60 * (1 + 1e-9), `the reference moved at up to ${speed.toFixed(3)} deg/s`);
  // Held at 30°, then at 50°: the arm got there (last sample of each hold).
  const lastAt = (deg) => ref.findLastIndex((r) => Math.abs(r - deg) < 1e-9);
  for (const deg of [30, 50]) {
    const i = lastAt(deg);
    assert.ok(i > 0, `the reference held ${deg}°`);
    assert.ok(Math.abs(theta[i] - deg) < 1.5, `at ${deg}°: θ = ${theta[i].toFixed(2)}°`);
  }
  assert.ok(Math.max(...theta) < 175, `the arm stayed inside the limit: max ${Math.max(...theta).toFixed(1)}°`);
  await page.locator('#rig-panel').screenshot({ path: join(ARTIFACTS, 'rig-jog.png') });
  assert.deepEqual(errors, []);
  await page.close();
});

test("the simulated overlay starts from the recording's first measured angle", async () => {
  const { page, errors } = await open();
  await connectAndArm(page);
  await page.click('#rig-run');
  await stateIs(page, 'idle', 10000);
  // The recording as the arm would have it after a re-arm away from zero:
  // every measured angle 37° lower.
  const { cols } = await storedColumns(page);
  const csv = await page.evaluate((columns) => {
    return import('./pkg/bowden_wasm.js').then(({ recordingColumns, recordingCsv }) => {
      const names = recordingColumns();
      const shift = (-37 * Math.PI) / 180;
      const n = columns.t_s.length;
      const rows = new Float64Array(n * names.length);
      for (let i = 0; i < n; i++) {
        names.forEach((c, j) => {
          rows[i * names.length + j] = columns[c][i] + (c === 'theta_rad' || c === 'theta_motor_rad' ? shift : 0);
        });
      }
      return recordingCsv(rows, 'fresh');
    });
  }, cols);
  await page.setInputFiles('#rig-open', { name: 'rearmed.csv', mimeType: 'text/csv', buffer: Buffer.from(csv) });
  await page.waitForFunction(() => /rearmed\.csv/.test(document.getElementById('rig-status').textContent));
  assert.match(await page.textContent('#rig-status'), /^Reopened rearmed\.csv/);
  const sim0 = Number(await page.getAttribute('#plot-rig', 'data-sim0'));
  const theta0 = cols.theta_rad[0] * DEG - 37;
  assert.ok(Math.abs(sim0 - theta0) < 1e-9, `the simulation starts at ${sim0}°, the recording at ${theta0}°`);
  assert.deepEqual(errors, []);
  await page.close();
});

test('a stored rig recording is identified from the Recordings list, to the numbers bowden identify prints for its CSV and link', async () => {
  const { page, errors } = await open();
  await connectAndArm(page);
  await page.click('#rig-run');
  await stateIs(page, 'idle', 10000);
  const { run } = await storedColumns(page);
  // The CSV the Identify button hands over is the one its CSV button saves:
  // the run read fresh angles (the default), and its first line says so.
  assert.equal(run.angleRead, 'fresh');
  const csv = await page.evaluate(async (id) => {
    const [{ openStore }, { recordingCsv }] = await Promise.all([import('./web/recording-store.js'), import('./pkg/bowden_wasm.js')]);
    return recordingCsv(await (await openStore()).rows(id), 'fresh');
  }, run.id);
  assert.match(csv, /^# angle_read=fresh\n/);
  const path = join(mkdtempSync(join(tmpdir(), 'bowden-rig-identify-')), `bowden-rig-run-${run.id}.csv`);
  writeFileSync(path, csv);
  const want = JSON.parse(execFileSync(CLI, ['identify', `${path}#${run.link}`, '--format', 'json'], { encoding: 'utf8' }));

  await page.click('#rig-recordings li:first-child button:text-is("Identify")');
  await page.waitForSelector('#identify-panel:not([hidden])');
  assert.match(await page.textContent('#identify-status'), new RegExp(`bowden-rig-run-${run.id}\\.csv added: 1 recording`));
  // What is known of it is the link it ran with.
  assert.equal(await page.inputValue('#identify-list input[type="text"]'), run.link);
  await page.click('#identify-start');
  await page.waitForSelector('#identify-panel[data-result]', { timeout: 20000 });
  assert.deepEqual(JSON.parse(await page.getAttribute('#identify-panel', 'data-result')), want);
  assert.ok(Object.keys(want.params).length > 0);
  // Removed, the set is empty and Identify is off.
  await page.click('#identify-list button:text-is("Remove")');
  assert.equal(await page.isDisabled('#identify-start'), true);
  assert.deepEqual(errors, []);
  await page.close();
});
