// The teaching page end to end: controls, URL state, sharing, bad links,
// animation, comparison, exports and layouts, in headless Chromium (Table I
// is checked against the CLI in page_shows_the_cli_numbers.test.mjs).
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { readFileSync } from 'node:fs';
import { createRequire } from 'node:module';
import { join } from 'node:path';
import { ARTIFACTS, BASE_URL, CLI, collectErrors, goto, launch, longTaskMs, sharedBrowser, watchLongTasks } from './browser.mjs';

const shared = sharedBrowser();
const open = shared.open;

async function metrics(page) {
  return page.evaluate(() =>
    Object.fromEntries([...document.querySelectorAll('#metrics [data-metric]')].map((d) => [d.dataset.metric, Number(d.dataset.value)])),
  );
}

function cli(args) {
  return execFileSync(CLI, args, { encoding: 'utf8' });
}

/** The colours of each plot's series, as in web/main.js. */
const PLOT_SERIES = {
  'plot-theta': ['--ref', '--theta', '--motor-line'],
  'plot-velocity': ['--accent', '--ref', '--bd'],
  'plot-torque': ['--torque', '--current'],
  'plot-phase': ['--theta'],
  'plot-observer': ['--accent'],
  'plot-fig2': ['--series-1', '--series-2', '--series-3', '--series-4'],
};

/**
 * For each plot of PLOT_SERIES, how many columns of its canvas hold a pixel
 * of one of its series' colours, and the width of its plotting area, in
 * canvas pixels.
 */
async function seriesInk(page) {
  return page.evaluate(async (plots) => {
    // uPlot draws on the next frame.
    await new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r)));
    // A colour as the canvas spells it, #rrggbb.
    const probe = document.createElement('canvas').getContext('2d');
    const rgb = (name) => {
      probe.fillStyle = getComputedStyle(document.documentElement).getPropertyValue(name).trim();
      return [1, 3, 5].map((i) => parseInt(probe.fillStyle.slice(i, i + 2), 16));
    };
    const out = {};
    for (const [id, names] of Object.entries(plots)) {
      const host = document.getElementById(id);
      // A plot out of view is drawn when it comes into view, as a reader
      // scrolling to it sees it.
      host.scrollIntoView({ block: 'center' });
      await new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r)));
      const canvas = host.querySelector('canvas');
      const colours = names.map(rgb);
      const { data, width } = canvas.getContext('2d').getImageData(0, 0, canvas.width, canvas.height);
      const columns = new Set();
      for (let i = 0; i < data.length; i += 4) {
        // Within a little of a series colour: a line's own pixels, not the
        // axes' grey or an antialiased edge.
        const near = colours.some(([r, g, b]) => Math.abs(data[i] - r) + Math.abs(data[i + 1] - g) + Math.abs(data[i + 2] - b) <= 24);
        if (near && data[i + 3] > 200) columns.add((i / 4) % width);
      }
      const plotWidth = Math.round(host.querySelector('.u-over').getBoundingClientRect().width * devicePixelRatio);
      out[id] = { columns: columns.size, plotWidth };
    }
    return out;
  }, PLOT_SERIES);
}

test('changing phi re-simulates: the metrics and the URL change', async () => {
  const { page, errors } = await open();
  const before = await metrics(page);
  await page.fill('#param-phi_deg', '180');
  await page.dispatchEvent('#param-phi_deg', 'change');
  await page.waitForFunction(() => location.hash.includes('phi_deg=180'));
  const after = await metrics(page);
  assert.notEqual(after.overshoot_deg, before.overshoot_deg);
  assert.equal(new URL(page.url()).hash, '#v=3&phi_deg=180');
  assert.deepEqual(errors, []);
  await page.close();
});

test('a slider works from the keyboard', async () => {
  const { page } = await open();
  const slider = page.locator('[data-key="phi_deg"] input[type="range"]');
  assert.equal(await slider.inputValue(), '0');
  await slider.focus();
  await page.keyboard.press('ArrowRight');
  await page.keyboard.press('ArrowRight');
  await page.waitForFunction(() => location.hash.includes('phi_deg='));
  // Two of the slider's 1000 steps over 0–720°, 1.44°, snapped to phi's
  // whole degrees.
  assert.equal(await slider.inputValue(), '2');
  assert.equal(await page.inputValue('#param-phi_deg'), '1');
  assert.equal(new URL(page.url()).hash, '#v=3&phi_deg=1');
  await page.close();
});

test('a copied link opens with the identical digest and metrics, as the CLI computes', async () => {
  const { page } = await open('#v=3&phi_deg=90&ctrl=pid&load_kg=0.25');
  await page.click('#copy-link');
  const url = await page.inputValue('#share-url');
  assert.match(url, /#v=3&phi_deg=90&load_kg=0\.25&ctrl=pid$/);
  const digest = await page.textContent('#digest');
  const m = await metrics(page);
  const second = await open(new URL(url).hash);
  assert.equal(await second.page.textContent('#digest'), digest);
  assert.deepEqual(await metrics(second.page), m);
  const fromCli = JSON.parse(cli(['run', '--link', url]));
  assert.equal(fromCli.digest, digest);
  for (const [key, value] of Object.entries(m)) assert.equal(value, fromCli.metrics[key], key);
  await page.close();
  await second.page.close();
});

test('the JSON export is byte for byte what the CLI prints', async () => {
  const { page } = await open('#v=3&phi_deg=360&obs=sto_implicit');
  const [download] = await Promise.all([page.waitForEvent('download'), page.click('#export-json')]);
  const text = readFileSync(await download.path(), 'utf8');
  assert.equal(text, cli(['run', '--link', '#v=3&phi_deg=360&obs=sto_implicit']));
  await page.close();
});

test('the CSV export downloads with the documented columns', async () => {
  const { page } = await open('#v=3&dur_s=1');
  const [download] = await Promise.all([page.waitForEvent('download'), page.click('#export-csv')]);
  const digest = await page.textContent('#digest');
  assert.equal(download.suggestedFilename(), `bowden-${digest}.csv`);
  const text = readFileSync(await download.path(), 'utf8');
  const lines = text.trimEnd().split('\n');
  // The first line says which run it is, as the command that prints it.
  assert.equal(lines[0], `# bowden run --link 'v=3&dur_s=1' --format csv (digest ${digest})`);
  assert.equal(lines[1], 't_s,ref_deg,theta_s_deg,theta_m_deg,vel_hat_deg_s,vel_bd_deg_s,tau_nm,current_a');
  assert.equal(lines.length, 2 + 201);
  const [json] = await Promise.all([page.waitForEvent('download'), page.click('#export-json')]);
  assert.equal(json.suggestedFilename(), `bowden-${digest}.json`);
  assert.equal(JSON.parse(readFileSync(await json.path(), 'utf8')).link, 'v=3&dur_s=1');
  assert.equal(text, cli(['run', '--format', 'csv', '--link', 'v=3&dur_s=1']));
  await page.close();
});

test('a bad link names the bad keys, loads the rest, and the page still works', async () => {
  const { page, errors } = await open('#v=3&phi_deg=9999&mu=0.2&ctrl=lqr&%3Cimg%20src%3Dx%3E=1');
  const banner = page.locator('#link-error');
  await banner.waitFor({ state: 'visible' });
  const text = await banner.textContent();
  assert.match(text, /`phi_deg`: 9999 is out of range; allowed: 0 to 720 deg/);
  assert.match(text, /`ctrl`: `lqr` is not an option; allowed: twisting, pid, adaptive/);
  assert.match(text, /<img src=x>/, 'the link text is shown as text');
  assert.equal(await banner.locator('img').count(), 0, 'and never becomes HTML');
  assert.equal(await page.inputValue('#param-mu'), '0.2');
  assert.equal(await page.inputValue('#param-phi_deg'), '0');
  // The bad link stays in the address bar until the user edits.
  await page.waitForTimeout(600);
  assert.equal(new URL(page.url()).hash, '#v=3&phi_deg=9999&mu=0.2&ctrl=lqr&%3Cimg%20src%3Dx%3E=1');
  // The banner can be dismissed.
  await page.click('#link-error button.dismiss');
  assert.equal(await banner.isVisible(), false);
  await page.fill('#param-phi_deg', '90');
  await page.dispatchEvent('#param-phi_deg', 'change');
  await page.waitForFunction(() => location.hash === '#v=3&phi_deg=90&mu=0.2');
  assert.deepEqual(errors, []);
  await page.screenshot({ path: join(ARTIFACTS, 'bad-link.png') });
  await page.close();
});

test('an out-of-range number in a field shows the allowed range and changes nothing', async () => {
  const { page } = await open();
  const digest = await page.textContent('#digest');
  await page.click('details[data-group="sampling"] summary');
  await page.fill('#param-h_ms', '1000');
  await page.dispatchEvent('#param-h_ms', 'change');
  const error = page.locator('#param-h_ms-error');
  await error.waitFor({ state: 'visible' });
  assert.equal(await error.textContent(), '`h_ms`: 1000 is out of range; allowed: 0.1 to 50 ms; kept 5');
  assert.equal(await page.textContent('#digest'), digest);
  // The field shows again the value that runs, marked invalid.
  assert.equal(await page.inputValue('#param-h_ms'), '5');
  assert.equal(await page.getAttribute('#param-h_ms', 'aria-invalid'), 'true');
  await page.fill('#param-h_ms', '2');
  await page.dispatchEvent('#param-h_ms', 'change');
  assert.equal(await error.isVisible(), false);
  assert.equal(await page.getAttribute('#param-h_ms', 'aria-invalid'), null);
  await page.close();
});

test('the canvas animates while playing', async () => {
  const { page } = await open('#v=3&phi_deg=180');
  const snap = () => page.evaluate(() => document.getElementById('mechanism').toDataURL());
  const still = await snap();
  await page.click('#play');
  await page.waitForTimeout(400);
  const first = await snap();
  await page.waitForTimeout(400);
  const second = await snap();
  assert.notEqual(first, still);
  assert.notEqual(second, first);
  await page.screenshot({ path: join(ARTIFACTS, 'playing.png') });
  await page.click('#play');
  await page.close();
});

test('Compare runs the three controllers and tabulates them', async () => {
  const { page } = await open('#v=3&phi_deg=90');
  await page.click('#compare');
  const panel = page.locator('#compare-panel');
  await panel.waitFor({ state: 'visible' });
  assert.equal(await panel.getAttribute('data-runs'), '3');
  const head = await page.locator('#compare-table thead th').allTextContents();
  assert.deepEqual(head.slice(1), ['twisting', 'PID', 'adaptive (stand-in)']);
  const digests = await page.locator('#compare-table tbody tr:last-child td').allTextContents();
  assert.equal(new Set(digests).size, 3);
  const pid = JSON.parse(cli(['run', '--link', 'v=3&phi_deg=90&ctrl=pid']));
  assert.equal(digests[1], pid.digest);
  await panel.screenshot({ path: join(ARTIFACTS, 'compare.png') });
  await page.close();
});

for (const viewport of [
  { width: 1024, height: 768 },
  { width: 1920, height: 1080 },
]) {
  test(`the page works at ${viewport.width}×${viewport.height}`, async () => {
    const { page, errors } = await open('#v=3&phi_deg=450&load_kg=0.5', viewport);
    const overflow = await page.evaluate(() => document.documentElement.scrollWidth - window.innerWidth);
    assert.ok(overflow <= 0, `horizontal overflow of ${overflow} px`);
    const box = await page.locator('#mechanism').boundingBox();
    assert.ok(box.width > 300, JSON.stringify(box));
    // Each plot draws its series across its plotting area.
    for (const [id, ink] of Object.entries(await seriesInk(page))) {
      assert.ok(ink.columns >= 0.9 * ink.plotWidth, `${id}: ${JSON.stringify(ink)}`);
    }
    await page.screenshot({ path: join(ARTIFACTS, `page-${viewport.width}x${viewport.height}.png`), fullPage: true });
    assert.deepEqual(errors, []);
    await page.close();
  });
}

/**
 * Scrolls the observer's portrait in and waits, up to 5 s, for its canvas
 * to change, then for a few more frames: what a reader sees once it is
 * drawn. A plot drawn while out of view does not change, and the wait runs
 * out.
 */
const observerPixels = (page) =>
  page.evaluate(async () => {
    const host = document.getElementById('plot-observer');
    const canvas = host.querySelector('canvas');
    const frame = () => new Promise((r) => requestAnimationFrame(() => r()));
    const before = canvas.toDataURL();
    host.scrollIntoView({ block: 'center' });
    const end = performance.now() + 5000;
    while (canvas.toDataURL() === before && performance.now() < end) await frame();
    for (let i = 0; i < 3; i++) await frame();
    return canvas.toDataURL();
  });

test('presenting while a plot below the fold waits for a newer run rebuilds it with that run', async () => {
  // The presentation mode builds every plot again. The portrait, out of
  // view, has the edit's run waiting for it, not drawn: the rebuilt plot
  // must show that run, not the one it last drew.
  const edited = await open();
  await edited.page.fill('#param-phi_deg', '360');
  await edited.page.dispatchEvent('#param-phi_deg', 'change');
  await edited.page.waitForFunction(() => location.hash === '#v=3&phi_deg=360');
  for (const on of [true, false]) {
    await edited.page.click('#present');
    await edited.page.waitForFunction((want) => (document.documentElement.dataset.present === 'true') === want, on);
  }
  const rebuilt = await observerPixels(edited.page);
  const fresh = await open('#v=3&phi_deg=360');
  assert.equal(rebuilt, await observerPixels(fresh.page));
  for (const { page, errors } of [edited, fresh]) {
    assert.deepEqual(errors, []);
    await page.close();
  }
});

test('a plot below the fold, edited while out of view, shows the latest run when scrolled to', async () => {
  // The observer's phase portrait (Fig. 10) is drawn only when it can be seen; what it then
  // shows must be the run of the last edit, pixel for pixel as a page
  // opened on that run's link draws it.
  const pixels = observerPixels;
  const edited = await open();
  const inView = await edited.page.evaluate(() => {
    const r = document.getElementById('plot-observer').getBoundingClientRect();
    return r.top < innerHeight + 200;
  });
  assert.equal(inView, false, 'the observer portrait starts out of view at 1440×900');
  for (const phi of ['90', '360']) {
    await edited.page.fill('#param-phi_deg', phi);
    await edited.page.dispatchEvent('#param-phi_deg', 'change');
  }
  const unseen = await edited.page.evaluate(() => document.querySelector('#plot-observer canvas').toDataURL());
  const deferred = await pixels(edited.page);
  // Out of view, the edits did not draw it: it changed only when it came in.
  assert.notEqual(unseen, deferred, 'the portrait was drawn while out of view');
  const fresh = await open('#v=3&phi_deg=360');
  const direct = await pixels(fresh.page);
  const first = await open();
  const before = await pixels(first.page);
  assert.equal(deferred, direct);
  assert.notEqual(deferred, before, 'the φ = 360° portrait differs from the φ = 0° one');
  for (const { page, errors } of [edited, fresh, first]) {
    assert.deepEqual(errors, []);
    await page.close();
  }
});

test('only the parameters that matter now are shown, with a switch for all of them', async () => {
  const { page, errors } = await open();
  const visible = (key) => page.locator(`[data-key="${key}"]`).isVisible();
  // A step with the twisting law and an observer: its gains, not PID's,
  // not the sine's or the sweep's.
  assert.equal(await visible('l1'), true);
  assert.equal(await visible('kp'), false);
  assert.equal(await visible('ad_lambda'), false);
  assert.equal(await visible('ref_deg'), true);
  assert.equal(await visible('amp_deg'), false);
  assert.equal(await visible('k2'), true);
  // Fewer stops for the keyboard before the controller menu than the 37 of
  // a page that showed everything: the first stop skips the toolbar to the
  // parameters, and from there the menu is a few stops on.
  await page.keyboard.press('Tab');
  assert.equal(await page.evaluate(() => document.activeElement.id), 'skip-to-params');
  await page.keyboard.press('Enter');
  const from = await page.evaluate(() => document.activeElement.id);
  const before = await page.evaluate((start) => {
    const all = [...document.querySelectorAll('button, input, select, summary, a[href]')].filter((e) => (e.offsetParent !== null || e.classList.contains('skip-link')) && !e.disabled);
    return all.indexOf(document.getElementById('param-ctrl')) - all.indexOf(document.getElementById(start));
  }, from);
  assert.ok(before > 0 && before < 30, `${before} stops from the parameters to the controller menu`);
  let presses = 2;
  while ((await page.evaluate(() => document.activeElement.id)) !== 'param-ctrl' && presses < 40) {
    await page.keyboard.press('Tab');
    presses += 1;
  }
  assert.ok(presses < 30, `${presses} key presses to the controller menu`);
  // PID chosen: its gains appear, the twisting law's go.
  await page.selectOption('#param-ctrl', 'pid');
  assert.equal(await visible('kp'), true);
  assert.equal(await visible('l1'), false);
  // The switch shows all, and says how many it hid.
  assert.match(await page.textContent('#show-all-note'), /\((\d+) that do not matter now are hidden\)/);
  await page.check('#show-all-params');
  assert.equal(await visible('l1'), true);
  assert.equal(await visible('ad_lambda'), false, 'in its closed group');
  assert.equal(await page.locator('[data-group="adaptive"]').isVisible(), true);
  assert.equal(await page.textContent('#show-all-note'), '');
  // A link keeps every value, shown or not.
  await page.uncheck('#show-all-params');
  await page.waitForFunction(() => location.hash.includes('ctrl=pid'));
  assert.deepEqual(errors, []);
  await page.close();
});

/** axe-core's source, evaluated in the page (past its CSP, as a tool would). */
const AXE = readFileSync(createRequire(import.meta.url).resolve('axe-core/axe.min.js'), 'utf8');

for (const [colorScheme, present] of [['light', false], ['dark', false], ['light', true], ['dark', true]]) {
  const mode = present ? ' in presentation mode' : '';
  test(`axe-core finds no WCAG 2 A/AA violation in the ${colorScheme} theme${mode}, with every panel open`, async () => {
    const page = await shared.browser.context.newPage();
    await page.setViewportSize({ width: 1366, height: 900 });
    await page.emulateMedia({ colorScheme });
    const errors = collectErrors(page);
    await goto(page, `${BASE_URL}#lesson=headline&step=4`);
    await page.waitForSelector('body[data-ready="true"]', { timeout: 20000 });
    await page.waitForSelector('#lesson-panel[data-ready="true"]', { timeout: 20000 });
    if (present) await page.click('#present');
    await page.check('#show-all-params');
    await page.evaluate(() => document.querySelectorAll('details').forEach((d) => (d.open = true)));
    await page.click('#reproduce');
    await page.waitForSelector('#table1-panel:not([hidden])', { timeout: 20000 });
    await page.click('#calibrate');
    await page.evaluate(AXE);
    const violations = await page.evaluate(async () => {
      const r = await window.axe.run(document, { runOnly: { type: 'tag', values: ['wcag2a', 'wcag2aa', 'wcag21a', 'wcag21aa'] } });
      return r.violations.map((v) => `${v.id}: ${v.nodes.map((n) => `${n.target.join(' ')} ${n.any[0]?.message ?? ''}`).join(' | ')}`);
    });
    assert.deepEqual(violations, []);
    assert.deepEqual(errors, []);
    await page.close();
  });
}

test('Compare and Table I say when they are for earlier settings, and recompute on a click', async () => {
  const { page, errors } = await open();
  await page.click('#compare');
  await page.waitForSelector('#compare-panel[data-runs="3"]', { timeout: 20000 });
  await page.click('#reproduce');
  await page.waitForSelector('#table1-panel:not([hidden])', { timeout: 20000 });
  assert.equal(await page.isVisible('#compare-stale'), false);
  assert.equal(await page.isVisible('#table1-stale'), false);
  await page.fill('#param-phi_deg', '180');
  await page.dispatchEvent('#param-phi_deg', 'change');
  assert.equal(await page.isVisible('#compare-stale'), true);
  assert.equal(await page.isVisible('#table1-stale'), true);
  const before = await page.getAttribute('#table1-table tbody tr td', 'data-value');
  await page.click('#table1-again');
  await page.waitForFunction(() => document.getElementById('table1-stale').hidden, null, { timeout: 20000 });
  // Table I's cells set φ themselves; μ would move them. Compare moves with φ.
  assert.equal(await page.getAttribute('#table1-table tbody tr td', 'data-value'), before);
  await page.click('#compare-again');
  await page.waitForFunction(() => document.getElementById('compare-stale').hidden, null, { timeout: 20000 });
  assert.deepEqual(errors, []);
  await page.close();
});

test('the tension colour scale is fixed for a run and follows the run', async () => {
  const { page, errors } = await open('#v=3&phi_deg=90');
  const scale = () => page.getAttribute('#mechanism', 'data-tension-max-n');
  const first = await scale();
  for (const at of ['40', '300', '600']) {
    await page.fill('#scrub', at);
    await page.dispatchEvent('#scrub', 'input');
    assert.equal(await scale(), first, `at sample ${at}`);
  }
  // A stiffer pretension pulls both cables harder: the scale follows it.
  await page.evaluate(() => { location.hash = '#v=3&phi_deg=90&pretension_n=150'; });
  await page.waitForFunction((f) => Number(document.querySelector('#mechanism').dataset.tensionMaxN) > f, Number(first));
  assert.ok(Number(await scale()) > Number(first), `${first} → ${await scale()} N`);
  assert.deepEqual(errors, []);
  await page.close();
});

const LAYOUT_SIZES = [
  { width: 390, height: 844 },
  { width: 768, height: 1024 },
  { width: 1024, height: 768 },
  { width: 1366, height: 768 },
  { width: 1920, height: 1080 },
];

for (const viewport of LAYOUT_SIZES) {
  test(`no card overlaps another at ${viewport.width}×${viewport.height}, wherever the page is scrolled`, async () => {
    const { page, errors } = await open('', viewport);
    const found = await page.evaluate(async () => {
      const cards = [...document.querySelectorAll('main .controls, main .stage > .card, main .plots > .card, main .side > .card')];
      const frame = () => new Promise((r) => requestAnimationFrame(() => r()));
      const overlaps = [];
      const end = document.documentElement.scrollHeight - innerHeight;
      for (const y of [0, end / 3, (2 * end) / 3, end]) {
        scrollTo(0, y);
        await frame();
        await frame();
        const boxes = cards.map((c) => [c.id || c.className + ':' + (c.querySelector('h2, h3')?.textContent ?? ''), c.getBoundingClientRect()]);
        for (let i = 0; i < boxes.length; i++) {
          for (let j = i + 1; j < boxes.length; j++) {
            const [na, a] = boxes[i];
            const [nb, b] = boxes[j];
            const w = Math.min(a.right, b.right) - Math.max(a.left, b.left);
            const h = Math.min(a.bottom, b.bottom) - Math.max(a.top, b.top);
            if (w > 1 && h > 1) overlaps.push(`${na} × ${nb} at scroll ${Math.round(y)}`);
          }
        }
      }
      scrollTo(0, 0);
      await frame();
      const top = (sel) => document.querySelector(sel).getBoundingClientRect().top;
      return {
        overlaps,
        overflow: document.documentElement.scrollWidth - innerWidth,
        mech: top('.mech-card'),
        controls: top('main .controls'),
        side: top('main .side'),
      };
    });
    assert.deepEqual(found.overlaps, []);
    assert.ok(found.overflow <= 0, `horizontal overflow of ${found.overflow} px`);
    if (viewport.width < 900) {
      // A phone or a portrait tablet: the mechanism first, the parameters last.
      assert.ok(found.mech < found.side && found.side < found.controls, JSON.stringify(found));
    }
    // Every button of the page is reachable: Reproduce Table I takes a real click.
    await page.click('#reproduce');
    await page.waitForSelector('#table1-panel:not([hidden])', { timeout: 20000 });
    assert.deepEqual(errors, []);
    await page.close();
  });
}

test('a v=1 link opens the run it always did, and the address becomes the same run as a v=3 link', async () => {
  const old = '#v=1&phi_deg=90&ctrl=pid';
  const then = JSON.parse(cli(['run', '--link', old]));
  const { page, errors } = await open(old);
  // The page writes the canonical link of what it runs: v=3, naming every
  // version-1 default that differs from today's.
  await page.waitForFunction(() => location.hash.startsWith('#v=3&'));
  const hash = new URL(page.url()).hash;
  assert.equal(hash, `#${then.link}`);
  assert.match(hash, /&f0_n=1&/);
  // The numbers are the version-1 run's, bit for bit: the page's metrics are
  // the CLI's for the old link, and differ from today's defaults at 90°.
  const shown = await metrics(page);
  for (const [key, value] of Object.entries(then.metrics).filter(([, v]) => v !== null)) {
    assert.equal(shown[key], value, key);
  }
  assert.equal(await page.locator('#digest').textContent(), then.digest);
  const now = JSON.parse(cli(['run', '--link', '#v=3&phi_deg=90&ctrl=pid']));
  assert.notEqual(now.digest, then.digest);
  assert.deepEqual(errors, []);
  await page.close();
});

/** The long tasks of the page's main thread, as a PerformanceObserver sees them. */
async function openWatchingLongTasks(fragment = '') {
  const page = await shared.browser.context.newPage();
  await page.setViewportSize({ width: 1440, height: 900 });
  const errors = collectErrors(page);
  await watchLongTasks(page);
  await goto(page, `${BASE_URL}${fragment}`);
  await page.waitForSelector('body[data-ready="true"]', { timeout: 20000 });
  return { page, errors };
}

test('Fig. 6, Table I and Compare run in the workers: the main thread has no long task after an edit, none near the old seconds on load', async () => {
  const { page, errors } = await openWatchingLongTasks();
  // Fig. 6 starts itself after the first paint, in the workers.
  await page.waitForFunction(() => /off the main thread/.test(document.getElementById('fig6-status').textContent), null, { timeout: 20000 });
  const onLoad = await longTaskMs(page);
  // The old page froze 2.3–2.5 s on Fig. 6; what is left on load is the
  // first layout and the modules' evaluation (docs/BENCHMARKS.md).
  assert.ok(onLoad.every((ms) => ms < 150), `long tasks on load: ${onLoad}`);
  // An edit, then Table I, Compare and Fig. 6 again: no task over 50 ms.
  await page.evaluate(() => { window.__longTasks = []; });
  await page.fill('#param-phi_deg', '180');
  await page.dispatchEvent('#param-phi_deg', 'change');
  await page.click('#reproduce');
  await page.locator('#table1-panel').waitFor({ state: 'visible' });
  assert.match(await page.textContent('#work-status'), /Table I: 12 runs in \d+ ms, off the main thread/);
  await page.click('#compare');
  await page.locator('#compare-panel').waitFor({ state: 'visible' });
  await page.click('#compute-fig6');
  await page.waitForFunction(() => /Computed in/.test(document.getElementById('fig6-status').textContent), null, { timeout: 20000 });
  const afterEdit = await longTaskMs(page);
  assert.deepEqual(afterEdit.filter((ms) => ms > 50), [], `long tasks after the edit: ${afterEdit}`);
  assert.deepEqual(errors, []);
  await page.close();
});

test('an address changed while the page is still starting wins: its run is shown and the address stays', async () => {
  const page = await shared.browser.context.newPage();
  const errors = collectErrors(page);
  // The moment the first run shows its digest, before the page's plots are
  // built and its handlers wired, the address changes (as Back or a typed
  // link would change it).
  await page.addInitScript(() => {
    addEventListener('DOMContentLoaded', () => {
      const digest = document.getElementById('digest');
      new MutationObserver((_, observer) => {
        observer.disconnect();
        window.__changedWhileReady = document.body.dataset.ready;
        location.hash = 'v=3&phi_deg=270';
      }).observe(digest, { childList: true, characterData: true, subtree: true });
    });
  });
  await goto(page, `${BASE_URL}#v=3&phi_deg=90`);
  await page.waitForSelector('body[data-ready="true"]', { timeout: 20000 });
  // It did change during the start-up.
  assert.equal(await page.evaluate(() => window.__changedWhileReady), undefined);
  await page.waitForFunction(() => document.getElementById('param-phi_deg').value === '270', null, { timeout: 5000 });
  // Past the address's follow-up (4 times a second): it still names 270.
  await page.waitForTimeout(600);
  assert.match(await page.evaluate(() => location.hash), /phi_deg=270/);
  const expected = JSON.parse(cli(['run', '--link', '#v=3&phi_deg=270']));
  assert.equal(await page.locator('#digest').textContent(), expected.digest);
  assert.deepEqual(errors, []);
  await page.close();
});

test('a rig worker that fails to load says so at Connect, and the next Connect starts one that works', async () => {
  // The service worker would answer the script from its cache: blocked, so
  // that the failure is the network's.
  const browser = await launch({ serviceWorkers: 'block' });
  try {
    let failing = true;
    let requests = 0;
    await browser.context.route('**/web/rig-worker.js', (route) => {
      requests += 1;
      return failing ? route.fulfill({ status: 503, body: 'unavailable' }) : route.continue();
    });
    const page = await browser.context.newPage();
    const errors = collectErrors(page);
    await goto(page, BASE_URL);
    await page.waitForSelector('body[data-ready="true"]', { timeout: 20000 });
    // The early start (once the page is idle after Fig. 6) asked for the
    // script and failed without a word.
    const until = Date.now() + 10000;
    while (requests === 0 && Date.now() < until) await page.waitForTimeout(50);
    assert.equal(requests, 1, 'the page started its rig worker early');
    await page.waitForTimeout(300);
    assert.doesNotMatch(await page.textContent('#rig-status'), /did not load/);
    await page.selectOption('#rig-transport', 'virtual');
    await page.click('#rig-connect');
    await page.waitForFunction(() => /did not load/.test(document.getElementById('rig-status').textContent), null, { timeout: 8000 });
    assert.equal(await page.getAttribute('#rig-panel', 'data-state'), 'closed');
    assert.equal(await page.isDisabled('#rig-connect'), false);
    // The server is back: Connect starts a new worker, which opens the rig.
    failing = false;
    await page.click('#rig-connect');
    await page.waitForFunction(() => document.getElementById('rig-panel').dataset.state === 'connected', null, { timeout: 8000 });
    await page.click('#rig-disconnect');
    await page.waitForFunction(() => document.getElementById('rig-panel').dataset.state === 'closed', null, { timeout: 8000 });
    assert.deepEqual(errors.filter((e) => !/rig-worker\.js|503/.test(e)), []);
  } finally {
    await browser.close();
  }
});

test('the page compiles its wasm once: the compute workers and the rig worker are handed the module, not the file', async () => {
  const page = await shared.browser.context.newPage();
  const errors = collectErrors(page);
  // The page's requests and its dedicated workers' both come here.
  const wasmRequests = [];
  page.on('request', (request) => {
    if (/\.wasm$/.test(new URL(request.url()).pathname)) wasmRequests.push(request.url());
  });
  await goto(page, BASE_URL);
  await page.waitForSelector('body[data-ready="true"]', { timeout: 20000 });
  // Fig. 6 runs in the pool's workers, each of which now has the core.
  await page.waitForFunction(() => /Computed in/.test(document.getElementById('fig6-status').textContent), null, { timeout: 20000 });
  // A Table I in the pool, then a run on the virtual rig in the rig worker.
  await page.click('#reproduce');
  await page.waitForFunction(() => /Table I: 12 runs in \d+ ms/.test(document.getElementById('work-status').textContent), null, { timeout: 20000 });
  await page.selectOption('#rig-transport', 'virtual');
  await page.click('#rig-connect');
  await page.waitForFunction(() => document.getElementById('rig-panel').dataset.state === 'connected', null, { timeout: 8000 });
  await page.click('#rig-disconnect');
  await page.waitForFunction(() => document.getElementById('rig-panel').dataset.state === 'closed', null, { timeout: 8000 });
  assert.ok(page.workers().length >= 2, `workers: ${page.workers().length}`);
  assert.deepEqual(wasmRequests.map((u) => new URL(u).pathname.replace(/.*\//, '')), ['bowden_wasm_bg.wasm']);
  assert.deepEqual(errors, []);
  await page.close();
});

test('Fig. 6 shows its progress and can be cancelled, keeping the curves it had', async () => {
  const { page, errors } = await open();
  await page.waitForFunction(() => /Computed in/.test(document.getElementById('fig6-status').textContent), null, { timeout: 20000 });
  // Compute, read the progress, and Cancel in one task: the 48 runs can end
  // within about 100 ms, before a separate click on Cancel would land.
  const running = await page.evaluate(() => {
    document.getElementById('compute-fig6').click();
    const cancel = document.getElementById('cancel-fig6');
    const seen = { status: document.getElementById('fig6-status').textContent, cancelShown: !cancel.hidden };
    cancel.click();
    return seen;
  });
  assert.match(running.status, /Computing: \d+ of 48 sine runs/);
  assert.equal(running.cancelShown, true);
  await page.waitForFunction(() => /Cancelled/.test(document.getElementById('fig6-status').textContent));
  assert.equal(await page.isVisible('#cancel-fig6'), false);
  // The page goes on: a new computation finishes.
  await page.click('#compute-fig6');
  await page.waitForFunction(() => /Computed in/.test(document.getElementById('fig6-status').textContent), null, { timeout: 20000 });
  assert.deepEqual(errors, []);
  await page.close();
});

test('a link too costly for Table I or Fig. 6 is refused at once with what makes it costly, and the page goes on', async () => {
  const { page, errors } = await open('#v=3&plant_dt_ms=0.01&dur_s=60');
  await page.waitForFunction(() => /over the 5e7/.test(document.getElementById('fig6-status').textContent), null, { timeout: 20000 });
  assert.match(await page.textContent('#fig6-status'), /`figure fig6` would take the work of .* costly: `plant_dt_ms` = 0\.01 \(default 0\.1\); allowed: `plant_dt_ms` ≥ 0\.037/);
  await page.click('#reproduce');
  await page.waitForFunction(() => /`table1` would take the work of/.test(document.getElementById('work-status').textContent));
  assert.match(await page.textContent('#work-status'), /costly: `dur_s` = 60 \(default 3\), `plant_dt_ms` = 0\.01/);
  assert.equal(await page.isVisible('#table1-panel'), false);
  // The single run of the link itself is within its budget and was shown.
  assert.equal(await page.locator('#plot-theta').getAttribute('data-points'), '12001');
  assert.deepEqual(errors, []);
  await page.close();
});

test('the page calibrates in its workers to the bytes the CLI prints, and opens the fitted values', async () => {
  const { page, errors } = await open('#v=3&phi_deg=90');
  await page.click('#calibrate');
  await page.waitForSelector('#calibrate-panel:not([hidden])');
  // Two of the thirteen parameters, a short search: seconds, not a minute.
  for (const box of await page.locator('#calibrate-keys input').all()) {
    const key = await box.getAttribute('value');
    if (!['f0_n', 'pre_friction'].includes(key)) await box.uncheck();
  }
  await page.fill('#calibrate-samples', '6');
  await page.fill('#calibrate-descents', '2');
  await page.click('#calibrate-start');
  await page.waitForFunction(() => /Calibrated in/.test(document.getElementById('calibrate-status').textContent), null, { timeout: 120000 });
  const text = await page.textContent('#calibrate-json');
  // The trend rows are on by default, as for the defaults' own fit.
  assert.equal(await page.isChecked('#calibrate-trend-rows'), true);
  const cliText = cli(['calibrate', '--trend-rows', '--link', 'v=3&phi_deg=90', '--fit', 'f0_n,pre_friction', '--samples', '6', '--descents', '2', '--format', 'json']);
  assert.equal(text, cliText);
  const fitted = JSON.parse(cliText);
  assert.equal(await page.textContent('#calibrate-digest'), fitted.digest);
  assert.equal(await page.textContent('#calibrate-command'), "bowden calibrate --trend-rows --link 'v=3&phi_deg=90' --fit f0_n,pre_friction --samples 6 --descents 2 --format json");
  assert.deepEqual(
    await page.locator('#calibrate-params tbody tr').evaluateAll((rows) => rows.map((r) => [r.dataset.key, Number(r.querySelector('td').dataset.value)])),
    Object.entries(fitted.params),
  );
  // Opening the result runs the fitted link: the same digest as the CLI's run of it.
  await page.click('#calibrate-open');
  await page.waitForFunction((l) => location.hash === `#${l}`, fitted.link);
  const run = JSON.parse(cli(['run', '--link', fitted.link]));
  await page.waitForFunction((d) => document.getElementById('digest').textContent === d, run.digest);
  assert.deepEqual(errors, []);
  await page.close();
});

test('a calibration can be cancelled, and a bad or costly one is refused before any work', async () => {
  const { page, errors } = await open('#v=3');
  await page.click('#calibrate');
  await page.click('#calibrate-start');
  await page.waitForFunction(() => /Searching: [1-9]\d* of 1001/.test(document.getElementById('calibrate-status').textContent), null, { timeout: 60000 });
  await page.click('#calibrate-cancel');
  assert.equal(await page.textContent('#calibrate-status'), 'Calibration cancelled; nothing was changed.');
  assert.equal(await page.isVisible('#calibrate-result'), false);
  assert.equal(await page.isEnabled('#calibrate-start'), true);
  assert.equal(new URL(page.url()).hash, '#v=3');
  // A search size out of range names what is allowed.
  await page.fill('#calibrate-samples', '-3');
  await page.click('#calibrate-start');
  assert.match(await page.textContent('#calibrate-status'), /Search points: -3 is not a whole number; allowed: 0 to 100000/);
  // Over its budget: refused at once with what to lower.
  await page.fill('#calibrate-samples', '1000');
  await page.fill('#param-dur_s', '30');
  await page.dispatchEvent('#param-dur_s', 'change');
  await page.click('#calibrate-start');
  assert.match(await page.textContent('#calibrate-status'), /`calibrate` would take the work of .* costly: `dur_s` = 30 \(default 3\); allowed: about \d+ Halton points/);
  // The page goes on: the next calibration runs.
  await page.fill('#calibrate-samples', '0');
  await page.fill('#calibrate-descents', '1');
  await page.fill('#param-dur_s', '0.5');
  await page.dispatchEvent('#param-dur_s', 'change');
  for (const box of await page.locator('#calibrate-keys input').all()) {
    if ((await box.getAttribute('value')) !== 'f0_n') await box.uncheck();
  }
  await page.click('#calibrate-start');
  await page.waitForFunction(() => /Calibrated in/.test(document.getElementById('calibrate-status').textContent), null, { timeout: 120000 });
  assert.deepEqual(errors, []);
  await page.close();
});

test('before Connect, the hardware panel says how to wire, which bitrate, which browsers and what Linux needs', async () => {
  const { page, errors } = await open();
  const help = page.locator('#rig-help');
  assert.equal(await help.getAttribute('open'), '');
  const text = await help.textContent();
  for (const needle of ['120 Ω', '1 Mbit/s', 'Chrome', 'dialout', 'candleLight', 'input-signal timeout']) {
    assert.ok(text.includes(needle), `no ${needle}`);
  }
  // Its link lands on the wiring section of the rendered hardware docs.
  const href = await help.locator('a').getAttribute('href');
  const docs = await browserPage(page, new URL(href, page.url()).toString());
  assert.equal(await docs.locator('#wiring').count(), 1);
  await docs.close();
  assert.deepEqual(errors, []);
  await page.close();
});

async function browserPage(from, url) {
  const p = await from.context().newPage();
  await goto(p, url);
  return p;
}

test('the dev server, seen from the browser: the page may use serial and USB and no one may frame it; a path out of the site is not served', async () => {
  const page = await shared.browser.context.newPage();
  const errors = collectErrors(page);
  const response = await goto(page, BASE_URL);
  const h = response.headers();
  assert.equal(h['referrer-policy'], 'no-referrer');
  assert.match(h['permissions-policy'], /serial=\(self\), usb=\(self\)/);
  assert.match(h['content-security-policy'], /frame-ancestors 'none'$/);
  assert.equal(h['x-content-type-options'], 'nosniff');
  await page.waitForSelector('body[data-ready="true"]', { timeout: 20000 });
  // Encoded dots reach the server as they are; it must not climb out of the site.
  const statuses = await page.evaluate(async () =>
    Promise.all(['%2e%2e/Cargo.toml', 'web/%2e%2e/%2e%2e/Cargo.toml', '..%2fCargo.toml'].map((p) => fetch(p).then((r) => r.status))),
  );
  for (const s of statuses) assert.ok(s === 404 || s === 400, `${statuses}`);
  assert.deepEqual(errors.filter((e) => !/status of 40[04]/.test(e)), []);
  await page.close();
});
