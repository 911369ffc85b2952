// The served page runs the slice in wasm, plots it, and shows the same
// numbers as the native CLI, bit for bit.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { mkdirSync } from 'node:fs';
import { join } from 'node:path';
import { ARTIFACTS, BASE_URL, CLI, collectErrors, goto, launch } from './browser.mjs';

let browser;
let page;
let errors;
let response;

before(async () => {
  browser = await launch();
  page = await browser.context.newPage();
  errors = collectErrors(page);
  response = await goto(page, BASE_URL);
  await page.waitForSelector('body[data-ready="true"]', { timeout: 15000 });
});

after(async () => {
  await browser?.close();
});

test('the page loads with no console errors or page errors', async () => {
  assert.equal(response.status(), 200);
  assert.deepEqual(errors, []);
});

test('the page is served with a CSP that forbids inline script and eval', async () => {
  const csp = response.headers()['content-security-policy'] ?? '';
  const scriptSrc = csp.split(';').map((d) => d.trim()).find((d) => d.startsWith('script-src')) ?? '';
  assert.match(scriptSrc, /'self'/);
  assert.doesNotMatch(scriptSrc, /'unsafe-inline'|'unsafe-eval'/);
});

test('the plot exists and holds every sample of the run', async () => {
  const canvas = page.locator('#plot-theta canvas');
  assert.equal(await canvas.count(), 1);
  const box = await canvas.boundingBox();
  assert.ok(box.width > 300 && box.height > 200, JSON.stringify(box));
  const points = Number(await page.locator('#plot-theta').getAttribute('data-points'));
  const cli = JSON.parse(execFileSync(CLI, ['run', '--format', 'json'], { encoding: 'utf8' }));
  assert.equal(points, cli.samples);
  // The drawn curve is not blank: the canvas holds the series' colour.
  const inked = await page.evaluate(() => {
    const c = document.querySelector('#plot-theta canvas');
    const data = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
    let n = 0;
    for (let i = 3; i < data.length; i += 4) if (data[i] > 0) n++;
    return n;
  });
  assert.ok(inked > 1000, `only ${inked} painted pixels`);
});

test('the numbers shown match what the CLI computes, bit for bit', async () => {
  const cli = JSON.parse(execFileSync(CLI, ['run', '--format', 'json'], { encoding: 'utf8' }));
  assert.equal(await page.locator('#digest').textContent(), cli.digest);
  const shown = await page.evaluate(() =>
    Object.fromEntries([...document.querySelectorAll('#metrics [data-metric]')].map((d) => [d.dataset.metric, d.dataset.value])),
  );
  const expected = Object.entries(cli.metrics).filter(([, v]) => v !== null);
  assert.ok(expected.length >= 7, JSON.stringify(cli.metrics));
  for (const [key, value] of expected) assert.equal(Number(shown[key]), value, key);
  const itaeText = await page.locator('[data-metric="itae_deg_s"]').textContent();
  assert.match(itaeText, /deg·s$/);
});

test('a screenshot of the page is saved for a person to look at', async () => {
  mkdirSync(ARTIFACTS, { recursive: true });
  const path = join(ARTIFACTS, 'page.png');
  await page.screenshot({ path, fullPage: true });
  await page.setViewportSize({ width: 1024, height: 768 });
  await page.screenshot({ path: join(ARTIFACTS, 'page-1024.png'), fullPage: true });
});
