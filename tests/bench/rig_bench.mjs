// Benchmark of the hardware loop (not a test: it asserts nothing and prints
// figures for docs/BENCHMARKS.md).
//
//   node tests/bench/rig_bench.mjs [URL] [SECONDS] [RUNS]   (serve the site first)
//
// First, natively: `bowden drive` runs the same RigSession for SECONDS
// (default 60) against `bowden rig --pty` on the same schedule policy, with
// a thread that sleeps: what this machine does to any 5 ms loop. Then in
// headless Chromium, the browser's floor: the loop's Pacer with nothing to
// do, in a worker of the same page, for SECONDS. Then the page's worker
// drives the virtual rig for SECONDS, RUNS times (default 2). For each
// phase, the machine's CPU time from /proc/stat: how busy its cores were and
// how much the hypervisor took (steal). For each: the loop period's
// jitter, the longest period, how often the grid moved after a late start,
// the share of a core spent waiting out the timer's margin, and memory after
// a full collection in the page and in the worker (JS heaps, and the
// worker's wasm memory), beside the size of the recording itself. Then,
// under Node, the wasm cost of one sample on the host side (receive the
// reply, control, encode the command).
//
// BENCH_FLAGS="--js-flags=--trace-gc" adds browser flags, for diagnosis.
import { spawn } from 'node:child_process';
import { existsSync, mkdtempSync, readFileSync, rmSync } from 'node:fs';
import { createInterface } from 'node:readline';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { chromium } from 'playwright-core';

const url = process.argv[2] ?? process.env.BOWDEN_URL ?? 'http://127.0.0.1:8000/';
const seconds = Number(process.argv[3] ?? 60);
const runs = Number(process.argv[4] ?? 2);

const profile = mkdtempSync(join(tmpdir(), 'bowden-rig-bench-'));

/** The machine's CPU counters (Linux): call once before, once after. */
function cpuTimes() {
  try {
    const f = readFileSync('/proc/stat', 'utf8').split('\n')[0].trim().split(/\s+/).slice(1).map(Number);
    return { busy: f[0] + f[1] + f[2] + f[5] + f[6], idle: f[3] + f[4], steal: f[7] ?? 0 };
  } catch {
    return null;
  }
}
const cpuShare = (a, b) => {
  if (!a || !b) return 'not measured';
  const total = b.busy + b.idle + b.steal - (a.busy + a.idle + a.steal);
  const pc = (x) => `${((100 * x) / total).toFixed(1)} %`;
  return `busy ${pc(b.busy - a.busy)}, stolen ${pc(b.steal - a.steal)}`;
};

/** `bowden drive` against `bowden rig --pty` for `secs`: its summary line. */
async function nativeRun(secs) {
  const cli = process.env.BOWDEN_CLI ?? ['target/release/bowden', 'target/debug/bowden'].find((p) => existsSync(p));
  if (!cli) return null;
  const rig = spawn(cli, ['rig', '--pty'], { stdio: ['ignore', 'pipe', 'ignore'] });
  try {
    const tty = await new Promise((resolve, reject) => {
      createInterface({ input: rig.stdout }).once('line', resolve);
      rig.once('exit', (code) => reject(new Error(`bowden rig --pty exited (${code}) before naming its tty`)));
    });
    const out = join(profile, 'native.csv');
    const drive = spawn(cli, ['drive', '--port', tty.trim(), '--adapter', 'slcan', '--link', `v=3&dur_s=${secs}`, '--out', out], { stdio: ['ignore', 'pipe', 'pipe'] });
    let text = '';
    drive.stdout.on('data', (d) => (text += d));
    drive.stderr.on('data', (d) => (text += d));
    await new Promise((resolve) => drive.once('exit', resolve));
    const line = text.split('\n').find((l) => l.startsWith('drive:')) ?? text;
    const num = (re) => Number(line.match(re)?.[1] ?? NaN);
    return { line, p99Ms: num(/p99 ([\d.]+) ms/), maxJitterMs: num(/max ([\d.]+) ms/), skipped: num(/(\d+) periods skipped/), regridded: num(/(\d+) late starts/) };
  } finally {
    rig.kill('SIGINT');
  }
}

const cpuBeforeNative = cpuTimes();
const native = await nativeRun(seconds);
const cpuNative = cpuShare(cpuBeforeNative, cpuTimes());
const context = await chromium.launchPersistentContext(profile, {
  executablePath: process.env.BOWDEN_CHROMIUM ?? '/usr/bin/chromium',
  headless: true,
  args: [...(process.env.BENCH_FLAGS ? process.env.BENCH_FLAGS.split(' ') : []), '--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run', '--disable-background-networking', '--disable-component-update', '--disable-sync'],
});
try {
  // The reference worker is served into the site's origin from here.
  await context.route('**/bench/pacer-reference-worker.js', (route) =>
    route.fulfill({ contentType: 'text/javascript', body: readFileSync(new URL('./pacer-reference-worker.js', import.meta.url)) }),
  );
  const page = await context.newPage();
  const cdp = await context.newCDPSession(page);
  await page.goto(`${url}#v=3&dur_s=${seconds}`);
  await page.waitForSelector('body[data-ready="true"]');
  const state = (s) => page.waitForFunction((x) => document.getElementById('rig-panel').dataset.state === x, s, { timeout: 10000 });
  await page.click('#rig-connect');
  await state('connected');

  // The worker's own DevTools session, for its heap.
  const { targetInfos } = await cdp.send('Target.getTargets');
  const target = targetInfos.find((t) => t.type === 'worker' && t.url.includes('rig-worker'));
  const { sessionId } = await cdp.send('Target.attachToTarget', { targetId: target.targetId, flatten: false });
  let nextId = 0;
  const replies = new Map();
  cdp.on('Target.receivedMessageFromTarget', (e) => {
    const m = JSON.parse(e.message);
    replies.get(m.id)?.(m.result);
  });
  const inWorker = (method, params = {}) =>
    new Promise((resolve) => {
      const id = ++nextId;
      replies.set(id, resolve);
      cdp.send('Target.sendMessageToTarget', { sessionId, message: JSON.stringify({ id, method, params }) });
    });
  // The worker reports its statistics with every state message.
  const workerStats = () =>
    page.evaluate(
      () =>
        new Promise((resolve) => {
          const w = window.__bowdenRigWorker;
          w.addEventListener('message', function on(e) {
            if (e.data.type === 'state' && e.data.jitter) {
              w.removeEventListener('message', on);
              resolve({ ...e.data.jitter, samples: e.data.samples });
            }
          });
        }),
    );
  const memory = async () => {
    await cdp.send('HeapProfiler.collectGarbage');
    await inWorker('HeapProfiler.collectGarbage');
    const pageHeap = (await cdp.send('Runtime.getHeapUsage')).usedSize;
    const workerHeap = (await inWorker('Runtime.getHeapUsage')).usedSize;
    const stats = await workerStats();
    return { pageHeap, workerHeap, wasm: stats.wasmBytes, samples: stats.samples };
  };

  // Memory is read after a full collection in the page and in the worker
  // (which stalls the loop, so never during a run): once armed before the
  // first run, then after each run. A run's own statistics are the run's
  // alone. Equal readings after run 1 and run 2 mean nothing accumulates
  // from one run to the next.
  // The machine's floor, first: the same Pacer with nothing to do, in a
  // worker of this page, for as long as a run.
  const cpuBeforeFloor = cpuTimes();
  const floor = await page.evaluate(
    (secs) =>
      new Promise((resolve, reject) => {
        const w = new Worker('/bench/pacer-reference-worker.js', { type: 'module' });
        w.onmessage = (e) => {
          w.terminate();
          resolve(e.data);
        };
        w.onerror = (e) => reject(new Error(`the reference worker failed: ${e.message}`));
        w.postMessage({ seconds: secs });
      }),
    seconds,
  );
  floor.cpu = cpuShare(cpuBeforeFloor, cpuTimes());
  const mb = (x) => (x / 1e6).toFixed(2);
  const ncols = await page.evaluate(async () => (await import('./pkg/bowden_wasm.js')).recordingColumns().length);
  const rows = [];
  let before = null;
  for (let run = 1; run <= runs; run++) {
    await page.click('#rig-arm');
    await state('armed');
    await page.waitForTimeout(1000);
    if (!before) before = await memory();
    const cpuBefore = cpuTimes();
    await page.click('#rig-run');
    await state('running');
    await page.waitForFunction(() => document.getElementById('rig-panel').dataset.state === 'idle', null, { timeout: (seconds + 10) * 1000 });
    const cpu = cpuShare(cpuBefore, cpuTimes());
    const after = await memory();
    const jitter = { ...(await workerStats()), cpu };
    const status = await page.evaluate(() => document.getElementById('rig-status').textContent);
    rows.push({ after, jitter, status });
  }
  const cells = (f) => rows.map(f).join(' | ');
  const both = (f) => `${f(floor)} | ${cells((r) => f(r.jitter))}`;
  console.log(`| ${seconds} s at 200 Hz in the page's workers | floor: the pacer alone | ${cells((_, i) => `virtual rig, run ${i + 1}`)} |`);
  console.log(`|---|---:|${cells(() => '---:').replace(/ /g, '')}|`);
  console.log(`| periods measured | ${both((j) => j.n)} |`);
  console.log(`| p99 of \\|period − 5 ms\\| (target ≤ 1 ms) | ${both((j) => `${j.p99Ms.toFixed(2)} ms`)} |`);
  console.log(`| longest period (target: none over 10 ms) | ${both((j) => `${j.maxPeriodMs.toFixed(1)} ms`)} |`);
  console.log(`| the five longest periods, ms (s into the run) | ${both((j) => j.worst.map((w) => `${w.ms.toFixed(1)} (${(w.atMs / 1000).toFixed(1)})`).join(', '))} |`);
  console.log(`| longest work in one period | ${both((j) => `${j.maxStepMs.toFixed(1)} ms`)} |`);
  console.log(`| periods that started late (> 0.25 ms), after which the grid moved | ${both((j) => j.regridded)} |`);
  console.log(`| periods skipped after a stall | ${both((j) => j.skipped)} |`);
  console.log(`| the machine's CPU time during it (all cores) | ${both((j) => j.cpu)} |`);
  console.log(`| share of one core spent waiting out the timer's margin | ${both((j) => `${(100 * j.spinShare).toFixed(1)} %`)} |`);
  console.log(`| samples recorded (${ncols} columns of f64) | — | ${cells((r) => `${r.after.samples} (${mb(r.after.samples * ncols * 8)} MB)`)} |`);
  const memoryRow = (label, k) => console.log(`| ${label}; ${mb(before[k])} MB armed before run 1 | — | ${cells((r) => `${mb(r.after[k])} MB`)} |`);
  memoryRow('page JS heap after a full GC', 'pageHeap');
  memoryRow('worker JS heap after a full GC', 'workerHeap');
  memoryRow('worker wasm memory', 'wasm');
  console.log(`| final status | — | ${cells((r) => r.status.replace(/\|/g, '/'))} |`);
  if (native) {
    console.log(`\nNatively, \`bowden drive\` on \`bowden rig --pty\` for ${seconds} s, the same RigSession on a sleeping thread (machine: ${cpuNative}):`);
    console.log(`| p99 of \\|period − 5 ms\\| | longest period | periods skipped | late starts that moved the grid |`);
    console.log('|---:|---:|---:|---:|');
    console.log(`| ${native.p99Ms.toFixed(2)} ms | ${(5 + native.maxJitterMs).toFixed(1)} ms | ${native.skipped} | ${native.regridded} |`);
    console.log('');
  }
} finally {
  await context.close();
  rmSync(profile, { recursive: true, force: true });
}

// Host-side cost of one sample in wasm, under Node.
const pkg = new URL('../../target/site/pkg/', import.meta.url);
const wasm = await import(new URL('bowden_wasm.js', pkg));
await wasm.default({ module_or_path: readFileSync(new URL('bowden_wasm_bg.wasm', pkg)) });
const rig = new wasm.Rig('v=3&dur_s=60', 'slcan', 1);
const device = new wasm.VirtualRig('v=3&dur_s=60', 'slcan', 1);
let t = 0;
const costs = [];
const pump = (timed) => {
  device.advance(t);
  const back = device.takeOutput();
  const t0 = performance.now();
  if (back) rig.receive(back, t);
  rig.tick(t);
  const out = rig.takeOutput();
  const dt = performance.now() - t0;
  if (timed) costs.push(dt * 1000);
  if (out) device.receive(out, t);
  t += 0.005;
};
rig.connect(t);
for (let i = 0; i < 20; i++) pump(false);
rig.arm(t);
for (let i = 0; i < 20; i++) pump(false);
rig.start(t);
for (let i = 0; i < 6000; i++) pump(i > 200);
costs.sort((a, b) => a - b);
const q = (p) => costs[Math.floor(p * (costs.length - 1))].toFixed(2);
console.log(`\n| one sample on the host side in wasm (receive + control + encode) | µs |`);
console.log('|---|---:|');
console.log(`| median | ${q(0.5)} |`);
console.log(`| p99 | ${q(0.99)} |`);
console.log(`| target | ≤ 50 |`);
