// Benchmark of the page's cold load (not a test: it asserts nothing and
// prints figures for docs/BENCHMARKS.md): the longest main-thread task
// (PerformanceObserver, type `longtask`, the browser's own 50 ms threshold;
// 0 when there is none) from navigation until the page is ready, each load
// in a fresh browser profile (no cache, no service worker), the builds
// alternating load by load so that they share the machine's load.
//
//   node tests/bench/cold_load_bench.mjs [LOADS] URL [URL…]
//
// Serve each build on its own port first (`cargo xtask serve --port N`, or
// any static server on a copy of target/site).

import { launch, longTaskMs, watchLongTasks } from '../e2e/browser.mjs';

const args = process.argv.slice(2);
const loads = /^\d+$/.test(args[0] ?? '') ? Number(args.shift()) : 10;
const urls = args.length ? args : [process.env.BOWDEN_URL ?? 'http://127.0.0.1:8000/'];
const longest = Object.fromEntries(urls.map((u) => [u, []]));
for (let i = 0; i < loads; i++) {
  for (const url of urls) {
    // `launch` gives a fresh profile each time, removed on close.
    const browser = await launch();
    try {
      const page = await browser.context.newPage();
      await page.setViewportSize({ width: 1440, height: 900 });
      await watchLongTasks(page);
      await page.goto(url);
      // Not waitForSelector: Playwright evaluates its selector engine in the
      // page for that, a task of 30-60 ms on this machine that the observer
      // counts as the page's own. A plain function is small to evaluate.
      await page.evaluate(() => new Promise((resolve) => {
        const check = () => (document.body.dataset.ready === 'true' ? resolve() : setTimeout(check, 50));
        check();
      }));
      await page.waitForTimeout(800);
      const tasks = await longTaskMs(page);
      // Every entry is over 50 ms (the browser reports no other); a tenth
      // of a millisecond, so that 50.3 ms does not print as 50.
      longest[url].push(tasks.length ? Math.round(Math.max(...tasks) * 10) / 10 : 0);
    } finally {
      await browser.close();
    }
  }
}
for (const url of urls) {
  const xs = longest[url];
  const sorted = [...xs].sort((a, b) => a - b);
  const over = xs.filter((x) => x > 0).length;
  console.log(`${url}: longest task per load (ms) ${xs.join(', ')}; median ${sorted[Math.floor(xs.length / 2)]}, worst ${sorted.at(-1)}, ${over} of ${xs.length} loads over 50 ms`);
}
