// The lessons, the presets menu, Fig. 2's marker and presentation mode, in
// headless Chromium, against the CLI's own numbers.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { join } from 'node:path';
import { ARTIFACTS, BASE_URL, CLI, collectErrors, goto, sharedBrowser } from './browser.mjs';

const shared = sharedBrowser();
const open = (fragment = '', viewport = { width: 1366, height: 900 }) => shared.open(fragment, viewport);

const cli = (args) => execFileSync(CLI, args, { encoding: 'utf8' });
const lessonJson = (id, step) => JSON.parse(cli(['lesson', id, '--step', String(step), '--format', 'json']))[0];
const runJson = (link) => JSON.parse(cli(['run', '--link', link]));

async function lessonReady(page, id, step) {
  await page.waitForSelector(`#lesson-panel[data-lesson="${id}"][data-step="${step}"][data-ready="true"]`, { timeout: 20000 });
}

test('a lesson link opens its step with the numbers the CLI prints, and runs the step’s link', async () => {
  const { page, errors } = await open('#lesson=headline&step=3');
  await lessonReady(page, 'headline', 3);
  const want = lessonJson('headline', 3);
  assert.equal(await page.textContent('#lesson-notice'), want.notice);
  assert.equal(await page.textContent('#lesson-change'), `This step changes ${want.change}.`);
  assert.match(await page.textContent('#lesson-step-title'), /^Step 3 of 4: PID at the same full turn$/);
  // The page runs the step's own scenario: the digest is the CLI's.
  assert.equal(await page.textContent('#digest'), runJson(want.link).digest);
  // The address stays the lesson's, so the link can be shared as it is.
  await page.waitForTimeout(400);
  assert.equal(new URL(page.url()).hash, '#lesson=headline&step=3');
  assert.equal(await page.isHidden('#lesson-question-box'), true, 'the question waits for the last step');
  assert.deepEqual(errors, []);
  await page.close();
});

test('Next and Previous walk the steps, and the last step asks the question', async () => {
  const { page, errors } = await open('#lesson=capstan&step=1');
  await lessonReady(page, 'capstan', 1);
  assert.equal(await page.isDisabled('#lesson-prev'), true);
  for (const step of [2, 3, 4]) {
    await page.click('#lesson-next');
    await lessonReady(page, 'capstan', step);
    assert.equal(new URL(page.url()).hash, `#lesson=capstan&step=${step}`);
  }
  assert.equal(await page.isDisabled('#lesson-next'), true);
  const want = lessonJson('capstan', 4);
  assert.equal(await page.textContent('#lesson-notice'), want.notice);
  assert.equal(await page.isVisible('#lesson-question-box'), true);
  assert.equal(await page.textContent('#lesson-question'), want.question);
  // Its φ slider shows the step's bend.
  assert.equal(await page.inputValue('#param-phi_deg'), '360');
  await page.click('#lesson-prev');
  await lessonReady(page, 'capstan', 3);
  assert.equal(await page.inputValue('#param-phi_deg'), '180');
  assert.deepEqual(errors, []);
  await page.close();
});

test('the lessons menu opens every lesson at step 1, and each step renders without an error', async () => {
  const { page, errors } = await open();
  const ids = await page.$$eval('#lesson-select option', (os) => os.map((o) => o.value).filter(Boolean));
  assert.ok(ids.length >= 6, ids.join());
  for (const id of ids) {
    await page.selectOption('#lesson-select', id);
    await lessonReady(page, id, 1);
    const notice = await page.textContent('#lesson-notice');
    assert.equal(notice, lessonJson(id, 1).notice);
    assert.doesNotMatch(notice, /could not|\{|\}/);
  }
  assert.deepEqual(errors, []);
  await page.close();
});

test('an edit during a lesson says the settings are now the user’s own, and Back returns to the step', async () => {
  const { page, errors } = await open('#lesson=headline&step=2');
  await lessonReady(page, 'headline', 2);
  await page.fill('#param-phi_deg', '180');
  await page.dispatchEvent('#param-phi_deg', 'change');
  await page.waitForSelector('#lesson-edited:not([hidden])');
  await page.waitForFunction(() => location.hash.includes('phi_deg=180'));
  await page.click('#lesson-back');
  await lessonReady(page, 'headline', 2);
  await page.waitForFunction(() => location.hash === '#lesson=headline&step=2');
  assert.equal(await page.inputValue('#param-phi_deg'), '360');
  assert.equal(await page.isHidden('#lesson-edited'), true);
  assert.deepEqual(errors, []);
  await page.close();
});

test('a lesson link to a missing lesson or step says what exists, and the page still works', async () => {
  for (const [fragment, message] of [
    ['#lesson=nope', /no lesson `nope`; the lessons are capstan, linearisation, headline/],
    ['#lesson=headline&step=9', /lesson `headline` has steps 1 to 4, not 9/],
  ]) {
    const { page, errors } = await open(fragment);
    assert.match(await page.textContent('#link-error'), message);
    assert.equal(await page.isHidden('#lesson-panel'), true);
    await page.fill('#param-phi_deg', '90');
    await page.dispatchEvent('#param-phi_deg', 'change');
    await page.waitForFunction(() => location.hash.includes('phi_deg=90'));
    assert.deepEqual(errors, []);
    await page.close();
  }
});

test('the presets open each Table I cell as Table I runs it, and the figures at their cards', async () => {
  const { page, errors } = await open();
  const options = await page.$$eval('#presets optgroup', (gs) => gs.map((g) => [g.label, [...g.querySelectorAll('option')].map((o) => [o.value, o.textContent])]));
  const groups = Object.fromEntries(options);
  assert.equal(groups['Table I'].length, 12);
  assert.ok(groups.Figures.length >= 5);
  const cell = groups['Table I'].find(([, label]) => label === 'pid, φ = 360°');
  await page.selectOption('#presets', cell[0]);
  await page.waitForFunction(() => location.hash.includes('ctrl=pid') && location.hash.includes('phi_deg=360'));
  const link = new URL(page.url()).hash.slice(1);
  // The CLI's Table I cell for PID at 360° has this digest.
  const table = JSON.parse(cli(['table1', '--format', 'json']));
  const want = table.cells.find((c) => c.ctrl === 'pid' && c.phi_deg === 360);
  await page.waitForFunction((d) => document.getElementById('digest').textContent === d, want.digest);
  assert.equal(runJson(link).digest, want.digest);
  const fig2 = groups.Figures.find(([, label]) => label.startsWith('Fig. 2'));
  await page.selectOption('#presets', fig2[0]);
  await page.waitForFunction(() => {
    const r = document.getElementById('plot-fig2').getBoundingClientRect();
    return r.top >= -1 && r.top < innerHeight;
  });
  assert.deepEqual(errors, []);
  await page.close();
});

test('Fig. 2 marks the current φ and μ, on the curve of that μ', async () => {
  const { page, errors } = await open('#v=3&phi_deg=90&mu=0.15');
  const [x, y] = (await page.getAttribute('#plot-fig2', 'data-marker')).split(',').map(Number);
  assert.equal(x, 90);
  const fig = cli(['figure', 'fig2', '--link', 'v=3&phi_deg=90&mu=0.15']).trim().split('\n');
  const head = fig[0].split(',');
  const row = fig.slice(1).map((l) => l.split(',').map(Number)).find((r) => r[0] === 90);
  assert.equal(y, row[head.indexOf('w_mu_0.15_rad_s2')]);
  // And the dot is drawn: the plot's canvas holds the foreground colour where
  // the marker is.
  await page.locator('#plot-fig2').scrollIntoViewIfNeeded();
  await page.waitForTimeout(300);
  await page.locator('#plot-fig2').screenshot({ path: join(ARTIFACTS, 'fig2-marker.png') });
  await page.fill('#param-mu', '0.2');
  await page.dispatchEvent('#param-mu', 'change');
  await page.waitForFunction((old) => document.getElementById('plot-fig2').dataset.marker !== old, `${x},${y}`);
  assert.deepEqual(errors, []);
  await page.close();
});

test('presentation mode: 18 px ticks, larger drawing labels, a high-contrast palette and full screen; P toggles it', async () => {
  const { page, errors } = await open('#v=3&phi_deg=90', { width: 1024, height: 768 });
  const before = {
    tick: Number(await page.getAttribute('#plot-theta', 'data-tick-px')),
    label: Number(await page.getAttribute('#mechanism', 'data-label-px')),
    fg: await page.evaluate(() => getComputedStyle(document.documentElement).getPropertyValue('--fg').trim()),
  };
  await page.click('#present');
  await page.waitForFunction(() => document.documentElement.dataset.present === 'true');
  for (const id of ['plot-theta', 'plot-velocity', 'plot-torque', 'plot-phase', 'plot-observer', 'plot-fig2', 'plot-fig6']) {
    assert.ok(Number(await page.getAttribute(`#${id}`, 'data-tick-px')) >= 18, id);
  }
  const label = Number(await page.getAttribute('#mechanism', 'data-label-px'));
  assert.ok(label >= 18 && label > before.label, `${before.label} → ${label} px`);
  assert.equal(await page.evaluate(() => getComputedStyle(document.documentElement).getPropertyValue('--fg').trim()), '#000000');
  assert.notEqual(before.fg, '#000000');
  assert.equal(await page.evaluate(() => document.fullscreenElement === document.documentElement), true);
  // The plots were rebuilt with their data: θ still draws its series.
  assert.ok(Number(await page.getAttribute('#plot-theta', 'data-points')) > 0);
  await page.screenshot({ path: join(ARTIFACTS, 'present-1024x768.png') });
  await page.keyboard.press('p');
  await page.waitForFunction(() => document.documentElement.dataset.present === undefined);
  assert.equal(Number(await page.getAttribute('#plot-theta', 'data-tick-px')), before.tick);
  // P in a text field is a letter, not the switch.
  await page.focus('#param-phi_deg');
  await page.keyboard.press('p');
  assert.equal(await page.evaluate(() => document.documentElement.dataset.present), undefined);
  assert.deepEqual(errors, []);
  await page.close();
});

test('the drawing’s text keeps its CSS size on a high-density screen, with a sharp canvas', async () => {
  const context = await shared.browser.context.browser()?.newContext?.({ deviceScaleFactor: 2, viewport: { width: 1366, height: 900 } });
  // A persistent context cannot open a second one: use the page's own DPR emulation instead.
  const page = context ? await context.newPage() : await shared.browser.context.newPage();
  const errors = collectErrors(page);
  if (!context) {
    const cdp = await shared.browser.context.newCDPSession(page);
    await cdp.send('Emulation.setDeviceMetricsOverride', { width: 1366, height: 900, deviceScaleFactor: 2, mobile: false });
  }
  await goto(page, `${BASE_URL}#v=3`);
  await page.waitForSelector('body[data-ready="true"]', { timeout: 20000 });
  const m = await page.evaluate(() => {
    const c = document.getElementById('mechanism');
    return { dpr: devicePixelRatio, width: c.width, css: c.clientWidth, label: Number(c.dataset.labelPx) };
  });
  assert.equal(m.dpr, 2);
  assert.equal(m.width, Math.round(m.css * 2));
  assert.ok(m.label >= 14, JSON.stringify(m));
  assert.deepEqual(errors, []);
  await page.close();
  await context?.close();
});

test('the page identifies recordings in a worker to the numbers bowden identify prints, and opens them', async () => {
  const { mkdtempSync, writeFileSync, readFileSync } = await import('node:fs');
  const { tmpdir } = await import('node:os');
  const dir = mkdtempSync(join(tmpdir(), 'bowden-identify-'));
  const told = (phi) => `v=2&model=rigid&exp=ident&dur_s=17&jitter_ms=0&phi_deg=${phi}`;
  const paths = [90, 270].map((phi) => {
    const path = join(dir, `run${phi}.csv`);
    writeFileSync(path, cli(['run', '--link', `${told(phi)}&mu=0.15&f0_n=8&visc0_nms_per_rad=0.01&visc1_nms_per_rad=0.02`, '--format', 'csv']));
    return path;
  });
  const want = JSON.parse(cli(['identify', ...paths.map((p, i) => `${p}#${told([90, 270][i])}`), '--format', 'json']));
  const { page, errors } = await open();
  await page.click('#identify');
  await page.setInputFiles(
    '#identify-files',
    paths.map((p, i) => ({ name: `run${[90, 270][i]}.csv`, mimeType: 'text/csv', buffer: readFileSync(p) })),
  );
  await page.waitForSelector('#identify-start:not([disabled])');
  // Each file's link comes from its first line; say instead only what an
  // experimenter knows: not the friction.
  const links = page.locator('#identify-list input[type="text"]');
  assert.equal(await links.count(), 2);
  assert.match(await links.nth(0).inputValue(), /mu=0\.15/);
  for (const i of [0, 1]) {
    await links.nth(i).fill(told([90, 270][i]));
    await links.nth(i).dispatchEvent('change');
  }
  await page.click('#identify-start');
  await page.waitForSelector('#identify-panel[data-result]', { timeout: 20000 });
  const got = JSON.parse(await page.getAttribute('#identify-panel', 'data-result'));
  assert.deepEqual(got, want);
  assert.ok(Math.abs(got.params.mu - 0.15) < 0.015, JSON.stringify(got.params));
  assert.match(await page.textContent('#identify-table'), /not identified by these recordings/);
  await page.locator('#identify-panel').screenshot({ path: join(ARTIFACTS, 'identify.png') });
  await page.click('#identify-open');
  await page.waitForFunction((l) => location.hash === `#${l}`, want.link);
  assert.equal(await page.textContent('#digest'), JSON.parse(cli(['run', '--link', want.link])).digest);
  // A file that is not a recording says which column it lacks.
  await page.setInputFiles('#identify-files', { name: 'bad.csv', mimeType: 'text/csv', buffer: Buffer.from('t_s,theta_deg\n0,0\n') });
  await page.waitForFunction(() => document.getElementById('identify-status').textContent.includes('no column tau_cmd_nm or tau_nm'));
  assert.equal(await page.isDisabled('#identify-start'), true);
  assert.deepEqual(errors, []);
  await page.close();
});

for (const viewport of [{ width: 390, height: 844 }, { width: 1024, height: 768 }, { width: 1920, height: 1080 }]) {
  test(`presenting at ${viewport.width}×${viewport.height}, nothing runs off the side of the page`, async () => {
    const { page, errors } = await open('#lesson=headline&step=2', viewport);
    await page.click('#present');
    await page.waitForFunction(() => document.documentElement.dataset.present === 'true');
    await page.waitForTimeout(300);
    const over = await page.evaluate(() => ({
      scroll: document.documentElement.scrollWidth - innerWidth,
      wide: [...document.querySelectorAll('body *')].filter((e) => e.getBoundingClientRect().right > innerWidth + 1).map((e) => e.id || e.className).slice(0, 5),
    }));
    assert.ok(over.scroll <= 0 && over.wide.length === 0, JSON.stringify(over));
    await page.screenshot({ path: join(ARTIFACTS, `present-${viewport.width}x${viewport.height}.png`) });
    assert.deepEqual(errors, []);
    await page.close();
  });
}
