// The Tune panel in headless Chromium: a 4-angle tune in the workers shows
// its progress, ends with the JSON `bowden tune --format json` prints for
// the same arguments (byte for byte), and opens its link; Cancel stops a
// tune; bad input gets the CLI's one line.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { join } from 'node:path';
import { ARTIFACTS, axeViolations, CLI, sharedBrowser } from './browser.mjs';

const shared = sharedBrowser();
const cli = (args) => execFileSync(CLI, args, { encoding: 'utf8' });

async function openTune(viewport = { width: 1366, height: 900 }) {
  const { page, errors } = await shared.open('', viewport);
  await page.click('#tune');
  await page.waitForSelector('#tune-panel:not([hidden])');
  return { page, errors };
}

test('a 4-angle tune shows its progress, prints the CLI’s JSON and opens its link', async (t) => {
  const { page, errors } = await openTune();
  await page.fill('#tune-seed', '3');
  await page.click('#tune-start');
  await page.waitForSelector('#tune-panel[data-running="true"]');
  // Progress: the bar moves and the status names a generation.
  await page.waitForFunction(() => Number(document.getElementById('tune-progress').value) >= 2, null, { timeout: 30000 });
  assert.match(await page.textContent('#tune-status'), /^Step \d+ of 27: generation \d+ of 24, \d+ runs so far/);
  assert.equal(await page.isVisible('#tune-cancel'), true);
  await page.waitForSelector('#tune-panel[data-result]', { timeout: 60000 });
  const text = await page.getAttribute('#tune-panel', 'data-result');
  const seconds = Number(await page.getAttribute('#tune-panel', 'data-seconds'));
  t.diagnostic(`4-angle tune in the page: ${seconds} s`);

  const args = ['tune', '--link', 'v=3', '--phi', '0:360:4', '--objective', 'itae', '--over', 'worst', '--seed', '3', '--units', 'rad', '--generations', '24', '--format', 'json'];
  assert.equal(text, cli(args), 'the page’s JSON is the CLI’s, byte for byte');
  assert.equal(await page.textContent('#tune-command'), "bowden tune --link 'v=3' --phi '0:360:4' --objective itae --over worst --seed 3 --units rad --generations 24 --format json");
  const r = JSON.parse(text);
  assert.equal(r.gain_check_ok, true);
  // The four grid points, then the three held-out bends between them.
  assert.equal(await page.locator('#tune-points tbody tr').count(), 7);
  assert.equal(await page.textContent('#tune-points tbody tr:nth-child(5) td:nth-child(7)'), 'held-out bend');
  assert.match(await page.textContent('#tune-status'), /^Tuned in \d+\.\d s, \d+ runs in \d+ workers\.$/);
  await page.locator('#tune-panel').screenshot({ path: join(ARTIFACTS, 'tune-1366.png') });
  assert.deepEqual(await axeViolations(page, '#tune-panel'), []);

  await page.click('#tune-open');
  await page.waitForFunction((l) => location.hash === `#${l}`, r.link);
  assert.equal(await page.textContent('#digest'), JSON.parse(cli(['run', '--link', r.link])).digest);
  assert.deepEqual(errors, []);
  await page.close();
});

test('Cancel stops a tune between steps and leaves nothing changed', async (t) => {
  const { page, errors } = await openTune();
  const before = new URL(page.url()).hash;
  // A whole tune at these settings, timed first: the wait after Cancel
  // below is longer than that, so a tune that went on would have finished.
  await page.click('#tune-start');
  await page.waitForSelector('#tune-panel[data-result]', { timeout: 60000 });
  const whole = Number(await page.getAttribute('#tune-panel', 'data-seconds'));
  t.diagnostic(`a whole tune: ${whole} s`);
  await page.click('#tune-start');
  await page.waitForFunction(() => Number(document.getElementById('tune-progress').value) >= 1, null, { timeout: 30000 });
  await page.click('#tune-cancel');
  assert.equal(await page.textContent('#tune-status'), 'Tune cancelled; nothing was changed.');
  assert.equal(await page.getAttribute('#tune-panel', 'data-running'), null);
  assert.equal(await page.isEnabled('#tune-start'), true);
  assert.equal(await page.isHidden('#tune-cancel'), true);
  const progress = await page.getAttribute('#tune-progress', 'value');
  // No late result lands and the progress stops, for longer than a whole
  // tune took.
  await page.waitForTimeout(Math.max(2 * whole * 1000, 3000));
  assert.equal(await page.getAttribute('#tune-progress', 'value'), progress);
  assert.equal(await page.textContent('#tune-status'), 'Tune cancelled; nothing was changed.');
  assert.equal(await page.getAttribute('#tune-panel', 'data-result'), null);
  assert.equal(await page.isHidden('#tune-result'), true);
  assert.equal(new URL(page.url()).hash, before);
  assert.deepEqual(errors, []);
  await page.close();
});

test('bad ranges get the CLI’s one line, and a result fits a 390 px phone', async () => {
  const { page, errors } = await openTune({ width: 390, height: 844 });
  for (const [phi, mu, want] of [
    ['90:90:0', '', '--phi: `90:90:0` is an empty range (N = 0); allowed: LO:HI or LO:HI:N, N points from LO to HI, LO ≤ HI and N ≥ 1'],
    ['360:0:4', '', '--phi: `360:0:4` is an empty range (LO > HI); allowed: LO:HI or LO:HI:N, N points from LO to HI, LO ≤ HI and N ≥ 1'],
    ['0:360:4', '0:2', '--mu: `0:2` reaches outside the range of `mu`; allowed: LO and HI from 0 to 1'],
  ]) {
    await page.fill('#tune-phi', phi);
    await page.fill('#tune-mu', mu);
    await page.click('#tune-start');
    await page.waitForFunction(() => document.getElementById('tune-status').classList.contains('error'));
    assert.equal(await page.textContent('#tune-status'), want);
  }
  // A short tune's result fits the phone: only the tables scroll sideways.
  await page.fill('#tune-phi', '0:360:2');
  await page.fill('#tune-mu', '');
  await page.fill('#tune-seed', '6');
  await page.fill('#tune-generations', '6');
  await page.click('#tune-start');
  await page.waitForSelector('#tune-panel[data-result]', { timeout: 60000 });
  assert.equal(await page.evaluate(() => document.documentElement.scrollWidth), 390);
  await page.locator('#tune-panel').screenshot({ path: join(ARTIFACTS, 'tune-390.png') });
  assert.deepEqual(errors, []);
  await page.close();
});
