// Benchmark of the hardware loop (not a test: it asserts nothing and prints
// figures for docs/BENCHMARKS.md).
//
//   node tests/bench/rig_bench.mjs [URL] [SECONDS]   (serve the site first)
//
// In headless Chromium, the page's worker drives the virtual rig for SECONDS
// (default 60): the loop period's jitter, the longest period, and the JS
// heap before and after. Then, under Node, the wasm cost of one sample on the
// host side (receive the reply, control, encode the command).
import { mkdtempSync, readFileSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { chromium } from 'playwright-core';

const url = process.argv[2] ?? process.env.BOWDEN_URL ?? 'http://127.0.0.1:8000/';
const seconds = Number(process.argv[3] ?? 60);

const profile = mkdtempSync(join(tmpdir(), 'bowden-rig-bench-'));
const context = await chromium.launchPersistentContext(profile, {
  executablePath: process.env.BOWDEN_CHROMIUM ?? '/usr/bin/chromium',
  headless: true,
  args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run', '--disable-background-networking', '--disable-component-update', '--disable-sync'],
});
try {
  const page = await context.newPage();
  const cdp = await context.newCDPSession(page);
  await cdp.send('Performance.enable');
  const heap = async () => {
    const { metrics } = await cdp.send('Performance.getMetrics');
    return metrics.find((m) => m.name === 'JSHeapUsedSize').value / 1e6;
  };
  await page.goto(`${url}#v=1&dur_s=${seconds}`);
  await page.waitForSelector('body[data-ready="true"]');
  const state = (s) => page.waitForFunction((x) => document.getElementById('rig-panel').dataset.state === x, s, { timeout: 10000 });
  await page.click('#rig-connect');
  await state('connected');
  await page.click('#rig-arm');
  await state('armed');
  await page.click('#rig-run');
  await state('running');
  await page.waitForTimeout(2000);
  const heapStart = await heap();
  await state('idle').catch(() => {});
  await page.waitForFunction(() => document.getElementById('rig-panel').dataset.state === 'idle', null, { timeout: (seconds + 10) * 1000 });
  const heapEnd = await heap();
  const last = await page.evaluate(() => document.getElementById('rig-status').textContent);
  // The worker reports its period statistics with every state message.
  const jitter = await page.evaluate(
    () =>
      new Promise((resolve) => {
        const w = window.__bowdenRigWorker;
        if (!w) resolve(null);
        w.addEventListener('message', function on(e) {
          if (e.data.type === 'state' && e.data.jitter) {
            w.removeEventListener('message', on);
            resolve(e.data.jitter);
          }
        });
        w.postMessage({ type: 'stop' });
      }),
  );
  console.log(`| run | ${seconds} s at 200 Hz, virtual rig in the page's worker |`);
  console.log('|---|---|');
  if (jitter) {
    console.log(`| periods measured | ${jitter.n} |`);
    console.log(`| p99 of |period − 5 ms| | ${jitter.p99Ms.toFixed(3)} ms (target ≤ 1 ms) |`);
    console.log(`| longest period | ${jitter.maxPeriodMs.toFixed(3)} ms (target: none over 10 ms) |`);
    console.log(`| longest work in one period (the worker's own) | ${jitter.maxStepMs.toFixed(3)} ms |`);
    console.log(`| periods skipped after a stall | ${jitter.skipped} |`);
  }
  console.log(`| JS heap, 2 s into the run → end | ${heapStart.toFixed(2)} MB → ${heapEnd.toFixed(2)} MB (page) |`);
  console.log(`| final status | ${last} |`);
} finally {
  await context.close();
  rmSync(profile, { recursive: true, force: true });
}

// Host-side cost of one sample in wasm, under Node.
const pkg = new URL('../../target/site/pkg/', import.meta.url);
const wasm = await import(new URL('bowden_wasm.js', pkg));
await wasm.default({ module_or_path: readFileSync(new URL('bowden_wasm_bg.wasm', pkg)) });
const rig = new wasm.Rig('v=1&dur_s=60', 'slcan', 1);
const device = new wasm.VirtualRig('v=1&dur_s=60', 'slcan', 1);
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
