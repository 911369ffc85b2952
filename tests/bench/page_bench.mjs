// Benchmark of the teaching page in headless Chromium (not a test: it
// asserts nothing and prints figures for docs/BENCHMARKS.md).
//
//   node tests/bench/page_bench.mjs [URL]   (serve the site first: cargo xtask serve)
//
// Measures: navigation to the first plot; the main thread's long tasks while
// the page loads; re-simulation plus redraw over 100 slider changes at the
// default settings; the animation's frames while it plays; Fig. 6 and Table I
// computed in the page's worker pool, from the click to the redrawn result;
// the default calibration in the pool, once; all in one browser, side by side.
import { mkdtempSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { chromium } from 'playwright-core';
import { longTaskMs, watchLongTasks } from '../e2e/browser.mjs';

const url = process.argv[2] ?? process.env.BOWDEN_URL ?? 'http://127.0.0.1:8000/';
const quantile = (xs, q) => {
  const s = [...xs].sort((a, b) => a - b);
  return s[Math.min(s.length - 1, Math.floor(q * s.length))];
};

const profile = mkdtempSync(join(tmpdir(), 'bowden-bench-'));
const context = await chromium.launchPersistentContext(profile, {
  executablePath: process.env.BOWDEN_CHROMIUM ?? '/usr/bin/chromium',
  headless: true,
  args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run', '--disable-background-networking', '--disable-component-update', '--disable-sync'],
  viewport: { width: 1440, height: 900 },
});
try {
  const firstPlot = [];
  const loadTasks = [];
  for (let i = 0; i < 5; i++) {
    const page = await context.newPage();
    // Long tasks (over 50 ms, the browser's own definition) from navigation
    // until the page is ready and its first Fig. 6 is in.
    await watchLongTasks(page);
    await page.goto(url);
    await page.waitForSelector('body[data-ready="true"]');
    firstPlot.push(await page.evaluate(() => performance.getEntriesByName('bowden-first-plot')[0].startTime));
    await page.waitForFunction(() => /Computed in/.test(document.getElementById('fig6-status').textContent), null, { timeout: 60000 });
    const tasks = await longTaskMs(page);
    loadTasks.push(tasks.length === 0 ? 0 : Math.max(...tasks));
    await page.close();
  }

  const page = await context.newPage();
  await page.goto(url);
  await page.waitForSelector('body[data-ready="true"]');
  // 100 slider changes of φ, each measured from the input event to the end of
  // the redraw work it queued (microtasks flushed).
  const changes = await page.evaluate(async () => {
    const slider = document.querySelector('[data-key="phi_deg"] input[type="range"]');
    const out = [];
    for (let i = 0; i < 110; i++) {
      slider.value = String((i * 37) % 1000);
      const t0 = performance.now();
      slider.dispatchEvent(new Event('input', { bubbles: true }));
      await null;
      await null;
      out.push(performance.now() - t0);
      await new Promise((r) => requestAnimationFrame(() => r()));
    }
    return out.slice(10);
  });
  // Slider change to the next frame the browser paints, at the default 3 s
  // run and at a 60 s run: 50 changes each, one frame apart.
  const toFrame = async (duration) =>
    page.evaluate(async (duration) => {
      const set = (key, v) => {
        const slider = document.querySelector(`[data-key="${key}"] input[type="range"]`);
        slider.value = String(v);
        slider.dispatchEvent(new Event('input', { bubbles: true }));
      };
      const box = document.querySelector('[data-key="dur_s"] input[type="number"]');
      box.value = String(duration);
      box.dispatchEvent(new Event('change', { bubbles: true }));
      await new Promise((r) => setTimeout(r, 200));
      const out = [];
      for (let i = 0; i < 55; i++) {
        const t0 = performance.now();
        set('phi_deg', (i * 37) % 1000);
        await new Promise((r) => requestAnimationFrame(() => setTimeout(r, 0)));
        out.push(performance.now() - t0);
        await new Promise((r) => setTimeout(r, 20));
      }
      return out.slice(5);
    }, duration);
  const resim = await page.evaluate(() => window.__bowdenPerf.resim.slice(-100));
  const frame3 = await toFrame(3);
  const frame60 = await toFrame(60);
  await toFrame(3);

  // Back to the default φ, then play for 5 s: the animation's own work per
  // frame, and the interval between frames.
  await page.evaluate(() => {
    const slider = document.querySelector('[data-key="phi_deg"] input[type="range"]');
    slider.value = '0';
    slider.dispatchEvent(new Event('input', { bubbles: true }));
    window.__bowdenPerf.frames.length = 0;
  });
  await page.click('#play');
  const intervals = await page.evaluate(
    () =>
      new Promise((resolve) => {
        const out = [];
        let last = null;
        const end = performance.now() + 5000;
        const step = (now) => {
          if (last !== null) out.push(now - last);
          last = now;
          if (now < end) requestAnimationFrame(step);
          else resolve(out);
        };
        requestAnimationFrame(step);
      }),
  );
  const frameWork = await page.evaluate(() => [...window.__bowdenPerf.frames]);
  await page.click('#play');

  // Fig. 6 (48 sine runs) and Table I (12 step runs, 2 sine runs) in the
  // worker pool, 5 times each: from the click to the redrawn result.
  const pooled = await page.evaluate(async () => {
    const until = (pred) =>
      new Promise((resolve) => {
        const poll = () => (pred() ? resolve() : setTimeout(poll, 1));
        poll();
      });
    const fig6 = [];
    const table1 = [];
    for (let i = 0; i < 5; i++) {
      const status = document.getElementById('fig6-status');
      status.textContent = '';
      const t0 = performance.now();
      document.getElementById('compute-fig6').click();
      await until(() => /Computed in/.test(status.textContent));
      fig6.push(performance.now() - t0);
    }
    for (let i = 0; i < 5; i++) {
      const panel = document.getElementById('table1-panel');
      panel.hidden = true;
      const t0 = performance.now();
      document.getElementById('reproduce').click();
      await until(() => !panel.hidden && panel.querySelector('tbody tr') !== null);
      table1.push(performance.now() - t0);
    }
    // The default calibration (1000 search points, 2 descents), once.
    document.getElementById('calibrate').click();
    const status = document.getElementById('calibrate-status');
    const t0 = performance.now();
    document.getElementById('calibrate-start').click();
    await until(() => /Calibrated in/.test(status.textContent));
    const calibration = [performance.now() - t0];
    return { fig6, table1, calibration };
  });

  const row = (name, xs, target) =>
    `| ${name} | ${xs.length} | ${quantile(xs, 0.5).toFixed(2)} | ${quantile(xs, 0.95).toFixed(2)} | ${Math.max(...xs).toFixed(2)} | ${target} |`;
  console.log('| measure (ms) | n | median | p95 | max | target |');
  console.log('|---|---:|---:|---:|---:|---|');
  console.log(row('navigation to first plot', firstPlot, '≤ 500'));
  console.log(row('longest main-thread task while loading (0: none over 50)', loadTasks, '≤ 50'));
  console.log(row('slider change: re-simulation + redraw', changes, 'median ≤ 16, p95 ≤ 33'));
  console.log(row('  of which simulate() (run, plots, panels)', resim, ''));
  console.log(row('slider change to the next painted frame, 3 s run', frame3, 'p95 ≤ 33'));
  console.log(row('slider change to the next painted frame, 60 s run', frame60, 'p95 ≤ 100'));
  console.log(row('animation: work per frame', frameWork, ''));
  console.log(row('animation: interval between frames', intervals, 'p95 ≤ 16.7'));
  console.log(row('Fig. 6 in the worker pool, click to redrawn plot', pooled.fig6, '≤ 300'));
  console.log(row('Table I in the worker pool, click to table', pooled.table1, '≤ 100'));
  console.log(row('the default calibration in the worker pool', pooled.calibration, '≤ 60,000 (natively)'));
} finally {
  await context.close();
  rmSync(profile, { recursive: true, force: true });
}
