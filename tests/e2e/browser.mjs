// Shared set-up of the browser tests: Debian's Chromium, driven by
// playwright-core, with the flags this machine needs and a fresh profile.
import { mkdirSync, mkdtempSync, readFileSync, rmSync } from 'node:fs';
import { createRequire } from 'node:module';
import { after, before } from 'node:test';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { chromium } from 'playwright-core';

export const BASE_URL = process.env.BOWDEN_URL ?? 'http://127.0.0.1:8000/';
export const CLI = process.env.BOWDEN_CLI ?? 'target/debug/bowden';
export const ARTIFACTS = process.env.BOWDEN_ARTIFACTS ?? 'target/e2e';

const FLAGS = [
  '--headless',
  '--no-sandbox',
  '--disable-gpu',
  '--disable-quic',
  '--no-first-run',
  '--disable-background-networking',
  '--disable-component-update',
  '--disable-sync',
];

/**
 * Launches Chromium with a new, empty user-data-dir. Returns the persistent
 * context and a `close` that also removes the profile. The page's service
 * worker runs as it does for a user, unless `serviceWorkers: 'block'`: a
 * test that replaces the site's files with routes needs that, since a
 * worker answers the requests it caches before any route sees them.
 */
export async function launch({ serviceWorkers = 'allow' } = {}) {
  const profile = mkdtempSync(join(tmpdir(), 'bowden-chromium-'));
  const context = await chromium.launchPersistentContext(profile, {
    executablePath: process.env.BOWDEN_CHROMIUM ?? '/usr/bin/chromium',
    headless: true,
    args: FLAGS,
    viewport: { width: 1280, height: 800 },
    serviceWorkers,
  });
  return {
    context,
    async close() {
      await context.close();
      rmSync(profile, { recursive: true, force: true });
    },
  };
}

/** Records console errors and page errors of `page` into the returned array. */
/**
 * Records the page's long tasks (the browser's own: over 50 ms) from its
 * next navigation on, as `{ start, ms }` in `window.__longTasks`; set it to
 * `[]` to start again.
 */
export async function watchLongTasks(page) {
  await page.addInitScript(() => {
    window.__longTasks = [];
    new PerformanceObserver((list) => {
      for (const e of list.getEntries()) window.__longTasks.push({ start: e.startTime, ms: e.duration });
    }).observe({ type: 'longtask', buffered: true });
  });
}

/** The durations (ms) of the long tasks recorded since the last restart. */
export function longTaskMs(page) {
  return page.evaluate(() => window.__longTasks.map((t) => t.ms));
}

export function collectErrors(page) {
  const errors = [];
  page.on('console', (msg) => {
    if (msg.type() === 'error') errors.push(`console: ${msg.text()} (${msg.location().url})`);
  });
  page.on('pageerror', (err) => errors.push(`pageerror: ${err.message}`));
  return errors;
}

/**
 * `page.goto(url)`, and if it fails (a timeout), the error names the
 * requests that had not finished, with how long each had waited: a stalled
 * navigation is then a lead, not a mystery.
 */
export async function goto(page, url) {
  const pending = new Map();
  const started = (r) => pending.set(r, Date.now());
  const ended = (r) => pending.delete(r);
  page.on('request', started);
  page.on('requestfinished', ended);
  page.on('requestfailed', ended);
  try {
    return await page.goto(url);
  } catch (err) {
    const now = Date.now();
    const list = [...pending].map(([r, t]) => `${r.method()} ${r.url()} (${now - t} ms)`).join('; ');
    err.message += `\nrequests not finished: ${list || 'none'}`;
    throw err;
  } finally {
    page.off('request', started);
    page.off('requestfinished', ended);
    page.off('requestfailed', ended);
  }
}

/**
 * One Chromium for a test file: launched before its tests and closed after
 * them. `shared.browser` is the launched browser; `shared.open(fragment,
 * viewport)` opens the page at `fragment`, waits until it is ready and
 * returns `{page, errors}`.
 */
export function sharedBrowser() {
  const shared = { browser: null };
  before(async () => {
    shared.browser = await launch();
    mkdirSync(ARTIFACTS, { recursive: true });
  });
  after(async () => {
    await shared.browser?.close();
  });
  shared.open = async (fragment = '', viewport = { width: 1440, height: 900 }) => {
    const page = await shared.browser.context.newPage();
    await page.setViewportSize(viewport);
    const errors = collectErrors(page);
    await goto(page, `${BASE_URL}${fragment}`);
    await page.waitForSelector('body[data-ready="true"]', { timeout: 20000 });
    return { page, errors };
  };
  return shared;
}

/**
 * Chromium with a fake device: `pageScript` (a file beside this one) as an
 * init script of every page, and `workerScript` imported by the rig worker
 * before its own code (init scripts do not run in workers). The routes
 * replace the worker's script, so the page's service worker, which would
 * answer it from its cache first, is blocked.
 */
export async function launchWithFakes({ pageScript, workerScript }) {
  const here = new URL('.', import.meta.url).pathname;
  const browser = await launch({ serviceWorkers: 'block' });
  const { context } = browser;
  await context.addInitScript({ path: join(here, pageScript) });
  await context.route('**/web/rig-worker.js', async (route) => {
    const response = await route.fetch();
    const body = `import '/__fake__/${workerScript}';\n${await response.text()}`;
    await route.fulfill({ response, body });
  });
  await context.route(`**/__fake__/${workerScript}`, (route) =>
    route.fulfill({ contentType: 'text/javascript', body: readFileSync(join(here, workerScript), 'utf8') }),
  );
  return browser;
}

/** axe-core's source, evaluated in the page (past its CSP, as a tool would). */
const AXE = readFileSync(createRequire(import.meta.url).resolve('axe-core/axe.min.js'), 'utf8');
const WCAG = { runOnly: { type: 'tag', values: ['wcag2a', 'wcag2aa', 'wcag21a', 'wcag21aa'] } };

/**
 * axe-core's WCAG 2 A/AA violations in `target` (a page or a frame), within
 * the selector `context` if given, each as one line.
 */
export async function axeViolations(target, context) {
  await target.evaluate(AXE);
  return target.evaluate(
    async ([ctx, options]) => {
      const r = await window.axe.run(ctx ?? document, options);
      return r.violations.map((v) => `${v.id}: ${v.nodes.map((n) => `${n.target.join(' ')} ${n.any[0]?.message ?? ''}`).join(' | ')}`);
    },
    [context, WCAG],
  );
}
