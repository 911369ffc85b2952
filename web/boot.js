// The page's first script. It lets the browser paint the page's frame (the
// HTML and its style sheets) before it fetches, parses and runs the
// simulator: main.js, its modules and the wasm. Loaded at once, those land
// in the same stretch of the main thread as the first style and layout, and
// on a cold load on two cores that stretch ran over 50 ms.

const status = document.getElementById('status');
let started = false;

function start() {
  if (started) return;
  started = true;
  import('./main.js').catch((err) => {
    // main.js reports its own errors; this is one of loading it: a module
    // that did not arrive or does not parse.
    status.textContent = `The simulator could not load: ${err?.message ?? err}. Reload the page; if it persists, the site's files are incomplete.`;
    status.classList.add('error');
    console.error(err);
  });
}

// After the first frame: a task queued from requestAnimationFrame runs once
// that frame is painted. A tab in the background paints no frames: there it
// starts at once, and a timer starts it if no frame comes.
if (document.visibilityState === 'hidden') start();
else {
  requestAnimationFrame(() => setTimeout(start, 0));
  setTimeout(start, 250);
}
