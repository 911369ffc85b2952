// Unit tests of the embed page's address and its iframe snippet.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { DEFAULT_PLOT, embedUrl, fullPageUrl, iframeSnippet, plotFromQuery } from '../../web/embed-link.js';

const PLOTS = ['theta', 'velocity', 'torque', 'phase', 'observer'];

test('the embed URL is beside the page that asks, with the link as its fragment', () => {
  for (const page of ['https://example.org/lab/', 'https://example.org/lab/index.html', 'https://example.org/lab/?x=1#v=2&phi_deg=1']) {
    assert.equal(embedUrl(page, 'v=2&phi_deg=90'), 'https://example.org/lab/embed.html#v=2&phi_deg=90', page);
  }
  assert.equal(embedUrl('http://127.0.0.1:8000/#v=2', 'v=2'), 'http://127.0.0.1:8000/embed.html#v=2');
});

test('the embed URL names its plot only when it is not the default', () => {
  assert.equal(embedUrl('https://example.org/', 'v=2', DEFAULT_PLOT), 'https://example.org/embed.html#v=2');
  assert.equal(embedUrl('https://example.org/', 'v=2&ctrl=pid', 'velocity'), 'https://example.org/embed.html?plot=velocity#v=2&ctrl=pid');
});

test('the full page is the embed page\'s folder, with the link and without the embed\'s query', () => {
  assert.equal(fullPageUrl('https://example.org/lab/embed.html?plot=phase#v=2&phi_deg=1', 'v=2&phi_deg=90'), 'https://example.org/lab/#v=2&phi_deg=90');
});

test('the plot key gives a named plot, the default when absent, and a message naming the allowed ones otherwise', () => {
  assert.deepEqual(plotFromQuery('', PLOTS), { plot: 'theta', error: null });
  assert.deepEqual(plotFromQuery('?plot=', PLOTS), { plot: 'theta', error: null });
  assert.deepEqual(plotFromQuery('?plot=phase', PLOTS), { plot: 'phase', error: null });
  const unknown = { plot: 'theta', error: '`plot` names no plot; allowed: theta, velocity, torque, phase, observer' };
  assert.deepEqual(plotFromQuery('?plot=Phase', PLOTS), unknown);
  // Text from the address is not repeated: it could be anything.
  assert.deepEqual(plotFromQuery(`?plot=${encodeURIComponent('a\nb\u202e')}`, PLOTS), unknown);
});

test('the snippet writes every & of the link as &amp; and quotes its attributes', () => {
  const src = 'https://example.org/embed.html#v=2&exp=sine&amp_deg=45';
  assert.equal(
    iframeSnippet(src, { width: 560, height: 420, title: 'Bowden Lab: "θ" <here>' }),
    '<iframe src="https://example.org/embed.html#v=2&amp;exp=sine&amp;amp_deg=45" width="560" height="420" title="Bowden Lab: &quot;θ&quot; &lt;here&gt;" loading="lazy"></iframe>',
  );
});
