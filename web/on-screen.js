// Drawing only what can be seen: a plot below the fold is not redrawn at
// every slider change, but once, with its latest data, when it scrolls into
// view (or within a margin of it). In software rendering each canvas a frame
// touches costs a copy of its pixels, so this is most of a slider change's
// paint.

export class OnScreen {
  /** `margin`: how far outside the viewport still counts as on screen. */
  constructor(margin = '200px') {
    this.shown = new Set();
    this.waiting = new Map();
    this.observer = new IntersectionObserver(
      (entries) => {
        for (const entry of entries) {
          if (!entry.isIntersecting) {
            this.shown.delete(entry.target);
            continue;
          }
          this.shown.add(entry.target);
          const jobs = this.waiting.get(entry.target);
          if (!jobs) continue;
          this.waiting.delete(entry.target);
          for (const job of jobs.values()) job();
        }
      },
      { rootMargin: `${margin} 0px` },
    );
  }

  /** Starts following `el`. Until its first report it counts as off screen. */
  watch(el) {
    this.observer.observe(el);
  }

  /**
   * Runs `job` now if `el` is on screen; otherwise when it comes on. Of the
   * waiting jobs of one `kind` only the latest runs; jobs of different kinds
   * run in the order they were first asked for.
   */
  when(el, kind, job) {
    if (this.shown.has(el)) {
      job();
      return;
    }
    let jobs = this.waiting.get(el);
    if (!jobs) this.waiting.set(el, (jobs = new Map()));
    jobs.set(kind, job);
  }

  /** Stops following `el` (a plot that was rebuilt) and drops its jobs. */
  forget(el) {
    this.observer.unobserve(el);
    this.shown.delete(el);
    this.waiting.delete(el);
  }

  /** Runs every waiting job now (before printing: paper has no viewport). */
  flush() {
    const waiting = [...this.waiting.values()];
    this.waiting.clear();
    for (const jobs of waiting) for (const job of jobs.values()) job();
  }
}
