// The page's state lives in the URL fragment. These helpers read and write
// it; the core's link codec decides what a fragment means.

/** The fragment of `location`-like `{hash}` without its `#`. */
export function fragmentOf(loc) {
  const hash = loc?.hash ?? '';
  return hash.startsWith('#') ? hash.slice(1) : hash;
}

/**
 * A function that brings the address's fragment to `getLink()` soon, keeping
 * its path and query. Chrome refuses more than about 100 history updates in
 * 10 s, and a dragged slider re-simulates at every step: the address follows
 * at most once every `ms`, and always ends on the last state.
 */
export function addressFollower(getLink, ms = 250) {
  let timer = null;
  const write = () => {
    const hash = `#${getLink()}`;
    if (location.hash !== hash) history.replaceState(null, '', hash);
  };
  const follow = () => {
    if (timer !== null) return;
    timer = setTimeout(() => {
      timer = null;
      write();
    }, ms);
  };
  /** Brings the address to the link now, dropping a pending update. */
  follow.now = () => {
    if (timer !== null) clearTimeout(timer);
    timer = null;
    write();
  };
  return follow;
}

/** The page URL for `link` (a canonical `v=3&…` fragment), on `base`. */
export function urlFor(base, link) {
  const u = new URL(base);
  u.hash = link;
  return u.toString();
}
