// The embed page in another site's frame, in headless Chromium: the host
// pages are served by a second server on another origin (another name for
// this machine's loopback, another port), so frame-ancestors and the
// Permissions-Policy are checked as a real embedding meets them.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { mkdirSync } from 'node:fs';
import { createServer } from 'node:http';
import { join } from 'node:path';
import { ARTIFACTS, axeViolations, BASE_URL, CLI, collectErrors, goto, launch } from './browser.mjs';

let browser;
let host;
let hostOrigin;
const hostPages = new Map();

before(async () => {
  browser = await launch();
  mkdirSync(ARTIFACTS, { recursive: true });
  // The host pages' server: no CSP of its own, nothing but the pages.
  host = createServer((req, res) => {
    const html = hostPages.get(req.url);
    res.writeHead(html ? 200 : 404, { 'content-type': 'text/html; charset=utf-8' });
    res.end(html ?? 'not found\n');
  });
  await new Promise((resolve) => host.listen(0, '127.0.0.1', resolve));
  // Another origin than the site's: another host name and another port.
  const name = new URL(BASE_URL).hostname === 'localhost' ? '127.0.0.1' : 'localhost';
  hostOrigin = `http://${name}:${host.address().port}`;
});

after(async () => {
  await browser?.close();
  await new Promise((resolve) => (host ? host.close(resolve) : resolve()));
});

let pageCount = 0;

/** A host page on the other origin with `body` (HTML) in it; its URL. */
function hostPage(body) {
  const path = `/host-${++pageCount}.html`;
  hostPages.set(path, `<!doctype html><html lang="en"><head><meta charset="utf-8"><title>A course page</title><link rel="icon" href="data:,"></head><body style="margin: 16px">${body}</body></html>`);
  return `${hostOrigin}${path}`;
}

/** The iframe element of `page` matched by `selector`, and its frame once it is ready. */
async function readyFrame(page, selector = 'iframe') {
  const element = await page.waitForSelector(selector);
  const frame = await element.contentFrame();
  await frame.waitForSelector('body[data-ready="true"]', { timeout: 20000 });
  return { element, frame };
}

/** Opens a host page framing `src` at `width`×`height`; the page, its frame, its errors. */
async function framed(src, { width = 560, height = 420, colorScheme = 'light', allow } = {}) {
  const page = await browser.context.newPage();
  await page.setViewportSize({ width: width + 32, height: height + 32 });
  await page.emulateMedia({ colorScheme });
  const errors = collectErrors(page);
  const attrs = allow ? ` allow="${allow}"` : '';
  await goto(page, hostPage(`<iframe src="${src.replaceAll('&', '&amp;')}" width="${width}" height="${height}" title="Bowden Lab"${attrs}></iframe>`));
  const { frame } = await readyFrame(page);
  return { page, frame, errors };
}

function cli(args) {
  return execFileSync(CLI, args, { encoding: 'utf8' });
}

async function metrics(frame) {
  return frame.evaluate(() =>
    Object.fromEntries([...document.querySelectorAll('#metrics [data-metric]')].map((d) => [d.dataset.metric, Number(d.dataset.value)])),
  );
}

const canvasSnap = (frame) => frame.evaluate(() => document.getElementById('mechanism').toDataURL());

test('another site frames the embed page: it plays, and shows the digest and metrics the CLI gives for its link', async () => {
  const link = 'v=3&phi_deg=90&load_kg=0.25&ctrl=pid';
  const { page, frame, errors } = await framed(`${BASE_URL}embed.html#${link}`);
  const fromCli = JSON.parse(cli(['run', '--link', link]));
  assert.equal(await frame.textContent('#digest'), fromCli.digest);
  const m = await metrics(frame);
  assert.ok(Object.keys(m).length >= 5, JSON.stringify(m));
  for (const [key, value] of Object.entries(m)) assert.equal(value, fromCli.metrics[key], key);
  // It plays at once; Pause holds the frame.
  assert.equal(await frame.getAttribute('#play', 'aria-pressed'), 'true');
  const first = await canvasSnap(frame);
  await page.waitForTimeout(400);
  const second = await canvasSnap(frame);
  assert.notEqual(second, first, 'the mechanism moves');
  await frame.click('#play');
  assert.equal(await frame.getAttribute('#play', 'aria-pressed'), 'false');
  const paused = await canvasSnap(frame);
  await page.waitForTimeout(300);
  assert.equal(await canvasSnap(frame), paused, 'paused, it holds still');
  // The link back opens the full page on the same run, in a new tab.
  assert.equal(await frame.getAttribute('#open-full', 'href'), `${BASE_URL}#${link}`);
  assert.equal(await frame.getAttribute('#open-full', 'target'), '_blank');
  // φ in the frame re-simulates: the frame's address and digest follow.
  await frame.fill('#param-phi_deg', '360');
  await frame.dispatchEvent('#param-phi_deg', 'change');
  const edited = 'v=3&phi_deg=360&load_kg=0.25&ctrl=pid';
  await frame.waitForFunction((l) => location.hash === `#${l}`, edited);
  assert.equal(await frame.textContent('#digest'), JSON.parse(cli(['run', '--link', edited])).digest);
  assert.equal(await frame.getAttribute('#open-full', 'href'), `${BASE_URL}#${edited}`);
  // The controller menu too.
  await frame.selectOption('#param-ctrl', 'twisting');
  const twisting = 'v=3&phi_deg=360&load_kg=0.25';
  await frame.waitForFunction((l) => location.hash === `#${l}`, twisting);
  assert.equal(await frame.textContent('#digest'), JSON.parse(cli(['run', '--link', twisting])).digest);
  // A dragged slider re-simulates at every step; the address follows
  // without flooding the history, and ends on the last step.
  await frame.focus('[data-key="phi_deg"] input[type="range"]');
  for (let i = 0; i < 40; i++) await page.keyboard.press('ArrowRight');
  const phi = await frame.inputValue('#param-phi_deg');
  assert.ok(Number(phi) > 360, phi);
  const dragged = `v=3&phi_deg=${phi}&load_kg=0.25`;
  await frame.waitForFunction((l) => location.hash === `#${l}`, dragged);
  assert.equal(await frame.textContent('#digest'), JSON.parse(cli(['run', '--link', dragged])).digest);
  assert.deepEqual(errors, []);
  await page.close();
});

test('the full page framed by another site is refused by its frame-ancestors, while the embed page beside it loads', async () => {
  const page = await browser.context.newPage();
  const refusals = [];
  page.on('console', (msg) => {
    if (/frame-ancestors/.test(msg.text())) refusals.push(msg.text());
  });
  await goto(
    page,
    hostPage(`<iframe id="full" src="${BASE_URL}#v=3&amp;phi_deg=90" title="full"></iframe><iframe id="embed" src="${BASE_URL}embed.html#v=3&amp;phi_deg=90" title="embed"></iframe>`),
  );
  await readyFrame(page, '#embed');
  const full = await (await page.$('#full')).contentFrame();
  // Chromium puts its error page in place of the refused document.
  for (let i = 0; i < 100 && !/^chrome-error:/.test(full.url()); i++) await page.waitForTimeout(50);
  assert.match(full.url(), /^chrome-error:/);
  assert.equal(await full.$('#digest'), null);
  assert.equal(refusals.length, 1, refusals.join('\n'));
  assert.match(refusals[0], /Framing 'http:\/\/[^']+\/' violates the following Content Security Policy directive: "frame-ancestors 'none'"/);
  await page.close();
});

test('the embed page has no rig panel, loads no code that reaches a device, and is denied Web Serial and WebUSB even when its host delegates them', async () => {
  const page = await browser.context.newPage();
  const scripts = [];
  page.on('response', (r) => {
    if (['script', 'worker'].includes(r.request().resourceType())) scripts.push(r);
  });
  const errors = collectErrors(page);
  await goto(page, hostPage(`<iframe src="${BASE_URL}embed.html#v=3" allow="serial; usb" title="embed"></iframe>`));
  const { frame } = await readyFrame(page);
  assert.equal(await frame.$('#rig-panel'), null);
  assert.equal(await frame.$('[id^="rig-"]'), null);
  const denied = await frame.evaluate(async () => {
    const out = { serial: document.featurePolicy.allowsFeature('serial'), usb: document.featurePolicy.allowsFeature('usb') };
    const attempt = async (call) => {
      try {
        await call();
        return 'allowed';
      } catch (err) {
        return err.name;
      }
    };
    out.requestPort = await attempt(() => navigator.serial.requestPort());
    out.getPorts = await attempt(() => navigator.serial.getPorts());
    out.requestDevice = await attempt(() => navigator.usb.requestDevice({ filters: [] }));
    return out;
  });
  assert.deepEqual(denied, { serial: false, usb: false, requestPort: 'SecurityError', getPorts: 'SecurityError', requestDevice: 'SecurityError' });
  // What the page loaded: its modules, none of which names a device API or
  // the rig's modules.
  const names = scripts.map((r) => new URL(r.url()).pathname);
  assert.ok(names.includes('/web/embed.js'), names.join(' '));
  for (const r of scripts) {
    const text = await r.text();
    assert.doesNotMatch(text, /navigator\.(serial|usb)|requestPort|requestDevice|rig-panel|rig-worker/, r.url());
  }
  // The denials above are the three this test made, and nothing else failed.
  assert.ok(errors.every((e) => /Permissions policy violation: (serial|usb) is not allowed/.test(e)), errors.join('\n'));
  // The full page, on its own, may use both: the denial is the embed's.
  const full = await browser.context.newPage();
  await goto(full, BASE_URL);
  assert.deepEqual(await full.evaluate(() => [document.featurePolicy.allowsFeature('serial'), document.featurePolicy.allowsFeature('usb')]), [true, true]);
  await full.close();
  await page.close();
});

test("the Embed button's snippet, pasted into another site, frames the same run, and Copy copies it", async () => {
  // amp_deg: a bare `&amp_deg=` in an attribute would read as `&_deg=`.
  const link = 'v=3&exp=sine&amp_deg=45&phi_deg=90';
  const page = await browser.context.newPage();
  await page.setViewportSize({ width: 1366, height: 900 });
  await browser.context.grantPermissions(['clipboard-read', 'clipboard-write'], { origin: new URL(BASE_URL).origin });
  const errors = collectErrors(page);
  await goto(page, `${BASE_URL}#${link}`);
  await page.waitForSelector('body[data-ready="true"]', { timeout: 20000 });
  const digest = await page.textContent('#digest');
  await page.click('#open-embed');
  await page.waitForSelector('#embed-dialog[open]');
  const snippet = await page.inputValue('#embed-snippet');
  assert.equal(await page.getAttribute('#embed-snippet', 'readonly'), '');
  assert.match(snippet, /^<iframe src="[^"]+" width="560" height="420" title="[^"]+" loading="lazy"><\/iframe>$/);
  assert.ok(snippet.includes(`src="${BASE_URL}embed.html#v=3&amp;exp=sine&amp;amp_deg=45&amp;phi_deg=90"`), snippet);
  await page.click('#embed-copy');
  await page.waitForFunction(() => document.getElementById('embed-status').textContent === 'Copied.');
  assert.equal(await page.evaluate(() => navigator.clipboard.readText()), snippet);
  // Another plot and size.
  await page.selectOption('#embed-plot', 'velocity');
  await page.selectOption('#embed-size', { label: '800 × 600' });
  const velocity = await page.inputValue('#embed-snippet');
  assert.ok(velocity.includes(`src="${BASE_URL}embed.html?plot=velocity#v=3&amp;`), velocity);
  assert.equal(await page.getAttribute('#embed-open', 'href'), `${BASE_URL}embed.html?plot=velocity#${link}`);
  await page.click('#close-embed');
  assert.equal(await page.isVisible('#embed-dialog'), false);

  const hosted = await browser.context.newPage();
  await hosted.setViewportSize({ width: 1400, height: 1100 });
  const hostErrors = collectErrors(hosted);
  await goto(hosted, hostPage(`<p>Step one:</p>${snippet}<p>Step two:</p>${velocity}`));
  const frames = await hosted.$$('iframe');
  assert.equal(frames.length, 2);
  for (const [element, plot, width, height] of [
    [frames[0], 'theta', 560, 420],
    [frames[1], 'velocity', 800, 600],
  ]) {
    await element.scrollIntoViewIfNeeded();
    const frame = await element.contentFrame();
    await frame.waitForSelector('body[data-ready="true"]', { timeout: 20000 });
    assert.equal(await frame.textContent('#digest'), digest, plot);
    assert.equal(await frame.evaluate(() => location.hash), `#${link}`);
    assert.equal(await frame.getAttribute('body', 'data-plot'), plot);
    const box = await element.boundingBox();
    assert.deepEqual([Math.round(box.width), Math.round(box.height)], [width + 4, height + 4], 'the size, with the default 2 px border');
  }
  assert.deepEqual(errors, []);
  assert.deepEqual(hostErrors, []);
  await hosted.close();
  await page.close();
});

test('the plot key picks the embed\'s plot, and an unknown plot or a bad link says what is allowed', async () => {
  const page = await browser.context.newPage();
  await page.setViewportSize({ width: 560, height: 420 });
  const errors = collectErrors(page);
  await goto(page, `${BASE_URL}embed.html?plot=phase#v=3&phi_deg=180`);
  await page.waitForSelector('body[data-ready="true"]', { timeout: 20000 });
  assert.equal(await page.getAttribute('body', 'data-plot'), 'phase');
  assert.equal(await page.textContent('#plot-title'), 'Tracking error phase portrait (Fig. 3)');
  assert.equal(await page.isVisible('#link-error'), false);
  await goto(page, `${BASE_URL}embed.html?plot=nope#v=3&phi_deg=9999&mu=0.2`);
  await page.waitForSelector('body[data-ready="true"]', { timeout: 20000 });
  assert.equal(await page.getAttribute('body', 'data-plot'), 'theta');
  const text = await page.textContent('#link-error');
  assert.match(text, /`phi_deg`: 9999 is out of range; allowed: 0 to 720 deg/);
  assert.match(text, /`plot` names no plot; allowed: theta, velocity, torque, phase, observer/);
  // The rest of the link runs, as on the full page.
  assert.equal(await page.textContent('#digest'), JSON.parse(cli(['run', '--link', 'v=3&mu=0.2'])).digest);
  // The bad link stays in the address until an edit.
  await page.waitForTimeout(300);
  assert.equal(new URL(page.url()).hash, '#v=3&phi_deg=9999&mu=0.2');
  assert.deepEqual(errors, []);
  await page.close();
});

for (const colorScheme of ['light', 'dark']) {
  test(`axe-core finds no WCAG 2 A/AA violation on the embed page in a frame, or in the Embed dialog, in the ${colorScheme} theme`, async () => {
    const { page, frame, errors } = await framed(`${BASE_URL}embed.html#v=3&phi_deg=90`, { colorScheme });
    await frame.click('#play');
    await frame.click('.embed-metrics summary');
    assert.deepEqual(await axeViolations(frame), []);
    assert.deepEqual(errors, []);
    await page.close();

    const full = await browser.context.newPage();
    await full.emulateMedia({ colorScheme });
    await goto(full, BASE_URL);
    await full.waitForSelector('body[data-ready="true"]', { timeout: 20000 });
    await full.click('#open-embed');
    assert.deepEqual(await axeViolations(full, '#embed-dialog'), []);
    await full.close();
  });
}

/**
 * Where the embed's parts are in its frame: overflow past the frame, the
 * boxes of the parts that must not overlap, and the plot's drawn size.
 */
async function embedLayout(frame) {
  return frame.evaluate(async () => {
    await new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r)));
    const box = (sel) => document.querySelector(sel).getBoundingClientRect().toJSON();
    const parts = {
      head: box('.embed-head'),
      mechanism: box('#mechanism'),
      plot: box('#plot .uplot'),
      controls: box('.embed-controls'),
      slider: box('[data-key="phi_deg"] input[type="range"]'),
      ctrl: box('#param-ctrl'),
      play: box('#play'),
    };
    return {
      overflowX: document.documentElement.scrollWidth - innerWidth,
      overflowY: document.documentElement.scrollHeight - innerHeight,
      parts,
      legendBottom: box('#plot .u-legend').bottom,
      plotHostBottom: box('#plot').bottom,
      plotCanvasHeight: box('#plot canvas').height,
      width: innerWidth,
      height: innerHeight,
    };
  });
}

for (const colorScheme of ['light', 'dark']) {
  for (const [width, height] of [
    [560, 420],
    [800, 600],
  ]) {
    test(`the embed fills a ${width}×${height} frame without overflow or overlap in the ${colorScheme} theme (screenshot)`, async () => {
      const { page, frame, errors } = await framed(`${BASE_URL}embed.html#v=3&phi_deg=180`, { width, height, colorScheme });
      const found = await embedLayout(frame);
      assert.ok(found.overflowX <= 0 && found.overflowY <= 0, JSON.stringify(found));
      for (const [name, b] of Object.entries(found.parts)) {
        assert.ok(b.left >= 0 && b.top >= 0 && b.right <= found.width + 0.5 && b.bottom <= found.height + 0.5, `${name} leaves the frame: ${JSON.stringify(b)}`);
      }
      const stacked = ['head', 'mechanism', 'plot', 'controls'];
      for (let i = 0; i < stacked.length; i++) {
        for (let j = i + 1; j < stacked.length; j++) {
          const a = found.parts[stacked[i]];
          const b = found.parts[stacked[j]];
          const w = Math.min(a.right, b.right) - Math.max(a.left, b.left);
          const h = Math.min(a.bottom, b.bottom) - Math.max(a.top, b.top);
          assert.ok(w <= 1 || h <= 1, `${stacked[i]} overlaps ${stacked[j]}`);
        }
      }
      // The legend is whole, the curves have room, the drawing is large.
      assert.ok(found.legendBottom <= found.plotHostBottom + 0.5, JSON.stringify(found));
      assert.ok(found.plotCanvasHeight >= 0.25 * height, `plot ${found.plotCanvasHeight} px of ${height}`);
      assert.ok(found.parts.mechanism.width >= 0.7 * width, `mechanism ${found.parts.mechanism.width} px of ${width}`);
      await page.screenshot({ path: join(ARTIFACTS, `embed-${width}x${height}-${colorScheme}.png`) });
      assert.deepEqual(errors, []);
      await page.close();
    });
  }

  test(`the Embed dialog fits a projector and a phone in the ${colorScheme} theme (screenshot)`, async () => {
    for (const viewport of [
      { width: 1366, height: 768 },
      { width: 390, height: 844 },
    ]) {
      const page = await browser.context.newPage();
      await page.emulateMedia({ colorScheme });
      const errors = collectErrors(page);
      await page.setViewportSize(viewport);
      await goto(page, `${BASE_URL}#v=3&phi_deg=90&ctrl=pid`);
      await page.waitForSelector('body[data-ready="true"]', { timeout: 20000 });
      await page.click('#open-embed');
      const fit = await page.evaluate(() => {
        const d = document.getElementById('embed-dialog');
        const r = d.getBoundingClientRect();
        return { inside: r.left >= 0 && r.top >= 0 && r.right <= innerWidth && r.bottom <= innerHeight, overflow: d.scrollWidth - d.clientWidth };
      });
      assert.deepEqual(fit, { inside: true, overflow: 0 }, JSON.stringify(viewport));
      await page.screenshot({ path: join(ARTIFACTS, `embed-dialog-${viewport.width}x${viewport.height}-${colorScheme}.png`) });
      assert.deepEqual(errors, []);
      await page.close();
    }
  });
}
