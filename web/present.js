// Presentation mode, for a lecture hall: large type in the page, the plots
// and the drawing; a high-contrast palette (style.css, [data-present]); and
// full screen. The P key toggles it, outside text fields.

import { setPlotTypeScale } from './plots.js';

/** The plots' type scale in presentation mode: 12 px ticks become 18 px. */
export const PRESENT_TYPE_SCALE = 1.5;

export class Presentation {
  /**
   * `rebuild()` builds the plots again with the new type scale;
   * `mechanism` is the drawing (its `setPresenting`).
   */
  constructor({ rebuild, mechanism }) {
    this.rebuild = rebuild;
    this.mechanism = mechanism;
    this.on = false;
    this.button = document.getElementById('present');
    this.button.addEventListener('click', () => this.toggle());
    document.addEventListener('keydown', (e) => {
      if (e.key !== 'p' && e.key !== 'P') return;
      if (e.ctrlKey || e.metaKey || e.altKey) return;
      const t = e.target;
      if (t instanceof HTMLElement && (t.isContentEditable || ['INPUT', 'SELECT', 'TEXTAREA'].includes(t.tagName))) return;
      this.toggle();
    });
  }

  toggle() {
    this.set(!this.on);
  }

  set(on) {
    if (on === this.on) return;
    this.on = on;
    const root = document.documentElement;
    if (on) root.dataset.present = 'true';
    else delete root.dataset.present;
    this.button.setAttribute('aria-pressed', String(on));
    this.button.textContent = on ? 'Leave presentation' : 'Present';
    setPlotTypeScale(on ? PRESENT_TYPE_SCALE : 1);
    this.rebuild();
    this.mechanism.setPresenting(on);
    // Full screen needs a user gesture; a page that refuses it still
    // presents, in its window.
    if (on && !document.fullscreenElement) {
      document.documentElement.requestFullscreen?.().catch(() => {});
    } else if (!on && document.fullscreenElement) {
      document.exitFullscreen?.().catch(() => {});
    }
  }
}
