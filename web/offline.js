// Offline: registers the service worker that the build writes at the site's
// root (sw.js, from web/sw.js), which keeps this build in the browser after
// one visit. Where service workers are not to be had (an insecure origin,
// file://, a browser without them, a refusal), the page works as before,
// online only. Says how it went in `data-offline` on <html>.

/** Registers the worker; resolves to 'registered', 'unavailable' or 'failed: …'. */
export async function registerOffline() {
  const root = document.documentElement;
  if (!window.isSecureContext || !('serviceWorker' in navigator)) {
    root.dataset.offline = 'unavailable';
    return root.dataset.offline;
  }
  try {
    await navigator.serviceWorker.register(new URL('../sw.js', import.meta.url), { scope: new URL('../', import.meta.url).href });
    root.dataset.offline = 'registered';
  } catch (err) {
    root.dataset.offline = `failed: ${err?.message ?? err}`;
  }
  return root.dataset.offline;
}
