// Bowden Lab offline: the service worker. The build (xtask/src/offline.rs)
// writes it to the site's root, so that it serves the whole site, after a
// line that defines BUILD = { version, files }: the build's version, a
// digest of its files, and every file it has.
//
// - install: every file of the build into the cache `bowden-lab-<version>`,
//   fetched past the HTTP cache. If the server has another build by the end
//   (it was rebuilt meanwhile), the install fails and the worker before
//   stays; the browser tries again on a later visit.
// - fetch: from that cache first, from the network for anything it lacks.
// - a page load first asks the server which build it has (build.json,
//   waiting at most CHECK_MS): offline, or too slow, or the same build, and
//   the page comes from the cache. Another build, and from then on this
//   worker takes every request from the network (the cache only where the
//   network fails), so that a reload after a rebuild shows the new build at
//   once, while the browser installs the new worker, which replaces this one.
// - activate: deletes every other build's cache and takes over open pages.

const PREFIX = 'bowden-lab-';
const CACHE = `${PREFIX}${BUILD.version}`;
const CHECK_MS = 1000;
const scope = new URL(self.registration.scope);
let outdated = false;

/** The cache's key for a URL: no fragment, and a folder is its index.html. */
function key(url) {
  const u = new URL(url);
  u.hash = '';
  if (u.pathname.endsWith('/')) u.pathname += 'index.html';
  return u.href;
}

/** The version of the build the server has, or null (offline, slow, no answer). */
async function serverBuild() {
  const abort = new AbortController();
  const timer = setTimeout(() => abort.abort(), CHECK_MS);
  try {
    const response = await fetch(new URL('build.json', scope), { cache: 'no-store', signal: abort.signal });
    return response.ok ? (await response.json()).version : null;
  } catch {
    return null;
  } finally {
    clearTimeout(timer);
  }
}

self.addEventListener('install', (event) => {
  event.waitUntil(
    (async () => {
      try {
        const cache = await caches.open(CACHE);
        await cache.addAll(BUILD.files.map((file) => new Request(new URL(file, scope), { cache: 'reload' })));
        const now = await serverBuild();
        if (now !== BUILD.version) throw new Error(`the server has build ${now} now, not ${BUILD.version}`);
      } catch (err) {
        await caches.delete(CACHE);
        throw err;
      }
      await self.skipWaiting();
    })(),
  );
});

self.addEventListener('activate', (event) => {
  event.waitUntil(
    (async () => {
      for (const name of await caches.keys()) {
        if (name.startsWith(PREFIX) && name !== CACHE) await caches.delete(name);
      }
      await self.clients.claim();
    })(),
  );
});

self.addEventListener('fetch', (event) => {
  const { request } = event;
  // Another origin's, or not a read: the browser's own business.
  if (request.method !== 'GET' || !request.url.startsWith(scope.href)) return;
  event.respondWith(respond(request));
});

async function respond(request) {
  if (request.mode === 'navigate' && !outdated) {
    const now = await serverBuild();
    if (now !== null && now !== BUILD.version) {
      outdated = true;
      self.registration.update().catch(() => {});
    }
  }
  // `caches.match` with a name, not `caches.open`: that would make again a
  // cache the next worker has deleted.
  const cached = () => caches.match(key(request.url), { cacheName: CACHE });
  if (!outdated) {
    const hit = await cached();
    if (hit) return hit;
    return fetch(request);
  }
  try {
    return await fetch(request);
  } catch (err) {
    const hit = await cached();
    if (hit) return hit;
    throw err;
  }
}
