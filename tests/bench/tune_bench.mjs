// Benchmark of the Tune panel in headless Chromium (not a test: it asserts
// nothing and prints figures for docs/BENCHMARKS.md).
//
//   node tests/bench/tune_bench.mjs [URL]   (serve the site first: cargo xtask serve)
//
// Measures the default 4-angle tune (φ = 0:360:4, 24 generations) in the
// page's worker pool, from the click on Tune to the result, for seeds 1 to
// 5, and the main thread's long tasks (over 50 ms) meanwhile.
import { launch, longTaskMs, watchLongTasks } from '../e2e/browser.mjs';

const url = process.argv[2] ?? process.env.BOWDEN_URL ?? 'http://127.0.0.1:8000/';
const browser = await launch();
const { context } = browser;
try {
  const page = await context.newPage();
  await page.setViewportSize({ width: 1366, height: 900 });
  await watchLongTasks(page);
  await page.goto(url);
  await page.waitForSelector('body[data-ready="true"]', { timeout: 20000 });
  const workers = await page.evaluate(() => Math.max(1, Math.min(8, navigator.hardwareConcurrency || 2)));
  await page.click('#tune');
  const rows = [];
  for (let seed = 1; seed <= 5; seed++) {
    await page.fill('#tune-seed', String(seed));
    await page.evaluate(() => {
      window.__longTasks.length = 0;
    });
    const t0 = Date.now();
    await page.click('#tune-start');
    await page.waitForSelector('#tune-panel[data-running="true"]');
    await page.waitForSelector('#tune-panel[data-result]:not([data-running])', { timeout: 120000 });
    const wall = (Date.now() - t0) / 1000;
    const inPage = Number(await page.getAttribute('#tune-panel', 'data-seconds'));
    const r = JSON.parse(await page.getAttribute('#tune-panel', 'data-result'));
    const long = await longTaskMs(page);
    rows.push({ seed, wall, inPage, runs: r.runs, worst: Math.max(...r.per_phi.map((p) => p.score)), longest: long.length ? Math.max(...long) : 0, long: long.length });
  }
  const med = (xs) => [...xs].sort((a, b) => a - b)[Math.floor(xs.length / 2)];
  console.log(`| seed | click to result (s) | in the panel (s) | runs | held-out worst score | main-thread tasks > 50 ms (longest ms) |\n|---:|---:|---:|---:|---:|---|`);
  for (const r of rows) console.log(`| ${r.seed} | ${r.wall.toFixed(2)} | ${r.inPage.toFixed(2)} | ${r.runs} | ${r.worst.toFixed(3)} | ${r.long} (${r.longest.toFixed(0)}) |`);
  console.log(`\nmedian click to result ${med(rows.map((r) => r.wall)).toFixed(2)} s over ${rows.length} tunes, ${workers} workers`);
} finally {
  await browser.close();
}
