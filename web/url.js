// The page's state lives in the URL fragment. These helpers read and write
// it; the core's link codec decides what a fragment means.

/** The fragment of `location`-like `{hash}` without its `#`. */
export function fragmentOf(loc) {
  const hash = loc?.hash ?? '';
  return hash.startsWith('#') ? hash.slice(1) : hash;
}

/** The page URL for `link` (a canonical `v=2&…` fragment), on `base`. */
export function urlFor(base, link) {
  const u = new URL(base);
  u.hash = link;
  return u.toString();
}
