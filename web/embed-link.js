// The embed page's address and its iframe snippet. The fragment is the
// experiment link, exactly as on the full page; the query holds the embed's
// own key, `plot`, so that the fragment stays a link the CLI reads. No DOM
// here, so node --test can check it.

/** The embed page, beside the full page. */
export const EMBED_PAGE = 'embed.html';

/** The plot an embed shows when its address names none. */
export const DEFAULT_PLOT = 'theta';

/** The frame sizes the Embed dialog offers, the first by default (CSS px). */
export const EMBED_SIZES = [
  { width: 560, height: 420 },
  { width: 800, height: 600 },
];

/**
 * The embed page's URL for `link` (a `v=3&…` fragment) showing `plot`,
 * resolved against `pageHref`, the address of the page that asks: a site
 * served from a folder embeds from that folder.
 */
export function embedUrl(pageHref, link, plot = DEFAULT_PLOT) {
  const u = new URL(EMBED_PAGE, pageHref);
  if (plot !== DEFAULT_PLOT) u.searchParams.set('plot', plot);
  u.hash = link;
  return u.toString();
}

/** The full page's URL for `link`, from the embed page at `embedHref`. */
export function fullPageUrl(embedHref, link) {
  const u = new URL('./', embedHref);
  u.hash = link;
  return u.toString();
}

/**
 * The plot an embed address asks for: `{plot, error}`. `search` is its query
 * (`?plot=velocity`), `names` the plots there are. A name that is not one
 * gets the default and a message that says what is allowed (it does not
 * repeat the address's text, which could be anything).
 */
export function plotFromQuery(search, names) {
  const asked = new URLSearchParams(search).get('plot');
  if (asked === null || asked === '') return { plot: DEFAULT_PLOT, error: null };
  if (names.includes(asked)) return { plot: asked, error: null };
  return { plot: DEFAULT_PLOT, error: `\`plot\` names no plot; allowed: ${names.join(', ')}` };
}

/** `text` for a double-quoted HTML attribute. */
function attribute(text) {
  return text.replaceAll('&', '&amp;').replaceAll('"', '&quot;').replaceAll('<', '&lt;').replaceAll('>', '&gt;');
}

/**
 * The HTML that frames the embed at `src`. Each `&` of the link is written
 * `&amp;`: a bare one can read as a character reference (`&amp_deg=` would
 * lose its key).
 */
export function iframeSnippet(src, { width, height, title }) {
  return `<iframe src="${attribute(src)}" width="${width}" height="${height}" title="${attribute(title)}" loading="lazy"></iframe>`;
}
