// The served page runs the slice in wasm, plots it, and shows the same
// numbers as the native CLI, bit for bit.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { mkdirSync } from 'node:fs';
import { join } from 'node:path';
import { formatMetric } from '../../web/format.js';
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
  // The θs curve is drawn across the plot: pixels of its colour in nearly
  // every column of the plotting area. θm, drawn over it and close to it, is
  // hidden from the legend first.
  const legend = (label) => page.locator('#plot-theta .u-legend .u-series', { hasText: label });
  await legend('θm').click();
  const drawn = await thetaInk();
  // And it is that curve: with θs hidden too, its colour is gone.
  await legend('θs').click();
  const hidden = await thetaInk();
  await legend('θs').click();
  await legend('θm').click();
  assert.ok(drawn.columns >= 0.95 * drawn.plotWidth, JSON.stringify(drawn));
  assert.ok(drawn.pixels >= 2 * drawn.columns, JSON.stringify(drawn));
  assert.equal(hidden.pixels, 0, JSON.stringify(hidden));
});

/**
 * In the θ plot's canvas, the pixels of the θs series' colour, the columns
 * that hold any, and the width of the plotting area, in canvas pixels.
 */
async function thetaInk() {
  return page.evaluate(async () => {
    // uPlot redraws on the next frame.
    await new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r)));
    const host = document.getElementById('plot-theta');
    const canvas = host.querySelector('canvas');
    const ctx = canvas.getContext('2d');
    // The colour as the canvas spells it, #rrggbb.
    const probe = document.createElement('canvas').getContext('2d');
    probe.fillStyle = getComputedStyle(document.documentElement).getPropertyValue('--theta').trim();
    const [r, g, b] = [1, 3, 5].map((i) => parseInt(probe.fillStyle.slice(i, i + 2), 16));
    const { data, width } = ctx.getImageData(0, 0, canvas.width, canvas.height);
    let pixels = 0;
    const columns = new Set();
    for (let i = 0; i < data.length; i += 4) {
      // Within a little of it: the line's own pixels, not its antialiased edge.
      const near = Math.abs(data[i] - r) + Math.abs(data[i + 1] - g) + Math.abs(data[i + 2] - b) <= 24;
      if (near && data[i + 3] > 200) {
        pixels += 1;
        columns.add((i / 4) % width);
      }
    }
    const plotWidth = Math.round(host.querySelector('.u-over').getBoundingClientRect().width * devicePixelRatio);
    return { pixels, columns: columns.size, plotWidth };
  });
}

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

test('Reproduce Table I shows every cell and trend verdict the CLI computes, beside the paper', async () => {
  const cli = JSON.parse(execFileSync(CLI, ['table1', '--format', 'json'], { encoding: 'utf8' }));
  await page.click('#reproduce');
  await page.locator('#table1-panel').waitFor({ state: 'visible' });
  const shown = await page.evaluate(() => ({
    rows: [...document.querySelectorAll('#table1-table tbody tr')].map((tr) => ({
      ctrl: tr.dataset.ctrl,
      phi: Number(tr.dataset.phiDeg),
      cells: [...tr.querySelectorAll('td')].map((td) => ({
        metric: td.dataset.metric,
        value: td.dataset.value,
        sim: td.querySelector('strong')?.textContent,
        text: td.textContent,
      })),
    })),
    trends: [...document.querySelectorAll('#table1-trends li')].map((li) => {
      const link = li.querySelector('a.mark');
      const target = link ? document.querySelector(link.getAttribute('href')) : null;
      return {
        holds: li.dataset.holds,
        text: li.textContent,
        link: link?.textContent ?? null,
        reason: target?.textContent ?? null,
        code: target ? [...target.querySelectorAll('code')].map((c) => c.textContent) : [],
        report: target?.querySelector('a.report-link')?.getAttribute('href') ?? null,
        reasonInside: target ? li.contains(target) : false,
      };
    }),
  }));
  // Every cell of the CLI's table is a row of the page's, and no other.
  assert.equal(shown.rows.length, cli.cells.length);
  for (const cell of cli.cells) {
    const what = `${cell.ctrl}, φ = ${cell.phi_deg}°`;
    const row = shown.rows.find((r) => r.ctrl === cell.ctrl && r.phi === cell.phi_deg);
    assert.ok(row, `${what}: no row`);
    assert.ok(row.cells.length > 0, `${what}: no metric shown`);
    for (const c of row.cells) {
      assert.ok(c.metric in cell.metrics, `${what}: the page shows ${c.metric}, which the CLI does not have`);
      const value = cell.metrics[c.metric];
      // The exact number, and its text as the page formats it, beside the
      // paper's value in parentheses.
      assert.equal(c.value, value === null ? '' : String(value), `${what}: ${c.metric}`);
      assert.equal(c.sim, formatMetric('', value), `${what}: ${c.metric}`);
      assert.match(c.text, /\(-?\d[\d.e+-]*\)$/, `${what}: ${c.metric} has no paper value beside it`);
    }
  }
  const twisting0 = shown.rows.find((r) => r.ctrl === 'twisting' && r.phi === 0);
  assert.match(twisting0.cells.find((c) => c.metric === 'overshoot_deg').text, /\(28\.51\)$/, "the paper's overshoot");
  // Every trend, in the CLI's order, with its verdict.
  assert.equal(shown.trends.length, cli.trends.length);
  cli.trends.forEach((trend, i) => {
    const li = shown.trends[i];
    assert.equal(li.holds, String(trend.holds), trend.claim);
    assert.ok(li.text.includes(`${trend.holds ? 'Holds' : 'Does not hold'}: ${trend.claim}`), `${trend.claim}: ${li.text}`);
    assert.ok(li.text.includes(trend.detail), `${trend.claim}: ${li.text}`);
    // Each ✗ is a link to its reason, the CLI's text, under the trend; a ✓ links nowhere.
    if (trend.holds) {
      assert.equal(li.link, null, trend.claim);
    } else {
      assert.equal(li.link, '✗', trend.claim);
      // The page sets the CLI's `code spans` as code: the same text, without the backticks.
      assert.equal(li.reason, `Why: ${trend.reason.replaceAll('`', '')} In the reproduction report`, trend.claim);
      assert.deepEqual(li.code, trend.reason.split('`').filter((_, j) => j % 2), trend.claim);
      assert.equal(li.report, `docs/REPRODUCTION.html#trend-${trend.key}`, trend.claim);
      assert.ok(li.reasonInside, trend.claim);
    }
  });
  assert.ok(cli.trends.some((t) => !t.holds), 'the calibrated defaults leave trends that do not hold; their links are tested');
  // Following a ✗ focuses its reason and leaves the experiment link alone.
  const before = await page.evaluate(() => location.hash);
  const failing = cli.trends.find((t) => !t.holds);
  await page.click(`#table1-trends li[data-key="${failing.key}"] a.mark`);
  assert.equal(await page.evaluate(() => document.activeElement?.id), `trend-why-${failing.key}`);
  assert.equal(await page.evaluate(() => location.hash), before);
  mkdirSync(ARTIFACTS, { recursive: true });
  await page.locator('#table1-panel').screenshot({ path: join(ARTIFACTS, 'table1.png') });
  await page.screenshot({ path: join(ARTIFACTS, 'page.png'), fullPage: true });
});
