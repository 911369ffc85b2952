// The full page's Embed dialog: the iframe snippet for the current run, in
// a read-only box with a Copy button. The snippet's src is the embed page
// beside this page, with this run's link as its fragment.

import { EMBED_SIZES, DEFAULT_PLOT, embedUrl, iframeSnippet } from './embed-link.js';
import { RUN_PLOTS } from './run-view.js';

const $ = (id) => document.getElementById(id);

/** Wires the Embed button and its dialog. `getLink()`: the current run's link. */
export function setupEmbedDialog({ getLink }) {
  const dialog = $('embed-dialog');
  const plotMenu = $('embed-plot');
  const sizeMenu = $('embed-size');
  const snippet = $('embed-snippet');
  const status = $('embed-status');
  for (const [name, spec] of Object.entries(RUN_PLOTS)) {
    const option = new Option(spec.title, name, name === DEFAULT_PLOT, name === DEFAULT_PLOT);
    plotMenu.append(option);
  }
  EMBED_SIZES.forEach(({ width, height }, i) => sizeMenu.append(new Option(`${width} × ${height}`, String(i))));

  const update = () => {
    const src = embedUrl(location.href, getLink(), plotMenu.value);
    const size = EMBED_SIZES[Number(sizeMenu.value)];
    snippet.value = iframeSnippet(src, { ...size, title: `Bowden Lab: ${RUN_PLOTS[plotMenu.value].title}` });
    $('embed-open').href = src;
    status.textContent = '';
  };
  plotMenu.addEventListener('change', update);
  sizeMenu.addEventListener('change', update);
  $('open-embed').addEventListener('click', () => {
    update();
    dialog.showModal();
  });
  $('embed-copy').addEventListener('click', async () => {
    snippet.select();
    try {
      await navigator.clipboard.writeText(snippet.value);
      status.textContent = 'Copied.';
    } catch {
      status.textContent = 'Select the text and copy it.';
    }
  });
  $('close-embed').addEventListener('click', () => dialog.close());
}
