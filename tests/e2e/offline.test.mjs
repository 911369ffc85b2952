// Offline: after one visit the service worker has the whole build, and the
// page, its wasm, its workers and its docs work with the network off
// (Chromium's offline mode); a rebuilt site replaces the build, and its
// cache, on the next reload.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { renameSync } from 'node:fs';
import { BASE_URL, CLI, collectErrors, goto, launch } from './browser.mjs';

/** The page at `url`, loaded, and once its service worker controls it. */
async function visit(context, url) {
  const page = await context.newPage();
  const errors = collectErrors(page);
  await goto(page, url);
  await page.waitForSelector('body[data-ready="true"]', { timeout: 20000 });
  await page.waitForFunction(() => navigator.serviceWorker.controller?.state === 'activated', null, { timeout: 60000 });
  return { page, errors };
}

/** The worker's caches, each with how many entries it holds. */
function caches(page) {
  return page.evaluate(async () => {
    const out = {};
    for (const name of await globalThis.caches.keys()) out[name] = (await (await globalThis.caches.open(name)).keys()).length;
    return out;
  });
}

/** The build the server has now, and the files its worker precaches. */
function build(page) {
  return page.evaluate(async () => {
    const { version } = await (await fetch('build.json', { cache: 'no-store' })).json();
    const worker = await (await fetch('sw.js', { cache: 'no-store' })).text();
    const files = JSON.parse(worker.match(/files: (\[.*\]) \};/)[1]);
    return { version, files };
  });
}

/**
 * The network goes away for the page and for its service worker. Offline
 * emulation alone does not reach a service worker's own fetches in every
 * Chromium (Playwright issue 2311), so they are also aborted as a lost
 * connection would fail them.
 */
async function goOffline(context) {
  await context.setOffline(true);
  await context.route('**', swOffline);
}

async function goOnline(context) {
  await context.unroute('**', swOffline);
  await context.setOffline(false);
}

function swOffline(route) {
  return route.request().serviceWorker() ? route.abort('internetdisconnected') : route.fallback();
}

test('after one visit the page works offline: the wasm loads, a run gives the CLI digest, the workers compute, the docs open', async () => {
  const browser = await launch();
  const { context } = browser;
  try {
    const { page } = await visit(context, BASE_URL);
    const { version, files } = await build(page);
    // One cache, named by the build, with every file of the build.
    assert.deepEqual(await caches(page), { [`bowden-lab-${version}`]: files.length });
    for (const f of ['index.html', 'pkg/bowden_wasm_bg.wasm', 'web/main.js', 'web/compute-worker.js', 'docs/index.html', 'docs/REPRODUCTION.html', 'web/docs.css', 'web/icon.svg']) {
      assert.ok(files.includes(f), f);
    }
    await page.close();

    await goOffline(context);
    const { page: offline, errors } = await (async () => {
      const p = await context.newPage();
      const errs = collectErrors(p);
      // The network is gone, for the worker too: what it lacks fails.
      // (An HTML page with its icon: an image opened as a page makes the
      // browser ask for /favicon.ico, which the build has not, whenever it likes.)
      await goto(p, `${BASE_URL}docs/index.html`);
      const probe = await p.evaluate(() => fetch('build.json?not-cached', { cache: 'no-store' }).then(() => 'answered', () => 'failed'));
      assert.equal(probe, 'failed', 'the network still answered the service worker');
      errs.length = 0;
      const responses = [];
      p.on('response', (r) => responses.push(r));
      await goto(p, `${BASE_URL}#v=3&phi_deg=90&ctrl=pid`);
      await p.waitForSelector('body[data-ready="true"]', { timeout: 20000 });
      // Every file of the page came from the worker.
      assert.ok(responses.length > 10, `${responses.length} responses`);
      for (const r of responses) assert.ok(r.fromServiceWorker(), r.url());
      return { page: p, errors: errs };
    })();
    // The workers load their module and the wasm from the cache: Fig. 6
    // computes by itself after the load, and Table I below.
    await offline.waitForFunction(() => /Computed in/.test(document.getElementById('fig6-status').textContent), null, { timeout: 30000 });
    // A run computes, and it is the CLI's.
    const expected = JSON.parse(execFileSync(CLI, ['run', '--link', 'v=3&phi_deg=90&ctrl=pid'], { encoding: 'utf8' }));
    assert.equal(await offline.textContent('#digest'), expected.digest);
    await offline.fill('#param-phi_deg', '180');
    await offline.dispatchEvent('#param-phi_deg', 'change');
    await offline.waitForFunction(() => location.hash.includes('phi_deg=180'));
    const edited = JSON.parse(execFileSync(CLI, ['run', '--link', 'v=3&phi_deg=180&ctrl=pid'], { encoding: 'utf8' }));
    await offline.waitForFunction((d) => document.getElementById('digest').textContent === d, edited.digest);
    await offline.click('#reproduce');
    await offline.waitForSelector('#table1-panel:not([hidden])', { timeout: 30000 });
    // The docs open, and a ✗ leads into the report.
    await offline.click(`#table1-trends li[data-holds="false"] a.report-link`);
    await offline.waitForURL(/\/docs\/REPRODUCTION\.html#trend-/);
    assert.equal(await offline.textContent('main h1'), 'Reproducing the paper');
    assert.match(await offline.evaluate(() => document.querySelector(':target')?.id ?? ''), /^trend-/);
    await offline.click('a[href="index.html"]');
    assert.equal(await offline.textContent('main h1'), "Bowden Lab's docs");
    assert.deepEqual(errors, []);
  } finally {
    await goOnline(context);
    await browser.close();
  }
});

const REBUILD = {
  url: process.env.BOWDEN_REBUILD_URL,
  site: process.env.BOWDEN_REBUILD_SITE,
  next: process.env.BOWDEN_REBUILD_NEXT,
};

test(
  "a rebuilt site shows on the next reload, under a new cache, and the old build's cache is deleted",
  { skip: !REBUILD.url && 'needs the rebuild fixture of cargo xtask test (BOWDEN_REBUILD_URL, _SITE, _NEXT)' },
  async () => {
    const browser = await launch();
    const { context } = browser;
    try {
      const { page, errors } = await visit(context, REBUILD.url);
      assert.equal(await page.title(), 'Bowden Lab');
      const first = await build(page);
      assert.deepEqual(await caches(page), { [`bowden-lab-${first.version}`]: first.files.length });
      // The rebuild, swapped in as the build swaps a fresh folder in.
      renameSync(REBUILD.site, `${REBUILD.site}.old`);
      renameSync(REBUILD.next, REBUILD.site);
      // One reload shows it: the worker of the old build asks the server
      // which build it has, and steps aside.
      await page.reload();
      await page.waitForSelector('body[data-ready="true"]', { timeout: 20000 });
      assert.equal(await page.title(), 'Bowden Lab (rebuilt)');
      const second = await build(page);
      assert.notEqual(second.version, first.version);
      // The new worker takes over with the new build's cache; the old one is gone.
      const want = `bowden-lab-${second.version}`;
      const end = Date.now() + 60000;
      let now;
      while (Date.now() < end) {
        now = await page.evaluate(async () => ({ names: await caches.keys(), controller: navigator.serviceWorker.controller?.state }));
        if (now.names.length === 1 && now.names[0] === want && now.controller === 'activated') break;
        await page.waitForTimeout(200);
      }
      assert.deepEqual(await caches(page), { [`bowden-lab-${second.version}`]: second.files.length });
      // And that cache serves the new build offline.
      await goOffline(context);
      await page.reload();
      await page.waitForSelector('body[data-ready="true"]', { timeout: 20000 });
      assert.equal(await page.title(), 'Bowden Lab (rebuilt)');
      assert.deepEqual(errors, []);
    } finally {
      await goOnline(context);
      await browser.close();
    }
  },
);
