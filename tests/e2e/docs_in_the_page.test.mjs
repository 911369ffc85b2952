// The docs in the page: docs/*.md rendered to HTML under docs/ when the site
// is built, opened from the page, each of the page's citations landing on
// its section, each ✗ trend on the report's section on that trend, and
// readable in both themes.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { createRequire } from 'node:module';
import { join } from 'node:path';
import { ARTIFACTS, BASE_URL, collectErrors, goto, launch } from './browser.mjs';

let browser;

before(async () => {
  browser = await launch();
});

after(async () => {
  await browser?.close();
});

async function open(url = BASE_URL) {
  const page = await browser.context.newPage();
  const errors = collectErrors(page);
  await goto(page, url);
  return { page, errors };
}

/** Whether `page` has an element whose id is `id`, and where it is. */
function element(page, id) {
  return page.evaluate((id) => {
    const e = document.getElementById(id);
    return e && { tag: e.tagName, top: Math.round(e.getBoundingClientRect().top), text: e.textContent };
  }, id);
}

test('the Docs link opens the docs, whose pages show their headings, link to their sections and lead back', async () => {
  const { page, errors } = await open();
  await page.waitForSelector('body[data-ready="true"]', { timeout: 20000 });
  await page.click('#open-docs');
  await page.waitForURL(/\/docs\/$/);
  assert.equal(await page.textContent('main h1'), "Bowden Lab's docs");
  await page.click('main a[href="REPRODUCTION.html"]');
  await page.waitForURL(/\/docs\/REPRODUCTION\.html$/);
  assert.equal(await page.textContent('main h1'), 'Reproducing the paper');
  assert.equal(await page.title(), 'Reproducing the paper · Bowden Lab');
  // The contents lead to a section: the heading with that id, scrolled to.
  await page.click('.toc a[href="#table-i"]');
  const heading = await element(page, 'table-i');
  assert.equal(heading.tag, 'H2');
  assert.match(heading.text, /^Table I/);
  assert.ok(heading.top >= 0 && heading.top < 100, JSON.stringify(heading));
  // A link between docs goes to the other doc's page.
  await page.click('main a[href="LINKS.html"]');
  await page.waitForURL(/\/docs\/LINKS\.html$/);
  assert.equal(await page.textContent('main h1'), 'Experiment links');
  // The site's stylesheets apply (a CSP that blocked them, or an inline
  // style, would leave the browser's defaults and an error).
  assert.equal(await page.evaluate(() => getComputedStyle(document.querySelector('.doc')).maxWidth), '1140px');
  await page.click('a.back');
  await page.waitForSelector('body[data-ready="true"]', { timeout: 20000 });
  assert.deepEqual(errors, []);
  await page.close();
});

test("every citation of a doc on the page opens a section that exists", async () => {
  const { page } = await open();
  await page.waitForSelector('body[data-ready="true"]', { timeout: 20000 });
  const links = await page.evaluate(() => [...document.querySelectorAll('a[href^="docs/"]')].map((a) => a.href));
  // The toolbar's Docs, two in the rig's setup, Table I's caption, About.
  assert.ok(links.length >= 5, links.join(' '));
  for (const href of links) {
    const doc = await browser.context.newPage();
    const response = await goto(doc, href);
    assert.equal(response.status(), 200, href);
    const id = decodeURIComponent(new URL(href).hash.slice(1));
    if (id) assert.ok(await element(doc, id), `${href}: no element with id ${id}`);
    await doc.close();
  }
  await page.close();
});

test("a ✗ trend's link lands on the report's section on that trend, at the defaults and where other trends fail", async () => {
  const failing = {};
  for (const fragment of ['', '#v=3&obs=sto_implicit']) {
    const { page, errors } = await open(`${BASE_URL}${fragment}`);
    await page.waitForSelector('body[data-ready="true"]', { timeout: 20000 });
    await page.click('#reproduce');
    await page.waitForSelector('#table1-panel:not([hidden])', { timeout: 30000 });
    const shown = await page.evaluate(() =>
      [...document.querySelectorAll('#table1-trends li[data-holds="false"]')].map((li) => ({
        key: li.dataset.key,
        href: li.querySelector('a.report-link')?.getAttribute('href'),
      })),
    );
    assert.ok(shown.length > 0, `no trend fails at ${fragment || 'the defaults'}`);
    for (const { key, href } of shown) assert.equal(href, `docs/REPRODUCTION.html#trend-${key}`, key);
    failing[fragment] = shown.map((s) => s.key);
    // A reader follows the first: the report opens on that trend.
    await page.click(`#table1-trends li[data-key="${shown[0].key}"] a.report-link`);
    await page.waitForURL(/\/docs\/REPRODUCTION\.html#trend-/);
    const target = await page.evaluate(() => {
      const t = document.querySelector(':target');
      return t && { id: t.id, top: Math.round(t.getBoundingClientRect().top) };
    });
    assert.equal(target?.id, `trend-${shown[0].key}`);
    assert.ok(target.top >= 0 && target.top < 100, JSON.stringify(target));
    // Every other ✗ of this table lands on an element of the report too.
    for (const { key } of shown) assert.ok(await element(page, `trend-${key}`), key);
    assert.deepEqual(errors, []);
    await page.close();
  }
  // Under the implicit observer, trends that hold at the defaults fail:
  // their anchors are on the report's rows, not on a reason.
  const onlyImplicit = failing['#v=3&obs=sto_implicit'].filter((k) => !failing[''].includes(k));
  assert.ok(onlyImplicit.length > 0, JSON.stringify(failing));
});

test('every docs page fits a phone: nothing wider than 390 px but what scrolls by itself', async () => {
  const page = await browser.context.newPage();
  await page.setViewportSize({ width: 390, height: 844 });
  for (const doc of ['index', 'REPRODUCTION', 'LINKS', 'HARDWARE', 'BENCHMARKS']) {
    await goto(page, `${BASE_URL}docs/${doc}.html`);
    // Long commands and links wrap; wide tables and code blocks scroll in
    // their own box.
    const overflow = await page.evaluate(() => document.documentElement.scrollWidth - innerWidth);
    assert.ok(overflow <= 0, `${doc}: ${overflow} px wider than the phone`);
  }
  await page.close();
});

/** axe-core's source, evaluated in the page (past its CSP, as a tool would). */
const AXE = readFileSync(createRequire(import.meta.url).resolve('axe-core/axe.min.js'), 'utf8');

for (const colorScheme of ['light', 'dark']) {
  test(`a docs page follows the ${colorScheme} theme and axe-core finds no WCAG 2 A/AA violation on it`, async () => {
    const page = await browser.context.newPage();
    await page.setViewportSize({ width: 1366, height: 900 });
    await page.emulateMedia({ colorScheme });
    const errors = collectErrors(page);
    await goto(page, `${BASE_URL}docs/REPRODUCTION.html#trend-joule`);
    const colours = await page.evaluate(() => ({
      page: getComputedStyle(document.body).backgroundColor,
      text: getComputedStyle(document.querySelector('article p')).color,
    }));
    // style.css's --bg and --fg of that theme.
    assert.deepEqual(
      colours,
      colorScheme === 'dark' ? { page: 'rgb(15, 20, 27)', text: 'rgb(230, 233, 239)' } : { page: 'rgb(244, 245, 248)', text: 'rgb(28, 35, 48)' },
    );
    await page.screenshot({ path: join(ARTIFACTS, `docs-reproduction-${colorScheme}.png`) });
    await page.evaluate(AXE);
    const violations = await page.evaluate(async () => {
      const r = await window.axe.run(document, { runOnly: { type: 'tag', values: ['wcag2a', 'wcag2aa', 'wcag21a', 'wcag21aa'] } });
      return r.violations.map((v) => `${v.id}: ${v.nodes.slice(0, 5).map((n) => `${n.target.join(' ')} ${n.any[0]?.message ?? ''}`).join(' | ')}`);
    });
    assert.deepEqual(violations, []);
    assert.deepEqual(errors, []);
    await page.close();
  });
}
