// Benchmark of identification in the page (not a test: it asserts nothing
// and prints figures for docs/BENCHMARKS.md).
//
//   node tests/bench/identify_bench.mjs [URL] [RUNS]   (serve the site first:
//   cargo xtask serve; build the CLI: cargo build --release -p bowden_cli)
//
// The workload of docs/IDENTIFY.md: two 17 s exp=ident recordings, at 90°
// and 270°, made by `bowden run --format csv`, opened in the identification
// panel with what an experimenter knows of each as its link; timed from the
// click on Identify to the result on screen (the fit runs in the page's
// worker pool), RUNS times in one page, and natively (`bowden identify`,
// the same files) side by side.
import { execFileSync } from 'node:child_process';
import { mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { performance } from 'node:perf_hooks';
import { chromium } from 'playwright-core';

const url = process.argv[2] ?? process.env.BOWDEN_URL ?? 'http://127.0.0.1:8000/';
const runs = Number(process.argv[3] ?? 5);
const cli = process.env.BOWDEN_CLI ?? 'target/release/bowden';
const told = (phi) => `v=3&model=rigid&exp=ident&dur_s=17&jitter_ms=0&phi_deg=${phi}`;
const stats = (xs) => {
  const s = [...xs].sort((a, b) => a - b);
  return `min ${s[0].toFixed(0)} ms, median ${s[Math.floor(s.length / 2)].toFixed(0)} ms, max ${s[s.length - 1].toFixed(0)} ms`;
};

const dir = mkdtempSync(join(tmpdir(), 'bowden-identify-bench-'));
const browser = await chromium.launch({
  executablePath: process.env.BOWDEN_CHROMIUM ?? '/usr/bin/chromium',
  args: ['--no-sandbox', '--disable-gpu'],
});
try {
  const files = [90, 270].map((phi) => {
    const path = join(dir, `run${phi}.csv`);
    writeFileSync(path, execFileSync(cli, ['run', '--link', `${told(phi)}&mu=0.15&f0_n=8&visc0_nms_per_rad=0.01&visc1_nms_per_rad=0.02`, '--format', 'csv']));
    return { path, phi };
  });
  const args = ['identify', ...files.map((f) => `${f.path}#${told(f.phi)}`), '--format', 'json'];
  const native = [];
  for (let i = 0; i < runs; i++) {
    const t0 = performance.now();
    execFileSync(cli, args);
    native.push(performance.now() - t0);
  }
  const page = await (await browser.newContext({ viewport: { width: 1440, height: 900 }, serviceWorkers: 'block' })).newPage();
  await page.goto(url);
  await page.waitForSelector('body[data-ready="true"]');
  await page.click('#identify');
  await page.setInputFiles('#identify-files', files.map((f) => ({ name: `run${f.phi}.csv`, mimeType: 'text/csv', buffer: readFileSync(f.path) })));
  await page.waitForSelector('#identify-start:not([disabled])');
  const links = page.locator('#identify-list input[type="text"]');
  for (const [i, f] of files.entries()) {
    await links.nth(i).fill(told(f.phi));
    await links.nth(i).dispatchEvent('change');
  }
  const inPage = [];
  for (let i = 0; i < runs; i++) {
    inPage.push(
      await page.evaluate(
        () =>
          new Promise((resolve) => {
            const panel = document.getElementById('identify-panel');
            delete panel.dataset.result;
            const t0 = performance.now();
            new MutationObserver((_, observer) => {
              if (panel.dataset.result) {
                observer.disconnect();
                resolve(performance.now() - t0);
              }
            }).observe(panel, { attributes: true, attributeFilter: ['data-result'] });
            document.getElementById('identify-start').click();
          }),
      ),
    );
  }
  console.log(`identification of two 17 s recordings (90°, 270°), ${runs} runs each:`);
  console.log(`  in the page, click to result: ${stats(inPage)}`);
  console.log(`  bowden identify, whole process: ${stats(native)}`);
} finally {
  await browser.close();
  rmSync(dir, { recursive: true, force: true });
}
